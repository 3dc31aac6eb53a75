#pragma once
// Grounding (DESIGN.md §3-§4): a wp formula with free holes becomes a small quantifier-free
// formula over the holes alone, by evaluating everything the concrete world and state decide.
//
//   - quantifiers over world sorts expand over the world's entities (short-circuiting once the
//     result is decided);
//   - world functions (base, in, blocks, route, ...) and state symbols at concrete arguments
//     become values; at arguments that depend on holes they stay as `Lookup` nodes, evaluated
//     per value of those holes;
//   - a term that is undefined (a world function of `none`, a route that does not exist, an
//     overflowing sum) makes every atom over it false, so a missing route falsifies the formula
//     at once; a Bool function at such arguments is false, so a formula is never undefined
//     (wp/defined.h and docs/language.md, "Undefined values", state the rules).
//
// Expects: terms from src/wp whose Vars are bound by the caller (outline parameters) or by
// quantifiers, whose quantifiers range over finite sorts (Bool or world sorts), and in which
// predicates and defined functions are inlined. An uninterpreted user function is reported as
// unsupported. Guarantees: the result mentions only holes, values, Boolean and Int operators,
// `Lookup` and `InDomain`; each node lists the holes it depends on.
#include <algorithm>
#include <array>
#include <memory>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "smt/budget.h"
#include "wp/formula.h"
#include "world/routes.h"
#include "world/world.h"

namespace tampc::smt {

using wp::BaseSort;
using wp::Sort;

// A concrete value of any sort. Entities are their dense world index; a Path is the route
// between two bases, encoded as `from * baseCount + to`.
struct Value {
  enum class Tag : std::uint8_t { Undefined, None, Bool, Int, Entity };
  Tag tag = Tag::Undefined;
  BaseSort sort = BaseSort::Error;  // the entity's sort (Entity only)
  std::int64_t v = 0;

  static Value undefined() { return {}; }
  static Value none() { return {Tag::None, BaseSort::None, 0}; }
  static Value boolean(bool b) { return {Tag::Bool, BaseSort::Bool, b ? 1 : 0}; }
  static Value integer(std::int64_t i) { return {Tag::Int, BaseSort::Int, i}; }
  static Value entity(BaseSort sort, std::uint32_t index) { return {Tag::Entity, sort, index}; }

  bool defined() const { return tag != Tag::Undefined; }
  bool isTrue() const { return tag == Tag::Bool && v != 0; }
  std::uint32_t index() const { return static_cast<std::uint32_t>(v); }
  bool operator==(const Value&) const = default;
};

// Thrown for input the grounder cannot handle (an uninterpreted function, a quantifier over
// Int); the runtime reports it as a diagnostic. Never thrown for well-formed outlines over the
// stdlib.
struct GroundError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The world as the grounder sees it: entity counts per sort, the builtins' tables, names.
class WorldView {
 public:
  // `routes` must be computed for `world.domain` (with the path filter of the outline's
  // `require path`, if any); both must outlive the view. `world.scene` must be present.
  WorldView(const world::World& world, const world::Routes& routes);

  const world::World& world() const { return world_; }
  const world::Routes& routes() const { return routes_; }
  std::size_t baseCount() const { return baseCount_; }

  // Every value of a finite sort, in declaration order (for Path: every existing route).
  const std::vector<Value>& entities(BaseSort sort) const;
  bool finite(BaseSort sort) const;

  Value builtin(int builtin, std::span<const Value> args) const;
  Value route(world::BaseId from, world::BaseId to) const;
  std::optional<world::Route> routeOf(Value path) const;

  std::string name(Value value) const;  // `s12`, `3`, `true`, `none`, `b0->b4`
  // The slots `blocker` blocks (the inverse of world::Domain::blockersOf), for the indexes.
  const std::vector<world::SlotId>& blockedBy(world::SlotId blocker) const { return blockedBy_[blocker.index]; }
  // The slots of region `region` as values, in index order.
  const std::vector<Value>& slotsIn(std::uint32_t region) const { return slotsIn_[region]; }

