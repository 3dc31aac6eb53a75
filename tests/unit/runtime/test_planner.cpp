// The incremental planner end to end on shipped outlines and worlds: plans pass the checker,
// the thesis totals come out, and outlines without a plan say why.
#include <doctest/doctest.h>

#include <sstream>

#include "frontend/frontend.h"
#include "test_rng.h"
#include "runtime/checker.h"
#include "runtime/planner_setup.h"
#include "world/loader.h"

using namespace tampc;

namespace {

struct Run {
  frontend::SourceManager sources;
  std::ostringstream err;
  frontend::Diagnostics diags{sources, err};
  std::optional<frontend::ast::Unit> unit;
  std::optional<world::World> world;
  std::optional<runtime::PreparedOutline> prepared;
  runtime::PlanOutcome outcome;

  Run(const std::string& outline, const std::string& domain, const std::string& scene, std::int64_t maxLength,
      const runtime::PlanOptions& options = {}) {
    std::string root = TAMPC_SOURCE_ROOT;
    unit = frontend::loadUnit(root + "/" + outline, sources, diags, {{}, root});
    REQUIRE(unit);
    world = world::loadWorld(world::WorldFiles{domain, scene}, sources, diags);
    REQUIRE(world);
    auto* decl = runtime::findOutline(*unit, diags);
    REQUIRE(decl);
    runtime::PlanRequest request;
    request.maxLength = maxLength;
    prepared = runtime::prepareOutline(*unit, *decl, *world, request, diags);
    REQUIRE(prepared);
    outcome = runtime::planIncremental(prepared->program, *prepared->view, prepared->initial, prepared->bindings,
                                       options, sources);
  }
};

const std::string kConfigs = std::string(TAMPC_SOURCE_ROOT) + "/examples/thesis/";

// A plan was found and the independent checker accepts it.
void requireCheckedPlan(const Run& run) {
  REQUIRE(run.outcome.kind == runtime::PlanOutcome::Kind::Found);
  auto report = runtime::checkPlan(run.outcome.plan, *run.world, runtime::checkOptionsFor(*run.prepared));
  CHECK(report.valid());
}

// No plan, and the reason names a requirement containing `text`.
void requireNoPlanNaming(const Run& run, const std::string& text) {
  REQUIRE(run.outcome.kind == runtime::PlanOutcome::Kind::NoPlan);
  CHECK(run.outcome.noPlan.requirement.find(text) != std::string::npos);
}

}  // namespace

TEST_CASE("thesis outline: the worked example and a Table 6.1 pair give the thesis totals") {
  for (auto [scene, total] : {std::pair{"Scena_SAT_5predmeta", 63}, std::pair{"Scena_SAT_20predmeta", 249}}) {
    Run run("outlines/thesis.tp", kConfigs + "Domen_SAT_10blokiranja.txt", kConfigs + scene + std::string(".txt"), 300);
    requireCheckedPlan(run);
    CHECK(run.outcome.plan.totalLength() == total);
  }
}

TEST_CASE("mutually blocking machine slots that are all needed: no plan, with the reason") {
  Run run("outlines/thesis.tp", kConfigs + "Domen_UNSAT_zbog_blokiranja_u_masini.txt", kConfigs + "Scena_UNSAT.txt", 300);
  REQUIRE(run.outcome.kind == runtime::PlanOutcome::Kind::NoPlan);
  CHECK(run.outcome.noPlan.source.valid());
  CHECK_FALSE(run.outcome.noPlan.requirement.empty());
}

TEST_CASE("a bound on work stops the search at a backtrack, by count and not by clock") {
  // The mutual-blocking case needs 7 backtracks, 15 queries and about 500 analysis checks.
  runtime::PlanOptions little;
  little.maxWork = 100;
  little.triesRestrictions = false;
  Run stopped("outlines/thesis.tp", kConfigs + "Domen_UNSAT_zbog_blokiranja_u_masini.txt",
              kConfigs + "Scena_UNSAT.txt", 300, little);
  REQUIRE(stopped.outcome.kind == runtime::PlanOutcome::Kind::Unknown);
  CHECK(stopped.outcome.noPlan.reason.find("gave up after 100 queries and checks") != std::string::npos);
  // The count is looked at after each backtrack, so the work done passes the bound by at most
  // one segment and its conflict analysis.
  CHECK(stopped.outcome.stats.backtracks >= 1);
  CHECK(stopped.outcome.stats.backtracks < 7);
  // The same bound twice stops at the same place: nothing depends on the machine's speed.
  Run again("outlines/thesis.tp", kConfigs + "Domen_UNSAT_zbog_blokiranja_u_masini.txt",
            kConfigs + "Scena_UNSAT.txt", 300, little);
  CHECK(again.outcome.stats.backtracks == stopped.outcome.stats.backtracks);
  CHECK(again.outcome.stats.checks == stopped.outcome.stats.checks);
}

