// The outline-aware checker (runtime/replay.h): hand-built plans on the checker's small world
// (test_checker_world.h), replayed against outlines written here. Each broken plan is caught by
// the rule it breaks, at its step, with a message that names the action, its source line and the
// requirement's text; a library that redefines `pickup` is replayed with its own effects.
#include <doctest/doctest.h>

#include <sstream>
#include <string>

#include "frontend/frontend.h"
#include "runtime/replay.h"
#include "test_checker_world.h"

namespace tampc::runtime {
namespace {

using test::checkerWorld;
using test::Steps;
using test::validPlan;

// A user domain over the stdlib: `wash` marks what stands in a region, if the hand is empty.
const char* const kWash = R"(state washed: Object -> Bool;
action wash(m: Region)
  requires holding == none
{
  forall o: Object. in(loc(o), m) ==> washed(o) := true;
}
outline w(machine: Region, storage: Region, max_length: Int) {
  require final forall o: Object. waiting0(o) ==> washed(o) && in(loc(o), storage);
  require always traveled <= max_length;
  wash(machine);
}
)";

// A stdlib variant: every pickup uses one charge; the outline allows two.
const char* const kBattery = R"(state robot: Base;
state holding: Object?;
state loc: Object -> Slot?;
state processed: Object -> Bool;
state traveled: Int;
state charges: Int;
predicate free(s: Slot) = forall o: Object. loc(o) != s;
predicate clear(s: Slot) = forall o: Object. !blocks(loc(o), s);
action pickup(o: Object, out ?p: Path)
  requires holding == none && loc(o) != none && clear(loc(o))
  requires ?p == route(robot, base(loc(o)))
{
  traveled := traveled + length(?p);
  robot := base(loc(o));
  holding, loc(o) := o, none;
  charges := charges + 1;
}
action place(o: Object, s: Slot, out ?p: Path)
  requires holding == o && free(s) && clear(s)
  requires ?p == route(robot, base(s))
{
  traveled := traveled + length(?p);
  robot := base(s);
  holding := none;
  loc(o) := s;
}
action run(m: Region) { forall o: Object. in(loc(o), m) ==> processed(o) := true; }
)";

const char* const kBatteryOutline = R"(outline b(machine: Region, storage: Region) {
  require final forall o: Object. waiting0(o) ==> processed(o) && in(loc(o), storage);
  require always charges <= 3;
  run(machine);
}
)";

struct Fixture {
  frontend::SourceManager sources;
  std::ostringstream err;
  frontend::Diagnostics diags{sources, err};
  frontend::ast::Unit unit;
  world::World world = checkerWorld();
  OutlineParams params;

  // `library` replaces the stdlib when given.
  explicit Fixture(const std::string& outline, const char* library = nullptr) {
    const std::string root = TAMPC_SOURCE_ROOT;
    if (library) {
      unit.modules.push_back(frontend::parseModule(sources.add("battery.tp", library), sources, diags));
    } else {
      auto stdlib = frontend::readSource(root + "/stdlib/tamp.tp", sources, diags);
      REQUIRE(stdlib);
      unit.modules.push_back(frontend::parseModule(*stdlib, sources, diags));
    }
    unit.modules.push_back(frontend::parseModule(sources.add("test.tp", outline), sources, diags));
    frontend::checkUnit(unit, diags);
    diags.flush();
    REQUIRE_MESSAGE(!diags.hasErrors(), err.str());
    params["machine"] = CheckValue::entity(CheckValue::BaseSort::Region, world.domain.findRegion("masina_za_obradu")->index);
    params["storage"] = CheckValue::entity(CheckValue::BaseSort::Region, world.domain.findRegion("skladiste")->index);
    params["max_length"] = CheckValue::integer(100);
  }

  const frontend::ast::Decl& outline() const {
    for (const auto& d : unit.root().decls)
      if (std::holds_alternative<frontend::ast::OutlineDecl>(d->node)) return *d;
    throw std::logic_error("no outline");
  }
  OutlineReport check(const Plan& plan) const {
    return checkOutlinePlan(plan, unit, outline(), world, params, sources);
  }
};

