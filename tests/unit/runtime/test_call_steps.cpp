// Plan steps for every action call (src/runtime/step_recorder.h, plan.h): the planner's steps for
// user actions, the stdlib's readable forms recognised by name and signature, the final check's
// hook for plans it cannot replay yet (final_check.h), and `--max-length` as the binding of
// `max_length` (planner_setup.h).
#include <doctest/doctest.h>

#include <sstream>

#include "frontend/frontend.h"
#include "runtime/replay.h"
#include "runtime/plan_writer.h"
#include "runtime/planner_setup.h"
#include "runtime/stdlib_symbols.h"
#include "world/loader.h"

using namespace tampc;
using runtime::ArgValue;
using runtime::CallStep;
using runtime::Plan;
using runtime::Step;

namespace {

const std::string kRoot = TAMPC_SOURCE_ROOT;
const std::string kDomain = kRoot + "/examples/thesis/Domen_SAT_primer_iz_rada.txt";
const std::string kScene = kRoot + "/examples/thesis/Scena_SAT_primer_iz_rada.txt";

// An outline (a file under the source root, or text that is checked after stdlib/tamp.tp unless
// `withStdlib` is false), prepared on the thesis's worked example and, when that succeeds, planned.
struct Planned {
  frontend::SourceManager sources;
  std::ostringstream err;
  frontend::Diagnostics diags{sources, err};
  frontend::ast::Unit unit;
  std::optional<world::World> world;
  frontend::ast::Decl* decl = nullptr;
  std::optional<runtime::PreparedOutline> prepared;
  runtime::PlanOutcome outcome;

  Planned(const std::string& outline, runtime::PlanRequest request, bool fromFile = false, bool withStdlib = true) {
    if (fromFile) {
      auto loaded = frontend::loadUnit(kRoot + "/" + outline, sources, diags, {{}, kRoot});
      REQUIRE(loaded);
      unit = std::move(*loaded);
    } else {
      if (withStdlib) {
        auto stdlib = frontend::readSource(kRoot + "/stdlib/tamp.tp", sources, diags);
        REQUIRE(stdlib);
        unit.modules.push_back(frontend::parseModule(*stdlib, sources, diags));
      }
      unit.modules.push_back(frontend::parseModule(sources.add("test.tp", outline), sources, diags));
      frontend::checkUnit(unit, diags);
    }
    REQUIRE_MESSAGE(!diags.hasErrors(), err.str());
    world = world::loadWorld(world::WorldFiles{kDomain, kScene}, sources, diags);
    REQUIRE(world);
    decl = runtime::findOutline(unit, diags);
    REQUIRE(decl);
    prepared = runtime::prepareOutline(unit, *decl, *world, request, diags);
    diags.flush();
    if (prepared)
      outcome = runtime::planIncremental(prepared->program, *prepared->view, prepared->initial, prepared->bindings,
                                         {}, sources);
  }

  const Plan& plan() const { return outcome.plan; }
  std::vector<const CallStep*> calls() const {
    std::vector<const CallStep*> out;
    for (const auto& s : outcome.plan.steps)
      if (const auto* c = std::get_if<CallStep>(&s.action)) out.push_back(c);
    return out;
  }
  ArgValue entity(world::EntityKind kind, const std::string& name) const {
    ArgValue v;
    v.kind = ArgValue::Kind::Entity;
    v.entity = kind;
    if (kind == world::EntityKind::Object) v.number = world->scene->findObject(name)->index;
    else v.number = world->domain.findName(name)->index;
    return v;
  }
};

runtime::PlanRequest maxLength(std::int64_t n) {
  runtime::PlanRequest r;
  r.maxLength = n;
  return r;
}

template <typename T>
std::size_t count(const Plan& plan) {
  return std::count_if(plan.steps.begin(), plan.steps.end(),
                       [](const Step& s) { return std::holds_alternative<T>(s.action); });
}

}  // namespace

