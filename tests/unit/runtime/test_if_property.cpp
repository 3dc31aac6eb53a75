// Property test of outline conditionals (the solver's choice, docs/language.md): on small random
// worlds (random_worlds.h), tests/golden/plan/either_region.tp, whose `if` has three branches with
// overlapping guards, has a plan exactly when a brute force over every order of the objects,
// every branch choice and every slot finds one; every plan found passes the checker.
//
// The brute force shares nothing with the planner: it applies the rules as stdlib/tamp.tp states
// them (findPlace judged before the pickup; pickup needs an empty hand, the object on a clear
// slot; place a free, clear slot; every call's travel within `max_length`, inclusive).
#include <doctest/doctest.h>

#include "random_plan.h"
#include "random_worlds.h"

#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "frontend/frontend.h"
#include "runtime/checker.h"
#include "runtime/planner_setup.h"
#include "world/loader.h"

using namespace tampc;

namespace {

using testing::RandomWorld;
using testing::Rng;

class EitherBruteForce : testing::Placement {
 public:
  explicit EitherBruteForce(const RandomWorld& w) : Placement(w) {}

  bool planExists() {
    std::vector<bool> done(waiting_.size(), false);
    auto held = heldAtStart();
    if (!held) return objects(done, 0, w_.robot, 0);  // the `skip` branch
    for (int s = 0; s < slots(); ++s) {  // the put-down branch, on every free, clear slot
      std::int64_t t = 0;
      if (occupied(s) || !clear(s) || !driveWithin(w_.robot, w_.slotBase[s], t)) continue;
      loc_[*held] = s;
      bool found = objects(done, 0, w_.slotBase[s], t);
      loc_[*held].reset();
      if (found) return true;
    }
    return false;
  }

 private:
  bool settled(int o) const {
    return loc_[o] && (w_.inRegion(*loc_[o], testing::kMachine) || w_.inRegion(*loc_[o], testing::kStorage));
  }

  // The foreach: any remaining object next, then any branch whose guard holds.
  bool objects(std::vector<bool>& done, std::size_t count, int robot, std::int64_t traveled) {
    if (count == waiting_.size()) {
      for (int o : waiting_)
        if (!settled(o)) return false;
      return true;
    }
    for (std::size_t i = 0; i < waiting_.size(); ++i) {
      if (done[i]) continue;
      int o = waiting_[i];
      done[i] = true;
      bool found = (settled(o) && objects(done, count + 1, robot, traveled)) ||
                   move(o, testing::kMachine, done, count, robot, traveled) ||
                   move(o, testing::kStorage, done, count, robot, traveled);
      done[i] = false;
      if (found) return true;
    }
    return false;
  }

  bool move(int o, int region, std::vector<bool>& done, std::size_t count, int robot, std::int64_t traveled) {
    return pickAndPlace(o, region, robot, traveled, [&](int at, std::int64_t t) { return objects(done, count + 1, at, t); });
  }
};

testing::PlannerAnswer plan(const RandomWorld& w, bool global = false) {
  testing::RandomPlanRequest r;
  r.outlinePath = "tests/golden/plan/either_region.tp";
  r.binds = {"machine=machine", "storage=storage"};
  r.global = global;
  return testing::planRandomWorld(w, r);
}

}  // namespace

TEST_CASE("an outline `if` with overlapping guards agrees with a brute force over its branch choices, in both strategies") {
  const int kWorlds = testing::scaledCount(200);
  Rng rng(20261219);
  int found = 0, held = 0;
  for (int i = 0; i < kWorlds; ++i) {
    RandomWorld w = generate(rng);
    bool exists = EitherBruteForce(w).planExists();
    testing::PlannerAnswer answer = plan(w);
    CAPTURE(i);
    CAPTURE(w.maxLength);
    CAPTURE(w.text);
    CAPTURE(answer.problems);
    REQUIRE(answer.kind != runtime::PlanOutcome::Kind::Unknown);
    bool planned = answer.kind == runtime::PlanOutcome::Kind::Found;
    CHECK(planned == exists);
    if (planned) {
      ++found;
      CHECK(answer.checkerAccepts);
    }
    for (const auto& o : w.objects) held += !o.slot;
    // The global strategy plans the `if` inside the loop too (one query, its branches regressed
    // per segment): the same verdict on every fourth world, a checked plan when there is one.
    if (i % 4 == 0) {
      testing::PlannerAnswer global = plan(w, true);
      CAPTURE(global.problems);
      REQUIRE(global.kind != runtime::PlanOutcome::Kind::Unknown);
      CHECK((global.kind == runtime::PlanOutcome::Kind::Found) == exists);
      if (global.kind == runtime::PlanOutcome::Kind::Found) CHECK(global.checkerAccepts);
    }
  }
  // Both verdicts (the outline is easy, so plans are the rule: 186 of 200 with this seed), and
  // some worlds where the robot starts with an object in its hand.
  CHECK(found > kWorlds / 5);
  CHECK(kWorlds - found >= kWorlds / 20);
  CHECK(held > kWorlds / 40);
}