TEST_CASE("the restriction re-plan of a no-plan does at most the first search's work and 100 more") {
  runtime::PlanOptions alone;
  alone.triesRestrictions = false;
  Run first("outlines/thesis.tp", kConfigs + "Domen_UNSAT_zbog_blokiranja_u_masini.txt", kConfigs + "Scena_UNSAT.txt",
            300, alone);
  REQUIRE(first.outcome.kind == runtime::PlanOutcome::Kind::NoPlan);
  Run both("outlines/thesis.tp", kConfigs + "Domen_UNSAT_zbog_blokiranja_u_masini.txt", kConfigs + "Scena_UNSAT.txt",
           300);
  REQUIRE(both.outcome.kind == runtime::PlanOutcome::Kind::NoPlan);
  // The re-plan finds the search failing at the same place, so the first answer stands.
  CHECK(both.outcome.noPlan.reason == first.outcome.noPlan.reason);
  CHECK(both.outcome.stats.queries == first.outcome.stats.queries);
}

TEST_CASE("pack_process_store: mutually blocking slots are fine when only one is needed") {
  // Physical rules only: the outline needs no heuristic to avoid the blocked pair as long as
  // enough other slots remain (the thesis example has 5 machine slots for 5 objects, two pairs
  // block each other one way; pack_process_store must still find a plan).
  Run run("outlines/pack_process_store.tp", kConfigs + "Domen_SAT_primer_iz_rada.txt",
          kConfigs + "Scena_SAT_primer_iz_rada.txt", 300);
  requireCheckedPlan(run);
}

TEST_CASE("pack_process_store on 20 objects and blocking machine slots: the slot order avoids every conflict") {
  // No slot rule: a slot hole tries first the slots that block no free slot, so packing never
  // strands an object behind another. In entity order the search met a conflict per set of
  // occupied machine slots and timed out; with the order it needs no backtrack at all.
  runtime::PlanOptions noBacktracks;
  noBacktracks.maxBacktracks = 0;
  for (const char* domain : {"Domen_SAT_10blokiranja", "Domen_SAT_30blokiranja", "Domen_UNSAT_19mesta"}) {
    Run run("outlines/pack_process_store.tp", kConfigs + domain + ".txt", kConfigs + "Scena_SAT_20predmeta.txt", 300,
            noBacktracks);
    requireCheckedPlan(run);
  }
}

TEST_CASE("an isolated storage is no plan without search, naming the route requirement") {
  // Packing succeeds; the first storing iteration is the first conflict, and it fails for every
  // state the robot can reach (the storage's base lies outside its part of the graph), so the
  // search ends there instead of re-packing 20 objects.
  Run run("outlines/thesis.tp", kConfigs + "Domen_UNSAT_nema_putanje_do_skladista.txt",
          kConfigs + "Scena_SAT_20predmeta.txt", 300);
  requireNoPlanNaming(run, "route(");
  // Proved per element on every state: the iteration that takes the first object fails.
  CHECK_FALSE(run.outcome.noPlan.iteration);
  CHECK(run.outcome.noPlan.reason.find("that takes o") != std::string::npos);
  CHECK(run.outcome.stats.backtracks == 0);
}

TEST_CASE("a bound that the paths exceed: no plan, naming the bound") {
  Run run("outlines/thesis.tp", kConfigs + "Domen_UNSAT_zbog_preduge_putanje.txt", kConfigs + "Scena_UNSAT.txt", 100);
  REQUIRE(run.outcome.kind == runtime::PlanOutcome::Kind::NoPlan);
  CHECK(run.outcome.noPlan.requirement == "traveled < max_length");
}

// Not in the sanitizer build, where this one search took 100 s (the analysis's three-valued
// evaluation at -O1 with UBSan); the same code runs there in the mutual-blocking cases above.
TEST_CASE("a bound every order exceeds: the storing orders are one conflict, not one each" *
          doctest::skip(testing::kScaledDown)) {
  // thesis.tp fixes the packing order and every slot of a region sits at one base, so every plan
  // of the worked example travels 49 and none is below 49. The storing loop's conflicts are
  // nogoods over the remaining objects as a set (`forall x. #remaining(x) ==> ...`), so the
  // search fails once per iteration instead of once per order of storing the five objects
  // (2824 backtracks with per-object nogoods).
  // The bound on the least travel would end this search before it starts, so it is off here.
  // The restriction re-plan is not what this case is about: without it the search alone runs
  // (under the sanitizers a re-plan of the same size took minutes).
  runtime::PlanOptions searchAlone;
  searchAlone.boundTravel = false;
  searchAlone.triesRestrictions = false;
  Run run("outlines/thesis.tp", kConfigs + "Domen_SAT_primer_iz_rada.txt", kConfigs + "Scena_SAT_primer_iz_rada.txt", 49,
          searchAlone);
  REQUIRE(run.outcome.kind == runtime::PlanOutcome::Kind::NoPlan);
  CHECK(run.outcome.noPlan.requirement == "traveled < max_length");
  CHECK(run.outcome.stats.backtracks <= 12);
}