 private:
  const world::World& world_;
  const world::Routes& routes_;
  std::size_t baseCount_ = 0;
  std::vector<std::vector<Value>> entities_;  // by BaseSort
  std::vector<std::vector<world::SlotId>> blockedBy_;  // by slot
  std::vector<std::vector<Value>> slotsIn_;            // by region
};

// The values a Member node tests against: sorted by valueLess, without repeats. The node is true
// when its argument is defined and (in != negate) for `in` its membership; an undefined argument
// gives `whenUndefined` (the value the expanded quantifier would have had).
struct MemberSet {
  std::vector<Value> values;
  bool negate = false;
  bool whenUndefined = false;
  bool contains(const Value& v) const;
  bool test(const Value& v) const { return v.defined() ? contains(v) != negate : whenUndefined; }
};

// The domains of a list of binders (a quantifier's, a ForallUpdate's) for forEachTuple
// (smt/tuples.h): binder i ranges over its sort's entities. Every binder's sort must be finite.
struct BinderDomains {
  const WorldView& world;
  const std::vector<wp::Binder>& binders;
  const std::vector<Value>& operator()(std::size_t i) const { return world.entities(binders[i].sort.base); }
};

// A point in a state's history (StateView::token), for indexes kept between queries.
struct StateToken {
  std::uint64_t state = 0;  // which state object
  std::uint64_t epoch = 0;  // bumped by every change its history does not record
  std::uint64_t size = 0;   // of its journal
  std::uint64_t last = 0;   // the sequence number of the journal's last entry then
};

// One cell of a one-argument state symbol written since a token: its argument and the value it
// held at the token.
struct ChangedCell {
  Value arg;
  Value old;
};

// The concrete state as the grounder reads it; implemented by runtime::State.
class StateView {
 public:
  virtual ~StateView() = default;
  // The value of state symbol `symbol` (an id from `symbolId`) at `args`.
  virtual Value read(std::size_t symbol, std::span<const Value> args) const = 0;
  virtual std::optional<std::size_t> symbolId(const std::string& name) const = 0;
  // The state as it is now, when it keeps a history that `changesSince` can read (none: it
  // keeps none, and an index built on it is built afresh for each query).
  virtual std::optional<StateToken> token() const { return std::nullopt; }
  // The cells of `symbol`, a function of one entity argument, written since `since` (each once,
  // with its value then); false when the history cannot say (another state, an undo or an
  // unrecorded change since, another kind of symbol).
  virtual bool changesSince(const StateToken& since, std::size_t symbol, std::vector<ChangedCell>& out) const {
    (void)since, (void)symbol, (void)out;
    return false;
  }
};

// The value multisets of the indexed quantifiers (ground_index.cpp), kept from one query to
// the next by whoever makes the queries, so that a query on a state a few writes after the last
// one updates them instead of evaluating the function at every element again.
class IndexKeeper {
 public:
  struct Entry {
    std::optional<StateToken> token;  // the state it describes; none: only the query that built it
    std::vector<Value> values;  // sorted by valueLess, with repeats: one per contribution
    std::size_t undefined = 0;  // elements whose value is undefined
  };
  Entry* find(std::uint64_t key) {
    auto it = entries_.find(key);
    return it == entries_.end() ? nullptr : &it->second;
  }
  Entry& put(std::uint64_t key, Entry entry) { return entries_[key] = std::move(entry); }

 private:
  std::unordered_map<std::uint64_t, Entry> entries_;
};

// ---------------------------------------------------------------------------------------------
// The grounded formula: a DAG in an arena owned by GroundQuery.

using GId = std::uint32_t;
enum class GKind : std::uint8_t {
  Const, Hole,
  Not, And, Or, Ite,
  Eq, Ne, Lt, Le,       // Gt, Ge are rewritten into these; every atom over undefined is false
  Add, Sub, Mul, Neg,
  Lookup,               // a world builtin or state symbol at hole-dependent arguments
  InDomain,             // arg[0]'s value is defined and in the domain of hole `a`
  Member,               // arg[0]'s value in MemberSet `a` (ground_index.h): a quantifier answered from an index
  Div, Mod,             // Euclidean; undefined at a zero divisor (wp/arith.h)
};

// Nodes are immutable once made. Their argument and hole lists live in the query's arenas, so
// making a node allocates nothing of its own (grounding makes one per evaluated subterm).
struct GNode {
  GKind kind = GKind::Const;
  Value value;                   // Const
  std::uint32_t a = 0;           // Hole: hole index; Lookup: lookup table index; InDomain: hole
  std::span<const GId> args;
  std::span<const std::uint32_t> holes;  // the holes this node depends on, sorted
};

// A bump allocator whose spans stay valid while it grows: it adds chunks, never moves them.
template <typename T>
class SpanArena {
 public:
  // The items stay valid while the arena lives.
  std::span<const T> copy(std::span<const T> items) {
    if (items.empty()) return {};
    if (chunks_.empty() || used_ + items.size() > capacity_) {
      capacity_ = std::max(kChunk, items.size());
      chunks_.push_back(std::make_unique<T[]>(capacity_));
      used_ = 0;
    }
    T* at = chunks_.back().get() + used_;
    std::copy(items.begin(), items.end(), at);
    used_ += items.size();
    return {at, items.size()};
  }

