#pragma once
// `--optimize length`: the plan with the least total travel under the outline, and a proof that
// none travels less, by branch and bound over the incremental search. Each round plans the
// outline with one more `require always traveled < B`, B the best length found so far (the
// bound is asserted after every step, as a written `require always` is, so the least-travel
// bound of travel.h prunes with it from the first conflict). A round that finds a plan lowers B;
// a round that answers "no plan" proves the best plan optimal.
//
// Expects: a prepared outline whose state has the stdlib's `traveled` (an Int that every move
// adds its length to). Guarantees:
//   - every plan returned is one the search found under the outline (the bound only removes
//     plans), so the caller's checker replays it as any other;
//   - `optimal` only after a round with bound B answered "no plan": every plan travels at
//     least B, the best plan's length;
//   - otherwise (the time limit, `--max-backtracks`, a solver `unknown`) the best plan so far, and
//     a lower bound that is sound: the largest least-travel bound a round measured (travel.h);
//   - the rounds share one deadline: the whole run keeps `--timeout`.
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>

#include "runtime/planner.h"

namespace tampc::runtime {

struct OptimizeStats {
  std::size_t plans = 0;   // rounds that found a better plan
  std::size_t proofs = 0;  // rounds that answered "no plan" (0 or 1)
  std::size_t rounds = 0;
};

struct OptimizeOutcome {
  PlanOutcome outcome;  // Found with plan.optimality set, or the first round's no-plan / unknown
  OptimizeStats stats;
};

// Whether the state has the stdlib's `traveled` (an Int state variable), which the optimizer
// minimises.
bool measuresTravel(const State& initial);

// A strategy that plans one round: planIncremental, or planGlobal (global.h), whose rounds are
// the global strategy's sequence of bounded calls (each one query of the whole outline).
using PlanFunction = PlanOutcome (*)(const OutlineProgram&, const smt::WorldView&, const State&,
                                     const std::map<std::string, smt::Value>&, const PlanOptions&,
                                     const frontend::SourceManager&);

// `onBetter` is told of each better plan as it comes (its length, the seconds since the start).
OptimizeOutcome optimizeLength(const OutlineProgram& program, const smt::WorldView& view, const State& initial,
                               const std::map<std::string, smt::Value>& bindings, const PlanOptions& options,
                               const frontend::SourceManager& sources,
                               const std::function<void(std::int64_t length, double seconds)>& onBetter = {},
                               PlanFunction plan = planIncremental);

// `program` with `require always traveled < bound` asserted after every step, as lowering
// asserts a written `require always` (wp/lower.cpp).
OutlineProgram withTravelBelow(const OutlineProgram& program, const std::string& symbol, std::int64_t bound);

}  // namespace tampc::runtime