std::string describe(const OutlineReport& report) {
  std::string text;
  for (const auto& v : report.violations) text += std::string(ruleName(v.rule)) + " | " + v.describe() + "\n";
  return text;
}

Step call(const char* action, std::vector<CallArg> args) { return Step{CallStep{action, std::move(args)}}; }
CallArg region(const world::World& w, const char* param, const char* name) {
  ArgValue v{ArgValue::Kind::Entity, world::EntityKind::Region, w.domain.findRegion(name)->index, {}};
  return {param, v};
}

// validPlan with its `run` replaced by a call of `wash`.
Plan washPlan(const world::World& w) {
  Plan plan = validPlan(w);
  plan.steps[7] = call("wash", {region(w, "m", "masina_za_obradu")});
  return plan;
}

void expectOne(const OutlineReport& report, Rule rule, const std::string& message) {
  INFO(describe(report));
  REQUIRE(report.violations.size() == 1);
  CHECK(report.violations[0].rule == rule);
  CHECK(report.violations[0].describe() == message);
}

TEST_CASE("the stdlib plan and a user action's plan replay to their goals") {
  Fixture f(kWash);
  OutlineReport report = f.check(washPlan(f.world));
  INFO(describe(report));
  CHECK(report.valid());
  CHECK(report.traveled == 21);
}

TEST_CASE("a user action whose requires does not hold") {
  Fixture f(kWash);
  Plan plan = washPlan(f.world);
  // Washing while o2 is in the hand: after step 9 (pickup of o2) instead of step 8.
  std::swap(plan.steps[7], plan.steps[8]);
  OutlineReport report = f.check(plan);
  INFO(describe(report));
  REQUIRE(!report.violations.empty());
  CHECK(report.violations[0].rule == Rule::Requires);
  CHECK(report.violations[0].describe() ==
        "step 9: requires of `wash` (test.tp:3:3) does not hold in `wash(masina_za_obradu)`: `holding == none`");
}

TEST_CASE("a plan that claims a state the effects do not give fails at `require final`") {
  Fixture f(kWash);
  Plan plan = washPlan(f.world);
  plan.steps[7] = call("wash", {region(f.world, "m", "table")});  // nothing of the machine gets washed
  expectOne(f.check(plan), Rule::Goal,
            "final state: `require final` (test.tp:8:3) does not hold: "
            "`forall o: Object. waiting0(o) ==> washed(o) && in(loc(o), storage)`");
}

TEST_CASE("`require always` broken in the middle of the plan") {
  Fixture f(kWash);
  f.params["max_length"] = CheckValue::integer(12);
  OutlineReport report = f.check(washPlan(f.world));
  INFO(describe(report));
  // The total reaches 13 at step 10's move, so `place` of step 11 breaks it, and every call after.
  REQUIRE(report.violations.size() == 3);
  CHECK(report.violations[0].rule == Rule::Always);
  CHECK(report.violations[0].describe() ==
        "step 11: `require always` (test.tp:9:3) does not hold after `place(o2, s4, b1 -> b2)`: `traveled <= max_length`");
}

