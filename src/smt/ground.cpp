#include "smt/ground.h"

#include <algorithm>
#include <functional>
#include <fmt/format.h>

#include "frontend/builtins.h"
#include "smt/tuples.h"
#include "wp/arith.h"
#include "world/sort_domains.h"

namespace tampc::smt {

using frontend::Builtin;
using wp::Kind;
using wp::Term;

std::optional<bool> valuesEqual(Value a, Value b) {
  if (!a.defined() || !b.defined()) return std::nullopt;
  return a.tag == b.tag && a.v == b.v && (a.tag != Value::Tag::Entity || a.sort == b.sort);
}

namespace {

// The language's operators on known values, shared by the two evaluators (evalNode on nodes,
// valueOf on terms): an atom over an undefined value is false, and arithmetic that overflows has
// no value (so every atom over it is false).
Value compareValues(GKind kind, Value a, Value b) {  // Eq, Ne, Lt, Le
  if (!a.defined() || !b.defined()) return Value::boolean(false);
  if (kind == GKind::Eq) return Value::boolean(*valuesEqual(a, b));
  if (kind == GKind::Ne) return Value::boolean(!*valuesEqual(a, b));
  if (a.tag != Value::Tag::Int || b.tag != Value::Tag::Int) return Value::boolean(false);
  return Value::boolean(kind == GKind::Lt ? a.v < b.v : a.v <= b.v);
}

Value arithmetic(GKind kind, Value a, Value b) {  // Add, Sub, Mul, Div, Mod
  if (a.tag != Value::Tag::Int || b.tag != Value::Tag::Int) return Value::undefined();
  Kind op = kind == GKind::Add   ? Kind::Add
            : kind == GKind::Sub ? Kind::Sub
            : kind == GKind::Div ? Kind::Div
            : kind == GKind::Mod ? Kind::Mod
                                 : Kind::Mul;
  auto r = wp::checkedArith(op, a.v, b.v);
  return r ? Value::integer(*r) : Value::undefined();
}

Value negated(Value a) {
  if (a.tag != Value::Tag::Int) return Value::undefined();
  auto r = wp::checkedNeg(a.v);
  return r ? Value::integer(*r) : Value::undefined();
}

// The values of an application's arguments: on the stack for up to four (every builtin and state
// symbol of the stdlib), which grounding and evaluation meet at every instance of a quantifier.
class ArgumentValues {
 public:
  explicit ArgumentValues(std::size_t count)
      : many_(count > fixed_.size() ? count : 0),
        values_(many_.empty() ? std::span<Value>(fixed_.data(), count) : std::span<Value>(many_)) {}
  ArgumentValues(const ArgumentValues&) = delete;  // values_ points into this object
  ArgumentValues& operator=(const ArgumentValues&) = delete;

  Value& operator[](std::size_t i) { return values_[i]; }
  std::span<const Value> all() const { return values_; }

