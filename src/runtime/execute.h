#pragma once
// Segment execution: the chosen values of a segment's holes applied to the concrete state, one
// command after another, with the plan steps of every call recorded (step_recorder.h).
//
// Expects: `q` a query over the state being executed on, with every hole of the block fixed to
// its model value. Guarantees: every assert of the block is evaluated again on the concrete
// state, so a disagreement between wp and execution is a std::logic_error at the step where it
// happens (an internal error, never a plan); the plan checker then replays the whole plan.
#include <set>
#include <string>

#include "runtime/plan.h"
#include "runtime/state.h"
#include "runtime/step_recorder.h"
#include "smt/ground.h"
#include "wp/gcl.h"

namespace tampc::runtime {

// The branches of outline `if`s an execution took.
using TakenBranches = std::set<const wp::gcl::Guarded*>;

// `taken`, when given, receives the branch of every outline `if` executed.
void execute(const wp::gcl::Block& block, State& state, smt::GroundQuery& q, Plan& plan, const StepRecorder& steps,
             TakenBranches* taken = nullptr);

// The holes whose values an execution of `block` that took `taken` read: every hole the block
// uses outside the branches it did not take. A branch is chosen by the choice holes alone (gcl.h),
// so two models that agree on these holes execute the same steps into the same state: the
// others are "don't care", and backtracking need not try their values one by one.
std::set<std::string> holesRead(const wp::gcl::Block& block, const TakenBranches& taken);

}  // namespace tampc::runtime
