// The plan checker: a valid plan passes, and one deliberately broken plan per rule is caught
// with the step number, the rule and a message that names the entities involved.
#include <doctest/doctest.h>

#include "runtime/checker.h"
#include "test_checker_world.h"

namespace tampc::runtime {
namespace {

using test::checkerWorld;
using test::Steps;
using test::validPlan;

CheckOptions thesisOptions(const world::World& world) {
  CheckOptions options;
  options.goal = processedAndStored(world, *world.domain.findRegion("masina_za_obradu"),
                                    *world.domain.findRegion("skladiste"));
  return options;
}

// The report's violations as "step: rule: message" lines, so a failure shows all of them.
std::string describe(const CheckReport& report) {
  std::string text;
  for (const auto& v : report.violations) text += std::string(ruleName(v.rule)) + " | " + v.describe() + "\n";
  return text;
}

// Replaces step `index` (0-based) of the valid plan and checks that exactly the expected
// violation comes out.
void expectOne(const world::World& world, Plan plan, Rule rule, std::size_t step, const std::string& message,
               const CheckOptions& options) {
  CheckReport report = checkPlan(plan, world, options);
  INFO(describe(report));
  REQUIRE(report.violations.size() == 1);
  CHECK(report.violations[0].rule == rule);
  CHECK(report.violations[0].step == step);
  CHECK(report.violations[0].describe() == message);
}

TEST_CASE("a valid plan replays to the goal") {
  auto world = checkerWorld();
  CheckReport report = checkPlan(validPlan(world), world, thesisOptions(world));
  INFO(describe(report));
  CHECK(report.valid());
  CHECK(report.final.traveled == 21);
  CHECK(report.final.robot == *world.domain.findBase("b2"));
  CHECK(!report.final.holding);
  CHECK(report.final.loc[0] == world.domain.findSlot("s6"));
  CHECK(report.final.loc[2] == world.domain.findSlot("s4"));
  CHECK(report.final.processed(world::ObjectId{0}));
  CHECK(!report.final.processed(world::ObjectId{1}));  // o1 was in the storage, not the machine
  CHECK(report.final.objectAt(*world.domain.findSlot("s5")) == world::ObjectId{1});
  CHECK(validPlan(world).totalLength() == 21);
}

TEST_CASE("rule move: the route starts where the robot stands") {
  auto world = checkerWorld();
  Steps s(world);
  Plan plan = validPlan(world);
  plan.steps[1] = s.move({"b2", "b1"}, 4);
  expectOne(world, plan, Rule::Move, 2, "step 2: move starting at b2, but the robot stands at b0",
            thesisOptions(world));
}

TEST_CASE("rule move: consecutive bases are joined by a path") {
  auto world = checkerWorld();
  Steps s(world);
  Plan plan = validPlan(world);
  plan.steps[9] = s.move({"b1", "b3", "b2"}, 4);
  CheckReport report = checkPlan(plan, world, thesisOptions(world));
  INFO(describe(report));
  REQUIRE(report.violations.size() == 2);
  CHECK(report.violations[0].describe() == "step 10: move from b1 to b3, but no path joins them");
  CHECK(report.violations[1].describe() == "step 10: move from b3 to b2, but no path joins them");
  CHECK(report.final.traveled == 21);  // the stated length stands in for the unknown one
}

TEST_CASE("rule move: a route names at least two bases") {
  auto world = checkerWorld();
  Steps s(world);
  Plan plan = validPlan(world);
  plan.steps.insert(plan.steps.begin(), s.move({"b0"}, 0));
  expectOne(world, plan, Rule::Move, 1,
            "step 1: move along the route `b0`, but a move needs at least two bases", thesisOptions(world));
}

TEST_CASE("rule move: a path requirement can forbid every path of a hop") {
  auto world = checkerWorld();
  CheckOptions options = thesisOptions(world);
  options.allowedPaths = world::avoidingAreas({*world.domain.findArea("food")});
  CheckReport report = checkPlan(validPlan(world), world, options);
  INFO(describe(report));
  // b0 -- b1 has an allowed parallel path of length 5, so those moves only misstate their length;
  // b1 -- b2 crosses food on its only path.
  std::size_t lengths = 0, forbidden = 0;
  for (const auto& v : report.violations) {
    if (v.rule == Rule::Length) ++lengths;
    if (v.rule == Rule::Move) {
      ++forbidden;
      CHECK(v.message.find("but every path joining them is forbidden by a path requirement") != std::string::npos);
    }
  }
  CHECK(lengths == 3);
  CHECK(forbidden == 3);
}

TEST_CASE("rule length: the stated length is the sum of the shortest joining paths") {
  auto world = checkerWorld();
  Steps s(world);
  Plan plan = validPlan(world);
  // b0 -- b1 has two paths (3 and 5); a move uses the shorter one.
  plan.steps[1] = s.move({"b0", "b1"}, 5);
  expectOne(world, plan, Rule::Length, 2, "step 2: move along `b0 -> b1` states length 5, but its paths add up to 3",
            thesisOptions(world));
  plan = validPlan(world);
  plan.steps[9] = s.move({"b1", "b0", "b1", "b2"}, 10);  // a real detour is allowed when stated right
  CheckReport report = checkPlan(plan, world, thesisOptions(world));
  INFO(describe(report));
  CHECK(report.valid());
  CHECK(report.final.traveled == 27);
}

TEST_CASE("rule pickup: the robot stands at the slot's base") {
  auto world = checkerWorld();
  Steps s(world);
  Plan plan = validPlan(world);
  plan.steps[3] = s.move({"b1", "b0", "b1"}, 6);  // a round trip that ends back at b1
  plan.steps.erase(plan.steps.begin() + 5);       // and no move before placing o2 in the machine
  // The pickup still takes o2 (the replay assumes its effect), so nothing later cascades.
  expectOne(world, plan, Rule::Pickup, 5,
            "step 5: pickup of o2 from s0, but the robot stands at b1 and s0 is reached from b0",
            thesisOptions(world));
}

TEST_CASE("rule pickup: the hand is empty") {
  auto world = checkerWorld();
  Steps s(world);
  Plan plan;
  plan.steps = {s.pickup("o0", "s1"), s.pickup("o2", "s0")};
  CheckReport report = checkPlan(plan, world, {});
  INFO(describe(report));
  REQUIRE(report.violations.size() == 1);
  CHECK(report.violations[0].describe() == "step 2: pickup of o2, but the robot already holds o0");
  CHECK(report.final.holding == world.scene->findObject("o0"));
  CHECK(report.final.loc[2] == world.domain.findSlot("s0"));  // o2 did not move

  plan.steps = {s.pickup("o0", "s1"), s.pickup("o0", "s1")};
  report = checkPlan(plan, world, {});
  REQUIRE(report.violations.size() == 1);
  CHECK(report.violations[0].describe() == "step 2: pickup of o0, but the robot already holds it");
}

TEST_CASE("rule pickup: the object stands on the named slot") {
  auto world = checkerWorld();
  Steps s(world);
  Plan plan;
  plan.steps = {s.pickup("o2", "s1")};
  CheckReport report = checkPlan(plan, world, {});
  INFO(describe(report));
  REQUIRE(report.violations.size() == 1);
  CHECK(report.violations[0].describe() == "step 1: pickup of o2 from s1, but o2 stands on s0");
  // The replay takes o2 from where it really stood, so later steps see it held.
  CHECK(report.final.holding == world.scene->findObject("o2"));
  CHECK(!report.final.loc[2]);
}

TEST_CASE("rule pickup: the slot is clear") {
  auto world = checkerWorld();
  Steps s(world);
  Plan plan = validPlan(world);
  // o2 on s0 first: o0 on s1 blocks s0.
  plan.steps[0] = s.pickup("o2", "s0");
  plan.steps[2] = s.place("o2", "s2");
  plan.steps[4] = s.pickup("o0", "s1");
  plan.steps[6] = s.place("o0", "s3");
  plan.steps[8] = s.pickup("o0", "s3");
  plan.steps[10] = s.place("o0", "s4");
  plan.steps[12] = s.pickup("o2", "s2");
  plan.steps[14] = s.place("o2", "s6");
  expectOne(world, plan, Rule::Pickup, 1, "step 1: pickup of o2 from s0, but s0 is blocked by o0 on s1",
            thesisOptions(world));
  // Taking o0 (on s2) out of the machine while o2 still stands on s3, which blocks s2.
  plan = validPlan(world);
  std::swap(plan.steps[8], plan.steps[12]);
  plan.steps[10] = s.place("o0", "s4");
  plan.steps[14] = s.place("o2", "s6");
  expectOne(world, plan, Rule::Pickup, 9, "step 9: pickup of o0 from s2, but s2 is blocked by o2 on s3",
            thesisOptions(world));
}

TEST_CASE("rule place: the robot holds the object") {
  auto world = checkerWorld();
  Steps s(world);
  Plan plan;
  plan.steps = {s.place("o0", "s0")};
  CheckReport report = checkPlan(plan, world, {});
  INFO(describe(report));
  // One step may break several rules at once; each is reported.
  REQUIRE(report.violations.size() == 3);
  CHECK(report.violations[0].describe() == "step 1: place of o0 on s0, but the robot holds nothing");
  CHECK(report.violations[1].describe() == "step 1: place of o0 on s0, but o2 already stands there");
  CHECK(report.violations[2].describe() == "step 1: place of o0 on s0, but s0 is blocked by o0 on s1");
  CHECK(report.final.loc[0] == world.domain.findSlot("s1"));

  plan.steps = {s.pickup("o0", "s1"), s.place("o2", "s1")};
  report = checkPlan(plan, world, {});
  REQUIRE(report.violations.size() == 1);
  CHECK(report.violations[0].describe() == "step 2: place of o2 on s1, but the robot holds o0");
}

TEST_CASE("rule place: the robot stands at the slot's base") {
  auto world = checkerWorld();
  Steps s(world);
  Plan plan = validPlan(world);
  // No move to the machine and back before placing o0 (steps 2 and 4 go).
  plan.steps.erase(plan.steps.begin() + 3);
  plan.steps.erase(plan.steps.begin() + 1);
  expectOne(world, plan, Rule::Place, 2, "step 2: place of o0 on s2, but the robot stands at b0 and s2 is reached from b1",
            thesisOptions(world));
}

TEST_CASE("rule place: the slot is free and clear") {
  auto world = checkerWorld();
  Steps s(world);
  Plan plan = validPlan(world);
  plan.steps[14] = s.place("o0", "s5");  // o1 stands there
  CheckReport report = checkPlan(plan, world, thesisOptions(world));
  INFO(describe(report));
  REQUIRE(report.violations.size() == 1);
  CHECK(report.violations[0].describe() == "step 15: place of o0 on s5, but o1 already stands there");
  // The replay puts o0 down anyway, so nothing cascades: both now share s5.
  CHECK(report.final.loc[0] == world.domain.findSlot("s5"));
  CHECK(report.final.loc[1] == world.domain.findSlot("s5"));

  plan = validPlan(world);
  std::swap(plan.steps[2], plan.steps[6]);  // o0 onto s3 first, then o2 onto s2 behind it
  plan.steps[2] = s.place("o0", "s3");
  plan.steps[6] = s.place("o2", "s2");
  report = checkPlan(plan, world, {});
  INFO(describe(report));
  REQUIRE(report.violations.size() >= 1);
  CHECK(report.violations[0].describe() == "step 7: place of o2 on s2, but s2 is blocked by o0 on s3");
}

TEST_CASE("rule bound: strict and non-strict comparison") {
  auto world = checkerWorld();
  CheckOptions options = thesisOptions(world);
  options.maxLength = 21;
  expectOne(world, validPlan(world), Rule::Bound, 14,
            "step 14: the total travel reaches 21, which is not below the bound 21", options);
  options.strict = false;
  CHECK(checkPlan(validPlan(world), world, options).valid());
  options.maxLength = 20;
  expectOne(world, validPlan(world), Rule::Bound, 14,
            "step 14: the total travel reaches 21, which is not within the bound 20", options);
  options.maxLength = 10;  // reported once, at the first move beyond it
  expectOne(world, validPlan(world), Rule::Bound, 10,
            "step 10: the total travel reaches 13, which is not within the bound 10", options);
}

TEST_CASE("rule bound: an overflowing total stops the replay") {
  auto world = checkerWorld();
  Steps s(world);
  Plan plan;
  // A path length near the int64 limit cannot come from a loaded world with these paths, so
  // build one whose paths are huge.
  world::World huge = world;
  world::Domain domain("huge", {});
  auto r = domain.addRegion({"r", std::nullopt, {}});
  auto a = domain.addBase({"a", r, std::nullopt, {}});
  auto b = domain.addBase({"b", r, std::nullopt, {}});
  domain.addPath({a, b, INT64_MAX / 2 + 1, {}, {}});
  huge.domain = std::move(domain);
  world::Scene scene("s", "huge", {});
  scene.setRobot(a, {});
  huge.scene = std::move(scene);
  MoveStep there{{a, b}, INT64_MAX / 2 + 1};
  MoveStep back{{b, a}, INT64_MAX / 2 + 1};
  plan.steps = {Step{there}, Step{back}, Step{there}};
  CheckOptions options;
  options.goal = [](const ReplayedState&) { return std::vector<std::string>{"never judged"}; };
  CheckReport report = checkPlan(plan, huge, options);
  INFO(describe(report));
  REQUIRE(report.violations.size() == 1);
  CHECK(report.violations[0].describe() == "step 2: the total travel overflows 64 bits");
  CHECK(plan.totalLength() == INT64_MAX);  // saturates
}

TEST_CASE("rule goal: the built-in goal and a caller's goal") {
  auto world = checkerWorld();
  Plan plan = validPlan(world);
  plan.steps.erase(plan.steps.begin() + 7);  // no run of the machine
  CheckReport report = checkPlan(plan, world, thesisOptions(world));
  INFO(describe(report));
  REQUIRE(report.violations.size() == 2);
  CHECK(report.violations[0].describe() == "final state: o0 was waiting, but no run of masina_za_obradu processed it");
  CHECK(report.violations[1].describe() == "final state: o2 was waiting, but no run of masina_za_obradu processed it");
  CHECK(report.violations[0].step == kFinalState);

  plan = validPlan(world);
  plan.steps.resize(11);  // o0 stays in the machine
  report = checkPlan(plan, world, thesisOptions(world));
  REQUIRE(report.violations.size() == 1);
  CHECK(report.violations[0].describe() == "final state: o0 stands on s2 in masina_za_obradu, not in skladiste");

  // Running the storage is not running the machine.
  Steps s(world);
  plan = validPlan(world);
  plan.steps[7] = s.run("skladiste");
  report = checkPlan(plan, world, thesisOptions(world));
  CHECK(report.violations.size() == 2);

  CheckOptions custom;
  custom.goal = [](const ReplayedState& state) {
    std::vector<std::string> failures;
    if (state.robot.index != 0) failures.push_back("leaves the robot away from b0");
    return failures;
  };
  report = checkPlan(validPlan(world), world, custom);
  REQUIRE(report.violations.size() == 1);
  CHECK(report.violations[0].describe() == "final state: leaves the robot away from b0");
  CHECK(report.violations[0].rule == Rule::Goal);
}

TEST_CASE("rule entity: ids the world does not have, and a world without a scene") {
  auto world = checkerWorld();
  Plan plan;
  plan.steps = {Step{PickupStep{world::ObjectId{9}, world::SlotId{0}}}, Step{MoveStep{{world::BaseId{7}}, 1}},
                Step{PlaceStep{world::ObjectId{0}, world::SlotId{70}}}, Step{RunStep{world::RegionId{5}}}};
  CheckReport report = checkPlan(plan, world, {});
  INFO(describe(report));
  REQUIRE(report.violations.size() == 4);
  for (const auto& v : report.violations) CHECK(v.rule == Rule::Entity);
  CHECK(report.violations[1].describe() == "step 2: move through base #7, which the domain does not have");

  world::World bare{world.domain, std::nullopt};
  report = checkPlan(validPlan(world), bare, {});
  REQUIRE(report.violations.size() == 1);
  CHECK(report.violations[0].rule == Rule::Entity);
}

TEST_CASE("a run processes exactly the objects standing in its region") {
  auto world = checkerWorld();
  Steps s(world);
  Plan plan;
  plan.steps = {s.pickup("o0", "s1"), s.run("table"), s.run("table"), s.run("skladiste")};
  CheckReport report = checkPlan(plan, world, {});
  CHECK(report.valid());
  CHECK(!report.final.processed(world::ObjectId{0}));  // held during the runs
  CHECK(report.final.processedIn[2] == std::vector<world::RegionId>{*world.domain.findRegion("table")});
  CHECK(report.final.processedIn[1] == std::vector<world::RegionId>{*world.domain.findRegion("skladiste")});
}

TEST_CASE("a held object at the start is in the robot's hand") {
  auto world = checkerWorld();
  world::Scene scene("held", "little", {});
  scene.setRobot(*world.domain.findBase("b1"), {});
  scene.addObject({"o0", std::nullopt, 1, true, {}, {}});
  world.scene = std::move(scene);
  Steps s(world);
  Plan plan;
  plan.steps = {s.place("o0", "s2"), s.run("masina_za_obradu"), s.pickup("o0", "s2"), s.move({"b1", "b2"}, 4),
                s.place("o0", "s4")};
  CheckReport report = checkPlan(plan, world, thesisOptions(world));
  INFO(describe(report));
  CHECK(report.valid());
}

}  // namespace
}  // namespace tampc::runtime
