#include "runtime/travel.h"

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <set>

#include "frontend/builtins.h"
#include "runtime/assignment.h"
#include "runtime/explain.h"
#include "smt/tuples.h"
#include "wp/arith.h"
#include "wp/wp.h"

namespace tampc::runtime {

namespace gcl = wp::gcl;
using smt::GroundQuery;
using smt::Value;
using wp::Term;

namespace {

using CellValues = std::map<Cell, std::vector<Value>, CellLess>;

// `into` with every value of `values` it lacks, in their order.
void addValues(std::vector<Value>& into, const std::vector<Value>& values) {
  for (const auto& v : values)
    if (std::find(into.begin(), into.end(), v) == into.end()) into.push_back(v);
}

// The measured variable: an Int state variable that a `require always` reads alone and bounds
// from above, with every such bound on it.
std::optional<TravelBound> findBound(const std::vector<Segment>& segments, const State& initial) {
  TravelBound bound;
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
    const StateSymbol& sym = initial.symbols()[*initial.symbolId(name)];
    if (sym.result.base != wp::BaseSort::Int || !sym.args.empty() || !antiMonotone(condition, name)) continue;
    if (bound.symbol.empty()) bound.symbol = name;
    if (name == bound.symbol) bound.bounds.emplace_back(condition, span);
  }
  if (bound.symbol.empty()) return std::nullopt;
  return bound;
}

// One segment as the measurement sees it: its requirements that read no Int state, its effects,
// and the cells it writes (the measured variable's own writes left out).
struct Piece {
  std::vector<Requirement> reqs;
  gcl::Block effects;
  std::vector<Term> targets;       // cells assigned
  std::set<std::string> updated;   // symbols updated at every argument, or at a cell a hole picks
};

// The states are over-approximated cell by cell: the measured variable at 0, every cell the
// measurement knows at its value in `state_`, the others open with the values they may have
// (`unsure_`). A cell no segment has written yet is known; a written one may hold any value its
// writer could leave there, found by asking for each value whether some choice leaves it.
class Measurer {
 public:
  Measurer(SearchContext& context, const State& initial, const TravelBound& bound)
      : context_(context), initial_(initial), bound_(bound), state_(initial), label_(context.labels.add(Label{})) {
    state_.write(*initial.symbolId(bound.symbol), {}, Value::integer(0));
  }

  // The least travel over `segments` (the whole program, in order); nothing when it gives up.
  std::optional<LeastTravel> measure(const std::vector<Segment>& segments, LeastTravel travel);

 private:
  struct Stage {
    std::optional<Position> position;  // a straight segment's
    const ForeachNode* loop = nullptr;
    std::int64_t through = 0;  // the least travel up to its end
  };

  std::optional<Piece> pieceOf(const Segment& segment);
  bool straight(const Segment& segment, Piece& piece);
  template <typename Add>
  bool pickedCells(const Piece& piece, const std::vector<CellDomain>& open, const Term& target, Add add);
  void dropImpossibleBranches(Piece& piece, const std::vector<CellDomain>& open);
  bool loop(const std::vector<Segment>& segments, std::size_t& i, Piece& piece, LeastTravel& travel);
  bool loopEnds(const ForeachNode& loop, const std::vector<Value>& elements, const Term& element, Piece& piece,
                LeastTravel::Loop& costs);

  void setCell(const Cell& cell, std::vector<Value> values);
  void unknownSymbol(std::size_t symbol);
  std::vector<CellDomain> openCells(const CellValues& overrides) const;
  std::optional<Cell> cellAt(const Term& target) const;
  Cell elementCell(const Term& target, const Term& element, const Value& x) const;
  std::vector<Value> valuesNow(const Cell& cell) const;
  std::optional<std::int64_t> leastGrowth(const gcl::Block& effects, const std::vector<Requirement>& reqs,
                                          const std::vector<CellDomain>& open, std::int64_t atLeast = 0);
  std::optional<std::int64_t> firstGrowth(const gcl::Block& own, const std::vector<Requirement>& reqs,
                                          const Renaming& fixed, const std::vector<CellDomain>& open);
  static constexpr std::int64_t kCannotStart = -1;
  // An element of a loop, as a candidate for its first iteration.
  struct FirstCandidate {
    Renaming fixed;           // the element hole fixed to it
    gcl::Block own;           // the iteration's effects for it
    std::vector<Requirement> ownReqs;  // its own requirements (ownRequirements)
    std::int64_t rest = 0;    // its least cost as a later iteration
    std::int64_t ownExtra = 0;  // first minus later, under its own requirements
  };
  std::optional<std::optional<std::int64_t>> leastFirstExtra(std::vector<FirstCandidate>& candidates,
                                                             const std::vector<Requirement>& reqs,
                                                             const std::vector<CellDomain>& atStart);
  std::vector<Value> endValues(const gcl::Block& effects, const std::vector<Requirement>& reqs,
                               const std::vector<CellDomain>& open, const Term& target);
  // What the loop's least-travel measure knows when it asks whether its iterations each take a
  // slot of their own (matchedLeast).
  struct LoopFacts {
    const ForeachNode& loop;
    const std::vector<Value>& elements;
    const Term& element;
    const Piece& piece;
    const std::vector<std::pair<Term, std::vector<Value>>>& elementEnds;
    const CellValues& atStart;
    const CellValues& atEnd;
    // In the order of `elements` while matchedLeast reads them; leastFirstExtra reorders them
    // after, and endsApart does not read them.
    const std::vector<FirstCandidate>& candidates;
  };
  struct Matched {
    std::int64_t least = 0;
    Term target;  // whose values must end apart (endsApart) for `least` to hold
  };
  std::optional<Matched> matchedLeast(const LoopFacts& facts, LeastTravel::Loop& costs);
  bool endsApart(const LoopFacts& facts, const Term& target);
  bool addLeast(std::int64_t growth) { return wp::addTo(least_, growth); }

