#include "runtime/planner.h"

#include <fmt/format.h>

#include <algorithm>
#include <memory>
#include <set>
#include <unordered_map>

#include "frontend/builtins.h"
#include "smt/ground_solve.h"
#include "wp/print.h"
#include "wp/subst.h"
#include "wp/wp.h"

namespace tampc::runtime {

namespace gcl = wp::gcl;
using smt::GroundQuery;
using smt::Value;
using wp::Term;

namespace {

// Learned requirements make every later query of their position larger; past this many the
// planner blocks choices instead.
constexpr std::size_t kMaxLearnedPerPosition = 64;

// Z3 resource units (about 5 per microsecond here, so a few seconds at most) for one decision
// of conflict analysis. Less makes the nogoods of the thesis's unsat cases too weak to end the
// search (at 1M, thesis.tp on 10 objects under 100 runs past 300 s instead of 28 s).
constexpr unsigned kAnalysisBudget = 20000000;

// The same for the check at the first conflict (Planner::failsEverywhere), which meets mostly
// satisfiable segments: a route that does not exist is found by the finite search alone.
constexpr unsigned kPreflightBudget = 200000;

// ---------------------------------------------------------------------------------------------
// Requirements and their labels

struct Label {
  enum class Kind { Requirement, Element, Final, Blocking };
  Kind kind = Kind::Requirement;
  frontend::Span span;    // where the requirement is written
  std::string origin;     // "`requires` of `place`"
  std::string where;      // "iteration 3 of `foreach ...` (line 13)"
  std::optional<std::uint64_t> iteration;
  std::size_t sequence = 0;  // the segment (in execution order) it was first asserted in
};

struct Requirement {
  Term term;  // over the state at the start of its segment; holes existential
  std::size_t label = 0;
};

// A sort whose entities a refutation treats alike, so that a nogood need not name them; but
// `fixed`, which it names and must go on naming (a world function applies to it).
struct Alike {
  wp::BaseSort sort;
  std::optional<smt::Value> fixed;
};

// The conjuncts of a block: for each assert C, wp(prefix, C), where the prefix is the commands
// before it without their asserts (wp is conjunctive and an assert only adds its condition, so
// the block's wp is exactly the conjunction of these).
// An `if` counts as one command whose inner asserts stay inside its wp.
struct AssertSite {
  Term term;
  frontend::Span span;
  gcl::AssertKind kind;
  std::string origin;
};

void collectAsserts(const gcl::Block& block, gcl::Block& prefix, std::vector<AssertSite>& out,
                    const std::string& action) {
  for (const auto& c : block) {
    if (const auto* a = std::get_if<gcl::Assert>(&c.node)) {
      wp::WpContext ctx;
      std::string origin = a->origin;
      if (a->kind == gcl::AssertKind::Where || a->kind == gcl::AssertKind::Path ||
          a->kind == gcl::AssertKind::Always)
        if (!action.empty()) origin += fmt::format(" at `{}`", action);
      out.push_back({wp::wp(prefix, a->condition, ctx), c.span, a->kind, origin});
      continue;  // its own conjunct: later ones need not repeat it
    } else if (const auto* call = std::get_if<gcl::Call>(&c.node)) {
      collectAsserts(call->body, prefix, out, call->action);
      continue;
    } else if (std::holds_alternative<gcl::If>(c.node)) {
      wp::WpContext ctx;
      prefix.push_back(c);
      out.push_back({wp::wp(prefix, wp::trueTerm(), ctx), c.span, gcl::AssertKind::Requires, "`if` guards"});
      continue;
    }
    prefix.push_back(c);
  }
}

// The block's effects alone: regressing a later requirement through a segment must not repeat
// the segment's own asserts, which are conjuncts of its query already.
gcl::Block effectsOf(const gcl::Block& block) {
  gcl::Block out;
  for (const auto& c : block) {
    if (std::holds_alternative<gcl::Assert>(c.node)) continue;
    if (const auto* call = std::get_if<gcl::Call>(&c.node)) {
      gcl::Block inner = effectsOf(call->body);
      out.insert(out.end(), inner.begin(), inner.end());
      continue;
    }
    out.push_back(c);
  }
  return out;
}

// Top-level conjunctions become separate requirements, so that propagation sees each part (a
// `?p == route(..)` inside a larger `requires` still defines ?p) and cores name only the parts
// that conflict.
void splitConjuncts(const Term& t, std::vector<Term>& out) {
  if (t.kind() == wp::Kind::And) {
    for (const auto& a : t.args()) splitConjuncts(a, out);
    return;
  }
  if (!t.isTrue()) out.push_back(t);
}

// ---------------------------------------------------------------------------------------------
// Conflicts as state nogoods

// One cell of the state: a state symbol at argument values.
struct Cell {
  std::size_t symbol = 0;
  std::vector<Value> args;
};

struct CellLess {
  bool operator()(const Cell& a, const Cell& b) const {
    if (a.symbol != b.symbol) return a.symbol < b.symbol;
    return std::lexicographical_compare(a.args.begin(), a.args.end(), b.args.begin(), b.args.end(), smt::valueLess);
  }
};

// A cell opened as a hole in conflict analysis: any value of its invariant, or (with a chain of
// world functions) any value the chain maps to the same entity as the cell's own value.
struct OpenCell {
  Cell cell;
  std::vector<frontend::Builtin> chain;
};

// A cell opened with the values it may take listed.
struct CellDomain {
  Cell cell;
  wp::Sort sort;
  std::vector<Value> values;
};

// One condition of a nogood on a state cell: equal to a value, mapped by a chain of world
// functions to an entity (`region(base(loc(o))) == r2`), or, for an Int that the requirements
// only bound from above, at least a value.
struct Literal {
  enum class Kind { Equals, MapsTo, AtLeast };
  Kind kind = Kind::Equals;
  Cell cell;
  std::vector<frontend::Builtin> chain;  // MapsTo
  Value value;                           // the cell's value, or the chain's image
};

// The sort of a literal's value: the cell's, or the chain's result.
wp::Sort literalSort(const Literal& l, const StateSymbol& sym) {
  if (l.kind == Literal::Kind::MapsTo) return wp::Sort{frontend::builtinInfo(l.chain.back()).result, false};
  return sym.result;
}

// The literal as a formula, with the cell's arguments and the value given as terms.
Term literalTerm(const Literal& l, const StateSymbol& sym, std::vector<Term> args, const Term& value) {
  Term cell = wp::app(wp::SymbolKind::State, sym.name, std::move(args), sym.result);
  switch (l.kind) {
    case Literal::Kind::Equals: return wp::eq(cell, value);
    case Literal::Kind::AtLeast: return wp::compare(wp::Kind::Ge, cell, value);
    case Literal::Kind::MapsTo:
      for (auto fn : l.chain) {
        const auto& info = frontend::builtinInfo(fn);
        cell = wp::app(wp::SymbolKind::Builtin, std::string(info.name), {cell}, wp::Sort{info.result, false},
                       static_cast<int>(fn));
      }
      return wp::eq(cell, value);
  }
  return wp::trueTerm();
}

// The state as a conflict reads it: every cell the grounder and the decision procedure look at
// is recorded, so the conflict is known to depend on those cells only.
class RecordingState : public smt::StateView {
 public:
  explicit RecordingState(const State& state) : state_(state) {}
  Value read(std::size_t symbol, std::span<const Value> args) const override {
    reads_.insert(Cell{symbol, {args.begin(), args.end()}});
    return state_.read(symbol, args);
  }
  std::optional<std::size_t> symbolId(const std::string& name) const override { return state_.symbolId(name); }
  const std::set<Cell, CellLess>& reads() const { return reads_; }

