// `--optimize length` (runtime/optimize.h) against the brute force of random_worlds.h: on random
// worlds the optimizer's plan travels exactly the brute force's least travel and is proved
// optimal, the checker accepts it, and "no plan" is given exactly where the brute force has none.
#include <doctest/doctest.h>

#include "least_travel_dp.h"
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

namespace tampc {
namespace {

// Issue 13's target: worlds of five to eight objects, where the orders alone are 120 to 40,320
// per loop, against LeastTravelDp (BruteForce's rules, memoised by state), which the test below
// checks against BruteForce where the enumeration is still quick. A world is answered when the
// optimizer proves its plan optimal or proves that there is no plan. Not every world is answered
// within the rounds' backtrack limit (a deterministic limit, so the counts below are too): where
// the optimizer stops, its plan and its lower bound must still bracket the least travel.
void checkLarger(Outline outline, std::uint64_t seed, testing::ObjectCount count, int worlds, int minAnswered) {
  testing::Rng rng(seed);
  int answered = 0;
  for (int i = 0; i < worlds; ++i) {
    testing::RandomWorld w = testing::generate(rng, count);
    std::optional<std::int64_t> least = testing::LeastTravelDp(w, outline).leastTravel();
    testing::RandomPlanRequest r;
    r.outlinePath = outline == Outline::Thesis ? "outlines/thesis.tp" : "outlines/pack_process_store.tp";
    r.optimize = true;
    r.options.maxBacktracks = 200;  // per round
    testing::PlannerAnswer answer = testing::planRandomWorld(w, r);
    CAPTURE(i);
    CAPTURE(w.maxLength);
    CAPTURE(w.text);
    CAPTURE(answer.problems);
    if (answer.kind == runtime::PlanOutcome::Kind::Unknown) continue;  // the first round's limit
    CHECK((answer.kind == runtime::PlanOutcome::Kind::Found) == least.has_value());
    if (answer.kind == runtime::PlanOutcome::Kind::NoPlan && !least) ++answered;  // proved: no plan at all
    if (answer.kind != runtime::PlanOutcome::Kind::Found || !least) continue;
    CHECK(answer.checkerAccepts);
    REQUIRE(answer.optimality);
    CHECK(answer.optimality->lowerBound <= *least);  // sound
    CHECK(answer.total >= *least);
    if (!answer.optimality->optimal) continue;
    CHECK(answer.total == *least);
    ++answered;
  }
  MESSAGE("answered " << answered << " of " << worlds);
  CHECK(answered >= minAnswered);
}
}  // namespace

TEST_CASE("LeastTravelDp: the brute force's least travel on worlds of one to four objects") {
  for (Outline outline : {Outline::PackProcessStore, Outline::Thesis}) {
    testing::Rng rng(20261226);
    for (int i = 0; i < testing::scaledCount(120); ++i) {
      testing::RandomWorld w = testing::generate(rng, i % 2 ? testing::ObjectCount{4, 4} : testing::ObjectCount{1, 3});
      CAPTURE(i);
      CAPTURE(w.text);
      CHECK(testing::LeastTravelDp(w, outline).leastTravel() == BruteForce(w, outline).leastTravel());
    }
  }
}

TEST_CASE("--optimize length on random worlds of 5-8 objects: the least travel, proved") {
  // pack_process_store: 9 of 10 (8 proved optimal, 1 proved to have no plan); the one left, the
  // 8-object world with optimum 82, stops at the limit with a bound of 72. thesis.tp: all 10 (2
  // optimal, 8 without a plan).
  checkLarger(Outline::PackProcessStore, 20261224, {5, 8}, testing::scaledCount(10), testing::scaledCount(9));
  checkLarger(Outline::Thesis, 20261225, {5, 8}, testing::scaledCount(10), testing::scaledCount(10));
}

}  // namespace tampc