  SearchContext& context_;
  const State& initial_;
  const TravelBound& bound_;
  State state_;
  std::size_t label_;  // of the conjuncts it adds
  CellValues unsure_;
  std::int64_t least_ = 0;
  std::vector<Stage> stages_;
  std::vector<LeastTravel::Part> parts_;
};

void Measurer::setCell(const Cell& cell, std::vector<Value> values) {
  if (values.size() == 1) {
    state_.write(cell.symbol, cell.args, values.front());
    unsure_.erase(cell);
  } else {
    unsure_[cell] = std::move(values);
  }
}

// Every cell of `symbol` may hold any value.
void Measurer::unknownSymbol(std::size_t symbol) {
  const StateSymbol& sym = initial_.symbols()[symbol];
  auto domainOf = [&](std::size_t i) -> const std::vector<Value>& { return context_.view().entities(sym.args[i].base); };
  smt::forEachTuple(sym.args.size(), domainOf, [&](std::span<const Value> args) {
    setCell(Cell{symbol, {args.begin(), args.end()}}, context_.refuter.cellValues(initial_, symbol));
  });
}

// The open cells, with `overrides` in place of what `unsure_` says.
std::vector<CellDomain> Measurer::openCells(const CellValues& overrides) const {
  std::vector<CellDomain> out;
  for (const auto& [cell, values] : unsure_)
    if (!overrides.count(cell)) out.push_back({cell, initial_.symbols()[cell.symbol].result, values});
  for (const auto& [cell, values] : overrides) out.push_back({cell, initial_.symbols()[cell.symbol].result, values});
  return out;
}

// The cell a target term writes; nothing when a hole picks it.
std::optional<Cell> Measurer::cellAt(const Term& target) const {
  Cell cell{*initial_.symbolId(target.name()), {}};
  GroundQuery q = context_.queries.make(state_);
  for (const auto& a : target.args()) {
    if (!wp::holes(a).empty()) return std::nullopt;
    cell.args.push_back(q.evaluate(a));
  }
  return cell;
}

// The cell a loop's element target (`loc(o)`) names for element `x`.
Cell Measurer::elementCell(const Term& target, const Term& element, const Value& x) const {
  Cell cell{*initial_.symbolId(target.name()), {}};
  GroundQuery q = context_.queries.make(state_);
  for (const auto& a : target.args()) cell.args.push_back(a == element ? x : q.evaluate(a));
  return cell;
}

std::vector<Value> Measurer::valuesNow(const Cell& cell) const {
  auto it = unsure_.find(cell);
  return it != unsure_.end() ? it->second : std::vector<Value>{state_.read(cell.symbol, cell.args)};
}

// The least growth of the measured variable over `effects`, under `reqs`, from any state the
// open cells allow: the smallest k for which some choice keeps it below k + 1, by doubling and
// bisection from `atLeast`, a growth known not to be beaten (0: it is asked whether it may
// shrink). Nothing when it may shrink or no bound is found.
std::optional<std::int64_t> Measurer::leastGrowth(const gcl::Block& effects, const std::vector<Requirement>& reqs,
                                                  const std::vector<CellDomain>& open, std::int64_t atLeast) {
  const Term measured = wp::stateVar(bound_.symbol, wp::Sort{wp::BaseSort::Int, false});
  auto grows = [&](std::int64_t below) {  // whether some choice ends it below `below`
    wp::WpContext ctx;
    std::vector<Requirement> all = reqs;
    all.push_back({wp::wp(effects, wp::compare(wp::Kind::Lt, measured, wp::intConst(below)), ctx), label_});
    return !context_.refuter.unsatisfiable(state_, open, all, kPreflightBudget);
  };
  if (atLeast == 0 && grows(0)) return std::nullopt;
  std::int64_t low = atLeast, high = atLeast + 1;  // not below `low`; below `high` once found
  while (!grows(high)) {
    if (high - atLeast > std::numeric_limits<std::int64_t>::max() / 4 - atLeast) return std::nullopt;
    low = high;
    high = atLeast + 2 * (high - atLeast);
  }
  while (high - low > 1) {
    std::int64_t mid = low + (high - low) / 2;
    (grows(mid) ? high : low) = mid;
  }
  return low;
}

// The least growth over an iteration that starts the loop, under all of `reqs` with the element
// fixed by `fixed`: kCannotStart when no choice runs it from the loop's start; nothing when it
// cannot be measured (an `unknown` within the budget counts as a choice, so it is never
// claimed to be larger than it is).
std::optional<std::int64_t> Measurer::firstGrowth(const gcl::Block& own, const std::vector<Requirement>& reqs,
                                                  const Renaming& fixed, const std::vector<CellDomain>& open) {
  std::vector<Requirement> all;
  for (const auto& r : reqs) all.push_back(Requirement{rename(r.term, fixed), r.label});
  wp::WpContext ctx;
  std::vector<Requirement> runs = all;
  runs.push_back({wp::wp(own, wp::trueTerm(), ctx), label_});
  if (context_.refuter.unsatisfiable(state_, open, runs, kPreflightBudget)) return kCannotStart;
  return leastGrowth(own, all, open);
}

// The least extra cost of the loop's first iteration over a later one, min over the elements.
// Each element's own measure (its own requirements, a lower bound) orders them; the first
// iteration is then measured under every requirement (firstGrowth: thesis.tp's size rule picks
// which element goes first) only while an element's own extra can still beat the best so far,
// since every requirement only raises it. Nothing inside when no element can go first (the
// loop then adds only the later costs); nothing at all when a growth cannot be measured.
std::optional<std::optional<std::int64_t>> Measurer::leastFirstExtra(std::vector<FirstCandidate>& candidates,
                                                                     const std::vector<Requirement>& reqs,
                                                                     const std::vector<CellDomain>& atStart) {
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const FirstCandidate& a, const FirstCandidate& b) { return a.ownExtra < b.ownExtra; });
  std::optional<std::int64_t> best;
  for (const auto& c : candidates) {
    if (best && c.ownExtra >= *best) break;
    auto first = firstGrowth(c.own, reqs, c.fixed, atStart);
    std::optional<std::int64_t> extra = c.ownExtra;  // too hard with the others: as any
    if (first && *first == kCannotStart) continue;
    if (first && !(extra = wp::checkedSub(*first, c.rest))) return std::nullopt;
    best = std::min(best.value_or(*extra), *extra);
  }
  return best;
}