 private:
  const State& state_;
  mutable std::set<Cell, CellLess> reads_;
};

// A failed segment's conflict over the state at its start: no completion of the outline exists
// from that position in any state where `term` holds. `symbols` names the state it reads.
struct Nogood {
  Term term;
  std::set<std::string> symbols;
  std::size_t label = 0;  // the requirement to name when this conflict ends the search
};

bool readsSymbol(const Term& t, const std::string& name) {
  bool found = false;
  wp::walk(t, [&](const Term& s) {
    if (s.kind() == wp::Kind::App && s.symbol() == wp::SymbolKind::State && s.name() == name) found = true;
    return !found;
  });
  return found;
}

// Whether `t` grows (weakly) with the Int state variable `name`: a sum of it and of terms that do
// not read it.
bool growsWith(const Term& t, const std::string& name) {
  if (!readsSymbol(t, name)) return true;
  if (t.kind() == wp::Kind::App && t.symbol() == wp::SymbolKind::State && t.name() == name && t.arity() == 0)
    return true;
  if (t.kind() == wp::Kind::Add)
    return std::all_of(t.args().begin(), t.args().end(), [&](const Term& a) { return growsWith(a, name); });
  return false;
}

// Whether a larger value of `name` can only make `t` false (at `positive` polarity): every
// occurrence is on the growing side of an upper bound, as in `traveled + length(?p) < max`.
// Then a conflict at value v is a conflict at every value >= v.
bool antiMonotone(const Term& t, const std::string& name, bool positive = true) {
  if (!readsSymbol(t, name)) return true;
  auto bound = [&](const Term& small, const Term& large) {
    // `small < large` is harder when small grows (positive) or easier when large grows.
    return positive ? growsWith(small, name) && !readsSymbol(large, name)
                    : growsWith(large, name) && !readsSymbol(small, name);
  };
  switch (t.kind()) {
    case wp::Kind::Not: return antiMonotone(t.arg(0), name, !positive);
    case wp::Kind::And:
    case wp::Kind::Or:
      return std::all_of(t.args().begin(), t.args().end(), [&](const Term& a) { return antiMonotone(a, name, positive); });
    case wp::Kind::Implies: return antiMonotone(t.arg(0), name, !positive) && antiMonotone(t.arg(1), name, positive);
    case wp::Kind::Forall:
    case wp::Kind::Exists: return antiMonotone(t.body(), name, positive);
    case wp::Kind::Lt:
    case wp::Kind::Le: return bound(t.arg(0), t.arg(1));
    case wp::Kind::Gt:
    case wp::Kind::Ge: return bound(t.arg(1), t.arg(0));
    default: return false;
  }
}

// The symbols a block may write, under any values of its holes.
void writtenSymbols(const gcl::Block& block, std::set<std::string>& out) {
  for (const auto& c : block) {
    if (const auto* a = std::get_if<gcl::Assign>(&c.node)) {
      for (const auto& t : a->targets) out.insert(t.name());
    } else if (const auto* u = std::get_if<gcl::ForallUpdate>(&c.node)) {
      out.insert(u->target.name());
    } else if (const auto* call = std::get_if<gcl::Call>(&c.node)) {
      writtenSymbols(call->body, out);
    } else if (const auto* i = std::get_if<gcl::If>(&c.node)) {
      for (const auto& b : i->branches) writtenSymbols(b.body, out);
    }
  }
}

// Whether every assignment to the state variable `name` in `block` moves it along a route: it is
// preceded, with nothing in between that changes its meaning, by an assert `?h == route(name, E)`
// and assigns exactly E. Then `name` stays among the bases reachable from its initial value.
bool movesAlongRoutes(const gcl::Block& block, const std::string& name, std::vector<Term> routed) {
  for (const auto& c : block) {
    if (const auto* a = std::get_if<gcl::Assert>(&c.node)) {
      std::vector<Term> parts;
      splitConjuncts(a->condition, parts);
      for (const auto& part : parts) {
        if (part.kind() != wp::Kind::Eq) continue;
        for (int side = 0; side < 2; ++side) {
          const Term& r = part.arg(1 - side);
          if (part.arg(side).kind() == wp::Kind::Hole && r.kind() == wp::Kind::App &&
              r.symbol() == wp::SymbolKind::Builtin && r.builtin() == static_cast<int>(frontend::Builtin::Route) &&
              r.arg(0).kind() == wp::Kind::App && r.arg(0).symbol() == wp::SymbolKind::State &&
              r.arg(0).name() == name && r.arg(0).arity() == 0)
            routed.push_back(r.arg(1));
        }
      }
    } else if (const auto* a = std::get_if<gcl::Assign>(&c.node)) {
      for (std::size_t i = 0; i < a->targets.size(); ++i)
        if (a->targets[i].name() == name &&
            std::find(routed.begin(), routed.end(), a->values[i]) == routed.end())
          return false;
      for (const auto& t : a->targets)
        std::erase_if(routed, [&](const Term& e) { return t.name() == name || readsSymbol(e, t.name()); });
    } else if (const auto* u = std::get_if<gcl::ForallUpdate>(&c.node)) {
      if (u->target.name() == name) return false;
      std::erase_if(routed, [&](const Term& e) { return readsSymbol(e, u->target.name()); });
    } else if (const auto* call = std::get_if<gcl::Call>(&c.node)) {
      if (!movesAlongRoutes(call->body, name, routed)) return false;
      std::set<std::string> written;
      writtenSymbols(call->body, written);
      for (const auto& w : written)
        std::erase_if(routed, [&](const Term& e) { return w == name || readsSymbol(e, w); });
    } else if (const auto* i = std::get_if<gcl::If>(&c.node)) {
      for (const auto& b : i->branches)
        if (!movesAlongRoutes(b.body, name, routed)) return false;
      routed.clear();
    } else if (std::holds_alternative<gcl::Do>(c.node)) {
      return false;
    }
  }
  return true;
}

// Whether every write of `block` to a state function with an argument of the loop's element sort
// is at the element itself (`loc(?o#3) := ...`), apart from the loop's own `#remaining` set:
// then an iteration changes no other element's cells, so an element's cells stay as they are
// until its own iteration, and those of an element done stay so for the rest of the loop.
// Collects the symbols written.
bool writesOnlyAtElement(const gcl::Block& block, const Term& element, const std::string& remaining,
                         std::set<std::string>& written) {
  auto atElement = [&](const Term& target) {
    return std::all_of(target.args().begin(), target.args().end(),
                       [&](const Term& a) { return a.sort().base != element.sort().base || a == element; });
  };
  for (const auto& c : block) {
    if (const auto* a = std::get_if<gcl::Assign>(&c.node)) {
      for (const auto& t : a->targets) {
        if (t.name() == remaining) continue;
        if (!atElement(t)) return false;
        written.insert(t.name());
      }
    } else if (const auto* u = std::get_if<gcl::ForallUpdate>(&c.node)) {
      if (u->target.name() == remaining) continue;
      if (!atElement(u->target)) return false;
      written.insert(u->target.name());
    } else if (const auto* call = std::get_if<gcl::Call>(&c.node)) {
      if (!writesOnlyAtElement(call->body, element, remaining, written)) return false;
    } else if (const auto* i = std::get_if<gcl::If>(&c.node)) {
      for (const auto& b : i->branches)
        if (!writesOnlyAtElement(b.body, element, remaining, written)) return false;
    } else if (std::holds_alternative<gcl::Do>(c.node)) {
      return false;
    }
  }
  return true;
}

// Whether `reqs` tell elements of the sort `element` apart by a world function applied to one
// (the thesis's `size(o2) <= size(o)`), other than to the one named `except`.
bool appliesWorldFunctionTo(const std::vector<Requirement>& reqs, wp::BaseSort element, const std::string& except) {
  for (const auto& r : reqs) {
    bool applies = false;
    wp::walk(r.term, [&](const Term& t) {
      if (t.kind() == wp::Kind::App && t.symbol() != wp::SymbolKind::State)
        for (const auto& a : t.args())
          applies = applies || (a.sort().base == element && !(a.kind() == wp::Kind::Var && a.name() == except));
      return !applies;
    });
    if (applies) return true;
  }
  return false;
}

// `element` when `reqs` treat its entities alike but the one named `except`: they name no other
// and apply no world function to one. Permuting the entities then maps a refutation of `reqs` to
// a refutation on the permuted state, so a nogood need not name them (Planner::nogoodFrom).
std::optional<Alike> alikeSort(const std::vector<Requirement>& reqs, wp::BaseSort element, const std::string& except) {
  if (appliesWorldFunctionTo(reqs, element, except)) return std::nullopt;
  for (const auto& r : reqs)
    for (const auto& v : wp::freeVars(r.term))
      if (v.sort.base == element && v.name != except) return std::nullopt;
  return Alike{element, std::nullopt};
}

// The element hole of a foreach iteration's first segment: the `?x` of its
// `#remaining(?x) := false`; none in a later segment of a cut body.
std::optional<Term> iterationElement(const gcl::Block& block, const std::string& remaining) {
  for (const auto& c : block)
    if (const auto* a = std::get_if<gcl::Assign>(&c.node))
      for (const auto& t : a->targets)
        if (t.name() == remaining && t.arity() == 1 && t.arg(0).kind() == wp::Kind::Hole) return t.arg(0);
  return std::nullopt;
}

// Whether `t` reads an Int state cell. Such a cell cannot be opened (it has no finite domain), so
// checks that hold for every state leave out the requirements that read one.
bool readsIntState(const Term& t) {
  bool found = false;
  wp::walk(t, [&](const Term& s) {
    found = found || (s.kind() == wp::Kind::App && s.symbol() == wp::SymbolKind::State && s.sort().base == wp::BaseSort::Int);
    return !found;
  });
  return found;
}

// Whether `t` reads a state cell of an element of `sort` other than `element` (a slot being free
// reads where every object stands).
bool readsOtherElements(const Term& t, wp::BaseSort sort, const Term& element) {
  bool others = false;
  wp::walk(t, [&](const Term& sub) {
    if (sub.kind() == wp::Kind::App && sub.symbol() == wp::SymbolKind::State)
      for (const auto& a : sub.args()) others = others || (a.sort().base == sort && a != element);
    return !others;
  });
  return others;
}

// The requirements on the loop element's own cells and on state no element indexes, after
// `renaming` (which may fix the element): an iteration checked on its own, whatever the other
// elements' iterations do.
std::vector<Requirement> ownRequirements(const std::vector<Requirement>& reqs, const Renaming& renaming,
                                         wp::BaseSort sort, const Term& element) {
  std::vector<Requirement> own;
  for (const auto& r : reqs) {
    Term t = rename(r.term, renaming);
    if (!readsOtherElements(t, sort, element)) own.push_back(Requirement{std::move(t), r.label});
  }
  return own;
}

// The cells a block assigns (`loc(?o#3)`, `robot`, in order of first write) and the symbols it
// updates for every argument at once.
void writeTargets(const gcl::Block& block, std::vector<Term>& assigned, std::set<std::string>& updated) {
  for (const auto& c : block) {
    if (const auto* a = std::get_if<gcl::Assign>(&c.node)) {
      for (const auto& t : a->targets)
        if (std::find(assigned.begin(), assigned.end(), t) == assigned.end()) assigned.push_back(t);
    } else if (const auto* u = std::get_if<gcl::ForallUpdate>(&c.node)) {
      updated.insert(u->target.name());
    } else if (const auto* call = std::get_if<gcl::Call>(&c.node)) {
      writeTargets(call->body, assigned, updated);
    } else if (const auto* i = std::get_if<gcl::If>(&c.node)) {
      for (const auto& b : i->branches) writeTargets(b.body, assigned, updated);
    }
  }
}

// The `require always` conditions a block asserts, with where they are written.
void alwaysConditions(const gcl::Block& block, std::vector<std::pair<Term, frontend::Span>>& out) {
  for (const auto& c : block) {
    if (const auto* a = std::get_if<gcl::Assert>(&c.node); a && a->kind == gcl::AssertKind::Always) {
      bool known = std::any_of(out.begin(), out.end(), [&](const auto& o) { return o.second == c.span; });
      if (!known) out.emplace_back(a->condition, c.span);
    } else if (const auto* call = std::get_if<gcl::Call>(&c.node)) {
      alwaysConditions(call->body, out);
    } else if (const auto* i = std::get_if<gcl::If>(&c.node)) {
      for (const auto& b : i->branches) alwaysConditions(b.body, out);
    }
  }
}

// The Int state variable a travel bound measures (`traveled`) and the `require always`
// conditions that bound it from above.
struct TravelBound {
  std::string symbol;
  std::vector<std::pair<Term, frontend::Span>> bounds;
};

// The state a travel bound is measured on: the variable at 0, every cell the measurement knows
// at its value (the others are open, with the values they may have).
struct Measuring {
  const TravelBound& bound;
  State state;
  std::size_t label = 0;  // of the conjuncts it adds
};

// The least travel of every plan from the initial state, and what it is made of: per loop, the
// least cost of each element's iteration when it is not the loop's first (it then starts where
// an iteration ends), and the least travel after the loop; the same after each straight
// segment (by position). So after any segment the travel still to come is bounded by what its
// state says is left: the requirement `Planner::requireTravelFits` adds.
struct LeastTravel {
  TravelBound bound;
  std::int64_t total = 0;
  struct Loop {
    std::vector<std::pair<Value, std::int64_t>> later;
    std::int64_t after = 0;
  };
  std::map<const ForeachNode*, Loop> loops;
  std::map<std::string, std::int64_t> afterSegment;
};

// ---------------------------------------------------------------------------------------------
// The cursor over the program

struct Segment {
  gcl::Block block;           // prologue + body, renamed for its instance
  std::vector<AssertSite> sites;
  std::vector<wp::NameSort> holes;  // introduced here, renamed
  std::string key;            // the position
  std::string where;          // for messages
  std::optional<std::uint64_t> iteration;
  bool structural = false;    // reached through a decision that read the state
  bool final = false;         // carries `require final`
  const ForeachNode* loop = nullptr;  // the innermost foreach around it
};

struct Item {
  gcl::Block block;                    // a segment body (renamed)
  const HandlerProgram* handler = nullptr;
  Renaming handlerEnv;
};

struct Frame {
  enum class Kind { Block, Items, Foreach, While };
  Kind kind = Kind::Block;
  const ProgramBlock* block = nullptr;
  std::shared_ptr<const std::vector<Item>> items;
  const ForeachNode* foreach = nullptr;
  const WhileNode* loop = nullptr;
  std::size_t index = 0;      // next node / item
  std::size_t total = 0;      // Foreach: elements
  std::size_t iteration = 0;  // Foreach/While: iterations started
  Renaming env;
  std::string where;          // description of the innermost loop iteration
  std::optional<std::uint64_t> iterationNumber;
};

class Planner;

class Cursor {
 public:
  std::vector<Frame> frames;
  gcl::Block prologue;  // a foreach iteration's element choice, for the next segment
  std::string prologueWhere;
  std::optional<std::uint64_t> prologueIteration;
  std::string prologueKey;
};

// ---------------------------------------------------------------------------------------------

std::string lineOf(frontend::Span span, const frontend::SourceManager& sources) {
  if (!span.valid()) return "";
  return fmt::format("line {}", sources.file(span.file).lineCol(span.begin).line);
}

std::string sourceText(frontend::Span span, const frontend::SourceManager& sources) {
  if (!span.valid()) return "";
  const auto& text = sources.file(span.file).text();
  if (span.end > text.size() || span.begin > span.end) return "";
  std::string out = text.substr(span.begin, span.end - span.begin);
  for (auto prefix : {"requires ", "require always ", "require final ", "require path ", "where "})
    if (out.rfind(prefix, 0) == 0) out = out.substr(std::string(prefix).size());
  // One line in messages.
  std::string compact;
  bool space = false;
  for (char c : out) {
    if (c == '\n' || c == '\r' || c == '\t' || c == ' ') {
      space = !compact.empty();
      continue;
    }
    if (space) compact += ' ';
    compact += c;
    space = false;
  }
  return compact;
}

struct Node {
  Cursor before;       // the cursor that yields this node's segment
  Cursor after;        // the cursor after it
  State state;         // before
  std::size_t steps = 0;
  Segment segment;
  std::vector<Requirement> base;     // the segment's own requirements
  std::vector<std::vector<std::pair<std::string, Value>>> blocked;
  std::vector<std::pair<std::string, Value>> model;  // own holes
  bool finalBefore = false;  // whether `require final` was asserted by an earlier segment
};

class Planner {
 public:
  Planner(const OutlineProgram& program, const smt::WorldView& view, const std::map<std::string, Value>& bindings,
          const PlanOptions& options, const frontend::SourceManager& sources)
      : program_(program), view_(view), bindings_(bindings), options_(options), sources_(sources),
        solver_(options.solver) {
    if (options.timeoutSeconds)
      deadline_ = std::chrono::steady_clock::now() +
                  std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                      std::chrono::duration<double>(*options.timeoutSeconds));
  }

  PlanOutcome run(const State& initial);

 private:
  // --- cursor ---
  std::optional<Segment> next(Cursor& cursor, const State& state, bool& unknown);
  void enterBlock(Cursor& cursor, const ProgramBlock& block, Renaming env, std::string where,
                  std::optional<std::uint64_t> iteration);
  void enterSteps(Cursor& cursor, const StepsNode& steps, const Frame& parent);
  std::string positionKey(const Cursor& cursor) const;
  std::string holeSuffix(const std::string& key);
  bool isLast(const Cursor& cursor) const;

  // --- queries ---
  GroundQuery makeQuery(const State& state) const;
  void declareHoles(GroundQuery& q, const std::vector<Requirement>& reqs, const std::vector<wp::NameSort>& own) const;
  smt::SolveResult solveNode(Node& node);
  void preferLeastBlockingSlots(GroundQuery& q, const Node& node) const;
  std::vector<Requirement> requirementsOf(const Segment& segment);
  std::vector<AssertSite> assertsOf(const gcl::Block& block);
  std::size_t addLabel(Label label);

  // --- execution ---
  void execute(const gcl::Block& block, State& state, GroundQuery& q, Plan& plan);
  void emitSteps(const gcl::Call& call, const State& before, const State& after, GroundQuery& q, Plan& plan);

  // --- conflicts ---
  std::optional<Nogood> analyze(const Node& node, const std::vector<std::size_t>& core);
  std::optional<Term> symmetricNogood(const Node& node, const std::vector<Requirement>& reqs,
                                      const std::vector<Literal>& literals, std::size_t label);
  std::optional<Nogood> stuckElementNogood(const Node& node);
  bool openable(const Node& node, const Cell& cell) const;
  std::vector<Literal> literalsOf(const Node& node, const std::set<Cell, CellLess>& reads,
                                  const std::vector<Requirement>& reqs, std::set<std::size_t>& bounds) const;
  std::size_t labelOf(const Node& node, const std::vector<Requirement>& reqs, const std::set<std::size_t>& bounds) const;
  bool openWhileRefuted(const Node& node, const std::vector<Requirement>& reqs, std::vector<OpenCell>& open,
                        std::set<Cell, CellLess>& tried);
  void minimiseRequirements(const Node& node, const std::vector<OpenCell>& open, std::vector<Requirement>& reqs,
                            unsigned z3Resources = kAnalysisBudget);
  Nogood nogoodFrom(const Node& node, const std::vector<OpenCell>& open, const std::vector<Requirement>& reqs,
                    const std::set<Cell, CellLess>& reads, std::optional<Alike> alike = std::nullopt);
  std::optional<Term> anonymousElements(const Node& node, const std::vector<Literal>& literals,
                                        const std::vector<Term>& conditions, const Alike& alike);
  // Every value a cell of `symbol` may take in any run: its invariant, else its sort's values.
  std::vector<Value> cellValues(const State& state, std::size_t symbol) const;
  std::vector<Value> openDomain(const Node& node, const OpenCell& open) const;
  // Whether `reqs` are unsatisfiable on `state` with the `open` cells free; Z3, where the finite
  // search gives up, spends at most `z3Resources` of its resource units (deterministic, unlike a
  // timeout; running out only makes a nogood weaker).
  bool refutes(const Node& node, const smt::StateView& state, const std::vector<OpenCell>& open,
               const std::vector<Requirement>& reqs, unsigned z3Resources);
  // The same with the open cells' values given.
  bool unsatisfiable(const smt::StateView& state, const std::vector<CellDomain>& open,
                     const std::vector<Requirement>& reqs, unsigned z3Resources);
  Term valueTerm(Value value, wp::Sort sort);
  std::optional<std::size_t> bestLabel(const std::vector<std::size_t>& core) const;
  void computeInvariants(const State& initial);
  // The elements of a loop whose set depends on no state (`staticSet`), from any state.
  std::vector<Value> loopElements(const ForeachNode& loop, const State& initial);
  std::optional<NoPlan> failsEverywhere(const State& initial);
  std::optional<LeastTravel> leastTravel(const State& initial);
  std::optional<NoPlan> travelExceeds(const LeastTravel& travel, const State& initial);
  void requireTravelFits(const Node& node);
  std::optional<std::int64_t> leastGrowth(const Measuring& measuring, const gcl::Block& effects,
                                          const std::vector<Requirement>& reqs, const std::vector<CellDomain>& open);
  std::vector<Value> endValues(const Measuring& measuring, const gcl::Block& effects, const std::vector<Requirement>& reqs,
                               const std::vector<CellDomain>& open, const Term& target);
  std::optional<NoPlan> refutedEverywhere(const Node& node, std::vector<Requirement> reqs);
  bool refutedWithReadsOpen(const Node& node, const std::vector<Requirement>& reqs, std::vector<OpenCell>& open,
                            bool intsFixed, unsigned z3Resources);

