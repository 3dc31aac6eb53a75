#pragma once
// `--strategy global`: the whole outline unrolled into one formula and decided by one solver
// call, where the incremental strategy (planner.h) solves one segment at a time and backtracks.
//
// The cursor (cursor.h) walks the program on the initial state without executing anything, so
// every segment of the unrolled outline is known before the query: each `foreach` iteration with
// its own element hole (`assert #remaining(?o#k)` and `#remaining(?o#k) := false`, so the
// elements of the iterations are all different and the order of the loop is the solver's
// choice), the holes of every iteration renamed apart, `require final` at the end. The state
// between the segments is a frame of solver constants per segment start (global_frames.h), each
// segment's requirements (labels.h) grounded in its frame, and the whole conjunction handed to
// Z3 with entities as bit-vectors (SolverOptions::alwaysZ3 and bitVectors: the
// finite search propagates but never searches), one query. Z3 is reached only through
// smt::Solver.
//
// Expects: a prepared outline (planner_setup.h) that `globalUnsupported` accepts. Guarantees:
//   - a plan is the model executed segment by segment (execute.h), every assert evaluated again
//     on the concrete state, so the caller's checker replays it as any plan;
//   - "no plan" only when Z3 (or propagation) proved the one formula unsatisfiable: no choice
//     of every hole satisfies the outline, the same verdict as the incremental strategy's
//     exhausted search; the message names a requirement of the unsat core (explain.h);
//   - `--timeout` bounds grounding (budget.h) and Z3's call (its timeout is cut to what is
//     left); a limit reached answers Unknown with its reason, never "no plan".
#include <map>
#include <optional>
#include <string>

#include "frontend/source.h"
#include "runtime/planner.h"
#include "runtime/unroll.h"

namespace tampc::runtime {

// A construct the global strategy cannot unroll before solving: what it is and where.
struct GlobalUnsupported {
  std::string construct;  // "a `while exists` loop", for the message
  std::string why;        // "its iterations depend on the state reached"
  frontend::Span span;
};

// The first construct of `program` whose unrolling depends on the state reached: a `while
// exists` (its iterations end when its condition has no solution on that state), or a
// `foreach` whose set reads the state. Handlers without these, and `if`s anywhere, are planned.
std::optional<GlobalUnsupported> globalUnsupported(const OutlineProgram& program);

// Plans `program` (which globalUnsupported accepts) by one query; the arguments are those of
// planIncremental. Throws smt::GroundError as it does.
PlanOutcome planGlobal(const OutlineProgram& program, const smt::WorldView& view, const State& initial,
                       const std::map<std::string, smt::Value>& bindings, const PlanOptions& options,
                       const frontend::SourceManager& sources);

}  // namespace tampc::runtime