// The values `target` (a cell term over the segment's holes) may have after `effects`, under
// `reqs`, from any state the open cells allow.
std::vector<Value> Measurer::endValues(const gcl::Block& effects, const std::vector<Requirement>& reqs,
                                       const std::vector<CellDomain>& open, const Term& target) {
  std::vector<Value> out;
  for (const Value& v : context_.refuter.cellValues(state_, *state_.symbolId(target.name()))) {
    wp::WpContext ctx;
    std::vector<Requirement> all = reqs;
    all.push_back({wp::wp(effects, wp::eq(target, context_.queries.constant(v, target.sort())), ctx), label_});
    if (!context_.refuter.unsatisfiable(state_, open, all, kPreflightBudget)) out.push_back(v);
  }
  return out;
}

std::optional<Piece> Measurer::pieceOf(const Segment& segment) {
  Piece piece;
  for (auto& r : context_.labels.requirementsOf(segment.sites, segment.where, segment.iteration))
    if (!readsIntState(r.term)) piece.reqs.push_back(std::move(r));
  piece.effects = effectsOf(segment.block);
  writeTargets(piece.effects, piece.targets, piece.updated);
  std::erase_if(piece.targets, [&](const Term& t) { return t.name() == bound_.symbol; });
  if (piece.updated.count(bound_.symbol)) return std::nullopt;
  return piece;
}

// Straight-line steps: their least growth from the state as known, and what they leave in the
// cells they write.
bool Measurer::straight(const Segment& segment, Piece& piece) {
  auto open = openCells({});
  dropImpossibleBranches(piece, open);
  auto growth = leastGrowth(piece.effects, piece.reqs, open);
  if (!growth || !addLeast(*growth)) return false;
  stages_.push_back({segment.position, nullptr, least_});
  parts_.push_back({nullptr, *growth});
  CellValues ends;
  auto add = [&](const Cell& cell, const std::vector<Value>& values) { addValues(ends[cell], values); };
  for (const auto& target : piece.targets) {
    if (auto cell = cellAt(target)) {
      auto values = endValues(piece.effects, piece.reqs, open, target);
      if (values.empty()) return false;  // no choice runs the steps: not the bound's to say
      add(*cell, values);
    } else if (!pickedCells(piece, open, target, add)) {
      piece.updated.insert(target.name());
    }
  }
  for (auto& [cell, values] : ends) setCell(cell, std::move(values));
  for (const auto& name : piece.updated) unknownSymbol(*initial_.symbolId(name));
  return true;
}

