// Property test of the outline-aware checker (runtime/replay.h) against the world-rule checker
// (runtime/checker.h): on random small worlds (random_worlds.h) and plans made only of the
// stdlib's steps, replaying outlines/pack_process_store.tp's own actions and requirements
// accepts exactly the plans that the physical rules, the thesis goal and the bound
// `traveled <= max_length` accept. The two share the move and length rules and nothing else:
// pickup, place and run are judged by the stdlib's `requires` and effects on one side and by
// checker.cpp's hand-written rules on the other.
//
// The plans are the planner's (when there is one) and random ones, both mutated. Each call
// comes with the move it drives along (a shortest route, possibly from the wrong base or with a
// wrong length), so that no plan has a move without its call: such a move is a `call`
// violation only for the outline-aware check, by design. Runs are of the machine only, since
// the thesis goal asks for a run of the machine where the outline asks for `processed`.
#include <doctest/doctest.h>

#include "random_worlds.h"

#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "frontend/frontend.h"
#include "runtime/checker.h"
#include "runtime/planner_setup.h"
#include "runtime/replay.h"
#include "world/loader.h"
#include "world/routes.h"

using namespace tampc;

namespace {

using testing::generate;
using testing::RandomWorld;
using testing::Rng;

// A call with the move before it (none: the robot does not drive).
struct Unit {
  std::optional<runtime::MoveStep> move;
  runtime::Step call;
};

class PlanMaker {
 public:
  PlanMaker(const world::World& world, Rng& rng)
      : world_(world), routes_(world::Routes::compute(world.domain)), rng_(rng) {}

  std::vector<Unit> units(const runtime::Plan& plan) const {
    std::vector<Unit> out;
    std::optional<runtime::MoveStep> move;
    for (const auto& step : plan.steps) {
      if (const auto* m = std::get_if<runtime::MoveStep>(&step.action)) move = *m;
      else out.push_back({std::exchange(move, std::nullopt), step});
    }
    return out;
  }

  runtime::Plan plan(const std::vector<Unit>& units) const {
    runtime::Plan plan;
    for (const auto& u : units) {
      if (u.move) plan.steps.push_back({*u.move});
      plan.steps.push_back(u.call);
    }
    return plan;
  }

  // A random call; the robot drives from `from` (mostly where it stands) to the slot's base.
  Unit randomUnit(world::BaseId& robot) {
    const auto& d = world_.domain;
    std::uint32_t objects = static_cast<std::uint32_t>(world_.scene->objects().size());
    world::ObjectId object{static_cast<std::uint32_t>(rng_.range(0, static_cast<int>(objects) - 1))};
    world::SlotId slot{static_cast<std::uint32_t>(rng_.range(0, static_cast<int>(d.slots().size()) - 1))};
    int kind = rng_.range(0, 9);
    if (kind == 0) return {std::nullopt, {runtime::RunStep{*d.findRegion("machine")}}};
    runtime::Step call = kind <= 4 ? runtime::Step{runtime::PickupStep{object, slot}}
                                   : runtime::Step{runtime::PlaceStep{object, slot}};
    Unit u{move(robot, d.slot(slot).base), call};
    if (u.move) robot = u.move->route.back();
    return u;
  }

  std::optional<runtime::MoveStep> move(world::BaseId from, world::BaseId to) {
    if (rng_.chance(10)) from = world::BaseId{static_cast<std::uint32_t>(rng_.range(0, static_cast<int>(world_.domain.bases().size()) - 1))};
    if (from == to) return std::nullopt;
    auto route = routes_.route(from, to);
    if (!route) return std::nullopt;
    runtime::MoveStep m{route->bases, route->length};
    if (rng_.chance(5)) m.length += rng_.chance(50) ? 1 : -1;
    return m;
  }

