// `--strategy global` (runtime/global.h) against the brute force of random_worlds.h: on random
// worlds the one query finds a plan exactly where the brute force has one, the checker accepts
// it, and with `--optimize length` its rounds of bounded queries end at the brute force's least
// travel, proved.
#include <doctest/doctest.h>

#include "random_plan.h"
#include "random_worlds.h"

namespace tampc {
namespace {

using testing::BruteForce;
using testing::Outline;

void checkGlobal(Outline outline, std::uint64_t seed, testing::ObjectCount count, int worlds, int minPlans) {
  testing::Rng rng(seed);
  int plans = 0;
  for (int i = 0; i < worlds; ++i) {
    testing::RandomWorld w = testing::generate(rng, count);
    std::optional<std::int64_t> least = BruteForce(w, outline).leastTravel();
    testing::RandomPlanRequest r;
    r.outlinePath = outline == Outline::Thesis ? "outlines/thesis.tp" : "outlines/pack_process_store.tp";
    r.global = true;
    CAPTURE(i);
    CAPTURE(w.maxLength);
    CAPTURE(w.text);
    testing::PlannerAnswer answer = testing::planRandomWorld(w, r);
    CAPTURE(answer.problems);
    REQUIRE(answer.kind != runtime::PlanOutcome::Kind::Unknown);
    CHECK((answer.kind == runtime::PlanOutcome::Kind::Found) == least.has_value());
    if (answer.kind != runtime::PlanOutcome::Kind::Found || !least) continue;
    CHECK(answer.checkerAccepts);
    CHECK(answer.total >= *least);
    r.optimize = true;
    testing::PlannerAnswer optimum = testing::planRandomWorld(w, r);
    REQUIRE(optimum.kind == runtime::PlanOutcome::Kind::Found);
    CHECK(optimum.checkerAccepts);
    REQUIRE(optimum.optimality);
    CHECK(optimum.optimality->optimal);
    CHECK(optimum.total == *least);
    ++plans;
  }
  CHECK(plans >= minPlans);
}

}  // namespace

TEST_CASE("--strategy global on random worlds (pack_process_store): the brute force's verdict and optimum") {
  checkGlobal(Outline::PackProcessStore, 20261230, {1, 3}, testing::scaledCount(60), testing::kScaledDown ? 1 : 12);
}

TEST_CASE("--strategy global on random worlds (thesis.tp): the brute force's verdict and optimum") {
  checkGlobal(Outline::Thesis, 20261231, {1, 3}, testing::scaledCount(60), testing::kScaledDown ? 1 : 12);
}

}  // namespace tampc