// A cell a hole picks (`loc(?held) := ?spot` where `?held == holding`): each value the holes in
// its arguments can take under the piece's requirements names a cell that may be written, with
// the values it may then hold; where several can, each may also keep its own. False, for the
// caller to take every cell of the symbol as unknown, when an argument is neither a hole nor
// ground, or the holes have too many values to ask about one by one.
template <typename Add>
bool Measurer::pickedCells(const Piece& piece, const std::vector<CellDomain>& open, const Term& target, Add add) {
  constexpr std::size_t kMostCells = 64;  // each costs a few refutations
  std::vector<Term> holes;
  for (const auto& a : target.args()) {
    if (wp::holes(a).empty()) continue;
    if (a.kind() != wp::Kind::Hole || a.sort().optional || !a.sort().isEntity()) return false;
    if (std::find(holes.begin(), holes.end(), a) == holes.end()) holes.push_back(a);
  }
  std::size_t tuples = 1;
  for (const auto& h : holes)
    if ((tuples *= context_.view().entities(h.sort().base).size()) > kMostCells) return false;
  std::vector<std::pair<Cell, std::vector<Value>>> written;
  auto domainOf = [&](std::size_t i) -> const std::vector<Value>& { return context_.view().entities(holes[i].sort().base); };
  smt::forEachTuple(holes.size(), domainOf, [&](std::span<const Value> tuple) {
    Renaming fixed;
    for (std::size_t i = 0; i < holes.size(); ++i)
      fixed.holes[holes[i].name()] = context_.queries.constant(tuple[i], holes[i].sort());
    std::vector<Requirement> reqs;
    for (const auto& r : piece.reqs) reqs.push_back(Requirement{rename(r.term, fixed), r.label});
    Term cell = rename(target, fixed);
    auto values = endValues(rename(piece.effects, fixed), reqs, open, cell);
    if (!values.empty()) written.emplace_back(*cellAt(cell), std::move(values));
  });
  if (written.empty()) return false;  // no choice runs the steps: the search says so, not the bound
  for (const auto& [cell, values] : written) {
    add(cell, values);
    if (written.size() > 1) add(cell, valuesNow(cell));
  }
  return true;
}

// The branches of an outline `if` (the solver's choice, gcl.h) that no choice can take from the
// state as known are dropped: without them the wp is the same under the piece's requirements,
// and their writes (the put-down `loc(?held) := ?spot` when the hand is empty) no longer make a
// whole symbol unknown, which would weaken every bound after them.
void Measurer::dropImpossibleBranches(Piece& piece, const std::vector<CellDomain>& open) {
  bool dropped = false;
  for (std::size_t k = 0; k < piece.effects.size(); ++k) {
    auto* choice = std::get_if<gcl::If>(&piece.effects[k].node);
    if (!choice || !choice->angelic || choice->branches.size() < 2) continue;
    gcl::Block prefix(piece.effects.begin(), piece.effects.begin() + static_cast<std::ptrdiff_t>(k));
    std::vector<gcl::Guarded> possible;
    for (const auto& b : choice->branches) {
      wp::WpContext ctx;
      Term taken = wp::wp(prefix, wp::mkAnd(b.guard, wp::wp(b.body, wp::trueTerm(), ctx)), ctx);
      std::vector<Requirement> all = piece.reqs;
      all.push_back({taken, label_});
      if (!context_.refuter.unsatisfiable(state_, open, all, kPreflightBudget)) possible.push_back(b);
    }
    if (possible.empty() || possible.size() == choice->branches.size()) continue;
    choice->branches = std::move(possible);
    dropped = true;
  }
  if (!dropped) return;
  piece.targets.clear();
  piece.updated.clear();
  writeTargets(piece.effects, piece.targets, piece.updated);
  std::erase_if(piece.targets, [&](const Term& t) { return t.name() == bound_.symbol; });
}