  void mutate(std::vector<Unit>& units) {
    if (units.empty()) return;
    std::size_t i = static_cast<std::size_t>(rng_.range(0, static_cast<int>(units.size()) - 1));
    std::size_t j = static_cast<std::size_t>(rng_.range(0, static_cast<int>(units.size()) - 1));
    switch (rng_.range(0, 4)) {
      case 0: units.erase(units.begin() + static_cast<std::ptrdiff_t>(i)); break;
      case 1: std::swap(units[i], units[j]); break;
      case 2: units.insert(units.begin() + static_cast<std::ptrdiff_t>(i), units[j]); break;
      case 3:
        if (units[i].move) units[i].move->length += 1;
        break;
      case 4: {
        world::SlotId slot{static_cast<std::uint32_t>(rng_.range(0, static_cast<int>(world_.domain.slots().size()) - 1))};
        if (auto* p = std::get_if<runtime::PickupStep>(&units[i].call.action)) p->slot = slot;
        if (auto* p = std::get_if<runtime::PlaceStep>(&units[i].call.action)) p->slot = slot;
        break;
      }
    }
  }

 private:
  const world::World& world_;
  world::Routes routes_;
  Rng& rng_;
};

TEST_CASE("the outline-aware check of pack_process_store agrees with the world rules and the thesis goal") {
  const std::string root = TAMPC_SOURCE_ROOT;
  frontend::SourceManager sources;
  std::ostringstream err;
  frontend::Diagnostics diags(sources, err);
  auto unit = frontend::loadUnit(root + "/outlines/pack_process_store.tp", sources, diags, {{}, root});
  REQUIRE(unit);
  frontend::ast::Decl* outline = runtime::findOutline(*unit, diags);
  REQUIRE(outline);

  Rng rng(20261217);
  int accepted = 0, rejected = 0;
  for (int i = 0; i < 120; ++i) {
    RandomWorld w = generate(rng);
    frontend::FileId file = sources.add("random" + std::to_string(i) + ".tp", w.text);
    auto world = world::loadWorld(file, file, sources, diags);
    REQUIRE_MESSAGE(world, err.str());
    runtime::PlanRequest request;
    request.maxLength = w.maxLength;
    auto prepared = runtime::prepareOutline(*unit, *outline, *world, request, diags);
    REQUIRE_MESSAGE(prepared, err.str());
    runtime::PlanOptions options;
    options.timeoutSeconds = 20;
    auto outcome = runtime::planIncremental(prepared->program, *prepared->view, prepared->initial, prepared->bindings,
                                            options, sources);
    runtime::OutlineParams params = runtime::checkParams(prepared->bindings);
    runtime::CheckOptions physical;
    physical.maxLength = w.maxLength;
    physical.strict = false;  // pack_process_store says `traveled <= max_length`
    physical.goal = runtime::processedAndStored(*world, *world->domain.findRegion("machine"),
                                                *world->domain.findRegion("storage"));

    PlanMaker maker(*world, rng);
    std::vector<std::vector<Unit>> plans;
    if (outcome.kind == runtime::PlanOutcome::Kind::Found) plans.push_back(maker.units(outcome.plan));
    for (int k = 0; k < 3; ++k) {
      std::vector<Unit> units;
      world::BaseId robot = world->scene->robot();
      int length = rng.range(0, 10);
      for (int n = 0; n < length; ++n) units.push_back(maker.randomUnit(robot));
      plans.push_back(std::move(units));
    }
    std::size_t base = plans.size();
    for (std::size_t k = 0; k < base; ++k)
      for (int m = 0; m < 4; ++m) {
        plans.push_back(plans[k]);
        for (int n = rng.range(1, 2); n > 0; --n) maker.mutate(plans.back());
      }
    for (const auto& units : plans) {
      runtime::Plan plan = maker.plan(units);
      runtime::OutlineReport outlineReport = runtime::checkOutlinePlan(plan, *unit, *outline, *world, params, sources);
      runtime::CheckReport worldReport = runtime::checkPlan(plan, *world, physical);
      std::string a, b;
      for (const auto& v : outlineReport.violations) a += v.describe() + "\n";
      for (const auto& v : worldReport.violations) b += v.describe() + "\n";
      CAPTURE(i);
      CAPTURE(w.text);
      CAPTURE(a);
      CAPTURE(b);
      REQUIRE(outlineReport.valid() == worldReport.valid());
      if (worldReport.valid()) {
        CHECK(outlineReport.traveled == worldReport.final.traveled);
        ++accepted;
      } else {
        ++rejected;
      }
    }
  }
  // Both answers occur often enough for the agreement to mean something.
  CHECK(accepted >= 40);
  CHECK(rejected >= 200);
}

}  // namespace