 private:
  static constexpr std::size_t kChunk = 4096;
  std::vector<std::unique_ptr<T[]>> chunks_;
  std::size_t used_ = 0, capacity_ = 0;
};

// A hole's candidate values, in the order the search tries them. A domain that is its sort's
// whole entity list shares the world's list instead of copying it: a Path hole's is every route
// (285,000 values on a 1000-object world), and every query declares a few such holes. The
// first change copies it (`edit`, or assigning a list).
class HoleDomain {
 public:
  HoleDomain() = default;
  static HoleDomain shared(const std::vector<Value>& whole) {
    HoleDomain d;
    d.shared_ = &whole;
    return d;
  }
  HoleDomain(std::vector<Value> values) : own_(std::move(values)) {}  // NOLINT: a list is a domain

  const std::vector<Value>& values() const { return shared_ ? *shared_ : own_; }
  std::vector<Value>& edit() {
    if (shared_) {
      own_ = *shared_;
      shared_ = nullptr;
    }
    return own_;
  }
  std::size_t size() const { return values().size(); }
  bool empty() const { return values().empty(); }
  const Value& front() const { return values().front(); }
  const Value& operator[](std::size_t i) const { return values()[i]; }
  std::vector<Value>::const_iterator begin() const { return values().begin(); }
  std::vector<Value>::const_iterator end() const { return values().end(); }

 private:
  const std::vector<Value>* shared_ = nullptr;  // the world's, which outlives every query
  std::vector<Value> own_;
};

struct HoleInfo {
  std::string name;      // unique within the query (`slot#3`)
  Sort sort;
  HoleDomain domain;     // for finite sorts; narrowed by unary facts
  bool finite = true;         // false for Int holes: only Z3 can choose those
  // Never eliminated by a defining equation `?h == T` (ground_solve.h, step 2): a state cell of
  // the global strategy's frames, whose definition is its transition; substituting it would
  // copy every earlier transition into every later conjunct.
  bool keep = false;
};

// One tracked assertion: a grounded conjunct and the label it is reported by.
struct Conjunct {
  GId root = 0;
  std::size_t label = 0;
};

class GroundQuery {
 public:
  GroundQuery(const WorldView& world, const StateView& state);
  // Nodes point into the query's own arenas.
  GroundQuery(const GroundQuery&) = delete;
  GroundQuery& operator=(const GroundQuery&) = delete;
  GroundQuery(GroundQuery&&) = default;
  ~GroundQuery();

  const WorldView& world() const { return world_; }

  // The search's time and memory budget (budget.h); without one nothing is limited. Making and
  // evaluating nodes then may throw LimitReached, after which the query must not be used.
  void setBudget(Budget* budget) { budget_ = budget; }
  Budget* budget() const { return budget_; }
  // The bytes the query's nodes and their lists take (what the memory budget bounds).
  std::size_t formulaBytes() const { return bytes_; }

  // Whether quantifiers of the shapes in ground_index.cpp are answered from indexes (the
  // default) or expanded element by element; the two give the same values (the unit test
  // compares them).
  void setIndexing(bool on) { indexing_ = on; }
  // Where the indexed quantifiers' sets are kept between queries (none: built per query).
  void setIndexKeeper(IndexKeeper* keeper) { keeper_ = keeper; }
  // Declares a hole (by its name in the terms to ground); its domain is its sort's entities.
  std::uint32_t addHole(const std::string& name, Sort sort);
  std::optional<std::uint32_t> findHole(const std::string& name) const;
  // Binds a free variable of the terms (an outline parameter) to a value.
  void bindVar(const std::string& name, Value value) { vars_[name] = value; }
  // Fixes a hole an earlier query chose: it grounds to its value.
  void fixHole(const std::string& name, Value value) {
    fixed_[name] = value;
    holeNodes_.clear();
  }
  // Treats the state cell `symbol(args)` as unknown: it grounds to hole `hole` instead of its
  // value. The planner uses this to ask whether a conflict holds whatever the cell's value is
  // (conflict generalisation); declare every open cell before adding conjuncts.
  void openCell(std::size_t symbol, std::vector<Value> args, std::uint32_t hole);
  bool hasOpenCells() const { return !openCells_.empty(); }
  // The view the conjuncts added from now on read their state symbols through (the global
  // strategy grounds each frame's conjuncts through its own view, which numbers the symbols
  // apart). Every view of one query must read a symbol id alike: nodes already made keep the ids
  // they got, and Lookups are evaluated through the current view.
  void setState(const StateView& state);

