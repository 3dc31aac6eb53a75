// `initial(f)` in the plan checker's goal evaluator (goal.h): it reads the scene's state, or the
// one `setInitial` gives, whatever the plan did since; the grounder reads the same values from
// the planner's State (state.h), whose `initial(f)` twins `held` ignores.
#include <doctest/doctest.h>

#include "runtime/checker.h"
#include "runtime/goal.h"
#include "test_checker_world.h"
#include "wp/initial.h"

using namespace tampc;
using runtime::GoalValue;
using wp::BaseSort;
using wp::Sort;
using wp::Term;

namespace {

// forall o: Object. loc(o) == initial(loc)(o)
Term everythingBack() {
  Sort object{BaseSort::Object, false}, slot{BaseSort::Slot, true};
  Term o = wp::var("o", object);
  return wp::forall({{"o", object}}, wp::eq(wp::app(wp::SymbolKind::State, "loc", {o}, slot),
                                            wp::app(wp::SymbolKind::State, wp::initialSymbol("loc"), {o}, slot)));
}

}  // namespace

TEST_CASE("the goal evaluator reads initial(loc) from the scene") {
  world::World world = runtime::test::checkerWorld();
  runtime::CheckOptions options;
  auto goal = runtime::outlineGoal(everythingBack(), {}, world, {});
  REQUIRE(goal.unsupported.empty());
  options.goal = goal.check;
  CHECK(runtime::checkPlan(runtime::Plan{}, world, options).valid());  // nothing moved
  auto report = runtime::checkPlan(runtime::test::validPlan(world), world, options);
  REQUIRE(report.violations.size() == 1);
  CHECK(report.violations[0].rule == runtime::Rule::Goal);
}

TEST_CASE("setInitial gives the state initial(f) reads; arguments are read in the current state") {
  world::World world = runtime::test::checkerWorld();
  runtime::GoalEvaluator evaluator(world, {});
  runtime::ReplayedState now = evaluator.initial();
  REQUIRE(!now.loc.empty());
  REQUIRE(now.loc[0]);
  // initial(robot) == robot holds at the start; after the robot moves it does not.
  Sort base{BaseSort::Base, false};
  Term same = wp::eq(wp::stateVar(wp::initialSymbol("robot"), base), wp::stateVar("robot", base));
  CHECK(evaluator.evaluate(same, now, {}).isTrue());
  runtime::ReplayedState moved = now;
  moved.robot = world::BaseId{now.robot.index == 0 ? 1u : 0u};
  CHECK_FALSE(evaluator.evaluate(same, moved, {}).isTrue());
  evaluator.setInitial(moved);
  CHECK(evaluator.evaluate(same, moved, {}).isTrue());
  // initial(loc)(holding): the argument is the object held now, its slot the initial one.
  Sort object{BaseSort::Object, true}, slot{BaseSort::Slot, true};
  runtime::ReplayedState holding = now;
  holding.holding = world::ObjectId{0};
  holding.loc[0].reset();
  Term where = wp::app(wp::SymbolKind::State, wp::initialSymbol("loc"), {wp::stateVar("holding", object)}, slot);
  evaluator.setInitial(now);
  CHECK(evaluator.evaluate(where, holding, {}) == GoalValue::entity(BaseSort::Slot, now.loc[0]->index));
}

TEST_CASE("initial(f) of state the checker does not replay cannot be judged") {
  Sort object{BaseSort::Object, false};
  Term o = wp::var("o", object);
  Term washed = wp::forall({{"o", object}}, wp::app(wp::SymbolKind::State, wp::initialSymbol("washed"), {o}, wp::boolSort()));
  auto problems = runtime::unjudgeable(washed, {});
  REQUIRE(problems.size() == 1);
  CHECK(problems[0] == "it reads state `initial(washed)`, which the checker does not replay");
}