TEST_CASE("the least travel of every plan: 20 objects under 100 is no plan without search") {
  // Each object's packing and storing trips cost at least their cheapest choice, the first under
  // the size rule (the largest object, o16, waits at b2); their sum (249, the optimum)
  // breaks `traveled < max_length` at the end of any plan, whatever the order. The search alone
  // took about two minutes here (and timed out on Domen_UNSAT_19mesta).
  for (const char* domain : {"Domen_SAT_2blokiranja", "Domen_UNSAT_19mesta"}) {
    Run run("outlines/thesis.tp", kConfigs + domain + ".txt", kConfigs + "Scena_SAT_20predmeta.txt", 100);
    requireNoPlanNaming(run, "traveled < max_length");
    CHECK(run.outcome.noPlan.reason.find("at least 249") != std::string::npos);
    CHECK(run.outcome.stats.backtracks == 0);
  }
}

TEST_CASE("the least travel guides the search: a tight bound is met without trying every order") {
  // Under 54 the worked example has plans (49), but most orders of packing are too long only
  // together with the storing. From the first conflict on, every segment must leave room for
  // the least travel still to come, so a too long order fails where it is chosen (about 10
  // backtracks), not at the end of the storing loop (thousands, 5 s).
  Run run("outlines/pack_process_store.tp", kConfigs + "Domen_SAT_primer_iz_rada.txt",
          kConfigs + "Scena_SAT_primer_iz_rada.txt", 54);
  requireCheckedPlan(run);
  CHECK(run.outcome.plan.totalLength() <= 54);
  CHECK(run.outcome.stats.backtracks <= 20);
}

TEST_CASE("the least travel is a lower bound, not more: one above it, a plan of exactly that length") {
  // On 10 objects the bound is 125, the thesis's own total (Table 6.1): under the strict `<`,
  // 125 is no plan and 126 is the plan of 125.
  const std::string domain = kConfigs + "Domen_SAT_10blokiranja.txt";
  const std::string scene = kConfigs + "Scena_SAT_10predmeta.txt";
  Run tight("outlines/thesis.tp", domain, scene, 125);
  requireNoPlanNaming(tight, "traveled < max_length");
  CHECK(tight.outcome.noPlan.reason.find("at least 125") != std::string::npos);
  Run loose("outlines/thesis.tp", domain, scene, 126);
  requireCheckedPlan(loose);
  CHECK(loose.outcome.plan.totalLength() == 125);
}

TEST_CASE("an isolated storage under pack_process_store: no plan at the first conflict") {
  // Packing 20 objects without the thesis heuristics runs into conflicts; the first of them
  // checks every segment the outline must reach on every state, and the storing loop's route
  // to the isolated storage fails there, so the search ends without re-packing.
  Run run("outlines/pack_process_store.tp", kConfigs + "Domen_UNSAT_nema_putanje_do_skladista.txt",
          kConfigs + "Scena_SAT_20predmeta.txt", 300);
  requireNoPlanNaming(run, "route(");
  CHECK(run.outcome.stats.backtracks == 0);
}

TEST_CASE("a storage slot that blocks a machine slot: the object still there is stuck, whatever the order") {
  // Domen_UNSAT_19mesta: s29 and s33 (storage) block s40 (machine), and all 20 storage slots are
  // needed. Once either is filled while an object is still on s40, that object can never be
  // picked up; the conflict names the slots, not the objects, so one nogood covers every order.
  Run run("outlines/thesis.tp", kConfigs + "Domen_UNSAT_19mesta.txt", kConfigs + "Scena_SAT_20predmeta.txt", 300);
  requireCheckedPlan(run);
  CHECK(run.outcome.plan.totalLength() == 249);
  CHECK(run.outcome.stats.backtracks <= 20);
}

TEST_CASE("mutually blocking machine slots under pack_process_store: occupied slots, not objects") {
  // Five objects, five machine slots, two of them blocking each other: the conflicts say which
  // slots are taken (`exists y. loc(y) == s13 && ...`), so the orders of the objects are not
  // searched one by one (this took 17 s with per-object nogoods).
  Run run("outlines/pack_process_store.tp", kConfigs + "Domen_UNSAT_zbog_blokiranja_u_masini.txt",
          kConfigs + "Scena_UNSAT.txt", 300);
  requireNoPlanNaming(run, "free(?slot)");
  CHECK(run.outcome.stats.backtracks <= 40);
}