  // Grounds a term in which every hole and variable has a value (effects on the concrete
  // state); throws GroundError when something is left open.
  Value evaluate(const wp::Term& t);

  // Grounds `formula` (Bool) and records it as a tracked conjunct.
  void addConjunct(const wp::Term& formula, std::size_t label);
  // Records an already grounded formula (a blocking clause built with make()).
  void addGroundConjunct(GId root, std::size_t label) { conjuncts_.push_back(Conjunct{root, label}); }

  const std::vector<HoleInfo>& holes() const { return holes_; }
  std::vector<HoleInfo>& holes() { return holes_; }
  const std::vector<Conjunct>& conjuncts() const { return conjuncts_; }
  const GNode& node(GId id) const { return nodes_[id]; }
  std::size_t nodeCount() const { return nodes_.size(); }

  // Evaluates a node under a (possibly partial) assignment; nothing when it depends on an
  // unassigned hole.
  std::optional<Value> eval(GId id, const std::vector<std::optional<Value>>& assignment) const;
  // Whether the Lookups of `table` are Bool-valued: formulas, false (never undefined) at `none`
  // or undefined arguments.
  bool lookupIsBool(std::uint32_t table) const { return lookups_[table].boolean; }
  // Whether `table` reads a state symbol (else a world builtin, fixed for the query).
  bool lookupIsState(std::uint32_t table) const { return lookups_[table].state; }
  // Evaluates a Lookup with concrete arguments.
  Value lookup(std::uint32_t table, std::span<const Value> args) const;
  // The hole of the open cell a Lookup of `table` reads at `args`, if that cell is open.
  std::optional<std::uint32_t> openCellHole(std::uint32_t table, std::span<const Value> args) const;
  // Whether `value` lies in the (current) domain of hole `hole`.
  bool inDomain(std::uint32_t hole, Value value) const;
  // The set of a Member node (its `a`).
  const MemberSet& memberSet(std::uint32_t set) const { return sets_[set]; }
  std::uint32_t addMemberSet(MemberSet set);

  // Builders used by the grounder and by the decision procedure (hole substitution).
  GId constant(Value value);
  GId holeRef(std::uint32_t hole);
  GId make(GKind kind, std::span<const GId> args, std::uint32_t a = 0);
  GId make(GKind kind, std::initializer_list<GId> args, std::uint32_t a = 0) {
    return make(kind, std::span<const GId>(args.begin(), args.size()), a);
  }
  // `id` with every occurrence of hole `hole` replaced by node `by`.
  GId substitute(GId id, std::uint32_t hole, GId by);

 private:
  struct LookupFn {
    bool state = false;
    std::size_t symbol = 0;  // state symbol id or frontend::Builtin
    bool boolean = false;    // Bool-valued: false (never undefined) at `none` or undefined arguments
  };
  struct Env;
  GId ground(const wp::Term& t, Env& env);
  GId groundVar(const wp::Term& t, const Env& env);
  GId groundHole(const wp::Term& t);
  std::size_t stateSymbol(const wp::Term& t);
  GId groundApp(const wp::Term& t, Env& env);
  GId groundConnective(const wp::Term& t, Env& env);
  GId groundComparison(const wp::Term& t, Env& env);
  GId groundArithmetic(const wp::Term& t, Env& env);
  Value valueOf(const wp::Term& t, Env& env);
  Value quantifierValue(const wp::Term& t, Env& env);
  std::optional<Value> evalNode(const GNode& n, const std::vector<std::optional<Value>>& assignment) const;
  GId groundQuantifier(const wp::Term& t, Env& env);
  // ground_index.cpp: a quantifier whose body compares a state function of its binder with a
  // term of the rest, answered from the function's values (nothing when the shape differs).
  struct IndexedShape;
  std::optional<IndexedShape> indexedShape(const wp::Term& t);
  const MemberSet* indexedSet(const IndexedShape& shape, bool once);
  std::optional<GId> groundIndexed(const wp::Term& t, Env& env);
  std::optional<Value> valueIndexed(const wp::Term& t, Env& env);
  const std::vector<Value>* narrowedRange(const wp::Term& t, Env& env);
  // make()'s: an And of many exclusions of one node's values becomes one Member node.
  GId combineExclusions(std::span<const GId> args);
  GId pushNode(const GNode& n);
  void charge(std::size_t bytes);
  Value apply(const LookupFn& fn, std::span<const Value> args) const;
  std::uint32_t lookupTable(bool state, std::size_t symbol, bool boolean);