TEST_CASE("a user action between two loops is one call step, in its place; findPlace gives none") {
  Planned p("tests/golden/plan/wash_between.tp", maxLength(300), true);
  REQUIRE(p.outcome.kind == runtime::PlanOutcome::Kind::Found);
  auto calls = p.calls();
  REQUIRE(calls.size() == 1);
  CHECK(calls[0]->action == "wash");
  REQUIRE(calls[0]->args.size() == 1);
  CHECK(calls[0]->args[0] == runtime::CallArg{"m", p.entity(world::EntityKind::Region, "masina_za_obradu")});
  // Five objects in, wash, five objects out: the call stands after the fifth place.
  const auto& steps = p.plan().steps;
  auto at = std::find_if(steps.begin(), steps.end(), [](const Step& s) { return std::holds_alternative<CallStep>(s.action); });
  CHECK(std::count_if(steps.begin(), at, [](const Step& s) { return std::holds_alternative<runtime::PlaceStep>(s.action); }) == 5);
  CHECK(count<runtime::PickupStep>(p.plan()) == 10);
  CHECK(count<runtime::PlaceStep>(p.plan()) == 10);
  CHECK(count<runtime::RunStep>(p.plan()) == 0);
  std::string text = runtime::writePlanText(p.plan(), *p.world);
  CHECK(text.find(". wash    m = masina_za_obradu\n") != std::string::npos);
  CHECK(text.find(" 10 pickups, 10 places, 0 runs, 1 call), total length ") != std::string::npos);
  std::string json = runtime::writePlanJson(p.plan(), *p.world);
  CHECK(json.find("    {\"action\": \"wash\", \"args\": {\"m\": \"masina_za_obradu\"}},\n") != std::string::npos);
}

TEST_CASE("a plan with call steps is checked by the outline-aware replay, which the physical checker cannot do") {
  Planned p("tests/golden/plan/wash_between.tp", maxLength(300), true);
  REQUIRE(p.outcome.kind == runtime::PlanOutcome::Kind::Found);
  runtime::OutlineReport report = runtime::checkOutlinePlan(p.plan(), p.unit, *p.decl, *p.world,
                                                            runtime::checkParams(p.prepared->bindings), p.sources);
  CHECK(report.valid());
  // The physical checker alone reports the call as unsupported instead of accepting it.
  CHECK(!runtime::checkPlan(p.plan(), *p.world, runtime::checkOptionsFor(*p.prepared)).valid());
}

TEST_CASE("a user action that drives along a Path hole: a move along the hole, then the call with ?p") {
  Planned p("tests/golden/plan/drive_path_hole.tp", maxLength(300), true);
  REQUIRE(p.outcome.kind == runtime::PlanOutcome::Kind::Found);
  const auto& steps = p.plan().steps;
  REQUIRE(steps.size() == 2);
  const auto* move = std::get_if<runtime::MoveStep>(&steps[0].action);
  const auto* call = std::get_if<CallStep>(&steps[1].action);
  REQUIRE(move);
  REQUIRE(call);
  CHECK(call->action == "go");
  REQUIRE(call->args.size() == 2);
  CHECK(call->args[0].param == "b");
  CHECK(call->args[0].value == p.entity(world::EntityKind::Base, "b1"));  // skladiste's only base
  CHECK(call->args[1].param == "?p");
  CHECK(call->args[1].value.kind == ArgValue::Kind::Route);
  CHECK(call->args[1].value.route == move->route);
  CHECK(move->length == 1);
  CHECK(runtime::writePlanText(p.plan(), *p.world).find("\n  2. go      b = b1, ?p = b0 -> b1\n") != std::string::npos);
}

TEST_CASE("a user action that sets `processed` for some objects is a call, not a `run`") {
  // The issue's `gentle`: it used to be printed and replayed as `run m`, which processes all.
  Planned p(R"(
action gentle(m: Region) { forall o: Object. in(loc(o), m) && size(o) < 5 ==> processed(o) := true; }
outline o(machine: Region) { gentle(machine); }
)",
            {});
  REQUIRE(p.outcome.kind == runtime::PlanOutcome::Kind::Found);
  REQUIRE(p.plan().steps.size() == 1);
  const auto* call = std::get_if<CallStep>(&p.plan().steps[0].action);
  REQUIRE(call);
  CHECK(call->action == "gentle");
  CHECK(count<runtime::RunStep>(p.plan()) == 0);
}

