#include "runtime/optimize.h"

#include <algorithm>
#include <chrono>

#include "runtime/stdlib_symbols.h"

namespace tampc::runtime {

namespace {

namespace gcl = wp::gcl;

// After every step (an outermost call) of `block`: the bound, as lowering appends a written
// `require always` to the call's body.
void boundSteps(gcl::Block& block, const wp::Term& condition) {
  for (auto& command : block) {
    if (auto* call = std::get_if<gcl::Call>(&command.node)) {
      call->body.push_back({frontend::Span{}, gcl::Assert{gcl::AssertKind::Always, condition, "the `--optimize` bound"}});
      continue;
    }
    if (auto* branching = std::get_if<gcl::If>(&command.node))
      for (auto& branch : branching->branches) boundSteps(branch.body, condition);
  }
}

}  // namespace

bool measuresTravel(const State& initial) {
  auto id = initial.symbolId(std::string(physicalSymbol(Physical::Traveled).name));
  return id && initial.symbols()[*id].args.empty() && initial.symbols()[*id].result.base == wp::BaseSort::Int;
}

OutlineProgram withTravelBelow(const OutlineProgram& program, const std::string& symbol, std::int64_t bound) {
  wp::Term condition =
      wp::compare(wp::Kind::Lt, wp::stateVar(symbol, wp::Sort{wp::BaseSort::Int, false}), wp::intConst(bound));
  return rebuiltWith(program, [&](wp::gcl::Block& body) { boundSteps(body, condition); });
}

OptimizeOutcome optimizeLength(const OutlineProgram& program, const smt::WorldView& view, const State& initial,
                               const std::map<std::string, smt::Value>& bindings, const PlanOptions& options,
                               const frontend::SourceManager& sources,
                               const std::function<void(std::int64_t length, double seconds)>& onBetter,
                               PlanFunction plan) {
  using Clock = std::chrono::steady_clock;
  const auto started = Clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - started).count(); };
  const std::string symbol(physicalSymbol(Physical::Traveled).name);
  const std::int64_t start = initial.read(*initial.symbolId(symbol), {}).v;

  OptimizeOutcome result;
  PlanOptions round = options;
  round.triesRestrictions = false;  // a bound's "no plan" is the proof; its blame is not shown
  round.travelFirst = true;          // the bound is tight: prune with it from the first segment
  // What each round proves holds in every later one: their bounds only tighten (planner.h).
  LearnedNogoods learned;
  round.keepLearned = &learned;
  PlanOptions first = options;
  first.keepLearned = &learned;
  result.outcome = plan(program, view, initial, bindings, first, sources);
  ++result.stats.rounds;
  if (result.outcome.kind != PlanOutcome::Kind::Found) return result;
  ++result.stats.plans;
  std::int64_t lowerBound = result.outcome.leastTravel.value_or(0);
  auto lengthOf = [&](const PlanOutcome& o) { return o.finalState.read(*o.finalState.symbolId(symbol), {}).v - start; };
  std::int64_t best = lengthOf(result.outcome);
  if (onBetter) onBetter(best, elapsed());
  bool optimal = best <= lowerBound;
  while (!optimal) {
    if (options.timeoutSeconds) {
      double left = *options.timeoutSeconds - elapsed();
      if (left <= 0) break;
      round.timeoutSeconds = left;
      round.solver.timeoutMs = std::max(1u, static_cast<unsigned>(left * 1000));
    }
    OutlineProgram bounded = withTravelBelow(program, symbol, start + best);
    PlanOutcome next = plan(bounded, view, initial, bindings, round, sources);
    ++result.stats.rounds;
    result.outcome.stats.backtracks += next.stats.backtracks;
    result.outcome.stats.queries += next.stats.queries;
    result.outcome.stats.segments += next.stats.segments;
    result.outcome.stats.learned += next.stats.learned;
    result.outcome.stats.checks += next.stats.checks;
    if (next.leastTravel) lowerBound = std::max(lowerBound, *next.leastTravel);
    if (next.kind == PlanOutcome::Kind::NoPlan) {
      ++result.stats.proofs;
      lowerBound = best;
      optimal = true;
    } else if (next.kind == PlanOutcome::Kind::Found) {
      ++result.stats.plans;
      best = lengthOf(next);  // below the bound, so better
      if (onBetter) onBetter(best, elapsed());
      PlanStats stats = result.outcome.stats;
      result.outcome.plan = std::move(next.plan);
      result.outcome.finalState = std::move(next.finalState);
      result.outcome.stats = stats;
      optimal = best <= lowerBound;
    } else {
      break;  // gave up: the best so far, not proved
    }
  }
  result.outcome.stats.seconds = elapsed();
  result.outcome.plan.optimality = Optimality{optimal, std::min(lowerBound, best)};
  return result;
}

}  // namespace tampc::runtime