  bool timedOut() const { return deadline_ && std::chrono::steady_clock::now() > *deadline_; }
  NoPlan noPlanFrom(const std::vector<std::size_t>& core, NoPlan::Kind kind, std::string reason = {});

  const OutlineProgram& program_;
  const smt::WorldView& view_;
  const std::map<std::string, Value>& bindings_;
  const PlanOptions& options_;
  const frontend::SourceManager& sources_;
  smt::Solver solver_;
  std::optional<std::chrono::steady_clock::time_point> deadline_;
  std::vector<Label> labels_;
  std::map<std::string, std::vector<Requirement>> learned_;  // by position
  std::map<std::string, std::size_t> positionIds_;
  std::size_t sequence_ = 0;
  PlanStats stats_;
  std::string unknownReason_;
  std::map<std::string, Value> entityVars_;  // `#Slot3`: the entity constants nogoods mention
  // Per state symbol: the values it can take in any run, where that is smaller than its sort
  // (a Base that only moves along routes stays in its start's connected part of the graph).
  std::map<std::size_t, std::vector<Value>> invariant_;
  // Once the first conflict has measured it: the least travel, for the requirement each segment
  // gets from it.
  std::optional<LeastTravel> leastTravel_;
  std::set<std::string> travelRequired_;  // the positions that have that requirement
  // The asserts of every segment block seen, by the block with its holes named by position
  // (Planner::assertsOf).
  std::unordered_map<gcl::Block, std::vector<AssertSite>, gcl::BlockHash> assertsByShape_;
};

// The block's asserts (collectAsserts). The iterations of a loop give blocks that differ only in
// the names of their holes, and wp is most of the cost of preparing a segment, so the asserts are
// computed once per block with its holes named by their position, and renamed for each use.
std::vector<AssertSite> Planner::assertsOf(const gcl::Block& block) {
  Renaming byPosition, back;
  std::vector<wp::NameSort> holes = introducedHoles(block);
  for (std::size_t i = 0; i < holes.size(); ++i) {
    std::string position = fmt::format("%{}", i);  // no hole of an outline can be named so
    byPosition.holes[holes[i].name] = wp::hole(position, holes[i].sort);
    back.holes[position] = wp::hole(holes[i].name, holes[i].sort);
  }
  auto [shape, added] = assertsByShape_.try_emplace(rename(block, byPosition));
  if (added) {
    gcl::Block prefix;
    collectAsserts(shape->first, prefix, shape->second, "");
  }
  std::vector<AssertSite> sites = shape->second;
  wp::Substitution named = substitutionOf(back);
  for (auto& site : sites) site.term = named.apply(site.term);
  return sites;
}

std::size_t Planner::addLabel(Label label) {
  label.sequence = sequence_;
  labels_.push_back(std::move(label));
  return labels_.size() - 1;
}

std::string Planner::holeSuffix(const std::string& key) {
  auto [it, inserted] = positionIds_.emplace(key, positionIds_.size() + 1);
  return "#" + std::to_string(it->second);
}

std::string Planner::positionKey(const Cursor& cursor) const {
  std::string key;
  for (const auto& f : cursor.frames) {
    switch (f.kind) {
      case Frame::Kind::Block: key += fmt::format("b{}.", f.index); break;
      case Frame::Kind::Items: key += fmt::format("i{}.", f.index); break;
      case Frame::Kind::Foreach: key += fmt::format("f{}.", f.iteration); break;
      case Frame::Kind::While: key += fmt::format("w{}.", f.iteration); break;
    }
  }
  return key;
}

void Planner::enterBlock(Cursor& cursor, const ProgramBlock& block, Renaming env, std::string where,
                         std::optional<std::uint64_t> iteration) {
  Frame f;
  f.kind = Frame::Kind::Block;
  f.block = &block;
  f.env = std::move(env);
  f.where = std::move(where);
  f.iterationNumber = iteration;
  cursor.frames.push_back(std::move(f));
}

// A piece instance: its holes renamed for the position, cut around calls that have handlers.
// In a cut piece each segment assigns the holes it introduces to their carriers, and the
// segments and handlers after it read the carriers instead of the holes (unroll.h).
void Planner::enterSteps(Cursor& cursor, const StepsNode& steps, const Frame& parent) {
  Renaming r = parent.env;
  std::string suffix = holeSuffix(positionKey(cursor));
  for (const auto& h : steps.holes) {
    if (auto it = steps.reads.find(h.name); it != steps.reads.end())
      r.holes[h.name] = wp::stateVar(it->second, wp::Sort{h.sort.base, true});
    else if (!r.holes.count(h.name))
      r.holes[h.name] = wp::hole(h.name + suffix, h.sort);
  }
  static const std::map<std::string, std::string> none;
  auto carriersIt = program_.carriers.find(steps.index);
  const auto& carriers = carriersIt != program_.carriers.end() ? carriersIt->second : none;
  gcl::Block body = rename(steps.piece->body, r);
  auto items = std::make_shared<std::vector<Item>>();
  Renaming carried;  // renamed hole -> its carrier, for the holes earlier segments chose
  gcl::Block current;
  auto flush = [&] {
    if (current.empty()) return;
    gcl::Block block = rename(current, carried);
    auto introduced = carriers.empty() ? std::vector<wp::NameSort>{} : introducedHoles(block);
    for (const auto& [name, carrier] : carriers) {
      const Term& chosen = r.holes.at(name);
      bool here = std::any_of(introduced.begin(), introduced.end(),
                              [&](const wp::NameSort& h) { return h.name == chosen.name(); });
      if (!here || carried.holes.count(chosen.name())) continue;
      Term state = wp::stateVar(carrier, wp::Sort{chosen.sort().base, true});
      block.push_back({steps.piece->span, gcl::Assign{{state}, {chosen}}});
      carried.holes[chosen.name()] = state;
    }
    items->push_back(Item{std::move(block), nullptr, {}});
    current.clear();
  };
  auto handlerFor = [&](const std::string& action, frontend::ast::HandlerWhen when) -> const HandlerProgram* {
    if (steps.inHandler) return nullptr;
    for (const auto& h : program_.handlers)
      if (h.action == action && h.when == when) return &h;
    return nullptr;
  };
  auto handlerItem = [&](const HandlerProgram& h, const std::vector<Term>& args) {
    Renaming env = parent.env;
    for (std::size_t i = 0; i < h.patterns.size() && i < args.size(); ++i) {
      const auto& p = h.patterns[i];
      if (p.wildcard) continue;
      Term arg = rename(args[i], carried);
      if (p.isHole) env.holes[p.name] = arg;
      else env.vars[p.name] = arg;
    }
    return Item{{}, &h, std::move(env)};
  };
  for (auto& c : body) {
    const auto* call = std::get_if<gcl::Call>(&c.node);
    const HandlerProgram* before = call ? handlerFor(call->action, frontend::ast::HandlerWhen::Before) : nullptr;
    const HandlerProgram* after = call ? handlerFor(call->action, frontend::ast::HandlerWhen::After) : nullptr;
    std::vector<Term> args = call ? call->args : std::vector<Term>{};
    if (before) {
      flush();
      items->push_back(handlerItem(*before, args));
    }
    current.push_back(std::move(c));
    if (after) {
      flush();
      items->push_back(handlerItem(*after, args));
    }
  }
  flush();
  Frame f;
  f.kind = Frame::Kind::Items;
  f.items = std::move(items);
  f.env = parent.env;
  f.where = parent.where;
  f.iterationNumber = parent.iterationNumber;
  cursor.frames.push_back(std::move(f));
}

// Whether nothing can follow the segment the cursor just produced.
bool Planner::isLast(const Cursor& cursor) const {
  for (const auto& f : cursor.frames) {
    switch (f.kind) {
      case Frame::Kind::Block:
        for (std::size_t i = f.index; i < f.block->size(); ++i) {
          const auto& n = (*f.block)[i].node;
          if (!std::holds_alternative<ForeachNode>(n)) return false;
          // A later foreach may have no elements, but only a static one is known not to.
          return false;
        }
        break;
      case Frame::Kind::Items:
        if (f.index < f.items->size()) return false;
        break;
      case Frame::Kind::Foreach:
        if (f.iteration < f.total) return false;
        break;
      case Frame::Kind::While: return false;
    }
  }
  return true;
}

std::optional<Segment> Planner::next(Cursor& cursor, const State& state, bool& unknown) {
  bool structural = false;
  while (!cursor.frames.empty()) {
    Frame& top = cursor.frames.back();
    switch (top.kind) {
      case Frame::Kind::Block: {
        if (top.index >= top.block->size()) {
          cursor.frames.pop_back();
          break;
        }
        const ProgramNode& node = (*top.block)[top.index++];
        if (const auto* steps = std::get_if<StepsNode>(&node.node)) {
          Frame parent = top;
          enterSteps(cursor, *steps, parent);
        } else if (const auto* loop = std::get_if<ForeachNode>(&node.node)) {
          GroundQuery q = makeQuery(state);
          std::size_t total = 0;
          for (const auto& e : view_.entities(loop->sort.base)) {
            q.bindVar(loop->var, e);
            if (q.evaluate(loop->where).isTrue()) ++total;
          }
          if (!loop->staticSet) structural = true;
          Frame f;
          f.kind = Frame::Kind::Foreach;
          f.foreach = loop;
          f.total = total;
          f.env = top.env;
          cursor.frames.push_back(std::move(f));
        } else {
          Frame f;
          f.kind = Frame::Kind::While;
          f.loop = &std::get<WhileNode>(node.node);
          f.env = top.env;
          cursor.frames.push_back(std::move(f));
        }
        break;
      }
      case Frame::Kind::Items: {
        if (top.index >= top.items->size()) {
          cursor.frames.pop_back();
          break;
        }
        const Item& item = (*top.items)[top.index];
        std::string key = positionKey(cursor);
        ++top.index;
        if (item.handler) {
          Frame parent = top;
          enterBlock(cursor, item.handler->body, item.handlerEnv, parent.where, parent.iterationNumber);
          break;
        }
        Segment s;
        s.key = key;
        s.where = top.where;
        s.iteration = top.iterationNumber;
        if (!cursor.prologue.empty()) {
          s.block = std::move(cursor.prologue);
          cursor.prologue.clear();
        }
        s.block.insert(s.block.end(), item.block.begin(), item.block.end());
        s.holes = introducedHoles(s.block);
        s.structural = structural;
        for (auto f = cursor.frames.rbegin(); f != cursor.frames.rend() && !s.loop; ++f)
          if (f->kind == Frame::Kind::Foreach) s.loop = f->foreach;
        return s;
      }
      case Frame::Kind::Foreach: {
        const ForeachNode& loop = *top.foreach;
        if (top.iteration >= top.total) {
          cursor.frames.pop_back();
          break;
        }
        ++top.iteration;
        std::string key = positionKey(cursor);
        std::string suffix = holeSuffix(key);
        Term element = wp::hole(loop.var + suffix, loop.sort);
        Term remaining = wp::app(wp::SymbolKind::State, loop.remaining, {element}, wp::boolSort());
        gcl::Block prologue;
        if (top.iteration == 1) {
          std::string x = "x";
          Term target = wp::app(wp::SymbolKind::State, loop.remaining, {wp::var(x, loop.sort)}, wp::boolSort());
          prologue.push_back({loop.span, gcl::ForallUpdate{{wp::Binder{x, loop.sort}}, wp::trueTerm(), target,
                                                           wp::substituteVar(loop.where, loop.var, wp::var(x, loop.sort))}});
        }
        prologue.push_back({loop.span, gcl::HoleIntro{{{element.name(), loop.sort}}}});
        prologue.push_back({loop.span, gcl::Assert{gcl::AssertKind::Where, remaining, "the element of the loop"}});
        prologue.push_back({loop.span, gcl::Assign{{remaining}, {wp::falseTerm()}}});
        Renaming env = top.env;
        env.vars[loop.var] = element;
        if (!loop.carrier.empty()) {  // the body is cut: its later segments read the element from state
          Term state = wp::stateVar(loop.carrier, wp::Sort{loop.sort.base, true});
          prologue.push_back({loop.span, gcl::Assign{{state}, {element}}});
          env.vars[loop.var] = state;
        }
        cursor.prologue = std::move(prologue);
        std::string where = fmt::format("iteration {} of `{}` ({})", top.iteration, loop.title, lineOf(loop.span, sources_));
        enterBlock(cursor, loop.body, std::move(env), where, top.iteration);
        break;
      }
      case Frame::Kind::While: {
        const WhileNode& loop = *top.loop;
        // The loop goes on while its condition has a solution on this state.
        GroundQuery q = makeQuery(state);
        Renaming probe = top.env;
        for (const auto& h : loop.holes) {
          q.addHole(h.name, h.sort);
          probe.holes.erase(h.name);
        }
        wp::Substitution s;
        for (const auto& [name, term] : probe.vars) s.bindVar(name, term);
        for (const auto& [name, term] : probe.holes) s.bindHole(name, term);
        q.addConjunct(s.apply(loop.condition), 0);
        structural = true;
        auto answer = solver_.solve(q);
        if (answer.status == smt::Status::Unknown) {
          unknown = true;
          unknownReason_ = answer.reason;
          return std::nullopt;
        }
        if (answer.status == smt::Status::Unsat) {
          cursor.frames.pop_back();
          break;
        }
        if (top.iteration >= options_.whileLimit) {
          unknown = true;
          unknownReason_ = fmt::format("`{}` did not end after {} iterations", loop.title, options_.whileLimit);
          return std::nullopt;
        }
        ++top.iteration;
        Renaming env = top.env;
        std::string suffix = holeSuffix(positionKey(cursor));
        for (const auto& h : loop.holes) env.holes[h.name] = wp::hole(h.name + suffix, h.sort);
        std::string where = fmt::format("iteration {} of `{}` ({})", top.iteration, loop.title, lineOf(loop.span, sources_));
        enterBlock(cursor, loop.body, std::move(env), where, top.iteration);
        break;
      }
    }
  }
  if (!cursor.prologue.empty()) {  // a foreach iteration with no steps still chooses its element
    Segment s;
    s.block = std::move(cursor.prologue);
    cursor.prologue.clear();
    s.holes = introducedHoles(s.block);
    s.key = "end.";
    s.structural = structural;
    return s;
  }
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------

GroundQuery Planner::makeQuery(const State& state) const {
  GroundQuery q(view_, state);
  for (const auto& [name, value] : bindings_) q.bindVar(name, value);
  for (const auto& [name, value] : entityVars_) q.bindVar(name, value);
  return q;
}

// ---------------------------------------------------------------------------------------------
// Conflict analysis

Term Planner::valueTerm(Value value, wp::Sort sort) {
  switch (value.tag) {
    case Value::Tag::Bool: return wp::boolConst(value.isTrue());
    case Value::Tag::Int: return wp::intConst(value.v);
    case Value::Tag::None: return wp::noneConst(wp::Sort{sort.base, true});
    case Value::Tag::Entity: {
      std::string name = fmt::format("#{}{}", frontend::ast::sortName(wp::Sort{value.sort, false}), value.index());
      entityVars_.emplace(name, value);
      return wp::var(name, wp::Sort{value.sort, false});
    }
    case Value::Tag::Undefined: break;
  }
  throw std::logic_error("a state cell without a value");
}

std::optional<std::size_t> Planner::bestLabel(const std::vector<std::size_t>& core) const {
  // A written requirement of the latest segment, and of those the latest in it: the one whose
  // failure closed the conflict (the route after the slot, the bound after the route).
  std::optional<std::size_t> best;
  for (std::size_t id : core) {
    const Label& l = labels_[id];
    if (l.kind == Label::Kind::Blocking || l.kind == Label::Kind::Element) continue;
    if (!best || std::tie(l.sequence, id) > std::tie(labels_[*best].sequence, *best)) best = id;
  }
  return best;
}

void Planner::computeInvariants(const State& initial) {
  const auto& symbols = initial.symbols();
  for (std::size_t id = 0; id < symbols.size(); ++id) {
    const auto& sym = symbols[id];
    if (!sym.args.empty() || sym.result.base != wp::BaseSort::Base || sym.result.optional) continue;
    bool routed = true;
    auto check = [&](const ProgramBlock& block, const auto& self) -> void {
      for (const auto& n : block) {
        if (!routed) return;
        std::visit(
            [&](const auto& node) {
              using T = std::decay_t<decltype(node)>;
              if constexpr (std::is_same_v<T, StepsNode>) routed = movesAlongRoutes(node.piece->body, sym.name, {});
              else self(node.body, self);
            },
            n.node);
      }
    };
    check(program_.body, check);
    for (const auto& h : program_.handlers) check(h.body, check);
    Value start = initial.read(id, {});
    if (!routed || start.tag != Value::Tag::Entity) continue;
    std::vector<Value> reach;
    for (const auto& b : view_.entities(wp::BaseSort::Base))
      if (b == start || view_.routes().reachable(world::BaseId{start.index()}, world::BaseId{b.index()}))
        reach.push_back(b);
    invariant_[id] = std::move(reach);
  }
}

// The world functions that map one entity sort to another (`base` of a slot, `region` of a
// base), composed: each chain partitions the sort into the classes of values it maps alike.
// Longest (coarsest) chains first.
std::vector<std::vector<frontend::Builtin>> entityChains(wp::BaseSort sort) {
  std::vector<std::vector<frontend::Builtin>> out;
  for (const auto& info : frontend::allBuiltins()) {
    if (info.params.size() != 1 || info.params[0] != sort) continue;
    if (info.result == wp::BaseSort::Bool || info.result == wp::BaseSort::Int || info.result == wp::BaseSort::Path)
      continue;
    for (auto tail : entityChains(info.result)) {
      tail.insert(tail.begin(), info.id);
      out.push_back(std::move(tail));
    }
    out.push_back({info.id});
  }
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return out;
}

Value applyChain(const smt::WorldView& view, Value value, const std::vector<frontend::Builtin>& chain) {
  for (auto fn : chain) {
    if (value.tag != Value::Tag::Entity) return Value::undefined();
    value = view.builtin(static_cast<int>(fn), std::span<const Value>(&value, 1));
  }
  return value;
}

std::vector<Value> Planner::cellValues(const State& state, std::size_t symbol) const {
  if (auto inv = invariant_.find(symbol); inv != invariant_.end()) return inv->second;
  const auto& result = state.symbols()[symbol].result;
  std::vector<Value> values = view_.entities(result.base);
  if (result.optional) values.push_back(Value::none());
  return values;
}

std::vector<Value> Planner::openDomain(const Node& node, const OpenCell& open) const {
  std::vector<Value> domain = cellValues(node.state, open.cell.symbol);
  if (!open.chain.empty()) {
    Value target = applyChain(view_, node.state.read(open.cell.symbol, open.cell.args), open.chain);
    std::erase_if(domain, [&](Value v) { return applyChain(view_, v, open.chain) != target; });
  }
  return domain;
}

bool Planner::refutes(const Node& node, const smt::StateView& state, const std::vector<OpenCell>& open,
                      const std::vector<Requirement>& reqs, unsigned z3Resources) {
  std::vector<CellDomain> domains;
  for (const auto& o : open)
    domains.push_back({o.cell, node.state.symbols()[o.cell.symbol].result, openDomain(node, o)});
  return unsatisfiable(state, domains, reqs, z3Resources);
}

bool Planner::unsatisfiable(const smt::StateView& state, const std::vector<CellDomain>& open,
                            const std::vector<Requirement>& reqs, unsigned z3Resources) {
  constexpr std::size_t kEffort = 20000;  // assignments before Z3 is asked
  GroundQuery q(view_, state);
  for (const auto& [name, value] : bindings_) q.bindVar(name, value);
  for (const auto& [name, value] : entityVars_) q.bindVar(name, value);
  for (std::size_t i = 0; i < open.size(); ++i) {
    auto hole = q.addHole(fmt::format("#cell{}", i), open[i].sort);
    q.holes()[hole].domain = open[i].values;
    q.openCell(open[i].cell.symbol, open[i].cell.args, hole);
  }
  declareHoles(q, reqs, {});
  for (const auto& r : reqs) q.addConjunct(r.term, r.label);
  return solver_.check(q, kEffort, z3Resources) == smt::Status::Unsat;
}

// The conflict of a failed segment as a nogood over its start state: the cells the unsat core
// reads, generalised. A cell is dropped when the core stays unsatisfiable whatever value (of its
// invariant) the cell has -- checked by opening the cell as a hole, jointly with every cell
// dropped before. A cell that cannot be dropped may still matter only through a world function
// of its value: `base(loc(o)) == b4` instead of `loc(o) == s43` when every slot of b4 conflicts
// alike, so the nogood covers every earlier choice among those slots. An Int cell the core only
// bounds from above is kept as a lower bound. What remains depends on history only through
// those cells, so the parent must avoid them.
std::optional<Nogood> Planner::analyze(const Node& node, const std::vector<std::size_t>& core) {
  for (std::size_t id : core)
    if (labels_[id].kind == Label::Kind::Blocking) return std::nullopt;  // tied to one concrete state
  // The core's requirements first, then the segment's others: the decision procedure looks at
  // conjuncts in order, so with cells open it meets the conflict before it enumerates the rest.
  std::vector<Requirement> coreReqs, allReqs;
  std::vector<Requirement> own = node.base;
  if (auto it = learned_.find(node.segment.key); it != learned_.end())
    own.insert(own.end(), it->second.begin(), it->second.end());
  for (const auto& r : own)
    if (std::find(core.begin(), core.end(), r.label) != core.end()) coreReqs.push_back(r);
  if (coreReqs.empty()) return std::nullopt;
  allReqs = coreReqs;
  for (const auto& r : own)
    if (std::find(core.begin(), core.end(), r.label) == core.end()) allReqs.push_back(r);
  // First the strongest generalisation: the whole segment with every finite cell open. When that
  // stays unsatisfiable the segment fails whatever happened before, up to Int cells; its
  // requirements are then minimised under the open cells (the minimal core of the concrete
  // state may lean on a cell, such as where an object stands, that a fuller core does not need).
  RecordingState whole(node.state);
  if (!refutes(node, whole, {}, allReqs, kAnalysisBudget)) return std::nullopt;
  std::vector<OpenCell> open;
  std::set<Cell, CellLess> tried;
  for (const auto& cell : whole.reads())
    if (openable(node, cell)) open.push_back({cell, {}});
  std::vector<Requirement> reqs = allReqs;
  if (refutes(node, node.state, open, reqs, kAnalysisBudget)) {
    for (const auto& o : open) tried.insert(o.cell);
    minimiseRequirements(node, open, reqs);
  } else {
    open.clear();
    reqs = coreReqs;
    if (node.segment.loop) {
      // In a loop iteration, an element still to come that can never be done: the conflict lies
      // with it, not with the choice at hand.
      if (auto stuck = stuckElementNogood(node)) return stuck;
      // Else the nogood over the elements as a set: when it holds, the cell-by-cell
      // generalisation below (many decisions) is not needed.
      RecordingState concrete(node.state);
      if (!refutes(node, concrete, {}, coreReqs, kAnalysisBudget)) return std::nullopt;
      std::set<std::size_t> bounds;
      auto literals = literalsOf(node, concrete.reads(), coreReqs, bounds);
      std::size_t label = labelOf(node, coreReqs, bounds);
      // Checked against the core and what was learned here (the conflicts of later iterations):
      // the segment's other requirements, over every cell open, would only make the check harder.
      std::vector<Requirement> checked = coreReqs;
      if (auto it = learned_.find(node.segment.key); it != learned_.end())
        for (const auto& r : it->second)
          if (std::find(core.begin(), core.end(), r.label) == core.end()) checked.push_back(r);
      if (auto symmetric = symmetricNogood(node, checked, literals, label)) {
        Nogood nogood{std::move(*symmetric), {node.segment.loop->remaining}, label};
        for (const auto& l : literals) nogood.symbols.insert(node.state.symbols()[l.cell.symbol].name);
        return nogood;
      }
    }
  }
  // Then the cells the decision reads; then those still read, up to a world function of their
  // value where that suffices.
  if (!openWhileRefuted(node, reqs, open, tried)) return std::nullopt;
  RecordingState recording(node.state);
  if (!refutes(node, recording, open, reqs, kAnalysisBudget)) return std::nullopt;
  for (const auto& cell : recording.reads()) {
    if (node.state.read(cell.symbol, cell.args).tag != Value::Tag::Entity) continue;
    for (auto& chain : entityChains(node.state.symbols()[cell.symbol].result.base)) {
      std::vector<OpenCell> trial = open;
      trial.push_back({cell, std::move(chain)});
      if (openDomain(node, trial.back()).size() > 1 && refutes(node, node.state, trial, reqs, kAnalysisBudget)) {
        open = std::move(trial);
        break;
      }
    }
  }
  RecordingState final(node.state);
  if (!refutes(node, final, open, reqs, kAnalysisBudget)) return std::nullopt;
  return nogoodFrom(node, open, reqs, final.reads(),
                    node.segment.loop ? alikeSort(reqs, node.segment.loop->sort.base, "") : std::nullopt);
}

bool Planner::openable(const Node& node, const Cell& cell) const {
  return node.state.symbols()[cell.symbol].result.base != wp::BaseSort::Int;  // an Int has no finite domain
}

// Literals for the cells a decision read: each equal to its value, except an Int state
// variable that every requirement only bounds from above, which becomes a lower bound.
std::vector<Literal> Planner::literalsOf(const Node& node, const std::set<Cell, CellLess>& reads,
                                         const std::vector<Requirement>& reqs, std::set<std::size_t>& bounds) const {
  const auto& symbols = node.state.symbols();
  std::vector<Literal> out;
  for (const auto& cell : reads) {
    const auto& sym = symbols[cell.symbol];
    bool isInt = sym.result.base == wp::BaseSort::Int && !sym.result.optional;
    bool bound = isInt && sym.args.empty() && std::all_of(reqs.begin(), reqs.end(), [&](const Requirement& r) {
                   return antiMonotone(r.term, sym.name);
                 });
    if (bound) bounds.insert(cell.symbol);
    out.push_back({bound ? Literal::Kind::AtLeast : Literal::Kind::Equals, cell, {}, node.state.read(cell.symbol, cell.args)});
  }
  return out;
}

// The requirement to name: one that bounds an Int kept as a lower bound when there is one (the
// travel ran out: the bound is the cause, not the route that would exceed it), else the latest
// written one.
std::size_t Planner::labelOf(const Node& node, const std::vector<Requirement>& reqs,
                             const std::set<std::size_t>& bounds) const {
  std::vector<std::size_t> used, bounding;
  for (const auto& r : reqs) {
    used.push_back(r.label);
    if (std::any_of(bounds.begin(), bounds.end(), [&](std::size_t id) { return readsSymbol(r.term, node.state.symbols()[id].name); }))
      bounding.push_back(r.label);
  }
  return bestLabel(bounding).value_or(bestLabel(used).value_or(used.front()));
}

// Drops every requirement the refutation does not need, last first.
void Planner::minimiseRequirements(const Node& node, const std::vector<OpenCell>& open, std::vector<Requirement>& reqs,
                                   unsigned z3Resources) {
  for (std::size_t k = reqs.size(); k-- > 0;) {
    std::vector<Requirement> trial = reqs;
    trial.erase(trial.begin() + static_cast<std::ptrdiff_t>(k));
    if (refutes(node, node.state, open, trial, z3Resources)) reqs = std::move(trial);
  }
}

// Opens the cells the refutation of `reqs` reads, as many as keep it a refutation: all new ones
// at once, else by symbol, else one by one; again for the cells that only an opened one brings in
// (loc(o) of every object an open element may be), until none is new. False when `reqs` are not
// refuted with `open` to begin with.
bool Planner::openWhileRefuted(const Node& node, const std::vector<Requirement>& reqs, std::vector<OpenCell>& open,
                               std::set<Cell, CellLess>& tried) {
  auto tryOpen = [&](const std::vector<OpenCell>& more) {
    std::vector<OpenCell> trial = open;
    trial.insert(trial.end(), more.begin(), more.end());
    if (!refutes(node, node.state, trial, reqs, kAnalysisBudget)) return false;
    open = std::move(trial);
    return true;
  };
  while (true) {
    RecordingState recording(node.state);
    if (!refutes(node, recording, open, reqs, kAnalysisBudget)) return false;
    std::vector<OpenCell> fresh;
    for (const auto& cell : recording.reads())
      if (openable(node, cell) && tried.insert(cell).second) fresh.push_back({cell, {}});
    if (fresh.empty()) return true;
    if (tryOpen(fresh)) continue;
    for (std::size_t i = 0; i < fresh.size();) {
      std::size_t j = i;
      while (j < fresh.size() && fresh[j].cell.symbol == fresh[i].cell.symbol) ++j;
      std::vector<OpenCell> group(fresh.begin() + static_cast<std::ptrdiff_t>(i),
                                  fresh.begin() + static_cast<std::ptrdiff_t>(j));
      if (!tryOpen(group) && group.size() > 1)
        for (const auto& c : group) tryOpen({c});
      i = j;
    }
  }
}

// The nogood of a refutation: every cell it reads that is not open, and the class of every cell
// opened up to a chain; an Int state variable that every requirement only bounds from above
// becomes a lower bound. With `alike`, a sort whose entities the refutation holds for under any
// permutation, each element's literals become `exists y. ...` where that is sound (anonymous).
Nogood Planner::nogoodFrom(const Node& node, const std::vector<OpenCell>& open, const std::vector<Requirement>& reqs,
                           const std::set<Cell, CellLess>& reads, std::optional<Alike> alike) {
  const auto& symbols = node.state.symbols();
  std::set<Cell, CellLess> kept = reads;
  for (const auto& o : open) kept.erase(o.cell);
  std::set<std::size_t> boundSymbols;
  std::vector<Literal> literals = literalsOf(node, kept, reqs, boundSymbols);
  for (const auto& o : open)
    if (!o.chain.empty())
      literals.push_back({Literal::Kind::MapsTo, o.cell, o.chain,
                          applyChain(view_, node.state.read(o.cell.symbol, o.cell.args), o.chain)});
  Nogood nogood;
  nogood.label = labelOf(node, reqs, boundSymbols);
  std::vector<Term> conditions;
  for (const auto& l : literals) {
    const auto& sym = symbols[l.cell.symbol];
    nogood.symbols.insert(sym.name);
    std::vector<Term> args;
    for (std::size_t i = 0; i < l.cell.args.size(); ++i) args.push_back(valueTerm(l.cell.args[i], sym.args[i]));
    conditions.push_back(literalTerm(l, sym, std::move(args), valueTerm(l.value, literalSort(l, sym))));
  }
  if (alike)
    if (auto anonymous = anonymousElements(node, literals, conditions, *alike)) {
      nogood.term = std::move(*anonymous);
      return nogood;
    }
  nogood.term = wp::mkAnd(std::move(conditions));
  return nogood;
}

// The literals (and their `conditions`) with each element of `element` they name replaced by an
// existential: `loc(#Object3) == #Slot12 && !#remaining(#Object3)` becomes
// `exists y. loc(y) == #Slot12 && !#remaining(y)`. One existential per element, without saying
// that they differ, so it is done only where no element can satisfy two of them (they give one
// cell different values); and only where each literal names at most one element. An element
// named only as one of the loop's remaining ones says no more than that some remain: when the
// loop's set is fixed, every state at this position has as many remaining as this one, so up to
// that many such elements are dropped.
std::optional<Term> Planner::anonymousElements(const Node& node, const std::vector<Literal>& literals,
                                               const std::vector<Term>& conditions, const Alike& alike) {
  const wp::BaseSort element = alike.sort;
  std::vector<Term> global;
  std::map<Value, std::vector<std::size_t>, decltype(&smt::valueLess)> groups(&smt::valueLess);
  for (std::size_t i = 0; i < literals.size(); ++i) {
    std::vector<Value> named;
    for (const auto& a : literals[i].cell.args)
      if (a.tag == Value::Tag::Entity && a.sort == element && std::find(named.begin(), named.end(), a) == named.end())
        named.push_back(a);
    if (literals[i].value.tag == Value::Tag::Entity && literals[i].value.sort == element &&
        std::find(named.begin(), named.end(), literals[i].value) == named.end())
      named.push_back(literals[i].value);
    if (named.size() > 1) return std::nullopt;
    if (named.empty()) global.push_back(conditions[i]);
    else groups[named.front()].push_back(i);
  }
  if (const ForeachNode* loop = node.segment.loop; loop && loop->staticSet && loop->sort.base == element) {
    auto remainingId = node.state.symbolId(loop->remaining);
    std::size_t remainingNow = 0;
    for (const auto& e : view_.entities(element))
      remainingNow += remainingId && node.state.read(*remainingId, std::span<const Value>(&e, 1)).isTrue();
    std::vector<Value> onlyRemaining;
    for (const auto& [e, members] : groups)
      if (!(alike.fixed && e == *alike.fixed) && members.size() == 1 && literals[members[0]].kind == Literal::Kind::Equals &&
          literals[members[0]].cell.symbol == remainingId && literals[members[0]].value.isTrue())
        onlyRemaining.push_back(e);
    if (onlyRemaining.size() <= remainingNow)
      for (const auto& e : onlyRemaining) groups.erase(e);
  }
  if (groups.empty() && global.empty()) return std::nullopt;
  // Two elements' literals exclude each other when they set one cell shape (symbol, the element
  // at the same place, the same other arguments) to different values.
  auto shape = [&](const Literal& l, Value e) {
    std::vector<Value> args = l.cell.args;
    for (auto& a : args)
      if (a == e) a = Value::none();
    return std::pair{l.cell.symbol, args};
  };
  auto exclude = [&](Value a, const std::vector<std::size_t>& la, Value b, const std::vector<std::size_t>& lb) {
    for (std::size_t i : la)
      for (std::size_t j : lb)
        if (literals[i].kind == Literal::Kind::Equals && literals[j].kind == Literal::Kind::Equals &&
            shape(literals[i], a) == shape(literals[j], b) && literals[i].value != literals[j].value)
          return true;
    return false;
  };
  for (auto a = groups.begin(); a != groups.end(); ++a)
    for (auto b = std::next(a); b != groups.end(); ++b)
      if (!exclude(a->first, a->second, b->first, b->second)) return std::nullopt;
  const wp::Sort sort{element, false};
  for (const auto& [e, members] : groups) {
    if (alike.fixed && e == *alike.fixed) {
      for (std::size_t i : members) global.push_back(conditions[i]);
      continue;
    }
    std::vector<Term> body;
    std::string constant = valueTerm(e, sort).name();
    for (std::size_t i : members) body.push_back(wp::substituteVar(conditions[i], constant, wp::var("#y", sort)));
    global.push_back(wp::exists({wp::Binder{"#y", sort}}, wp::mkAnd(std::move(body))));
  }
  return wp::mkAnd(std::move(global));
}

// A remaining element x of the loop whose own iteration must fail whenever it comes, so the
// iteration at hand fails with it: the body with x as its element is refuted with open every
// cell a later iteration may write (of the symbols the body writes: the global ones and those of
// other remaining elements) and kept only x's own cells, those of elements done, and the state
// the body does not write. Sound where the body writes element-indexed state only at its element
// (writesOnlyAtElement): the kept cells then stay as they are until x's iteration. Requirements
// on an Int the body writes (the travel) are left out, since it changes in between, and so is
// `require final`, which only the last iteration carries. In Domen_UNSAT_19mesta, storing an
// object on s33 blocks machine slot s40 for good: the object still on s40 is stuck, whatever
// order the other objects go in.
std::optional<Nogood> Planner::stuckElementNogood(const Node& node) {
  constexpr std::size_t kMaxOpenCells = 4096;
  const ForeachNode& loop = *node.segment.loop;
  if (!loop.carrier.empty()) return std::nullopt;
  auto element = iterationElement(node.segment.block, loop.remaining);
  std::set<std::string> written;
  if (!element || !writesOnlyAtElement(node.segment.block, *element, loop.remaining, written)) return std::nullopt;
  written.insert(loop.remaining);
  const auto& symbols = node.state.symbols();
  auto remainingId = node.state.symbolId(loop.remaining);
  if (!remainingId) return std::nullopt;
  auto isRemaining = [&](Value e) { return node.state.read(*remainingId, std::span<const Value>(&e, 1)).isTrue(); };
  std::vector<Value> candidates;
  for (const auto& e : view_.entities(loop.sort.base))
    if (isRemaining(e)) candidates.push_back(e);
  std::vector<Requirement> body;
  for (const auto& r : node.base) {
    if (labels_[r.label].kind == Label::Kind::Final) continue;
    bool changingInt = std::any_of(written.begin(), written.end(), [&](const std::string& name) {
      auto id = node.state.symbolId(name);
      return id && symbols[*id].result.base == wp::BaseSort::Int && readsSymbol(r.term, name);
    });
    if (!changingInt) body.push_back(r);
  }
  if (candidates.empty() || body.empty()) return std::nullopt;
  for (const auto& x : candidates) {
    // The cells later iterations may change before x's own: every cell of a written symbol,
    // except those at x or at an element done.
    std::vector<OpenCell> open;
    for (const auto& name : written) {
      auto id = node.state.symbolId(name);
      if (!id || symbols[*id].result.base == wp::BaseSort::Int) continue;
      std::vector<std::vector<Value>> tuples{{}};
      for (const auto& argSort : symbols[*id].args) {
        std::vector<std::vector<Value>> longer;
        for (const auto& t : tuples)
          for (const auto& v : view_.entities(argSort.base)) {
            if (argSort.base == loop.sort.base && (v == x || !isRemaining(v))) continue;
            longer.push_back(t);
            longer.back().push_back(v);
          }
        tuples = std::move(longer);
        if (open.size() + tuples.size() > kMaxOpenCells) return std::nullopt;
      }
      for (auto& t : tuples) open.push_back({Cell{*id, std::move(t)}, {}});
    }
    Renaming fixed;
    fixed.holes[element->name()] = valueTerm(x, loop.sort);
    std::vector<Requirement> reqs;
    for (const auto& r : body) reqs.push_back(Requirement{rename(r.term, fixed), r.label});
    if (!refutes(node, node.state, open, reqs, kAnalysisBudget)) continue;
    std::set<Cell, CellLess> tried;
    for (const auto& o : open) tried.insert(o.cell);
    minimiseRequirements(node, open, reqs);
    if (!openWhileRefuted(node, reqs, open, tried)) return std::nullopt;
    RecordingState final(node.state);
    if (!refutes(node, final, open, reqs, kAnalysisBudget)) return std::nullopt;
    // A kept cell of a written symbol stays as it is only while x remains, or once its element
    // is done.
    std::set<Cell, CellLess> opened, reads = final.reads();
    for (const auto& o : open) opened.insert(o.cell);
    reads.insert(Cell{*remainingId, {x}});
    for (const auto& cell : final.reads())
      if (!opened.count(cell) && written.count(symbols[cell.symbol].name))
        for (std::size_t i = 0; i < cell.args.size(); ++i)
          if (symbols[cell.symbol].args[i].base == loop.sort.base) reads.insert(Cell{*remainingId, {cell.args[i]}});
    // The other elements are alike where the requirements name none and apply no world function
    // to one; x itself only where no world function applies to it either (`size(x) > 3`).
    auto alike = alikeSort(reqs, loop.sort.base, valueTerm(x, loop.sort).name());
    if (alike && appliesWorldFunctionTo(reqs, loop.sort.base, "")) alike->fixed = x;
    Nogood nogood = nogoodFrom(node, open, reqs, reads, alike);
    // The requirement fails in the iteration that takes x, whichever that is.
    Label later = labels_[nogood.label];
    later.where = fmt::format("the iteration of `{}` ({}) that takes {}", loop.title, lineOf(loop.span, sources_),
                              view_.name(x));
    later.iteration.reset();
    nogood.label = addLabel(std::move(later));
    return nogood;
  }
  return std::nullopt;
}

// A nogood over the elements of the innermost foreach as a set, not as particular entities:
// G && forall x. #remaining(x) ==> P(x), where G is the conflict's literals on cells of no
// element, and P what every remaining element has in common on the element-indexed state the
// conflict reads (its value, or the coarsest class of a world-function chain they share, such
// as `region(base(loc(x))) == machine`). Proposed from the state, then verified: the position's
// requirements (its own and those learned there) must be unsatisfiable on every state where it
// holds (every element-indexed cell open, constrained only by the formula). So the storing
// loop's conflict "travel 95, robot at the storage, every remaining object in the machine"
// covers every order of storing, where the per-cell nogood pins which objects are stored and the
// search meets each subset again.
std::optional<Term> Planner::symmetricNogood(const Node& node, const std::vector<Requirement>& reqs,
                                             const std::vector<Literal>& literals, std::size_t label) {
  const ForeachNode* loop = node.segment.loop;
  if (!loop) return std::nullopt;
  const wp::BaseSort element = loop->sort.base;
  const auto& symbols = node.state.symbols();
  auto remainingId = node.state.symbolId(loop->remaining);
  if (!remainingId) return std::nullopt;
  auto overElement = [&](std::size_t symbol) {
    return symbols[symbol].args.size() == 1 && symbols[symbol].args[0].base == element;
  };
  // Requirements that tell elements apart by a world function (`size(o)` in the thesis's packing
  // order) make such a formula fail its check; do not spend the check on them.
  if (appliesWorldFunctionTo(reqs, element, "")) return std::nullopt;
  std::vector<Value> remaining;
  for (const auto& e : view_.entities(element))
    if (node.state.read(*remainingId, std::span<const Value>(&e, 1)).isTrue()) remaining.push_back(e);
  // G, and the element-indexed symbols the conflict reads.
  std::vector<Term> conditions;
  std::set<std::size_t> indexed;
  bool mentionsElement = false;
  for (const auto& l : literals) {
    const auto& sym = symbols[l.cell.symbol];
    if (overElement(l.cell.symbol)) {
      indexed.insert(l.cell.symbol);
      continue;
    }
    for (const auto& a : l.cell.args) mentionsElement = mentionsElement || (a.tag == Value::Tag::Entity && a.sort == element);
    std::vector<Term> args;
    for (std::size_t i = 0; i < l.cell.args.size(); ++i) args.push_back(valueTerm(l.cell.args[i], sym.args[i]));
    conditions.push_back(literalTerm(l, sym, std::move(args), valueTerm(l.value, literalSort(l, sym))));
  }
  indexed.erase(*remainingId);
  if (mentionsElement || indexed.empty() || remaining.empty()) return std::nullopt;
  std::vector<Requirement> base = reqs;
  for (const auto& l : literals)  // a lower bound stays sound only over requirements it bounds
    if (l.kind == Literal::Kind::AtLeast &&
        !std::all_of(base.begin(), base.end(), [&](const Requirement& r) { return antiMonotone(r.term, symbols[l.cell.symbol].name); }))
      return std::nullopt;
  for (const auto& c : conditions) base.push_back(Requirement{c, label});
  // P: per symbol, the coarsest class of a world-function chain that every remaining element's
  // value falls in (`region(base(loc(x)))`), tried first since it covers the most states; then
  // the value they all have, where they have one.
  Term x = wp::var("#element", wp::Sort{element, false});
  auto pattern = [&](bool coarse) {
    std::vector<Term> shared;
    for (std::size_t id : indexed) {
      const auto& sym = symbols[id];
      std::vector<Value> values;
      for (const auto& e : remaining) values.push_back(node.state.read(id, std::span<const Value>(&e, 1)));
      auto agree = [&](const std::vector<frontend::Builtin>& chain) {
        Value first = applyChain(view_, values.front(), chain);
        return first.defined() && std::all_of(values.begin(), values.end(), [&](Value v) { return applyChain(view_, v, chain) == first; });
      };
      std::optional<Literal> common;
      if (coarse && values.front().tag == Value::Tag::Entity)
        for (const auto& chain : entityChains(values.front().sort))
          if (agree(chain)) {
            common = Literal{Literal::Kind::MapsTo, {}, chain, applyChain(view_, values.front(), chain)};
            break;
          }
      if (!common && std::all_of(values.begin(), values.end(), [&](Value v) { return v == values.front(); }))
        common = Literal{Literal::Kind::Equals, {}, {}, values.front()};
      if (common) shared.push_back(literalTerm(*common, sym, {x}, valueTerm(common->value, literalSort(*common, sym))));
    }
    return wp::implies(wp::app(wp::SymbolKind::State, loop->remaining, {x}, wp::boolSort()), wp::mkAnd(shared));
  };
  // Verify: the requirements with the formula, one conjunct per element, and every cell the
  // decision reads open, until no new cell is read.
  auto holds = [&](const Term& each) {
    std::vector<Requirement> check = base;
    for (const auto& e : view_.entities(element))
      check.push_back(Requirement{wp::substituteVar(each, "#element", valueTerm(e, wp::Sort{element, false})), label});
    std::vector<OpenCell> open;
    return refutedWithReadsOpen(node, check, open, true, kAnalysisBudget);
  };
  std::optional<Term> chosen;
  Term coarse = pattern(true);
  if (holds(coarse)) {
    chosen = coarse;
  } else if (Term exact = pattern(false); !(exact == coarse) && holds(exact)) {
    chosen = exact;
  }
  if (!chosen) return std::nullopt;
  conditions.push_back(wp::forall({wp::Binder{"#element", wp::Sort{element, false}}}, *chosen));
  return wp::mkAnd(std::move(conditions));
}

void Planner::declareHoles(GroundQuery& q, const std::vector<Requirement>& reqs,
                           const std::vector<wp::NameSort>& own) const {
  for (const auto& h : own)
    if (!q.findHole(h.name)) q.addHole(h.name, h.sort);
  for (const auto& r : reqs)
    for (const auto& h : wp::holes(r.term))
      if (!q.findHole(h.name)) q.addHole(h.name, h.sort);
}

std::vector<Requirement> Planner::requirementsOf(const Segment& segment) {
  std::vector<Requirement> out;
  for (const auto& site : segment.sites) {
    Label label;
    label.kind = site.origin == "the element of the loop" ? Label::Kind::Element
                 : site.origin == "`require final`"        ? Label::Kind::Final
                                                           : Label::Kind::Requirement;
    label.span = site.span;
    label.origin = site.origin;
    label.where = segment.where;
    label.iteration = segment.iteration;
    std::vector<Term> parts;
    splitConjuncts(site.term, parts);
    for (auto& part : parts) out.push_back(Requirement{std::move(part), addLabel(label)});
  }
  return out;
}

// A value order, so a heuristic only: the search stays complete. A slot hole tries first the
// slots that block the fewest slots nobody stands on. Without it an outline with no slot rule
// (pack_process_store) fills the machine's blocking slots first, and then needs the slots they
// block: each such conflict is one set of occupied slots, and there are too many sets to learn
// them one by one. This is the thesis's slot rule (section 5.2.1) as a preference.
void Planner::preferLeastBlockingSlots(GroundQuery& q, const Node& node) const {
  const auto& domain = view_.world().domain;
  std::vector<std::size_t> blockedFree;  // per slot
  for (const auto& h : node.segment.holes) {
    if (h.sort.base != wp::BaseSort::Slot) continue;
    if (blockedFree.empty()) {
      std::vector<bool> occupied = node.state.held(wp::BaseSort::Slot, domain.slots().size());
      blockedFree.assign(domain.slots().size(), 0);
      for (const auto& b : domain.blockings())
        if (!occupied[b.blocked.index]) ++blockedFree[b.blocker.index];
    }
    auto key = [&](const Value& v) { return v.tag == Value::Tag::Entity ? blockedFree[v.index()] : 0; };
    auto& values = q.holes()[*q.findHole(h.name)].domain;
    std::stable_sort(values.begin(), values.end(), [&](const Value& a, const Value& b) { return key(a) < key(b); });
  }
}

smt::SolveResult Planner::solveNode(Node& node) {
  GroundQuery q = makeQuery(node.state);
  std::vector<Requirement> all = node.base;
  auto learnedIt = learned_.find(node.segment.key);
  if (learnedIt != learned_.end()) all.insert(all.end(), learnedIt->second.begin(), learnedIt->second.end());
  declareHoles(q, all, node.segment.holes);
  preferLeastBlockingSlots(q, node);
  for (const auto& r : all) q.addConjunct(r.term, r.label);
  // Blocking clauses: one earlier choice of this segment's own holes each.
  for (const auto& choice : node.blocked) {
    std::vector<smt::GId> differs;
    for (const auto& [name, value] : choice)
      if (auto h = q.findHole(name))
        differs.push_back(q.make(smt::GKind::Ne, {q.holeRef(*h), q.constant(value)}));
    Label label;
    label.kind = Label::Kind::Blocking;
    q.addGroundConjunct(q.make(smt::GKind::Or, std::move(differs)), addLabel(std::move(label)));
  }
  auto result = solver_.solve(q);
  ++stats_.queries;
  if (result.status == smt::Status::Sat) {
    node.model.clear();
    for (const auto& h : node.segment.holes)
      if (auto id = q.findHole(h.name)) node.model.emplace_back(h.name, result.model[*id]);
  }
  return result;
}

// ---------------------------------------------------------------------------------------------
// Execution on the concrete state

void Planner::execute(const gcl::Block& block, State& state, GroundQuery& q, Plan& plan) {
  for (const auto& c : block) {
    std::visit(
        [&](const auto& n) {
          using T = std::decay_t<decltype(n)>;
          if constexpr (std::is_same_v<T, gcl::Assign>) {
            std::vector<std::pair<std::size_t, std::vector<Value>>> cells;
            std::vector<Value> values;
            for (std::size_t i = 0; i < n.targets.size(); ++i) {
              const Term& t = n.targets[i];
              auto id = state.symbolId(t.name());
              if (!id) throw smt::GroundError(fmt::format("`{}` is not state", t.name()));
              std::vector<Value> args;
              for (const auto& a : t.args()) args.push_back(q.evaluate(a));
              cells.emplace_back(*id, std::move(args));
              values.push_back(q.evaluate(n.values[i]));
            }
            for (std::size_t i = 0; i < cells.size(); ++i) state.write(cells[i].first, cells[i].second, values[i]);
          } else if constexpr (std::is_same_v<T, gcl::ForallUpdate>) {
            auto id = state.symbolId(n.target.name());
            if (!id) throw smt::GroundError(fmt::format("`{}` is not state", n.target.name()));
            std::vector<std::pair<std::vector<Value>, Value>> writes;
            std::vector<std::size_t> at(n.binders.size(), 0);
            bool empty = false;
            for (const auto& b : n.binders) empty = empty || view_.entities(b.sort.base).empty();
            while (!empty) {
              for (std::size_t i = 0; i < n.binders.size(); ++i)
                q.bindVar(n.binders[i].name, view_.entities(n.binders[i].sort.base)[at[i]]);
              if (q.evaluate(n.guard).isTrue()) {
                std::vector<Value> args;
                for (const auto& a : n.target.args()) args.push_back(q.evaluate(a));
                writes.emplace_back(std::move(args), q.evaluate(n.value));
              }
              std::size_t i = n.binders.size();
              while (i > 0 && ++at[i - 1] == view_.entities(n.binders[i - 1].sort.base).size()) at[--i] = 0;
              if (i == 0) break;
            }
            for (const auto& [args, value] : writes) state.write(*id, args, value);
          } else if constexpr (std::is_same_v<T, gcl::Assert>) {
            // The model satisfies every assert; checking it here catches a grounding bug at
            // the step where it happens instead of in the checker.
            if (!q.evaluate(n.condition).isTrue())
              throw std::logic_error(fmt::format("the chosen values violate {} ({})", n.origin, wp::print(n.condition)));
          } else if constexpr (std::is_same_v<T, gcl::Call>) {
            State before = state;
            execute(n.body, state, q, plan);
            emitSteps(n, before, state, q, plan);
          } else if constexpr (std::is_same_v<T, gcl::If>) {
            for (const auto& b : n.branches)
              if (q.evaluate(b.guard).isTrue()) {
                execute(b.body, state, q, plan);
                return;
              }
            throw std::logic_error("no guard of an `if` holds");
          } else if constexpr (std::is_same_v<T, gcl::Abort>) {
            throw std::logic_error("`abort` reached");
          } else if constexpr (std::is_same_v<T, gcl::Do>) {
            throw smt::GroundError("a `do` loop in an outline");
          }
        },
        c.node);
  }
}

bool updatesProcessed(const gcl::Block& block) {
  for (const auto& c : block) {
    if (const auto* u = std::get_if<gcl::ForallUpdate>(&c.node); u && u->target.name() == "processed") return true;
    if (const auto* a = std::get_if<gcl::Assign>(&c.node))
      for (const auto& t : a->targets)
        if (t.name() == "processed") return true;
  }
  return false;
}

// The physical steps of one executed call, read off the stdlib's physical state (plan.h).
void Planner::emitSteps(const gcl::Call& call, const State& before, const State& after, GroundQuery& q, Plan& plan) {
  auto read = [](const State& s, const char* name, std::span<const Value> args = {}) -> std::optional<Value> {
    auto id = s.symbolId(name);
    if (!id) return std::nullopt;
    return s.read(*id, args);
  };
  auto r0 = read(before, "robot"), r1 = read(after, "robot");
  if (r0 && r1 && *r0 != *r1 && r0->tag == Value::Tag::Entity && r1->tag == Value::Tag::Entity) {
    auto route = view_.routes().route(world::BaseId{r0->index()}, world::BaseId{r1->index()});
    if (!route) throw std::logic_error("the robot moved between unconnected bases");
    plan.steps.push_back(Step{MoveStep{route->bases, route->length}});
  }
  auto h0 = read(before, "holding"), h1 = read(after, "holding");
  if (h0 && h1 && *h0 != *h1) {
    if (h0->tag == Value::Tag::Entity) {  // put down
      auto slot = read(after, "loc", std::span<const Value>(&*h0, 1));
      if (slot && slot->tag == Value::Tag::Entity)
        plan.steps.push_back(Step{PlaceStep{world::ObjectId{h0->index()}, world::SlotId{slot->index()}}});
    }
    if (h1->tag == Value::Tag::Entity) {  // taken
      auto slot = read(before, "loc", std::span<const Value>(&*h1, 1));
      if (slot && slot->tag == Value::Tag::Entity)
        plan.steps.push_back(Step{PickupStep{world::ObjectId{h1->index()}, world::SlotId{slot->index()}}});
    }
  }
  if (updatesProcessed(call.body))
    for (const auto& a : call.args)
      if (a.sort().base == wp::BaseSort::Region) {
        plan.steps.push_back(Step{RunStep{world::RegionId{q.evaluate(a).index()}}});
        break;
      }
}

// ---------------------------------------------------------------------------------------------

NoPlan Planner::noPlanFrom(const std::vector<std::size_t>& core, NoPlan::Kind kind, std::string reason) {
  NoPlan out;
  out.kind = kind;
  out.outline = program_.name;
  // The requirement to name: a written one (not the loop's element, not a blocking clause),
  // from the latest segment, since that is where the search ran out.
  auto bestId = bestLabel(core);
  const Label* best = bestId ? &labels_[*bestId] : nullptr;
  if (best) {
    out.iteration = best->iteration;
    out.requirement = sourceText(best->span, sources_);
    out.source = best->span;
    if (reason.empty()) {
      reason = fmt::format("{} cannot hold", best->origin);
      if (!out.requirement.empty()) reason = fmt::format("{} `{}` cannot hold", best->origin, out.requirement);
      if (!best->where.empty()) reason += " in " + best->where;
      else if (best->kind == Label::Kind::Final) reason += " at the end";
    }
  }
  if (reason.empty()) reason = "no choice satisfies the outline";
  out.reason = std::move(reason);
  return out;
}

// Whether `reqs` fail on every state: refuted with every finite cell they read open, again for
// the cells an opened one brings in. Then the reason for "no plan", from the requirements the
// refutation needs.
std::optional<NoPlan> Planner::refutedEverywhere(const Node& node, std::vector<Requirement> reqs) {
  std::vector<OpenCell> open;
  if (!refutedWithReadsOpen(node, reqs, open, false, kPreflightBudget)) return std::nullopt;
  minimiseRequirements(node, open, reqs, kPreflightBudget);
  std::vector<std::size_t> labels;
  for (const auto& r : reqs) labels.push_back(r.label);
  return noPlanFrom(labels, NoPlan::Kind::Unsat);
}

// Whether `reqs` are refuted with every finite cell they read open, opened round by round as an
// opened cell brings in more (loc(o) of every object an open element may be). An Int cell has
// no finite domain to open: with `intsFixed` it keeps its value (the caller's nogood says so),
// else a read of one means no. `open` ends with the cells opened.
bool Planner::refutedWithReadsOpen(const Node& node, const std::vector<Requirement>& reqs, std::vector<OpenCell>& open,
                                   bool intsFixed, unsigned z3Resources) {
  constexpr int kRounds = 8;
  std::set<Cell, CellLess> opened;
  for (const auto& o : open) opened.insert(o.cell);
  for (int round = 0; round < kRounds; ++round) {
    RecordingState recording(node.state);
    if (!refutes(node, recording, open, reqs, z3Resources)) return false;
    bool fresh = false;
    for (const auto& cell : recording.reads()) {
      if (opened.count(cell)) continue;
      if (!openable(node, cell)) {
        if (!intsFixed) return false;
        continue;
      }
      opened.insert(cell);
      open.push_back({cell, {}});
      fresh = true;
    }
    if (!fresh) return true;
  }
  return false;
}

// A segment the outline must reach whose requirements fail on every state (every finite cell
// open; requirements on Int state left out, since it changes) ends the search at once. A route
// that does not exist, such as to an isolated storage, is found so without search, however the
// segments before it could be done. The walk stops where the segments to come depend on the
// state (a `while`, a set that changes). Each loop body is checked once, at its first
// iteration, and so is the segment with `require final`.
std::vector<Value> Planner::loopElements(const ForeachNode& loop, const State& initial) {
  std::vector<Value> elements;
  GroundQuery where = makeQuery(initial);
  for (const auto& x : view_.entities(loop.sort.base)) {
    where.bindVar(loop.var, x);
    if (where.evaluate(loop.where).isTrue()) elements.push_back(x);
  }
  return elements;
}

std::optional<NoPlan> Planner::failsEverywhere(const State& initial) {
  Cursor cursor;
  enterBlock(cursor, program_.body, {}, "", std::nullopt);
  std::set<std::string> shapes;
  bool unknown = false;
  while (auto segment = next(cursor, initial, unknown)) {
    if (segment->structural) break;
    // The position without its iteration numbers: `b3.f17.b1.i0.` is `b3.f.b1.i0.`.
    std::string shape;
    for (std::size_t i = 0; i < segment->key.size(); ++i) {
      shape += segment->key[i];
      if (segment->key[i] == 'f' || segment->key[i] == 'w')
        while (i + 1 < segment->key.size() && std::isdigit(static_cast<unsigned char>(segment->key[i + 1]))) ++i;
    }
    if (isLast(cursor) && !program_.final.isTrue()) {
      segment->block.push_back({program_.finalSpan, gcl::Assert{gcl::AssertKind::Always, program_.final, "`require final`"}});
      shape += "final";
    }
    if (!shapes.insert(shape).second) continue;
    segment->sites = assertsOf(segment->block);
    Node node;
    node.state = initial;
    node.segment = std::move(*segment);
    // Requirements on Int state are left out: it changes, and an Int cell cannot be opened.
    std::vector<Requirement> reqs;
    for (auto& r : requirementsOf(node.segment))
      if (!readsIntState(r.term)) reqs.push_back(std::move(r));
    // A loop body is checked for each element the loop must take, with the requirements on that
    // element's cells and on state no element indexes (a slot being free reads every object, and
    // so would make the search too large to decide): the finite search then decides without Z3.
    const ForeachNode* loop = node.segment.loop;
    auto element = loop ? iterationElement(node.segment.block, loop->remaining) : std::nullopt;
    if (!element || !loop->staticSet) {
      if (auto none = refutedEverywhere(node, reqs)) return none;
      continue;
    }
    for (const auto& x : loopElements(*loop, initial)) {
      Term constant = valueTerm(x, loop->sort);
      Renaming fixed;
      fixed.holes[element->name()] = constant;
      if (auto none = refutedEverywhere(node, ownRequirements(reqs, fixed, loop->sort.base, constant))) return none;
    }
  }
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------
// The least travel of every plan

// Every plan must let a `require always` bound such as `traveled < max_length` hold after its
// last step, so when the travel that every plan must drive already breaks it, no plan exists,
// and no search is needed (the search would have to try every order of the objects to see it):
// Planner::travelExceeds. Where it does not, the same costs guide the search
// (Planner::requireTravelFits). The travel is bounded from below one loop at a time: each element's iteration costs at least
// its cheapest choice on any state the iteration can start in, and the loop at least the sum.
// The states are over-approximated per cell: a cell no segment has written is known; a written
// one may hold any value its writer could leave there, found by asking for each value whether
// some choice leaves it (wp of the effects). An iteration starts where the previous one ended
// (`robot` at the machine), except the first, which starts where the loop does. The
// requirements an iteration is measured under are only those on its own element's cells and on
// state no element indexes: dropping requirements only lowers the bound, so it stays sound.
// Gives up (nothing) on outlines it cannot measure: a `while`, a nested or cut loop, a loop
// whose body writes other elements' cells, another written Int, a growth that may be negative.
std::optional<LeastTravel> Planner::leastTravel(const State& initial) {
  Cursor cursor;
  enterBlock(cursor, program_.body, {}, "", std::nullopt);
  std::vector<Segment> segments;
  bool unknown = false;
  while (auto segment = next(cursor, initial, unknown)) {
    if (segment->structural) return std::nullopt;
    segment->sites = assertsOf(segment->block);
    segments.push_back(std::move(*segment));
  }
  if (unknown) return std::nullopt;

  // The measured variable: one that a `require always` reads alone and bounds from above.
  LeastTravel travel;
  TravelBound& bound = travel.bound;
  std::vector<std::pair<Term, frontend::Span>> conditions;
  for (const auto& segment : segments) alwaysConditions(segment.block, conditions);
  for (const auto& [condition, span] : conditions) {
    std::set<std::string> reads;
    wp::walk(condition, [&](const Term& t) {
      if (t.kind() == wp::Kind::App && t.symbol() == wp::SymbolKind::State) reads.insert(t.name());
      return true;
    });
    if (reads.size() != 1) continue;
    const std::string& name = *reads.begin();
    auto id = initial.symbolId(name);
    const StateSymbol& sym = initial.symbols()[*id];
    if (sym.result.base != wp::BaseSort::Int || !sym.args.empty() || !antiMonotone(condition, name)) continue;
    if (bound.symbol.empty()) bound.symbol = name;
    if (name == bound.symbol) bound.bounds.emplace_back(condition, span);
  }
  if (bound.symbol.empty()) return std::nullopt;
  std::set<std::string> written;
  for (const auto& segment : segments) writtenSymbols(segment.block, written);
  for (const auto& name : written)
    if (name != bound.symbol && initial.symbols()[*initial.symbolId(name)].result.base == wp::BaseSort::Int)
      return std::nullopt;  // the growth may depend on it, and an Int cell cannot be opened
  Measuring measuring{bound, initial, addLabel(Label{})};
  measuring.state.write(*initial.symbolId(bound.symbol), {}, Value::integer(0));

  std::map<Cell, std::vector<Value>, CellLess> unsure;
  auto setCell = [&](const Cell& cell, std::vector<Value> values) {
    if (values.size() == 1) {
      measuring.state.write(cell.symbol, cell.args, values.front());
      unsure.erase(cell);
    } else {
      unsure[cell] = std::move(values);
    }
  };
  auto unknownSymbol = [&](std::size_t symbol) {  // every cell may hold any value
    const StateSymbol& sym = initial.symbols()[symbol];
    std::vector<std::size_t> at(sym.args.size(), 0);
    for (const auto& a : sym.args)
      if (view_.entities(a.base).empty()) return;
    while (true) {
      Cell cell{symbol, {}};
      for (std::size_t i = 0; i < at.size(); ++i) cell.args.push_back(view_.entities(sym.args[i].base)[at[i]]);
      setCell(cell, cellValues(initial, symbol));
      std::size_t i = at.size();
      while (i > 0 && ++at[i - 1] == view_.entities(sym.args[i - 1].base).size()) at[--i] = 0;
      if (i == 0) return;
    }
  };
  // The open cells, with `overrides` in place of what `unsure` says.
  auto openCells = [&](const std::map<Cell, std::vector<Value>, CellLess>& overrides) {
    std::vector<CellDomain> out;
    for (const auto& [cell, values] : unsure)
      if (!overrides.count(cell)) out.push_back({cell, initial.symbols()[cell.symbol].result, values});
    for (const auto& [cell, values] : overrides) out.push_back({cell, initial.symbols()[cell.symbol].result, values});
    return out;
  };
  auto cellAt = [&](const Term& target) -> std::optional<Cell> {  // nothing when a hole picks it
    Cell cell{*initial.symbolId(target.name()), {}};
    GroundQuery q = makeQuery(measuring.state);
    for (const auto& a : target.args()) {
      if (!wp::holes(a).empty()) return std::nullopt;
      cell.args.push_back(q.evaluate(a));
    }
    return cell;
  };
  auto valuesNow = [&](const Cell& cell) {
    auto it = unsure.find(cell);
    return it != unsure.end() ? it->second : std::vector<Value>{measuring.state.read(cell.symbol, cell.args)};
  };

  struct Stage {
    std::string key;  // a straight segment's position
    const ForeachNode* loop = nullptr;
    std::int64_t through = 0;  // the least travel up to its end
  };
  std::vector<Stage> stages;
  std::int64_t least = 0;
  for (std::size_t i = 0; i < segments.size();) {
    const Segment& segment = segments[i];
    std::vector<Requirement> reqs;
    for (auto& r : requirementsOf(segment))
      if (!readsIntState(r.term)) reqs.push_back(std::move(r));
    gcl::Block effects = effectsOf(segment.block);
    std::vector<Term> targets;
    std::set<std::string> updated;
    writeTargets(effects, targets, updated);
    std::erase_if(targets, [&](const Term& t) { return t.name() == bound.symbol; });
    if (updated.count(bound.symbol)) return std::nullopt;
    const ForeachNode* loop = segment.loop;

    if (!loop) {  // straight-line steps
      auto open = openCells({});
      auto growth = leastGrowth(measuring, effects, reqs, open);
      if (!growth || __builtin_add_overflow(least, *growth, &least)) return std::nullopt;
      stages.push_back({segment.key, nullptr, least});
      std::vector<std::pair<Cell, std::vector<Value>>> ends;
      for (const auto& target : targets) {
        if (auto cell = cellAt(target)) ends.emplace_back(*cell, endValues(measuring, effects, reqs, open, target));
        else updated.insert(target.name());
      }
      for (auto& [cell, values] : ends) {
        if (values.empty()) return std::nullopt;  // no choice runs the steps: not the bound's to say
        setCell(cell, std::move(values));
      }
      for (const auto& name : updated) unknownSymbol(*initial.symbolId(name));
      ++i;
      continue;
    }

    // A loop: its iterations are the segments up to the next one of another loop.
    std::size_t end = i;
    while (end < segments.size() && segments[end].loop == loop) ++end;
    bool topLevel = std::any_of(program_.body.begin(), program_.body.end(), [&](const ProgramNode& n) {
      return std::get_if<ForeachNode>(&n.node) == loop;
    });
    auto element = iterationElement(segment.block, loop->remaining);
    std::set<std::string> elementWritten;
    if (!topLevel || !element || !loop->carrier.empty() || !loop->staticSet ||
        !writesOnlyAtElement(segment.block, *element, loop->remaining, elementWritten))
      return std::nullopt;
    std::vector<Value> elements = loopElements(*loop, initial);
    if (elements.size() != end - i) return std::nullopt;  // not one segment per iteration
    // Global cells the body writes, where they may be when an iteration starts and ends; the
    // loop's element cells, what an iteration leaves in its own.
    std::vector<Term> globals, atElement;
    for (const auto& target : targets) {
      if (target.name() == loop->remaining) continue;
      if (target.arity() == 0) globals.push_back(target);
      else if (std::find(target.args().begin(), target.args().end(), *element) != target.args().end() &&
               std::all_of(target.args().begin(), target.args().end(),
                           [&](const Term& a) { return a == *element || wp::holes(a).empty(); }))
        atElement.push_back(target);
      else
        updated.insert(target.name());
    }
    updated.erase(loop->remaining);
    for (const auto& name : updated) unknownSymbol(*initial.symbolId(name));
    std::vector<Requirement> anyElement = ownRequirements(reqs, {}, loop->sort.base, *element);
    std::map<Cell, std::vector<Value>, CellLess> atStart, atEnd;
    for (const auto& g : globals) {
      Cell cell = *cellAt(g);
      atStart[cell] = valuesNow(cell);
    }
    // Every start the loop can give an iteration: its own start or the end of an earlier one.
    auto anyStart = [&] {
      std::map<Cell, std::vector<Value>, CellLess> starts = atStart;
      for (const auto& [cell, values] : atEnd)
        for (const auto& v : values)
          if (std::find(starts[cell].begin(), starts[cell].end(), v) == starts[cell].end()) starts[cell].push_back(v);
      return openCells(starts);
    };
    // The end values, from any start (to a fixpoint; each round only adds values).
    for (bool grew = !globals.empty(); grew;) {
      grew = false;
      auto open = anyStart();
      for (const auto& g : globals) {
        Cell cell = *cellAt(g);
        auto values = endValues(measuring, effects, anyElement, open, g);
        grew = grew || values.size() != atEnd[cell].size();
        atEnd[cell] = std::move(values);
      }
    }
    std::vector<std::pair<Term, std::vector<Value>>> elementEnds;
    auto open = anyStart();
    for (const auto& target : atElement)
      elementEnds.emplace_back(target, endValues(measuring, effects, anyElement, open, target));
    // Each element's iteration, first (from the loop's start) and later (from an iteration's end).
    std::int64_t later = 0;
    std::optional<std::int64_t> firstExtra;
    LeastTravel::Loop& costs = travel.loops[loop];
    for (const auto& x : elements) {
      Term constant = valueTerm(x, loop->sort);
      Renaming fixed;
      fixed.holes[element->name()] = constant;
      gcl::Block own = rename(effects, fixed);
      std::vector<Requirement> ownReqs = ownRequirements(reqs, fixed, loop->sort.base, constant);
      auto first = leastGrowth(measuring, own, ownReqs, openCells(atStart));
      auto rest = globals.empty() ? first : leastGrowth(measuring, own, ownReqs, openCells(atEnd));
      if (!first || !rest || __builtin_add_overflow(later, *rest, &later)) return std::nullopt;
      costs.later.emplace_back(x, *rest);
      firstExtra = std::min(firstExtra.value_or(*first - *rest), *first - *rest);
    }
    if (__builtin_add_overflow(least, later + firstExtra.value_or(0), &least)) return std::nullopt;
    stages.push_back({"", loop, least});
    for (auto& [cell, values] : atEnd) {
      if (values.empty()) return std::nullopt;
      setCell(cell, std::move(values));
    }
    for (const auto& [target, values] : elementEnds) {
      if (values.empty()) return std::nullopt;
      for (const auto& x : elements) {
        Cell cell{*initial.symbolId(target.name()), {}};
        for (const auto& a : target.args()) cell.args.push_back(a == *element ? x : makeQuery(measuring.state).evaluate(a));
        setCell(cell, values);
      }
    }
    if (auto remaining = initial.symbolId(loop->remaining)) measuring.state.fill(*remaining, Value::boolean(false));
    i = end;
  }

  travel.total = least;
  for (const auto& stage : stages) {
    if (stage.loop) travel.loops[stage.loop].after = least - stage.through;
    else travel.afterSegment[stage.key] = least - stage.through;
  }
  return travel;
}

std::optional<NoPlan> Planner::travelExceeds(const LeastTravel& travel, const State& initial) {
  // A plan without steps checks no `require always`; one that grows the variable has a step.
  const std::size_t measured = *initial.symbolId(travel.bound.symbol);
  std::int64_t total = 0;
  if (travel.total <= 0 || __builtin_add_overflow(initial.read(measured, {}).v, travel.total, &total))
    return std::nullopt;
  State after = initial;
  after.write(measured, {}, Value::integer(total));
  for (const auto& [condition, span] : travel.bound.bounds) {
    if (holdsOn(condition, view_, after, bindings_)) continue;
    NoPlan out;
    out.kind = NoPlan::Kind::Unsat;
    out.outline = program_.name;
    out.requirement = sourceText(span, sources_);
    out.source = span;
    out.reason = fmt::format("`require always` `{}` cannot hold: every plan ends with `{}` at least {}",
                             out.requirement, travel.bound.symbol, total);
    return out;
  }
  return std::nullopt;
}

// The requirement the least travel gives a segment: its choices must leave the bounds room for
// the travel still to come, `traveled + (the least cost of each element still remaining) + (the
// least travel after the loop) < max_length`, regressed through the segment's effects. Every
// completion of a state that breaks it breaks `require always` at its end, so no plan is lost,
// and the search no longer tries the orders that only the end would refute. It is learned at
// the segment's position, so conflict analysis sees it like any other requirement there.
void Planner::requireTravelFits(const Node& node) {
  if (!travelRequired_.insert(node.segment.key).second) return;
  std::optional<Term> still;
  if (const ForeachNode* loop = node.segment.loop) {
    auto it = leastTravel_->loops.find(loop);
    if (it == leastTravel_->loops.end()) return;
    std::vector<Term> parts{wp::intConst(it->second.after)};
    for (const auto& [x, cost] : it->second.later) {
      Term remaining = wp::app(wp::SymbolKind::State, loop->remaining, {valueTerm(x, loop->sort)},
                               wp::Sort{wp::BaseSort::Bool, false});
      parts.push_back(wp::ite(remaining, wp::intConst(cost), wp::intConst(0)));
    }
    still = wp::add(std::move(parts));
  } else if (auto it = leastTravel_->afterSegment.find(node.segment.key); it != leastTravel_->afterSegment.end()) {
    still = wp::intConst(it->second);
  }
  if (!still) return;
  auto& here = learned_[node.segment.key];
  const Term measured = wp::stateVar(leastTravel_->bound.symbol, wp::Sort{wp::BaseSort::Int, false});
  gcl::Block block = effectsOf(node.segment.block);
  block.push_back({frontend::Span{}, gcl::Assign{{measured}, {wp::add(measured, *still)}}});  // not in the source
  for (const auto& [condition, span] : leastTravel_->bound.bounds) {
    wp::WpContext ctx;
    Label label;
    label.span = span;
    label.origin = "`require always`, with the least travel still to come,";
    label.where = node.segment.where;
    label.iteration = node.segment.iteration;
    here.push_back(Requirement{wp::wp(block, condition, ctx), addLabel(std::move(label))});
  }
}

// The least growth of the measured variable over `effects`, under `reqs`, from any state the
// open cells allow: the smallest k for which some choice keeps it below k + 1, by doubling and
// bisection. Nothing when it may shrink or no bound is found.
std::optional<std::int64_t> Planner::leastGrowth(const Measuring& measuring, const gcl::Block& effects,
                                                 const std::vector<Requirement>& reqs,
                                                 const std::vector<CellDomain>& open) {
  const Term measured = wp::stateVar(measuring.bound.symbol, wp::Sort{wp::BaseSort::Int, false});
  auto grows = [&](std::int64_t below) {  // whether some choice ends it below `below`
    wp::WpContext ctx;
    std::vector<Requirement> all = reqs;
    all.push_back({wp::wp(effects, wp::compare(wp::Kind::Lt, measured, wp::intConst(below)), ctx), measuring.label});
    return !unsatisfiable(measuring.state, open, all, kPreflightBudget);
  };
  if (grows(0)) return std::nullopt;
  std::int64_t low = 0, high = 1;  // not below `low`; below `high` once found
  while (!grows(high)) {
    if (high > std::numeric_limits<std::int64_t>::max() / 4) return std::nullopt;
    low = high;
    high *= 2;
  }
  while (high - low > 1) {
    std::int64_t mid = low + (high - low) / 2;
    (grows(mid) ? high : low) = mid;
  }
  return low;
}

// The values `target` (a cell term over the segment's holes) may have after `effects`, under
// `reqs`, from any state the open cells allow.
std::vector<Value> Planner::endValues(const Measuring& measuring, const gcl::Block& effects,
                                      const std::vector<Requirement>& reqs, const std::vector<CellDomain>& open,
                                      const Term& target) {
  std::vector<Value> out;
  for (const Value& v : cellValues(measuring.state, *measuring.state.symbolId(target.name()))) {
    wp::WpContext ctx;
    std::vector<Requirement> all = reqs;
    all.push_back({wp::wp(effects, wp::eq(target, valueTerm(v, target.sort())), ctx), measuring.label});
    if (!unsatisfiable(measuring.state, open, all, kPreflightBudget)) out.push_back(v);
  }
  return out;
}

PlanOutcome Planner::run(const State& initial) {
  PlanOutcome outcome;
  Plan plan;
  plan.outline = program_.name;
  plan.strategy = "incremental";
  computeInvariants(initial);
  std::vector<Node> stack;
  Cursor cursor;
  enterBlock(cursor, program_.body, {}, "", std::nullopt);
  State state = initial;
  bool finalDone = program_.final.isTrue();
  auto started = std::chrono::steady_clock::now();
  auto finish = [&](PlanOutcome::Kind kind) {
    stats_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    stats_.checks = solver_.stats().checks;
    stats_.z3Queries = solver_.stats().z3Queries;
    outcome.kind = kind;
    outcome.stats = stats_;
    return outcome;
  };
  bool checkedEverywhere = false;

  // Makes the node for the next segment; false at the end of the outline.
  auto prepare = [&](Node& node, bool& unknown) -> bool {
    node.before = cursor;
    node.finalBefore = finalDone;
    node.state = state;
    node.steps = plan.steps.size();
    auto segment = next(cursor, state, unknown);
    if (unknown) return false;
    if (!segment) {
      if (finalDone) return false;
      segment = Segment{};
      segment->key = "final.";
      segment->where = "";
      segment->final = true;
    } else if (!finalDone && isLast(cursor)) {
      segment->final = true;
    }
    if (segment->final) {
      segment->block.push_back({program_.finalSpan, gcl::Assert{gcl::AssertKind::Always, program_.final, "`require final`"}});
      finalDone = true;
    }
    segment->sites = assertsOf(segment->block);
    node.segment = std::move(*segment);
    node.after = cursor;
    ++sequence_;
    node.base = requirementsOf(node.segment);
    if (leastTravel_) requireTravelFits(node);
    return true;
  };

  while (true) {
    if (timedOut()) {
      outcome.noPlan = noPlanFrom({}, NoPlan::Kind::Unknown, "the time limit ran out");
      return finish(PlanOutcome::Kind::Unknown);
    }
    Node node;
    bool unknown = false;
    if (!prepare(node, unknown)) {
      if (unknown) {
        outcome.noPlan = noPlanFrom({}, NoPlan::Kind::Unknown, unknownReason_);
        return finish(PlanOutcome::Kind::Unknown);
      }
      outcome.plan = std::move(plan);
      outcome.finalState = state;
      return finish(PlanOutcome::Kind::Found);
    }
    smt::SolveResult result = solveNode(node);
    // Backtrack until some segment has a choice again.
    while (result.status == smt::Status::Unsat) {
      // At the first conflict (a plan found without one needs no such check), whether some
      // segment fails on every state, so no search can help.
      if (!checkedEverywhere) {
        checkedEverywhere = true;
        if (auto impossible = failsEverywhere(initial)) {
          outcome.noPlan = std::move(*impossible);
          return finish(PlanOutcome::Kind::NoPlan);
        }
        try {
          if (options_.boundTravel) leastTravel_ = leastTravel(initial);
        } catch (const smt::GroundError&) {
          // The bound only shortens the search; what cannot be ground is the search's to report,
          // where it meets it.
        }
        if (leastTravel_) {
          if (auto tooLong = travelExceeds(*leastTravel_, initial)) {
            outcome.noPlan = std::move(*tooLong);
            return finish(PlanOutcome::Kind::NoPlan);
          }
          for (const auto& waiting : stack) requireTravelFits(waiting);
        }
      }
      // The conflict as a nogood over the failed segment's start state; without one (the core
      // holds a blocking clause, or the segment was reached by a state-dependent decision) the
      // parent's choice is blocked: plain chronological backtracking.
      std::optional<Nogood> nogood;
      if (options_.learn && !node.segment.structural) nogood = analyze(node, result.core);
      std::vector<std::size_t> reason = nogood ? std::vector<std::size_t>{nogood->label} : result.core;
      // Conflict-directed backjumping: a parent that cannot write any cell of the nogood fails
      // with the same nogood (its position leads to the failed one whatever it chooses, since
      // the failed segment was not reached by a state-dependent decision), so it is skipped.
      std::optional<Node> parent;
      while (!parent) {
        if (stack.empty()) {
          outcome.noPlan = noPlanFrom(reason, NoPlan::Kind::Unsat);
          return finish(PlanOutcome::Kind::NoPlan);
        }
        Node candidate = std::move(stack.back());
        stack.pop_back();
        ++stats_.backtracks;
        if (options_.maxBacktracks && stats_.backtracks > *options_.maxBacktracks) {
          outcome.noPlan = noPlanFrom(reason, NoPlan::Kind::Unknown,
                                      fmt::format("gave up after {} backtracks", *options_.maxBacktracks));
          return finish(PlanOutcome::Kind::Unknown);
        }
        if (timedOut()) {
          outcome.noPlan = noPlanFrom({}, NoPlan::Kind::Unknown, "the time limit ran out");
          return finish(PlanOutcome::Kind::Unknown);
        }
        if (nogood) {
          std::set<std::string> written;
          writtenSymbols(candidate.segment.block, written);
          bool culprit = std::any_of(nogood->symbols.begin(), nogood->symbols.end(),
                                     [&](const std::string& name) { return written.count(name) > 0; });
          if (!culprit) {
            if (candidate.segment.structural) nogood.reset();  // its own position is not fixed
            node = std::move(candidate);
            continue;
          }
        }
        parent = std::move(candidate);
      }
      // The parent must not lead into the nogood: ¬wp(parent's effects, nogood) joins its
      // position's requirements (a fact about the position, so it is kept for later visits).
      bool learned = false;
      if (nogood) {
        auto& list = learned_[parent->segment.key];
        if (list.size() < kMaxLearnedPerPosition) {
          wp::WpContext ctx;
          Term t = wp::wp(effectsOf(parent->segment.block), wp::mkNot(nogood->term), ctx);
          labels_.push_back(labels_[nogood->label]);
          list.push_back(Requirement{std::move(t), labels_.size() - 1});
          ++stats_.learned;
          learned = true;
        }
      }
      if (!learned) parent->blocked.push_back(parent->model);
      state = parent->state;
      cursor = parent->before;
      plan.steps.resize(parent->steps);
      finalDone = parent->finalBefore;
      node = std::move(*parent);
      result = solveNode(node);
    }
    if (result.status == smt::Status::Unknown) {
      outcome.noPlan = noPlanFrom({}, NoPlan::Kind::Unknown, result.reason);
      return finish(PlanOutcome::Kind::Unknown);
    }
    // Execute the chosen values.
    cursor = node.after;
    finalDone = node.finalBefore || node.segment.final;
    GroundQuery q = makeQuery(state);
    for (const auto& [name, value] : node.model) q.fixHole(name, value);
    state = node.state;
    execute(node.segment.block, state, q, plan);
    ++stats_.segments;
    stack.push_back(std::move(node));
  }
}

}  // namespace

PlanOutcome planIncremental(const OutlineProgram& program, const smt::WorldView& view, const State& initial,
                            const std::map<std::string, Value>& bindings, const PlanOptions& options,
                            const frontend::SourceManager& sources) {
  Planner planner(program, view, bindings, options, sources);
  PlanOutcome outcome = planner.run(initial);
  return outcome;
}

bool holdsOn(const wp::Term& formula, const smt::WorldView& view, const State& state,
             const std::map<std::string, Value>& bindings) {
  GroundQuery q(view, state);
  for (const auto& [name, value] : bindings) q.bindVar(name, value);
  return q.evaluate(formula).isTrue();
}

}  // namespace tampc::runtime