TEST_CASE("arguments of every kind, in parameter order; an action that assigns nothing gives no step") {
  Planned p(R"(
state note: Int;
action mark(n: Int, on: Bool, o: Object, from: Slot?, r: Region, out ?p: Path) requires ?p == route(robot, robot) { note := n; }
action look(o: Object) requires loc(o) != none { }
outline o(machine: Region) { look(?x); mark(7, true, ?x, loc(?x), machine, ?p) where size(?x) == 6; }
)",
            {});
  REQUIRE(p.outcome.kind == runtime::PlanOutcome::Kind::Found);
  REQUIRE(p.plan().steps.size() == 1);
  const auto* call = std::get_if<CallStep>(&p.plan().steps[0].action);
  REQUIRE(call);
  REQUIRE(call->args.size() == 6);
  std::vector<std::string> keys;
  for (const auto& a : call->args) keys.push_back(a.param);
  CHECK(keys == std::vector<std::string>{"n", "on", "o", "from", "r", "?p"});
  CHECK(call->args[0].value.kind == ArgValue::Kind::Int);
  CHECK(call->args[0].value.number == 7);
  CHECK(call->args[1].value.kind == ArgValue::Kind::Bool);
  CHECK(call->args[1].value.number == 1);
  CHECK(call->args[2].value == p.entity(world::EntityKind::Object, "o0"));  // the object of size 6
  CHECK(call->args[3].value == p.entity(world::EntityKind::Slot, "s6"));
  CHECK(call->args[4].value == p.entity(world::EntityKind::Region, "masina_za_obradu"));
  CHECK(call->args[5].value.kind == ArgValue::Kind::Route);
  CHECK(call->args[5].value.route.size() == 1);  // the empty route: the robot stays
  CHECK(runtime::writePlanText(p.plan(), *p.world).find(
            "\n  1. mark    n = 7, on = true, o = o0, from = s6, r = masina_za_obradu, ?p = b0\n") != std::string::npos);
}

TEST_CASE("a library that redefines the stdlib's actions with the same signatures keeps the readable steps") {
  // A battery variant: pickup, place and run spend charge. Names and sorts are the stdlib's.
  Planned p(R"(
state robot: Base;
state holding: Object?;
state loc: Object -> Slot?;
state processed: Object -> Bool;
state traveled: Int;
state used: Int;
action pickup(obj: Object, out ?route: Path)
  requires holding == none && loc(obj) != none && ?route == route(robot, base(loc(obj)))
{ traveled := traveled + length(?route); robot := base(loc(obj)); holding := obj; loc(obj) := none; used := used + 1; }
action place(obj: Object, at: Slot, out ?route: Path)
  requires holding == obj && ?route == route(robot, base(at))
{ traveled := traveled + length(?route); robot := base(at); holding := none; loc(obj) := at; used := used + 1; }
action run(m: Region) { forall o: Object. in(loc(o), m) ==> processed(o) := true; used := used + 1; }
outline o(machine: Region, storage: Region) {
  require always used <= 3;
  pickup(?x, ?p1) where in(loc(?x), storage) == false;
  place(?x, ?s, ?p2) where in(?s, machine) && (forall o: Object. loc(o) != ?s);
  run(machine);
}
)",
            {}, false, false);
  REQUIRE(p.outcome.kind == runtime::PlanOutcome::Kind::Found);
  CHECK(p.calls().empty());
  CHECK(count<runtime::PickupStep>(p.plan()) == 1);
  CHECK(count<runtime::PlaceStep>(p.plan()) == 1);
  CHECK(count<runtime::RunStep>(p.plan()) == 1);
  CHECK(count<runtime::MoveStep>(p.plan()) >= 1);
}

