#pragma once
// The incremental planner (DESIGN.md §4): walks an outline's program (unroll.h) on the concrete
// state, one segment (a loop iteration's body, or the steps between loops) at a time. Each
// segment is one query, ∃ holes · ∧ wp(prefix, C) over every assert C of the segment (the
// action's `requires`, the call's `where`, `require path` per Path hole, `require always` after
// every step, the foreach element's membership, and `require final` in the last segment),
// grounded on the concrete state and decided by smt::Solver. The model fills the holes; the
// planner executes the segment's effects on the state and records the physical steps.
//
// Search: depth-first over segments. When a segment has no solution, the planner goes back to
// the previous one and asks for another choice there. What it excludes is learned from the
// failure: the unsat core (a set of requirements over the failed segment's start state, with its
// holes existential) is regressed through the previous segment with wp, so the next choice there
// must make the core satisfiable, which rules out the failed choice and every other choice
// that fails for the same reason. A learned requirement holds of the position (the same segment
// reached again later), so it is kept. Where regression is not sound (the failed segment was
// reached by a decision that depends on the state: a `while exists` test, a `foreach` whose set
// reads state) or would give a query over too many holes, the planner blocks the previous
// choice instead (a blocking clause), which is plain chronological backtracking. Either way the
// search is complete: when the first segment runs out of choices, no plan exists under the
// outline.
#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "frontend/source.h"
#include "runtime/plan.h"
#include "runtime/plan_writer.h"
#include "runtime/state.h"
#include "runtime/unroll.h"
#include "smt/solver.h"

namespace tampc::runtime {

struct PlanOptions {
  std::optional<std::uint64_t> maxBacktracks;  // none = unlimited
  std::optional<double> timeoutSeconds;        // the whole search
  smt::SolverOptions solver;
  bool learn = true;                 // regress cores; false = blocking clauses only (for tests)
  std::size_t regressionHoleLimit = 8;  // largest number of holes a learned requirement may bring
  std::size_t whileLimit = 10000;    // iterations of one `while exists` before giving up
};

struct PlanStats {
  std::size_t segments = 0;    // queries answered sat and executed
  std::size_t backtracks = 0;
  std::size_t learned = 0;     // requirements regressed into earlier segments
  std::size_t queries = 0;
  std::size_t z3Queries = 0;
};

struct PlanOutcome {
  enum class Kind { Found, NoPlan, Unknown };
  Kind kind = Kind::Unknown;
  Plan plan;
  State finalState;
  NoPlan noPlan;  // when not Found
  PlanStats stats;
};

// `bindings` gives every outline parameter its value. `world` must be the one `view` was made
// of; `initial` the state from initialState. Throws smt::GroundError for outlines the grounder
// cannot handle.
PlanOutcome planIncremental(const OutlineProgram& program, const smt::WorldView& view, const State& initial,
                            const std::map<std::string, smt::Value>& bindings, const PlanOptions& options,
                            const frontend::SourceManager& sources);

// Evaluates a closed requirement (such as `require final`) on a state.
bool holdsOn(const wp::Term& formula, const smt::WorldView& view, const State& state,
             const std::map<std::string, smt::Value>& bindings);

}  // namespace tampc::runtime