  const WorldView& world_;
  const StateView* state_;
  Budget* budget_ = nullptr;
  std::size_t bytes_ = 0;                      // formulaBytes()
  std::optional<std::size_t> grounding_;       // the label addConjunct is grounding, for messages
  std::vector<GNode> nodes_;
  SpanArena<GId> argArena_;
  SpanArena<std::uint32_t> holeArena_;
  std::vector<GId> keptScratch_;              // make()'s, which never re-enters itself
  std::vector<std::uint32_t> holeScratch_, mergeScratch_;
  std::vector<HoleInfo> holes_;
  std::unordered_map<std::string, std::uint32_t> holeIds_;
  std::unordered_map<std::string, Value> vars_;
  std::unordered_map<std::string, Value> fixed_;
  std::vector<LookupFn> lookups_;
  std::unordered_map<std::string, std::size_t> stateIds_;  // cache of state.symbolId
  // By term node, what a hole grounds to and which state symbol an application reads: grounding
  // meets the same nodes once per instance of the quantifiers around them, and a pointer hashes
  // faster than a name. Each entry holds its term, so that no other node can take its address.
  std::unordered_map<const wp::TermNode*, std::pair<wp::Term, GId>> holeNodes_;
  std::unordered_map<const wp::TermNode*, std::pair<wp::Term, std::size_t>> stateNodes_;
  std::vector<Conjunct> conjuncts_;
  struct ValueHash {
    std::size_t operator()(const Value& v) const {
      return std::hash<std::int64_t>{}(v.v) * 31 + static_cast<std::size_t>(v.tag) * 7 + static_cast<std::size_t>(v.sort);
    }
  };
  std::unordered_map<Value, GId, ValueHash> constants_;
  struct OpenCell {
    std::size_t symbol = 0;
    std::vector<Value> args;
    std::uint32_t hole = 0;
  };
  std::vector<OpenCell> openCells_;
  // openCells_ by a hash of (symbol, args), and each symbol's open holes (sorted): the global
  // strategy opens thousands of cells, which a scan per read made quadratic.
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> openIndex_;
  std::unordered_map<std::size_t, std::vector<std::uint32_t>> openHoles_;
  static std::uint64_t cellKey(std::size_t symbol, std::span<const Value> args);
  bool indexing_ = true;
  IndexKeeper* keeper_ = nullptr;
  IndexKeeper ownKeeper_;  // without a keeper: the query's own
  static std::uint64_t multisetKey(const IndexedShape& shape);
  const IndexKeeper::Entry& indexValues(const IndexedShape& shape);
  void contribute(const IndexedShape& shape, const Value& v, std::vector<Value>& out) const;
  std::vector<MemberSet> sets_;
  // indexedSet's cache, by (symbol, relation): the state is fixed for the query's life.
  std::unordered_map<std::uint64_t, std::uint32_t> indexCache_;
  // The quantifiers indexedShape did not match, by term node (each entry holds its term, as
  // holeNodes_ does).
  std::unordered_map<const wp::TermNode*, wp::Term> shapeCache_;
  const OpenCell* openCell(std::size_t symbol, std::span<const Value> args) const;
  GId true_ = 0, false_ = 0;
  static constexpr GId kNoNode = ~GId{0};
  std::vector<GId> holeRefs_;  // by hole: its node, or kNoNode before the first reference
  std::array<std::vector<GId>, static_cast<std::size_t>(BaseSort::Error) + 1> entityConstants_;  // by sort and index, like holeRefs_
};

// Comparison of two values by the language's rules: an atom over an undefined value is false.
std::optional<bool> valuesEqual(Value a, Value b);  // nothing when either is undefined
// A total order on values (for sets and maps keyed by values), not the language's `<`.
bool valueLess(const Value& a, const Value& b);

}  // namespace tampc::smt
