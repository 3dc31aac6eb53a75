// `--optimize length` (runtime/optimize.h) against the brute force of random_worlds.h: on random
// worlds the optimizer's plan travels exactly the brute force's least travel and is proved
// optimal, the checker accepts it, and "no plan" is given exactly where the brute force has none.
#include <doctest/doctest.h>

#include "random_plan.h"
#include "random_worlds.h"

namespace tampc {
namespace {

using testing::BruteForce;
using testing::Outline;

// `minProved`: of the worlds, how many must have a plan for the agreement to say something (with
// more objects the random graphs are more often disconnected or blocked).
void checkOptimum(Outline outline, std::uint64_t seed, testing::ObjectCount count, int worlds, int minProved) {
  testing::Rng rng(seed);
  int proved = 0;
  for (int i = 0; i < worlds; ++i) {
    testing::RandomWorld w = testing::generate(rng, count);
    std::optional<std::int64_t> least = BruteForce(w, outline).leastTravel();
    testing::RandomPlanRequest r;
    r.outlinePath = outline == Outline::Thesis ? "outlines/thesis.tp" : "outlines/pack_process_store.tp";
    r.optimize = true;
    testing::PlannerAnswer answer = testing::planRandomWorld(w, r);
    CAPTURE(i);
    CAPTURE(w.maxLength);
    CAPTURE(w.text);
    CAPTURE(answer.problems);
    REQUIRE(answer.kind != runtime::PlanOutcome::Kind::Unknown);
    CHECK((answer.kind == runtime::PlanOutcome::Kind::Found) == least.has_value());
    if (answer.kind != runtime::PlanOutcome::Kind::Found || !least) continue;
    CHECK(answer.checkerAccepts);
    REQUIRE(answer.optimality);
    CHECK(answer.optimality->optimal);
    CHECK(answer.total == *least);
    CHECK(answer.optimality->lowerBound == *least);
    ++proved;
  }
  CHECK(proved >= minProved);
}

}  // namespace

TEST_CASE("--optimize length on random worlds (pack_process_store): the brute force's least travel, proved") {
  checkOptimum(Outline::PackProcessStore, 20261220, {1, 3}, testing::scaledCount(200), testing::scaledCount(40));
  checkOptimum(Outline::PackProcessStore, 20261221, {4, 4}, testing::scaledCount(20), testing::scaledCount(5));
}

TEST_CASE("--optimize length on random worlds (thesis.tp): the brute force's least travel, proved") {
  checkOptimum(Outline::Thesis, 20261222, {1, 3}, testing::scaledCount(200), testing::scaledCount(40));
  checkOptimum(Outline::Thesis, 20261223, {4, 4}, testing::scaledCount(30), testing::scaledCount(10));
}

}  // namespace tampc