TEST_CASE("a call whose argument has the wrong sort, and a call of no action") {
  Fixture f(kWash);
  Plan plan = washPlan(f.world);
  ArgValue object{ArgValue::Kind::Entity, world::EntityKind::Object, 0, {}};
  plan.steps[7] = call("wash", {{"m", object}});
  OutlineReport report = f.check(plan);
  INFO(describe(report));
  REQUIRE(report.violations.size() == 2);  // the call, and the goal its effects would have given
  CHECK(report.violations[0].describe() == "step 8: argument `m` of `wash` is the object `o0`, but its sort is `Region`");
  CHECK(report.violations[0].rule == Rule::Call);
  CHECK(report.violations[1].rule == Rule::Goal);

  plan.steps[7] = call("dry", {region(f.world, "m", "masina_za_obradu")});
  report = f.check(plan);
  REQUIRE(report.violations.size() == 2);
  CHECK(report.violations[0].describe() == "step 8: a call of `dry`, but the outline declares no action `dry`");

  plan.steps[7] = call("wash", {});
  report = f.check(plan);
  REQUIRE(report.violations.size() == 2);
  CHECK(report.violations[0].describe() == "step 8: a call of `wash` with 0 arguments, but `wash` (test.tp:2:8) has 1 parameter");

  plan.steps[7] = call("wash", {region(f.world, "r", "masina_za_obradu")});
  report = f.check(plan);
  REQUIRE(report.violations.size() == 2);
  CHECK(report.violations[0].describe() == "step 8: argument 1 of `wash` is named `r`, but the parameter is `m`");
}

TEST_CASE("stdlib steps are calls of the outline's actions with their routes") {
  Fixture f(kWash);
  Steps s(f.world);
  SUBCASE("the pickup's slot is where the object stands") {
    Plan plan = washPlan(f.world);
    plan.steps[0] = s.pickup("o0", "s0");
    OutlineReport report = f.check(plan);
    INFO(describe(report));
    REQUIRE(!report.violations.empty());
    CHECK(report.violations[0].describe() == "step 1: pickup of o0 from s0, but o0 stands on s1");
  }
  SUBCASE("a route that is not the outline's shortest route is no Path value") {
    Plan plan = washPlan(f.world);
    plan.steps[1] = s.move({"b0", "b1", "b0", "b1"}, 9);
    OutlineReport report = f.check(plan);
    INFO(describe(report));
    REQUIRE(!report.violations.empty());
    CHECK(report.violations[0].rule == Rule::Call);
    CHECK(report.violations[0].describe() ==
          "step 3: the route `b0 -> b1 -> b0 -> b1` of `place` is not a value of sort `Path`, the outline's "
          "shortest routes: `route(b0, b1)` is `b0 -> b1`");
  }
  SUBCASE("a move no call drives along") {
    Plan plan = washPlan(f.world);
    plan.steps.insert(plan.steps.begin() + 7, s.move({"b1", "b2"}, 4));
    OutlineReport report = f.check(plan);
    INFO(describe(report));
    REQUIRE(!report.violations.empty());
    CHECK(report.violations[0].describe() == "step 9: the move of step 8 drives `b1 -> b2`, but no Path argument of `wash` is that route");
    plan.steps[8] = Step{RunStep{*f.world.domain.findRegion("masina_za_obradu")}};
    report = f.check(plan);
    REQUIRE(!report.violations.empty());
    CHECK(report.violations[0].describe() == "step 8: move along `b1 -> b2`, but the next step is not a call that drives along it");
  }
  SUBCASE("the physical rules still hold") {
    Plan plan = washPlan(f.world);
    plan.steps[1] = s.move({"b0", "b1"}, 4);
    expectOne(f.check(plan), Rule::Length, "step 2: move along `b0 -> b1` states length 4, but its paths add up to 3");
  }
}

TEST_CASE("a library's own pickup is replayed with its own effects") {
  Fixture f(kBatteryOutline, kBattery);
  Plan plan = validPlan(f.world);
  OutlineReport report = f.check(plan);
  INFO(describe(report));
  REQUIRE(report.violations.size() == 2);  // the fourth pickup uses a fourth charge, and it stays used
  CHECK(report.violations[1].rule == Rule::Always);
  CHECK(report.violations[0].describe() ==
        "step 13: `require always` (test.tp:3:3) does not hold after `pickup(o0, b2 -> b1)`: `charges <= 3`");
  plan.steps.resize(11);  // without the last pickup, the goal fails instead
  report = f.check(plan);
  REQUIRE(report.violations.size() == 1);
  CHECK(report.violations[0].rule == Rule::Goal);
}

}  // namespace
}  // namespace tampc::runtime
