#pragma once
// The planner's support check: before any search, finds every construct of a prepared outline
// that the grounder (src/smt/ground.h) cannot evaluate, and reports each at its source, so that
// an unsupported outline is refused at once with a precise message instead of by a GroundError
// thrown from somewhere in the middle of the search (or not at all, on a path that never meets
// the construct).
//
// Kinds, each with its code (src/frontend/diagnostic_kinds.def, docs/planner.md):
//   E0506  a call of a `function` declared without a body: no table gives its values;
//   E0507  a quantifier, or a `forall` update, over `Int`: it has no finite range to expand;
//   E0508  a `do` loop among the statements the planner executes;
//   E0509  a state symbol (read or assigned) that the planner's state has no table for.
// The frontend already rejects what leads to E0508 and E0509 in a checked unit (E0211, and every
// `state` declaration gets a table), so those two guard the planner against the lowering and
// the state setup drifting apart; tests/unit/runtime/test_supported.cpp produces them.
//
// Expects: `program` built by buildProgram, and `state` the initial
// state with the program's synthetic symbols added. Looks at every gcl block the planner may
// execute or ground: the lowered pieces (inlined action calls included), the handlers' pieces,
// every `foreach` set and `while exists` condition, and `require final`.
// Guarantees: returns true when none of the kinds occurs; otherwise has reported each distinct
// occurrence once, at the statement or requirement that holds it (with a note at the call when
// it comes from an action's body), and returns false.
#include "frontend/diagnostics.h"
#include "runtime/state.h"
#include "runtime/unroll.h"

namespace tampc::runtime {

bool checkSupported(const OutlineProgram& program, const State& state, frontend::Diagnostics& diags);

}  // namespace tampc::runtime