// A loop whose iterations are segments[i, end): each element's iteration costs at least its
// cheapest choice, from the loop's start for the first and from an iteration's end for the
// others; the loop at least the sum. Its global cells (those no argument indexes) are followed
// to a fixpoint of where an iteration may start and end; its element cells take what an
// iteration leaves in its own.
bool Measurer::loop(const std::vector<Segment>& segments, std::size_t& i, Piece& piece, LeastTravel& travel) {
  const Segment& segment = segments[i];
  const ForeachNode* loop = segment.loop;
  std::size_t end = i;
  while (end < segments.size() && segments[end].loop == loop) ++end;
  const auto& body = context_.program.body;
  bool topLevel = std::any_of(body.begin(), body.end(), [&](const ProgramNode& n) { return std::get_if<ForeachNode>(&n.node) == loop; });
  auto element = iterationElement(segment.block, loop->remaining);
  std::set<std::string> elementWritten;
  if (!topLevel || !element || !loop->carrier.empty() || !loop->staticSet ||
      !writesOnlyAtElement(segment.block, *element, loop->remaining, elementWritten))
    return false;
  std::vector<Value> elements = loopElements(*loop, context_.queries, initial_);
  if (elements.size() != end - i) return false;  // not one segment per iteration
  std::vector<Term> globals, atElement;
  for (const auto& target : piece.targets) {
    if (target.name() == loop->remaining) continue;
    if (target.arity() == 0) globals.push_back(target);
    else if (std::find(target.args().begin(), target.args().end(), *element) != target.args().end() &&
             std::all_of(target.args().begin(), target.args().end(),
                         [&](const Term& a) { return a == *element || wp::holes(a).empty(); }))
      atElement.push_back(target);
    else
      piece.updated.insert(target.name());
  }
  piece.updated.erase(loop->remaining);
  for (const auto& name : piece.updated) unknownSymbol(*initial_.symbolId(name));
  std::vector<Requirement> anyElement = ownRequirements(piece.reqs, {}, loop->sort.base, *element);
  CellValues atStart, atEnd;
  for (const auto& g : globals) {
    Cell cell = *cellAt(g);
    atStart[cell] = valuesNow(cell);
  }
  // Every start the loop can give an iteration: its own start or the end of an earlier one.
  auto anyStart = [&] {
    CellValues starts = atStart;
    for (const auto& [cell, values] : atEnd) addValues(starts[cell], values);
    return openCells(starts);
  };
  // The end values, from any start (to a fixpoint; each round only adds values).
  for (bool grew = !globals.empty(); grew;) {
    grew = false;
    auto open = anyStart();
    for (const auto& g : globals) {
      Cell cell = *cellAt(g);
      auto values = endValues(piece.effects, anyElement, open, g);
      grew = grew || values.size() != atEnd[cell].size();
      atEnd[cell] = std::move(values);
    }
  }
  std::vector<std::pair<Term, std::vector<Value>>> elementEnds;
  auto open = anyStart();
  for (const auto& target : atElement)
    elementEnds.emplace_back(target, endValues(piece.effects, anyElement, open, target));
  // Each element's iteration, first (from the loop's start) and later (from an iteration's end).
  std::int64_t later = 0;
  LeastTravel::Loop& costs = travel.loops[loop];
  std::vector<FirstCandidate> candidates;
  for (const auto& x : elements) {
    Term constant = context_.queries.constant(x, loop->sort);
    FirstCandidate c;
    c.fixed.holes[element->name()] = constant;
    c.own = rename(piece.effects, c.fixed);
    c.ownReqs = ownRequirements(piece.reqs, c.fixed, loop->sort.base, constant);
    auto rest = leastGrowth(c.own, c.ownReqs, openCells(atEnd));
    auto first = leastGrowth(c.own, c.ownReqs, openCells(atStart));
    if (!rest || !first || !wp::addTo(later, *rest)) return false;
    costs.later.emplace_back(x, *rest);
    auto extra = wp::checkedSub(*first, *rest);
    if (!extra) return false;
    c.rest = *rest;
    c.ownExtra = *extra;
    candidates.push_back(std::move(c));
  }
  // Before leastFirstExtra reorders the candidates.
  LoopFacts facts{*loop, elements, *element, piece, elementEnds, atStart, atEnd, candidates};
  std::optional<Matched> matched = matchedLeast(facts, costs);
  auto firstExtra = leastFirstExtra(candidates, piece.reqs, openCells(atStart));
  if (!firstExtra) return false;
  costs.firstExtra = firstExtra->value_or(0);
  if (!wp::addTo(later, costs.firstExtra)) return false;
  // The one costly question last, and only when its answer would raise the bound.
  if (matched && matched->least > later && endsApart(facts, matched->target)) {
    later = matched->least;
  } else {
    costs.ends.clear();  // the sum of each element's least is as strong
  }
  if (!addLeast(later)) return false;
  stages_.push_back({std::nullopt, loop, least_});
  parts_.push_back({loop, later});
  for (auto& [cell, values] : atEnd) {
    if (values.empty()) return false;
    setCell(cell, std::move(values));
  }
  for (const auto& [target, values] : elementEnds) {
    if (values.empty()) return false;
    for (const auto& x : elements) setCell(elementCell(target, *element, x), values);
  }
  if (auto remaining = initial_.symbolId(loop->remaining)) state_.fill(*remaining, Value::boolean(false));
  i = end;
  return true;
}