 private:
  std::array<Value, 4> fixed_;
  std::vector<Value> many_;
  std::span<Value> values_;
};

}  // namespace

// ---------------------------------------------------------------------------------------------
// GroundQuery: building

struct GroundQuery::Env {
  // Quantifier variables, innermost last; the names are the binders' own.
  std::vector<std::pair<const std::string*, Value>> bound;
  // The arguments of the nodes being grounded, innermost last: each level uses the tail it
  // pushed, by index, since deeper levels may grow the vector.
  std::vector<GId> args;
};

namespace {

// The node lists of finished queries. A planner makes one query after another, each growing its
// list to a few hundred nodes; a new query that takes a finished one's storage writes into memory
// already allocated and in cache, instead of copying its list at every doubling.
std::vector<std::vector<GNode>>& recycledNodeLists() {
  thread_local std::vector<std::vector<GNode>> lists;
  return lists;
}

constexpr std::size_t kRecycledLists = 4;                    // queries alive at once, about
constexpr std::size_t kMaxRecycledNodes = std::size_t{1} << 16;  // larger lists are freed

}  // namespace

GroundQuery::~GroundQuery() {
  auto& lists = recycledNodeLists();
  if (nodes_.capacity() == 0 || nodes_.capacity() > kMaxRecycledNodes || lists.size() >= kRecycledLists) return;
  nodes_.clear();
  lists.push_back(std::move(nodes_));
}

GroundQuery::GroundQuery(const WorldView& world, const StateView& state) : world_(world), state_(&state) {
  if (auto& lists = recycledNodeLists(); !lists.empty()) {
    nodes_ = std::move(lists.back());
    lists.pop_back();
  }
  for (bool b : {true, false}) {
    GNode n;
    n.kind = GKind::Const;
    n.value = Value::boolean(b);
    (b ? true_ : false_) = static_cast<GId>(nodes_.size());
    nodes_.push_back(n);
  }
}

std::uint32_t GroundQuery::addHole(const std::string& name, Sort sort) {
  auto index = static_cast<std::uint32_t>(holes_.size());
  HoleInfo info{name, sort, {}, world_.finite(sort.base)};
  if (info.finite) {
    if (sort.optional) {
      std::vector<Value> values = world_.entities(sort.base);
      values.push_back(Value::none());
      info.domain = std::move(values);
    } else {
      info.domain = HoleDomain::shared(world_.entities(sort.base));
    }
  }
  holes_.push_back(std::move(info));
  holeIds_[name] = index;
  return index;
}

std::optional<std::uint32_t> GroundQuery::findHole(const std::string& name) const {
  auto it = holeIds_.find(name);
  if (it == holeIds_.end()) return std::nullopt;
  return it->second;
}

std::uint64_t GroundQuery::cellKey(std::size_t symbol, std::span<const Value> args) {
  std::uint64_t key = symbol * 0x9e3779b97f4a7c15ull;
  for (const Value& v : args) key = (key ^ (static_cast<std::uint64_t>(v.v) * 31 + static_cast<std::uint64_t>(v.tag))) * 0x100000001b3ull;
  return key;
}

void GroundQuery::openCell(std::size_t symbol, std::vector<Value> args, std::uint32_t hole) {
  openIndex_[cellKey(symbol, args)].push_back(static_cast<std::uint32_t>(openCells_.size()));
  auto& holes = openHoles_[symbol];
  if (!std::binary_search(holes.begin(), holes.end(), hole)) holes.insert(std::lower_bound(holes.begin(), holes.end(), hole), hole);
  openCells_.push_back(OpenCell{symbol, std::move(args), hole});
}

const GroundQuery::OpenCell* GroundQuery::openCell(std::size_t symbol, std::span<const Value> args) const {
  auto it = openIndex_.find(cellKey(symbol, args));
  if (it == openIndex_.end()) return nullptr;
  for (std::uint32_t i : it->second) {
    const OpenCell& c = openCells_[i];
    if (c.symbol == symbol && std::equal(c.args.begin(), c.args.end(), args.begin(), args.end())) return &c;
  }
  return nullptr;
}

void GroundQuery::setState(const StateView& state) {
  state_ = &state;
  // Symbol ids come from the view: cached by name and by term node, and the quantifier shapes
  // that failed to index may index on another view.
  stateIds_.clear();
  stateNodes_.clear();
  shapeCache_.clear();
}

void GroundQuery::addConjunct(const wp::Term& formula, std::size_t label) {
  Env env;
  grounding_ = label;
  conjuncts_.push_back(Conjunct{ground(formula, env), label});
  grounding_.reset();
}

Value GroundQuery::evaluate(const wp::Term& t) {
  Env env;
  return valueOf(t, env);
}

// What ground() would fold `t` to when nothing in it is open, computed without making nodes:
// execution evaluates every assignment and assert of a segment this way.
Value GroundQuery::valueOf(const Term& t, Env& env) {
  auto truth = [&](const Term& arg) { return valueOf(arg, env).isTrue(); };
  switch (t.kind()) {
    case Kind::IntConst: return Value::integer(t.intValue());
    case Kind::BoolConst: return Value::boolean(t.boolValue());
    case Kind::NoneConst: return Value::none();
    case Kind::Var:
    case Kind::Hole: {
      if (t.kind() == Kind::Var)
        for (auto it = env.bound.rbegin(); it != env.bound.rend(); ++it)
          if (*it->first == t.name()) return it->second;
      const auto& known = t.kind() == Kind::Var ? vars_ : fixed_;
      if (auto found = known.find(t.name()); found != known.end()) return found->second;
      break;  // an open hole, or an unbound variable: ground() says which
    }
    case Kind::App: {
      ArgumentValues args(t.arity());
      for (std::size_t i = 0; i < t.arity(); ++i) args[i] = valueOf(t.arg(i), env);
      if (t.symbol() == wp::SymbolKind::Builtin) return apply(LookupFn{false, static_cast<std::size_t>(t.builtin()), t.isBool()}, args.all());
      if (t.symbol() == wp::SymbolKind::State && openCells_.empty()) {
        auto id = stateIds_.find(t.name());
        if (id == stateIds_.end()) {
          auto symbol = state_->symbolId(t.name());
          if (!symbol) break;
          id = stateIds_.emplace(t.name(), *symbol).first;
        }
        return apply(LookupFn{true, id->second, t.isBool()}, args.all());
      }
      break;
    }
    case Kind::Ite: return valueOf(t.arg(truth(t.arg(0)) ? 1 : 2), env);
    case Kind::Not: return Value::boolean(!truth(t.arg(0)));
    case Kind::And:  // like ground(), the first part that is not true is the value (undefined stays so)
      for (const auto& arg : t.args())
        if (Value v = valueOf(arg, env); !v.isTrue()) return v;
      return Value::boolean(true);
    case Kind::Or:
      for (const auto& arg : t.args())
        if (truth(arg)) return Value::boolean(true);
      return Value::boolean(false);
    case Kind::Implies: return truth(t.arg(0)) ? valueOf(t.arg(1), env) : Value::boolean(true);
    case Kind::Iff: {
      Value a = valueOf(t.arg(0), env), b = valueOf(t.arg(1), env);
      return compareValues(GKind::Eq, a, b);
    }
    case Kind::Eq: case Kind::Ne: case Kind::Lt: case Kind::Le: case Kind::Gt: case Kind::Ge: {
      Value a = valueOf(t.arg(0), env), b = valueOf(t.arg(1), env);
      switch (t.kind()) {
        case Kind::Eq: return compareValues(GKind::Eq, a, b);
        case Kind::Ne: return compareValues(GKind::Ne, a, b);
        case Kind::Lt: return compareValues(GKind::Lt, a, b);
        case Kind::Le: return compareValues(GKind::Le, a, b);
        case Kind::Gt: return compareValues(GKind::Lt, b, a);
        default: return compareValues(GKind::Le, b, a);
      }
    }
    case Kind::Add: case Kind::Mul: {
      Value acc = Value::integer(t.kind() == Kind::Add ? 0 : 1);
      for (std::size_t i = 0; i < t.arity(); ++i) {
        Value v = valueOf(t.arg(i), env);
        acc = i == 0 ? v : arithmetic(t.kind() == Kind::Add ? GKind::Add : GKind::Mul, acc, v);
      }
      return acc;
    }
    case Kind::Sub: return arithmetic(GKind::Sub, valueOf(t.arg(0), env), valueOf(t.arg(1), env));
    case Kind::Div: return arithmetic(GKind::Div, valueOf(t.arg(0), env), valueOf(t.arg(1), env));
    case Kind::Mod: return arithmetic(GKind::Mod, valueOf(t.arg(0), env), valueOf(t.arg(1), env));
    case Kind::Neg: return negated(valueOf(t.arg(0), env));
    case Kind::Forall:
    case Kind::Exists: {
      bool finite = true;
      for (const auto& b : t.binders()) finite = finite && world_.finite(b.sort.base);
      if (!finite) break;
      return quantifierValue(t, env);
    }
    case Kind::Lambda: case Kind::Sum: case Kind::Prod: case Kind::Count: case Kind::Min: case Kind::Max:
      break;  // ground() refuses them
  }
  // What has no value here (an open hole or cell, a function without a definition): grounding
  // reports it precisely.
  GId g = ground(t, env);
  if (nodes_[g].kind != GKind::Const) throw GroundError("a term with an open hole where a value is needed");
  return nodes_[g].value;
}

// valueOf() of a quantifier over finite sorts. Not inlined there: valueOf recurses through
// every subterm, and each level would pay for this loop's stack space.
[[gnu::noinline]] Value GroundQuery::quantifierValue(const Term& t, Env& env) {
  if (auto indexed = valueIndexed(t, env)) return *indexed;
  const bool isForall = t.kind() == Kind::Forall;
  const auto& binders = t.binders();
  const std::size_t mark = env.bound.size();
  Value result = Value::boolean(isForall);
  const std::vector<Value>* range = narrowedRange(t, env);
  auto domains = [&](std::size_t i) -> const std::vector<Value>& {
    return range ? *range : world_.entities(binders[i].sort.base);
  };
  // Like ground(), the instance that decides is the value.
  forEachTuple(binders.size(), domains, [&](std::span<const Value> tuple) {
    if (budget_) budget_->tick();
    env.bound.resize(mark);
    for (std::size_t i = 0; i < binders.size(); ++i) env.bound.emplace_back(&binders[i].name, tuple[i]);
    Value v = valueOf(t.body(), env);
    if (v.isTrue() == isForall) return true;
    result = v;
    return false;
  });
  env.bound.resize(mark);
  return result;
}

GId GroundQuery::constant(Value value) {
  // Interned: grounding folds most of a formula into constants, one per evaluated subterm, and
  // equal values need one node. Truth values, the most frequent, skip the hash.
  if (value.tag == Value::Tag::Bool) return value.isTrue() ? true_ : false_;
  if (value.tag == Value::Tag::Entity) {  // dense indices: a table per sort
    auto& table = entityConstants_[static_cast<std::size_t>(value.sort)];
    if (value.index() >= table.size()) table.resize(value.index() + 1, kNoNode);
    GId& slot = table[value.index()];
    if (slot == kNoNode) {
      GNode n;
      n.kind = GKind::Const;
      n.value = value;
      slot = pushNode(n);
    }
    return slot;
  }
  if (auto it = constants_.find(value); it != constants_.end()) return it->second;
  GNode n;
  n.kind = GKind::Const;
  n.value = value;
  GId id = pushNode(n);
  constants_.emplace(value, id);
  return id;
}

GId GroundQuery::holeRef(std::uint32_t hole) {
  // Interned like constants: one node per hole.
  if (hole >= holeRefs_.size()) holeRefs_.resize(hole + 1, kNoNode);
  if (holeRefs_[hole] != kNoNode) return holeRefs_[hole];
  GNode n;
  n.kind = GKind::Hole;
  n.a = hole;
  charge(sizeof(std::uint32_t));
  n.holes = holeArena_.copy(std::span<const std::uint32_t>(&hole, 1));
  return holeRefs_[hole] = pushNode(n);
}

GId GroundQuery::make(GKind kind, std::span<const GId> args, std::uint32_t a) {
  // And/Or absorb their constants, so a decided part never reaches the search or Z3.
  if (kind == GKind::And || kind == GKind::Or) {
    bool unit = kind == GKind::And;
    keptScratch_.clear();
    for (GId arg : args) {
      const GNode& n = nodes_[arg];
      if (n.kind == GKind::Const) {
        if (n.value.isTrue() != unit) return unit ? false_ : true_;
        continue;
      }
      keptScratch_.push_back(arg);
    }
    if (keptScratch_.empty()) return unit ? true_ : false_;
    if (keptScratch_.size() == 1) return keptScratch_[0];
    if (unit)
      if (GId combined = combineExclusions(keptScratch_); combined != kNoNode) return combined;
    args = keptScratch_;
  }
  if (kind == GKind::Ite && nodes_[args[0]].kind == GKind::Const)
    return nodes_[args[0]].value.isTrue() ? args[1] : args[2];
  holeScratch_.clear();
  for (GId arg : args) {
    const auto& hs = nodes_[arg].holes;
    if (hs.empty()) continue;
    mergeScratch_.clear();
    std::set_union(holeScratch_.begin(), holeScratch_.end(), hs.begin(), hs.end(), std::back_inserter(mergeScratch_));
    holeScratch_.swap(mergeScratch_);
  }
  if (kind == GKind::Lookup && lookups_[a].state)  // it may read any open cell of its symbol
    if (auto open = openHoles_.find(lookups_[a].symbol); open != openHoles_.end()) {
      mergeScratch_.clear();
      std::set_union(holeScratch_.begin(), holeScratch_.end(), open->second.begin(), open->second.end(),
                     std::back_inserter(mergeScratch_));
      holeScratch_.swap(mergeScratch_);
    }
  GNode n;
  n.kind = kind;
  n.a = a;
  n.args = args;  // only read while folding; copied into the arena below
  if (holeScratch_.empty()) return constant(evalNode(n, {}).value_or(Value::undefined()));  // everything known: fold
  charge(args.size() * sizeof(GId) + holeScratch_.size() * sizeof(std::uint32_t));
  n.args = argArena_.copy(args);
  n.holes = holeArena_.copy(holeScratch_);
  return pushNode(n);
}

GId GroundQuery::pushNode(const GNode& n) {
  charge(sizeof(GNode));
  nodes_.push_back(n);
  return static_cast<GId>(nodes_.size() - 1);
}

// Counts the bytes a new node or list takes, and stops before the formula outgrows the budget.
// Called before the allocation, so the budget's limit is never passed.
void GroundQuery::charge(std::size_t bytes) {
  bytes_ += bytes;
  if (!budget_) return;
  budget_->tick();
  if (bytes_ <= budget_->memoryBytes()) return;
  const std::size_t mb = budget_->memoryBytes() >> 20;
  throw LimitReached(LimitReached::Kind::Memory,
                     grounding_ ? fmt::format("grounding a requirement needs more than {} MB of nodes "
                                              "(`--ground-memory` sets the budget)", mb)
                                : fmt::format("deciding a query needs more than {} MB of nodes "
                                              "(`--ground-memory` sets the budget)", mb),
                     grounding_);
}

std::uint32_t GroundQuery::lookupTable(bool state, std::size_t symbol, bool boolean) {
  for (std::uint32_t i = 0; i < lookups_.size(); ++i)
    if (lookups_[i].state == state && lookups_[i].symbol == symbol) return i;
  lookups_.push_back(LookupFn{state, symbol, boolean});
  return static_cast<std::uint32_t>(lookups_.size() - 1);
}

// A Bool function at `none` or at an undefined argument is false, not undefined: formulas
// always have a truth value (wp/defined.h).
Value GroundQuery::apply(const LookupFn& fn, std::span<const Value> args) const {
  Value v;
  if (!fn.state) {
    v = world_.builtin(static_cast<int>(fn.symbol), args);
  } else {
    bool hasCell = true;
    for (const auto& arg : args)
      if (arg.tag != Value::Tag::Entity && arg.tag != Value::Tag::Int && arg.tag != Value::Tag::Bool)
        hasCell = false;  // a state function of `none`
    if (hasCell) v = state_->read(fn.symbol, args);
  }
  if (fn.boolean && !v.defined()) return Value::boolean(false);
  return v;
}

Value GroundQuery::lookup(std::uint32_t table, std::span<const Value> args) const {
  return apply(lookups_[table], args);
}

bool valueLess(const Value& a, const Value& b) {
  return std::tie(a.tag, a.sort, a.v) < std::tie(b.tag, b.sort, b.v);
}

std::optional<std::uint32_t> GroundQuery::openCellHole(std::uint32_t table, std::span<const Value> args) const {
  if (!lookups_[table].state) return std::nullopt;
  const OpenCell* open = openCell(lookups_[table].symbol, args);
  if (!open) return std::nullopt;
  return open->hole;
}

bool GroundQuery::inDomain(std::uint32_t hole, Value value) const {
  if (!value.defined()) return false;
  const auto& info = holes_[hole];
  if (!info.finite) return value.tag == Value::Tag::Int || value.tag == Value::Tag::Bool;
  // Domains are only narrowed or reordered, never given values of another sort, so one as large
  // as its whole sort holds every entity of it (a Path hole's domain is every route: searching
  // it was most of a large world's query).
  if (value.tag == Value::Tag::Entity && value.sort == info.sort.base &&
      info.domain.size() == world_.entities(info.sort.base).size() + (info.sort.optional ? 1 : 0))
    return true;
  return std::find(info.domain.begin(), info.domain.end(), value) != info.domain.end();
}

// Grounding: each term kind group has its own function, and ground() only dispatches. The
// groups make their nodes in the order the single switch did (arguments left to right, a
// decided part stopping before the rest), since node order is search order.
GId GroundQuery::ground(const Term& t, Env& env) {
  switch (t.kind()) {
    case Kind::IntConst: return constant(Value::integer(t.intValue()));
    case Kind::BoolConst: return t.boolValue() ? true_ : false_;
    case Kind::NoneConst: return constant(Value::none());
    case Kind::Var: return groundVar(t, env);
    case Kind::Hole: return groundHole(t);
    case Kind::App: return groundApp(t, env);
    case Kind::Ite: case Kind::Not: case Kind::And: case Kind::Or: case Kind::Implies: case Kind::Iff:
      return groundConnective(t, env);
    case Kind::Eq: case Kind::Ne: case Kind::Lt: case Kind::Le: case Kind::Gt: case Kind::Ge:
      return groundComparison(t, env);
    case Kind::Add: case Kind::Mul: case Kind::Sub: case Kind::Neg: case Kind::Div: case Kind::Mod:
      return groundArithmetic(t, env);
    case Kind::Forall:
    case Kind::Exists: return groundQuantifier(t, env);
    case Kind::Lambda: case Kind::Sum: case Kind::Prod: case Kind::Count: case Kind::Min: case Kind::Max:
      // A range of Int does not ground; runtime/supported.h refuses it before the search (E0507).
      throw GroundError("a `sum`, `prod`, `count`, `min` or `max` over a range of Int");
  }
  throw GroundError("unknown term kind");
}

GId GroundQuery::groundVar(const Term& t, const Env& env) {
  for (auto it = env.bound.rbegin(); it != env.bound.rend(); ++it)
    if (*it->first == t.name()) return constant(it->second);
  auto found = vars_.find(t.name());
  if (found == vars_.end()) throw GroundError(fmt::format("`{}` has no value here", t.name()));
  return constant(found->second);
}

GId GroundQuery::groundHole(const Term& t) {
  if (auto known = holeNodes_.find(t.node()); known != holeNodes_.end()) return known->second.second;
  GId result;
  if (auto f = fixed_.find(t.name()); f != fixed_.end()) {
    result = constant(f->second);
  } else {
    auto id = findHole(t.name());
    if (!id) throw GroundError(fmt::format("hole `?{}` is not declared in this query", t.name()));
    result = holeRef(*id);
  }
  holeNodes_.emplace(t.node(), std::pair{t, result});
  return result;
}

// The state symbol an application of state reads, cached by term node.
std::size_t GroundQuery::stateSymbol(const Term& t) {
  auto byNode = stateNodes_.find(t.node());
  if (byNode == stateNodes_.end()) {
    auto cached = stateIds_.find(t.name());
    if (cached == stateIds_.end()) {
      auto id = state_->symbolId(t.name());
      if (!id) throw GroundError(fmt::format("state `{}` has no value", t.name()));
      cached = stateIds_.emplace(t.name(), *id).first;
    }
    byNode = stateNodes_.emplace(t.node(), std::pair{t, cached->second}).first;
  }
  return byNode->second.second;
}

// A builtin or state application: its value when every argument is known (or the hole of the
// open cell it reads), else a Lookup node.
GId GroundQuery::groundApp(const Term& t, Env& env) {
  bool state = t.symbol() == wp::SymbolKind::State;
  if (!state && t.symbol() != wp::SymbolKind::Builtin)
    throw GroundError(fmt::format("function `{}` has no definition the planner can evaluate", t.name()));
  std::size_t symbol = state ? stateSymbol(t) : static_cast<std::size_t>(t.builtin());
  const std::size_t mark = env.args.size();
  bool allConst = true;
  for (const auto& arg : t.args()) {
    GId g = ground(arg, env);
    env.args.push_back(g);
    allConst = allConst && nodes_[g].kind == GKind::Const;
  }
  const std::span<const GId> args(env.args.data() + mark, t.arity());
  GId result;
  if (allConst) {
    ArgumentValues values(args.size());
    for (std::size_t i = 0; i < args.size(); ++i) values[i] = nodes_[args[i]].value;
    const OpenCell* open = state && !openCells_.empty() ? openCell(symbol, values.all()) : nullptr;
    result = open ? holeRef(open->hole) : constant(apply(LookupFn{state, symbol, t.isBool()}, values.all()));
  } else {
    result = make(GKind::Lookup, args, lookupTable(state, symbol, t.isBool()));
  }
  env.args.resize(mark);
  return result;
}

// Ite, Not, And, Or, Implies, Iff: a known condition or a deciding part folds.
GId GroundQuery::groundConnective(const Term& t, Env& env) {
  switch (t.kind()) {
    case Kind::Ite: {
      GId c = ground(t.arg(0), env);
      if (nodes_[c].kind == GKind::Const) return ground(nodes_[c].value.isTrue() ? t.arg(1) : t.arg(2), env);
      return make(GKind::Ite, {c, ground(t.arg(1), env), ground(t.arg(2), env)});
    }
    case Kind::Not: {
      GId a = ground(t.arg(0), env);
      if (nodes_[a].kind == GKind::Const) return nodes_[a].value.isTrue() ? false_ : true_;
      return make(GKind::Not, {a});
    }
    case Kind::And:
    case Kind::Or: {
      bool isAnd = t.kind() == Kind::And;
      const std::size_t mark = env.args.size();
      for (const auto& arg : t.args()) {
        GId g = ground(arg, env);
        if (nodes_[g].kind == GKind::Const && nodes_[g].value.isTrue() != isAnd) {  // decided
          env.args.resize(mark);
          return g;
        }
        env.args.push_back(g);
      }
      GId result = make(isAnd ? GKind::And : GKind::Or, std::span<const GId>(env.args.data() + mark, t.arity()));
      env.args.resize(mark);
      return result;
    }
    case Kind::Implies: {
      GId a = ground(t.arg(0), env);
      if (nodes_[a].kind == GKind::Const && !nodes_[a].value.isTrue()) return true_;
      GId b = ground(t.arg(1), env);
      if (nodes_[a].kind == GKind::Const) return b;
      return make(GKind::Or, {make(GKind::Not, {a}), b});
    }
    default:  // Iff
      return make(GKind::Eq, {ground(t.arg(0), env), ground(t.arg(1), env)});
  }
}

// Eq, Ne, Lt, Le, Gt, Ge (Gt and Ge as Lt and Le with the sides swapped).
GId GroundQuery::groundComparison(const Term& t, Env& env) {
  GId a = ground(t.arg(0), env);
  GId b = ground(t.arg(1), env);
  // An atom over an undefined term is false, whatever the other side.
  for (GId side : {a, b})
    if (nodes_[side].kind == GKind::Const && !nodes_[side].value.defined()) return false_;
  switch (t.kind()) {
    case Kind::Eq: return make(GKind::Eq, {a, b});
    case Kind::Ne: return make(GKind::Ne, {a, b});
    case Kind::Lt: return make(GKind::Lt, {a, b});
    case Kind::Le: return make(GKind::Le, {a, b});
    case Kind::Gt: return make(GKind::Lt, {b, a});
    default: return make(GKind::Le, {b, a});
  }
}

// Add, Mul (folded left to right), Sub, Div, Mod, Neg.
GId GroundQuery::groundArithmetic(const Term& t, Env& env) {
  switch (t.kind()) {
    case Kind::Add: case Kind::Mul: {
      std::vector<GId> args;
      for (const auto& arg : t.args()) args.push_back(ground(arg, env));
      if (args.empty()) return constant(Value::integer(t.kind() == Kind::Add ? 0 : 1));
      GId acc = args[0];
      for (std::size_t i = 1; i < args.size(); ++i)
        acc = make(t.kind() == Kind::Add ? GKind::Add : GKind::Mul, {acc, args[i]});
      return acc;
    }
    case Kind::Sub: return make(GKind::Sub, {ground(t.arg(0), env), ground(t.arg(1), env)});
    case Kind::Div: return make(GKind::Div, {ground(t.arg(0), env), ground(t.arg(1), env)});
    case Kind::Mod: return make(GKind::Mod, {ground(t.arg(0), env), ground(t.arg(1), env)});
    default: return make(GKind::Neg, {ground(t.arg(0), env)});  // Neg
  }
}

GId GroundQuery::groundQuantifier(const Term& t, Env& env) {
  bool isForall = t.kind() == Kind::Forall;
  const auto& binders = t.binders();
  for (const auto& b : binders)
    if (!world_.finite(b.sort.base))
      throw GroundError(fmt::format("a quantifier over `{}` cannot be expanded", b.name));
  if (auto indexed = groundIndexed(t, env)) return *indexed;
  const std::vector<Value>* range = narrowedRange(t, env);
  auto domains = [&](std::size_t i) -> const std::vector<Value>& {
    return range ? *range : world_.entities(binders[i].sort.base);
  };
  const std::size_t partsMark = env.args.size();  // the undecided instances
  const std::size_t mark = env.bound.size();
  // Every instance, in odometer order; stops as soon as one decides the result. Over an empty
  // domain there is none, and the empty And/Or below is true/false.
  std::optional<GId> decided;
  forEachTuple(binders.size(), domains, [&](std::span<const Value> tuple) {
    if (budget_) budget_->tick();  // instances that fold to constants make no node, but take time
    env.bound.resize(mark);
    for (std::size_t i = 0; i < binders.size(); ++i) env.bound.emplace_back(&binders[i].name, tuple[i]);
    GId g = ground(t.body(), env);
    if (nodes_[g].kind != GKind::Const) {
      env.args.push_back(g);
    } else if (nodes_[g].value.isTrue() != isForall) {
      decided = g;
      return false;
    }
    return true;
  });
  env.bound.resize(mark);
  GId result = decided ? *decided
                       : make(isForall ? GKind::And : GKind::Or,
                              std::span<const GId>(env.args.data() + partsMark, env.args.size() - partsMark));
  env.args.resize(partsMark);
  return result;
}

// ---------------------------------------------------------------------------------------------
// Evaluation (three-valued over partial assignments)

std::optional<Value> GroundQuery::eval(GId id, const std::vector<std::optional<Value>>& assignment) const {
  return evalNode(nodes_[id], assignment);
}

std::optional<Value> GroundQuery::evalNode(const GNode& n, const std::vector<std::optional<Value>>& assignment) const {
  // Evaluation walks a root's whole DAG (no memo), once per partial assignment the search
  // tries: on a large formula this is where a query's time goes, so it is what the clock counts.
  if (budget_) budget_->tick();
  switch (n.kind) {
    case GKind::Const: return n.value;
    case GKind::Hole:
      if (n.a < assignment.size() && assignment[n.a]) return *assignment[n.a];
      return std::nullopt;
    case GKind::And:
    case GKind::Or: {
      bool isAnd = n.kind == GKind::And;
      bool unknown = false;
      for (GId arg : n.args) {
        auto v = eval(arg, assignment);
        if (!v) unknown = true;
        else if (v->isTrue() != isAnd) return Value::boolean(!isAnd);
      }
      if (unknown) return std::nullopt;
      return Value::boolean(isAnd);
    }
    case GKind::Not: {
      auto v = eval(n.args[0], assignment);
      if (!v) return std::nullopt;
      return Value::boolean(!v->isTrue());
    }
    case GKind::Ite: {
      auto c = eval(n.args[0], assignment);
      if (!c) {
        auto a = eval(n.args[1], assignment);
        auto b = eval(n.args[2], assignment);
        if (a && b && *a == *b) return a;
        return std::nullopt;
      }
      return eval(n.args[c->isTrue() ? 1 : 2], assignment);
    }
    case GKind::Eq:
    case GKind::Ne:
    case GKind::Lt:
    case GKind::Le: {
      auto a = eval(n.args[0], assignment);
      if (a && !a->defined()) return Value::boolean(false);
      auto b = eval(n.args[1], assignment);
      if (b && !b->defined()) return Value::boolean(false);
      if (!a || !b) return std::nullopt;
      return compareValues(n.kind, *a, *b);
    }
    case GKind::Add:
    case GKind::Sub:
    case GKind::Mul:
    case GKind::Div:
    case GKind::Mod: {
      auto a = eval(n.args[0], assignment);
      auto b = eval(n.args[1], assignment);
      if (!a || !b) return std::nullopt;
      return arithmetic(n.kind, *a, *b);
    }
    case GKind::Neg: {
      auto a = eval(n.args[0], assignment);
      if (!a) return std::nullopt;
      return negated(*a);
    }
    case GKind::Lookup: {
      ArgumentValues args(n.args.size());
      for (std::size_t i = 0; i < n.args.size(); ++i) {
        auto v = eval(n.args[i], assignment);
        if (!v) return std::nullopt;
        args[i] = *v;
      }
      if (!openCells_.empty() && lookups_[n.a].state)
        if (const OpenCell* open = openCell(lookups_[n.a].symbol, args.all())) {
          if (open->hole < assignment.size() && assignment[open->hole]) return *assignment[open->hole];
          return std::nullopt;
        }
      return apply(lookups_[n.a], args.all());
    }
    case GKind::InDomain: {
      auto v = eval(n.args[0], assignment);
      if (!v) return std::nullopt;
      return Value::boolean(inDomain(n.a, *v));
    }
    case GKind::Member: {
      auto v = eval(n.args[0], assignment);
      if (!v) return std::nullopt;
      return Value::boolean(sets_[n.a].test(*v));
    }
  }
  return std::nullopt;
}

GId GroundQuery::substitute(GId root, std::uint32_t hole, GId by) {
  std::unordered_map<GId, GId> done;
  // Depth is that of the grounded formula, which the parser's nesting limit and the
  // planner's regression depth bound.
  std::function<GId(GId)> go = [&](GId id) -> GId {
    const auto& hs = nodes_[id].holes;
    if (!std::binary_search(hs.begin(), hs.end(), hole)) return id;
    if (nodes_[id].kind == GKind::Hole) return by;
    if (auto it = done.find(id); it != done.end()) return it->second;
    std::vector<GId> args;
    for (GId arg : nodes_[id].args) args.push_back(go(arg));
    GNode copy = nodes_[id];
    GId result = make(copy.kind, std::move(args), copy.a);
    done[id] = result;
    return result;
  };
  return go(root);
}

}  // namespace tampc::smt