TEST_CASE("the stdlib's actions are recognised by name and sorts, not by parameter names") {
  using frontend::ast::BaseSort;
  using frontend::ast::Sort;
  using runtime::ActionSignature;
  auto sig = [](std::string name, std::vector<runtime::ActionParam> params) { return ActionSignature{name, params}; };
  Sort region{BaseSort::Region, false}, object{BaseSort::Object, false}, path{BaseSort::Path, false};
  CHECK(runtime::stdlibAction(sig("run", {{"where", region, false}})) == runtime::StdlibAction::Run);
  CHECK(!runtime::stdlibAction(sig("run", {{"m", region, false}, {"fast", {BaseSort::Bool, false}, false}})));
  CHECK(!runtime::stdlibAction(sig("run", {{"m", {BaseSort::Region, true}, false}})));
  CHECK(!runtime::stdlibAction(sig("wash", {{"m", region, false}})));
  CHECK(runtime::stdlibAction(sig("pickup", {{"x", object, false}, {"r", path, true}})) == runtime::StdlibAction::Pickup);
  CHECK(!runtime::stdlibAction(sig("pickup", {{"x", object, false}, {"r", path, false}})));
  CHECK(runtime::stdlibAction(sig("place", {{"o", object, false}, {"s", {BaseSort::Slot, false}, false}, {"p", path, true}})) ==
        runtime::StdlibAction::Place);
}

TEST_CASE("--max-length binds `max_length`; without that parameter it is E0502, with --bind of it E0601") {
  {
    Planned p("outlines/kitchen.tp", maxLength(40), true);
    CHECK(!p.prepared);
    CHECK(p.err.str().find("outline `kitchen` has no parameter `max_length` to bind") != std::string::npos);
    CHECK(p.err.str().find("[E0502]") != std::string::npos);
  }
  {
    runtime::PlanRequest r = maxLength(40);
    r.binds = {"max_length=100"};
    Planned p("outlines/thesis.tp", r, true);
    CHECK(!p.prepared);
    CHECK(p.err.str() ==
          "tampc: error: `--bind max_length=100` and `--max-length 40` both bind `max_length`; give it one value [E0601]\n");
  }
  {
    runtime::PlanRequest r;
    r.binds = {"machine=masina_za_obradu", "machine=skladiste", "max_length=300"};
    Planned p("outlines/thesis.tp", r, true);
    CHECK(!p.prepared);
    CHECK(p.err.str().find("`--bind machine=masina_za_obradu` and `--bind machine=skladiste` both bind `machine`") !=
          std::string::npos);
  }
  {
    runtime::PlanRequest r;
    r.binds = {"max_length=300"};
    Planned p("outlines/thesis.tp", r, true);
    REQUIRE(p.prepared);
    CHECK(p.prepared->bindings.at("max_length") == smt::Value::integer(300));
  }
}

TEST_CASE("the checker's bound is the outline's own comparison, the tightest of several") {
  auto bound = [](const std::string& requirements) {
    Planned p("outline o(max_length: Int) {\n" + requirements + "\n}\n", maxLength(40));
    REQUIRE(p.prepared);
    auto options = runtime::checkOptionsFor(*p.prepared);
    REQUIRE(options.maxLength);
    return std::pair{*options.maxLength, options.strict};
  };
  CHECK(bound("require always traveled <= max_length;") == std::pair<std::int64_t, bool>{40, false});
  CHECK(bound("require always traveled < max_length;") == std::pair<std::int64_t, bool>{40, true});
  CHECK(bound("require always max_length >= traveled;") == std::pair<std::int64_t, bool>{40, false});
  CHECK(bound("require always max_length > traveled;") == std::pair<std::int64_t, bool>{40, true});
  CHECK(bound("require always traveled <= max_length;\nrequire always traveled < max_length;") ==
        std::pair<std::int64_t, bool>{40, true});
  CHECK(bound("require always traveled < 50 && traveled <= max_length;") == std::pair<std::int64_t, bool>{40, false});
}