// The loop's least when each iteration leaves its element on a slot no other object holds (so no
// two end on one slot), and the bases (the finest class of slots a world function gives) have
// fewer slots than elements: each element costs at least its least for ending at a base, and
// the least-cost assignment of elements to bases within their slot counts (assignment.h) bounds
// the later iterations. The first, from the loop's start, costs at least its least for the base
// it ends at, and the others at least the assignment less its part there (holding it to that
// base cannot make the assignment cheaper). Only sound once endsApart holds, which the caller
// asks. Nothing when it does not apply or cannot be measured: the sum of each element's least
// still holds.
std::optional<Measurer::Matched> Measurer::matchedLeast(const LoopFacts& facts, LeastTravel::Loop& costs) {
  constexpr std::size_t kMostPairs = 4096;  // elements x bases, each a bisection of refutations
  const auto& view = context_.view();
  for (const auto& [target, values] : facts.elementEnds) {
    if (!target.sort().isEntity() || values.empty()) continue;
    const wp::BaseSort sort = target.sort().base;
    if (std::any_of(values.begin(), values.end(), [](const Value& v) { return v.tag != Value::Tag::Entity; })) continue;
    auto chains = entityChains(sort);
    if (chains.empty()) continue;
    const std::vector<frontend::Builtin>& chain = chains.back();  // the finest classes
    std::vector<Value> classes;
    std::vector<std::size_t> capacity;
    for (const auto& v : values) {
      Value c = applyChain(view, v, chain);
      auto it = std::find(classes.begin(), classes.end(), c);
      if (it == classes.end()) {
        classes.push_back(c);
        capacity.push_back(0);
        it = classes.end() - 1;
      }
      ++capacity[static_cast<std::size_t>(it - classes.begin())];
    }
    const std::size_t n = facts.elements.size();
    if (std::all_of(capacity.begin(), capacity.end(), [&](std::size_t c) { return c >= n; })) continue;
    if (n * classes.size() > kMostPairs) continue;
    // The class term of the target's value at the end: `base(loc(o))`.
    Term classOf = target;
    wp::BaseSort classSort = sort;
    for (auto fn : chain) {
      const auto& info = frontend::builtinInfo(fn);
      classSort = info.result;
      classOf = wp::app(wp::SymbolKind::Builtin, std::string(info.name), {classOf}, wp::Sort{classSort, false},
                        static_cast<int>(fn));
    }
    // Per element and base: its least as a later iteration (from an iteration's end) and as the
    // first (from the loop's start), each ending at that base; kNoClass where it cannot.
    auto later = openCells(facts.atEnd), first = openCells(facts.atStart);
    std::vector<std::vector<std::int64_t>> matrix(n, std::vector<std::int64_t>(classes.size(), kNoClass));
    std::vector<std::vector<std::int64_t>> firsts = matrix;
    for (std::size_t i = 0; i < n; ++i) {
      const FirstCandidate& c = facts.candidates[i];
      for (std::size_t j = 0; j < classes.size(); ++j) {
        wp::WpContext ctx;
        std::vector<Requirement> reqs = c.ownReqs;
        Term at = wp::eq(rename(classOf, c.fixed), context_.queries.constant(classes[j], wp::Sort{classSort, false}));
        reqs.push_back({wp::wp(c.own, at, ctx), label_});
        for (auto [open, atLeast, into] : {std::tuple{&later, c.rest, &matrix}, std::tuple{&first, c.rest + c.ownExtra, &firsts}}) {
          if (context_.refuter.unsatisfiable(state_, *open, reqs, kPreflightBudget)) continue;  // cannot end there
          auto growth = leastGrowth(c.own, reqs, *open, atLeast);
          if (!growth) return std::nullopt;
          (*into)[i][j] = *growth;
        }
      }
    }
    auto assigned = leastAssignment(matrix, capacity);
    if (!assigned) return std::nullopt;
    // With f first, ending at base j: the others cost at least the assignment with f held to j
    // (no less than the assignment's least) less f's part there; where f cannot end at j as a
    // later iteration, the assignment without f (its least less f's part plus the refill).
    std::optional<std::int64_t> least;
    for (std::size_t f = 0; f < n; ++f) {
      const std::size_t at = assigned->of[f];
      const std::int64_t without = assigned->total - matrix[f][at] + assigned->refill[at];
      for (std::size_t j = 0; j < classes.size(); ++j) {
        if (firsts[f][j] == kNoClass) continue;
        auto bound = wp::checkedAdd(firsts[f][j], matrix[f][j] == kNoClass ? without : assigned->total - matrix[f][j]);
        if (!bound) return std::nullopt;
        least = std::min(least.value_or(*bound), *bound);
      }
    }
    if (!least) return std::nullopt;  // no element can go first: not this bound's to say
    costs.ends.clear();
    for (std::size_t j = 0; j < classes.size(); ++j) costs.ends.emplace_back(classes[j], capacity[j]);
    costs.endsChain = std::string(frontend::builtinInfo(chain.back()).name);
    costs.endsLeast = assigned->total;
    for (const auto& row : matrix)
      for (auto v : row)
        if (v != kNoClass) {
          costs.endsLow = std::min(costs.endsLow.value_or(v), v);
          costs.endsHigh = std::max(costs.endsHigh.value_or(v), v);
        }
    return Matched{*least, target};
  }
  return std::nullopt;
}

