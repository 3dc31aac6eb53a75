#pragma once
// Segment execution: the chosen values of a segment's holes applied to the concrete state, one
// command after another, with the plan steps of every call recorded (step_recorder.h).
//
// Expects: `q` a query over the state being executed on, with every hole of the block fixed to
// its model value. Guarantees: every assert of the block is evaluated again on the concrete
// state, so a disagreement between wp and execution is a std::logic_error at the step where it
// happens (an internal error, never a plan); the plan checker then replays the whole plan.
#include "runtime/plan.h"
#include "runtime/state.h"
#include "runtime/step_recorder.h"
#include "smt/ground.h"
#include "wp/gcl.h"

namespace tampc::runtime {

void execute(const wp::gcl::Block& block, State& state, smt::GroundQuery& q, Plan& plan, const StepRecorder& steps);

}  // namespace tampc::runtime
