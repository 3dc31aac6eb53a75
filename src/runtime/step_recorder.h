#pragma once
// The plan steps of executed action calls (plan.h, docs/plan-format.md "Steps"): the one place
// that decides which calls print and how.
//
//   - A call of an action whose effects assign nothing (no `:=` and no `forall` update anywhere
//     in its body, `findPlace`) gives no step: it only constrains holes.
//   - A call that changes the stdlib's `robot` (stdlib_symbols.h, by name and signature) gives a
//     MoveStep first, along the route of its Path argument that leads from the old base to the
//     new one (`?p` of pickup and place, or of a user action that drives along a Path hole), or
//     else along the shortest route of the outline's graph.
//   - The stdlib's `pickup`, `place` and `run` (recognised by name and signature, stdlib_symbols.h)
//     give their readable steps: the object and the slot it stood on before the call, the object
//     and the slot argument, the region argument.
//   - Every other call with effects is a CallStep with every argument, out-holes included, in
//     parameter order, keyed as declared (`?p` for an out-hole).
//
// Expects: the signatures of every action the program calls (actionSignatures), a state with the
// program's symbols, and per call a query with the call's holes fixed. Guarantees: the steps
// depend only on the call, its arguments' values and the state around it, so a replay that
// executes the outline's own definitions reproduces them. A call the signatures do not know, or
// an argument with no value (`route(a, b)` between unconnected bases), is a std::logic_error:
// lowering and the planner's checks make both impossible for a checked outline.
#include <cstddef>
#include <optional>

#include "runtime/action_signature.h"
#include "runtime/plan.h"
#include "runtime/state.h"
#include "smt/ground.h"
#include "wp/gcl.h"

namespace tampc::runtime {

class StepRecorder {
 public:
  StepRecorder(const ActionSignatures& actions, const State& state, const smt::WorldView& view);

  // Appends the steps of `call`, executed from `before` to `after`, to `plan`.
  void record(const wp::gcl::Call& call, const smt::StateView& before, const State& after, smt::GroundQuery& q,
              Plan& plan) const;

 private:
  ArgValue argValue(const smt::Value& value, const ActionSignature& action, const ActionParam& param) const;

  const ActionSignatures& actions_;
  const smt::WorldView& view_;
  std::optional<std::size_t> robot_, loc_;
};

// Whether a call's body assigns anything (an Assign or ForallUpdate, also inside an `if`).
bool assignsAnything(const wp::gcl::Block& block);

}  // namespace tampc::runtime