// Whether no iteration can end with its element's `target` cell (`loc(o)`) equal to another
// object's, from any state in which an iteration can start: the other elements' cells open with
// what they held before the loop and what an iteration may leave in them.
bool Measurer::endsApart(const LoopFacts& facts, const Term& target) {
  CellValues starts = facts.atStart;
  for (const auto& [cell, values] : facts.atEnd) addValues(starts[cell], values);
  // Every element's cells as before the loop or as its iteration may leave them, and whether it
  // is still to come.
  for (const auto& [t, ends] : facts.elementEnds)
    for (const auto& y : facts.elements) {
      Cell cell = elementCell(t, facts.element, y);
      std::vector<Value> values = valuesNow(cell);
      addValues(values, ends);
      starts[cell] = std::move(values);
    }
  if (auto remaining = initial_.symbolId(facts.loop.remaining))
    for (const auto& y : facts.elements) starts[Cell{*remaining, {y}}] = {Value::boolean(true), Value::boolean(false)};
  auto open = openCells(starts);
  // One question for every element at once: the element hole is left to the solver.
  const wp::Sort sort = facts.loop.sort;
  const Term other = wp::var("other#", sort);  // no outline variable can be named so
  Renaming toOther;
  toOther.holes[facts.element.name()] = other;
  Term shared = wp::exists({{other.name(), sort}}, wp::mkAnd(wp::compare(wp::Kind::Ne, other, facts.element),
                                                             wp::eq(rename(target, toOther), target)));
  wp::WpContext ctx;
  std::vector<Requirement> reqs = facts.piece.reqs;
  reqs.push_back({wp::wp(facts.piece.effects, shared, ctx), label_});
  return context_.refuter.unsatisfiable(state_, open, reqs, kAnalysisBudget);
}

std::optional<LeastTravel> Measurer::measure(const std::vector<Segment>& segments, LeastTravel travel) {
  for (std::size_t i = 0; i < segments.size();) {
    auto piece = pieceOf(segments[i]);
    if (!piece) return std::nullopt;
    if (!segments[i].loop) {
      if (!straight(segments[i], *piece)) return std::nullopt;
      ++i;
    } else if (!loop(segments, i, *piece, travel)) {
      return std::nullopt;
    }
  }
  travel.total = least_;
  travel.parts = std::move(parts_);
  for (const auto& stage : stages_) {
    if (stage.loop) travel.loops[stage.loop].after = least_ - stage.through;
    else travel.afterSegment[*stage.position] = least_ - stage.through;
  }
  return travel;
}

}  // namespace

std::optional<LeastTravel> measureLeastTravel(SearchContext& context, const State& initial) {
  Cursor cursor = context.walker.start();
  std::vector<Segment> segments;
  Advance next = context.walker.next(cursor, initial);
  for (; next.kind == Advance::Kind::Segment; next = context.walker.next(cursor, initial)) {
    if (next.segment.structural) return std::nullopt;
    next.segment.sites = context.asserts.of(next.segment.block);
    segments.push_back(std::move(next.segment));
  }
  if (next.kind == Advance::Kind::Undecided) return std::nullopt;
  auto bound = findBound(segments, initial);
  if (!bound) return std::nullopt;
  std::set<std::string> written;
  for (const auto& segment : segments) writtenSymbols(segment.block, written);
  for (const auto& name : written)
    if (name != bound->symbol && initial.symbols()[*initial.symbolId(name)].result.base == wp::BaseSort::Int)
      return std::nullopt;  // the growth may depend on it, and an Int cell cannot be opened
  LeastTravel travel;
  travel.bound = std::move(*bound);
  Measurer measurer(context, initial, travel.bound);  // refers to this bound; measure fills a copy
  return measurer.measure(segments, travel);
}

