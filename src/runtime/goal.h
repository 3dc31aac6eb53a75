#pragma once
// The plan checker's own evaluator of an outline's `require final` (part of the checker, see
// checker.h): the goal is a wp::Term, judged on the checker's replayed state with no help from
// src/smt, src/wp's passes or the planner, so a grounding bug cannot make a wrong plan look
// right. Only wp::Term, the data structure the outline's goal arrives in, is shared.
//
// Meaning (docs/language.md, and exactly what smt::GroundQuery::evaluate computes, which
// tests/unit/runtime/test_goal.cpp compares on random formulas): the values, comparisons,
// arithmetic, world functions and connectives of check_value.h, shared with the outline-aware
// replay (formulas are never undefined: a Bool function at `none` is false, and the
// connectives are classical); `ite` takes its `then` side when the condition is true;
//   - quantifiers range over the world's entities of their sort (Bool: false, true; Path: every
//     route of the outline's path filter), in declaration order with the last binder fastest;
//     the value is that of the first instance that decides it, else true (forall) / false;
//   - the state functions the checker replays are the stdlib's (stdlib/tamp.tp), by name and
//     signature: robot: Base, holding: Object?, loc: Object -> Slot?, processed: Object -> Bool,
//     traveled: Int;
//   - `initial(f)` (wp/initial.h) reads f in the initial state: by default the scene's, as the
//     replay starts it; `setInitial` gives another.
//
// Expects: a Bool term whose free variables are outline parameters given in `params`.
// Guarantees: a formula it cannot judge (a hole, a free variable without a value, a user
// function, a quantifier over Int, a state symbol the replay does not track, such as one the
// outline declares itself) is never evaluated: `outlineGoal` lists why, and the checker reports
// each reason as an `unsupported` violation instead of a guess.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "runtime/check_value.h"
#include "runtime/checker.h"
#include "wp/formula.h"
#include "world/routes.h"
#include "world/world.h"

namespace tampc::runtime {

// The checker's values (check_value.h), under the name the goal's callers know.
using GoalValue = CheckValue;

using GoalParams = std::map<std::string, GoalValue>;

// Why `formula` cannot be judged by the checker, one sentence part per problem (empty: it can).
std::vector<std::string> unjudgeable(const wp::Term& formula, const GoalParams& params);

// Evaluates closed formulas on replayed states of one world. `world` (with a scene) must outlive
// the evaluator; `allowedPaths` is the outline's path filter (empty: every path), so that Path
// values mean what they mean to the outline.
class GoalEvaluator {
 public:
  GoalEvaluator(const world::World& world, const world::EdgeFilter& allowedPaths);

  // The value of `formula`, which `unjudgeable` must have accepted.
  GoalValue evaluate(const wp::Term& formula, const ReplayedState& state, const GoalParams& params) const;
  // The state `initial(f)` reads (the scene's until this is called).
  void setInitial(ReplayedState initial) { initial_ = std::move(initial); }
  const ReplayedState& initial() const { return initial_; }

 private:
  struct Env;
  GoalValue eval(const wp::Term& t, Env& env) const;
  GoalValue quantifier(const wp::Term& t, Env& env) const;
  GoalValue stateRead(const wp::Term& t, const std::vector<GoalValue>& args, const ReplayedState& state) const;

  WorldFunctions world_;
  ReplayedState initial_;
};

// The checker's goal for an outline's `require final` `formula` with parameter values
// `params`: `check` says "does not satisfy `require final` ..." when it fails, and
// `unsupported` (when not empty) is why the checker cannot judge it at all.
struct OutlineGoal {
  GoalCheck check;
  std::vector<std::string> unsupported;
};
OutlineGoal outlineGoal(const wp::Term& formula, GoalParams params, const world::World& world,
                        const world::EdgeFilter& allowedPaths);

}  // namespace tampc::runtime
