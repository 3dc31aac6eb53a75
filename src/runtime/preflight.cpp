#include "runtime/preflight.h"

#include <algorithm>
#include <unordered_set>

#include "runtime/explain.h"

namespace tampc::runtime {

namespace {

// Whether `reqs` fail on every state; then the reason for "no plan", from the requirements the
// refutation needs.
// With `takes`, the requirements are those of the loop body for one element, and the answer
// names the iteration that takes it (the loop need not take it first).
struct Takes {
  const ForeachNode* loop;
  smt::Value element;
  std::size_t elements;  // how many the loop takes
};

std::optional<NoPlan> refutedEverywhere(SearchContext& context, const State& state, std::vector<Requirement> reqs,
                                        std::optional<Takes> takes = std::nullopt) {
  std::vector<OpenCell> open;
  if (!context.refuter.refutedWithReadsOpen(state, reqs, open, false, kPreflightBudget)) return std::nullopt;
  context.refuter.minimise(state, open, reqs, kPreflightBudget);
  // The conflict holds on every state, some of which no run reaches (an object opened onto a
  // slot the robot can never get to): the requirement to name is one the state at hand needs,
  // so the conflict is narrowed once more with no cell open. What is left is still a subset of
  // the proved conflict, and it names the requirement whose removal changes the answer here
  // (the unreachable route to the object, not the route on from it).
  context.refuter.minimise(state, {}, reqs, kPreflightBudget);
  std::vector<std::size_t> labels;
  for (const auto& r : reqs) {
    labels.push_back(r.label);
    if (!takes || takes->elements < 2) continue;
    Label named = context.labels[r.label];
    named.loop = loopPlace(takes->loop->title, takes->loop->span, context.sources);
    named.where = "the iteration of " + named.loop + " that takes " + context.queries.view().name(takes->element);
    named.iteration.reset();
    labels.back() = context.labels.add(std::move(named));
  }
  return explainNoPlan(context.labels, labels, NoPlan::Kind::Unsat, context.program.name, context.sources);
}

struct ShapeHash {
  std::size_t operator()(const std::pair<Position, bool>& s) const { return s.first.hash() * 2 + s.second; }
};

}  // namespace

std::optional<NoPlan> failsEverywhere(SearchContext& context, const State& initial) {
  const OutlineProgram& program = context.program;
  Cursor cursor = context.walker.start();
  // The positions checked, without their iteration numbers, and whether with `require final`.
  std::unordered_set<std::pair<Position, bool>, ShapeHash> shapes;
  for (Advance next = context.walker.next(cursor, initial); next.kind == Advance::Kind::Segment;
       next = context.walker.next(cursor, initial)) {
    Segment& segment = next.segment;
    if (segment.structural) break;
    bool final = context.walker.isLast(cursor) && !program.final.isTrue();
    if (final) context.walker.appendFinal(segment);
    if (!shapes.insert({segment.position.withoutIterations(), final}).second) continue;
    // Requirements on Int state are left out: it changes, and an Int cell cannot be opened.
    std::vector<Requirement> reqs;
    for (auto& r : context.requirementsOf(segment))
      if (!readsIntState(r.term)) reqs.push_back(std::move(r));
    // A loop body is checked for each element the loop must take, with the requirements on that
    // element's cells and on state no element indexes (a slot being free reads every object, and
    // so would make the search too large to decide): the finite search then decides without Z3.
    const ForeachNode* loop = segment.loop;
    auto element = loop ? iterationElement(segment.block, loop->remaining) : std::nullopt;
    if (!element || !loop->staticSet) {
      if (auto none = refutedEverywhere(context, initial, reqs)) return none;
      continue;
    }
    auto elements = loopElements(*loop, context.queries, initial);
    for (const auto& x : elements) {
      wp::Term constant = context.queries.constant(x, loop->sort);
      Renaming fixed;
      fixed.holes[element->name()] = constant;
      if (auto none = refutedEverywhere(context, initial, ownRequirements(reqs, fixed, loop->sort.base, constant),
                                        Takes{loop, x, elements.size()}))
        return none;
    }
  }
  return std::nullopt;
}

}  // namespace tampc::runtime