std::string travelTerms(const SearchContext& context, const LeastTravel& travel, std::int64_t start) {
  std::vector<std::string> terms;
  if (start != 0) terms.push_back(fmt::format("{} at the start", start));
  std::int64_t straight = 0;
  for (const auto& part : travel.parts) {
    if (!part.loop) {
      straight += part.least;
      continue;
    }
    const LeastTravel::Loop& costs = travel.loops.at(part.loop);
    if (costs.later.empty()) continue;
    auto [low, high] = std::minmax_element(costs.later.begin(), costs.later.end(),
                                           [](const auto& a, const auto& b) { return a.second < b.second; });
    std::string each = low->second == high->second ? fmt::format("each at least {}", low->second)
                                                   : fmt::format("each at least {} to {} by its element", low->second,
                                                                 high->second);
    std::int64_t firstExtra = costs.firstExtra;
    if (!costs.ends.empty()) {  // the assignment to bases (matchedLeast) is the stronger
      std::string slots;
      for (const auto& [base, count] : costs.ends)
        slots += slots.empty() ? fmt::format("{} slot{} at {}", count, count == 1 ? "" : "s", context.view().name(base))
                               : fmt::format(", {} at {}", count, context.view().name(base));
      each = costs.endsLow == costs.endsHigh
                 ? fmt::format("each at least {}", *costs.endsLow)
                 : fmt::format("each at least {} to {} by its element and the {} it ends at", *costs.endsLow,
                               *costs.endsHigh, costs.endsChain);
      each += fmt::format(", with no two on one slot ({})", slots);
      firstExtra = part.least - costs.endsLeast;
    }
    if (firstExtra > 0) each += fmt::format(", the first {} more", firstExtra);
    if (firstExtra < 0) each += fmt::format(", the first {} less", -firstExtra);
    std::size_t n = costs.later.size();
    terms.push_back(fmt::format("{} in the {} iteration{} of {}, {}", part.least, n, n == 1 ? "" : "s",
                                loopPlace(part.loop->title, part.loop->span, context.sources), each));
  }
  if (straight != 0) terms.push_back(fmt::format("{} in the steps outside loops", straight));
  std::string out;
  for (const auto& t : terms) out += (out.empty() ? "" : "; ") + t;
  return out;
}

std::optional<NoPlan> travelExceeds(const SearchContext& context, const LeastTravel& travel, const State& initial) {
  // A plan without steps checks no `require always`; one that grows the variable has a step.
  const std::size_t measured = *initial.symbolId(travel.bound.symbol);
  std::int64_t total = 0;
  if (travel.total <= 0) return std::nullopt;
  if (auto sum = wp::checkedAdd(initial.read(measured, {}).v, travel.total)) total = *sum;
  else return std::nullopt;
  State after = initial;
  after.write(measured, {}, Value::integer(total));
  for (const auto& [condition, span] : travel.bound.bounds) {
    if (context.queries.make(after).evaluate(condition).isTrue()) continue;
    NoPlan out;
    out.kind = NoPlan::Kind::Unsat;
    out.outline = context.program.name;
    out.requirement = sourceText(span, context.sources);
    out.source = span;
    out.reason = fmt::format("`require always` `{}` cannot hold: every plan ends with `{}` at least {}",
                             out.requirement, travel.bound.symbol, total);
    if (std::string terms = travelTerms(context, travel, initial.read(measured, {}).v); !terms.empty())
      out.reason += ": " + terms;
    return out;
  }
  return std::nullopt;
}

std::vector<Requirement> travelRequirements(SearchContext& context, const LeastTravel& travel, const Segment& segment) {
  std::optional<Term> still;
  if (const ForeachNode* loop = segment.loop) {
    auto it = travel.loops.find(loop);
    if (it == travel.loops.end()) return {};
    std::vector<Term> parts{wp::intConst(it->second.after)};
    for (const auto& [x, cost] : it->second.later) {
      Term remaining = wp::app(wp::SymbolKind::State, loop->remaining, {context.queries.constant(x, loop->sort)},
                               wp::Sort{wp::BaseSort::Bool, false});
      parts.push_back(wp::ite(remaining, wp::intConst(cost), wp::intConst(0)));
    }
    still = wp::add(std::move(parts));
  } else if (auto it = travel.afterSegment.find(segment.position); it != travel.afterSegment.end()) {
    still = wp::intConst(it->second);
  }
  if (!still) return {};
  std::vector<Requirement> out;
  const Term measured = wp::stateVar(travel.bound.symbol, wp::Sort{wp::BaseSort::Int, false});
  gcl::Block block = effectsOf(segment.block);
  block.push_back({frontend::Span{}, gcl::Assign{{measured}, {wp::add(measured, *still)}}});  // not in the source
  for (const auto& [condition, span] : travel.bound.bounds) {
    wp::WpContext ctx;
    Label label;
    label.span = span;
    label.origin = "`require always`, with the least travel still to come,";
    // The bound breaks in some step still to come, not in this segment, which can be done: the
    // message says after which segment, with no iteration of its own (issue 17).
    if (!segment.where.empty()) label.where = "the steps after " + segment.where;
    // And it is as deep as a failure gets: a run it prunes would go on to the end, past any
    // iteration a conflict beside it names (Labels::best takes the deepest).
    out.push_back(Requirement{wp::wp(block, condition, ctx), context.labels.add(std::move(label), kAtTheEnd)});
  }
  return out;
}

}  // namespace tampc::runtime
