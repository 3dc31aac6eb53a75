// Property test of user actions (docs/language.md, "Writing a new domain"): on small random
// worlds (random_worlds.h), each with a random set of user actions over user state, the planner
// finds a plan exactly when a brute force over the same outline finds one, and every plan it
// finds passes the outline-aware checker (runtime/replay.h).
//
// The outline is generated with the world. Its user state is `mark: Object -> Bool` and
// `tally: Int` (both start at their zero: false, 0); `tag(o)` runs in the loop after each object
// is stored, `sweep(m)` over a region with a `forall` update runs before or after the loop or not
// at all; their `requires`, the values they write and the final goal are drawn from small menus
// that make the order of the objects and the choice of the slots matter.
//
// The brute force shares nothing with the planner or the checker: it enumerates every order of
// the waiting objects and every storage slot, applies stdlib/tamp.tp's rules as
// random_worlds.h states them and each menu entry's meaning as written here.
#include <doctest/doctest.h>

#include "random_plan.h"
#include "random_worlds.h"

#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "frontend/frontend.h"
#include "runtime/planner_setup.h"
#include "runtime/replay.h"
#include "world/loader.h"

using namespace tampc;

namespace {

using testing::RandomWorld;
using testing::Rng;

// The user state the brute force tracks.
struct UserState {
  std::vector<bool> mark;
  std::int64_t tally = 0;
};

// One random action set and goal: menu indices, with their text and their meaning side by side.
struct UserActions {
  int tagRequires = 0, tagK = 0, tagValue = 0, tagAdd = 0;
  int sweepAt = 0;  // 0: no sweep, 1: before the loop, 2: after it
  int sweepRequires = 0, sweepK = 0, sweepValue = 0, sweepAdd = 0;
  int goal = 0, goalN = 0;

  static UserActions draw(Rng& rng) {
    UserActions a;
    a.tagRequires = rng.chance(40) ? 0 : rng.range(1, 4);
    a.tagK = rng.range(1, 3);
    a.tagValue = rng.range(0, 2);
    a.tagAdd = rng.range(0, 2);
    a.sweepAt = rng.range(0, 2);
    a.sweepRequires = rng.range(0, 2);
    a.sweepK = rng.range(0, 3);
    a.sweepValue = rng.range(0, 2);
    a.sweepAdd = rng.range(0, 1);
    a.goal = rng.chance(30) ? 0 : rng.range(1, 4);
    a.goalN = rng.range(0, 4);
    return a;
  }

  // tag(o)'s `requires`, and the value it writes to mark(o), as text and as meaning.
  std::string tagRequiresText() const {
    switch (tagRequires) {
      case 0: return "true";
      case 1: return "tally < " + std::to_string(tagK);
      case 2: return "!mark(o)";
      case 3: return "mark(o) || tally == 0";
      default: return "tally + 1 != " + std::to_string(tagK);
    }
  }
  bool tagAllowed(const UserState& u, int o) const {
    switch (tagRequires) {
      case 0: return true;
      case 1: return u.tally < tagK;
      case 2: return !u.mark[o];
      case 3: return u.mark[o] || u.tally == 0;
      default: return u.tally + 1 != tagK;
    }
  }
  static std::string valueText(int value, const std::string& cell) {
    return value == 0 ? "false" : value == 1 ? "true" : "!" + cell;
  }
  static bool valueOf(int value, bool old) { return value == 0 ? false : value == 1 ? true : !old; }

  std::string sweepRequiresText() const {
    switch (sweepRequires) {
      case 0: return "true";
      case 1: return "tally >= " + std::to_string(sweepK);
      default: return "tally <= " + std::to_string(sweepK);
    }
  }
  bool sweepAllowed(const UserState& u) const {
    switch (sweepRequires) {
      case 0: return true;
      case 1: return u.tally >= sweepK;
      default: return u.tally <= sweepK;
    }
  }

  std::string goalText() const {
    switch (goal) {
      case 0: return "true";
      case 1: return "forall o: Object. waiting0(o) ==> mark(o)";
      case 2: return "tally == " + std::to_string(goalN);
      case 3: return "tally <= " + std::to_string(goalN);
      default: return "exists o: Object. !mark(o)";
    }
  }
  bool goalHolds(const UserState& u, const RandomWorld& w) const {
    switch (goal) {
      case 0: return true;
      case 1:
        for (std::size_t o = 0; o < w.objects.size(); ++o)
          if (w.objects[o].waiting && !u.mark[o]) return false;
        return true;
      case 2: return u.tally == goalN;
      case 3: return u.tally <= goalN;
      default:
        for (bool m : u.mark)
          if (!m) return true;
        return false;
    }
  }

  std::string outline() const {
    std::ostringstream out;
    out << "state mark: Object -> Bool;\nstate tally: Int;\n"
        << "action tag(o: Object) requires " << tagRequiresText() << " {\n"
        << "  mark(o) := " << valueText(tagValue, "mark(o)") << ";\n  tally := tally + " << tagAdd << ";\n}\n"
        << "action sweep(m: Region) requires " << sweepRequiresText() << " {\n"
        << "  forall x: Object. in(loc(x), m) ==> mark(x) := " << valueText(sweepValue, "mark(x)") << ";\n"
        << "  tally := tally + " << sweepAdd << ";\n}\n"
        << "outline user_actions(storage: Region, max_length: Int) {\n"
        << "  require final forall o: Object. waiting0(o) ==> in(loc(o), storage);\n"
        << "  require final " << goalText() << ";\n"
        << "  require always traveled <= max_length;\n"
        << "  if holding != none -> place(?held, ?spot, ?p0) where ?held == holding\n"
        << "  [] holding == none -> skip\n  fi\n"
        << (sweepAt == 1 ? "  sweep(storage);\n" : "")
        << "  foreach o in Object where waiting0(o) {\n"
        << "    findPlace(?slot, storage); pickup(o, ?p1); place(o, ?slot, ?p2);\n    tag(o);\n  }\n"
        << (sweepAt == 2 ? "  sweep(storage);\n" : "") << "}\n";
    return out.str();
  }
};

class UserActionBruteForce : testing::Placement {
 public:
  UserActionBruteForce(const RandomWorld& w, const UserActions& a) : Placement(w), a_(a) {
    user_.mark.assign(w.objects.size(), false);
  }

  bool planExists() {
    auto held = heldAtStart();
    if (!held) return afterPutDown(w_.robot, 0);
    for (int s = 0; s < slots(); ++s) {  // the put-down branch, on every free, clear slot
      std::int64_t t = 0;
      if (occupied(s) || !clear(s) || !driveWithin(w_.robot, w_.slotBase[s], t)) continue;
      loc_[*held] = s;
      bool found = afterPutDown(w_.slotBase[s], t);
      loc_[*held].reset();
      if (found) return true;
    }
    return false;
  }

 private:

  // sweep(storage): its `requires` on the state before, then mark(x) for every object standing in
  // the storage (all at once), then the tally.
  bool sweep() {
    if (!a_.sweepAllowed(user_)) return false;
    std::vector<bool> old = user_.mark;
    for (std::size_t o = 0; o < loc_.size(); ++o)
      if (loc_[o] && w_.inRegion(*loc_[o], testing::kStorage)) user_.mark[o] = UserActions::valueOf(a_.sweepValue, old[o]);
    user_.tally += a_.sweepAdd;
    return true;
  }

  bool afterPutDown(int robot, std::int64_t traveled) {
    UserState before = user_;
    bool found = (a_.sweepAt != 1 || sweep()) && objects(robot, traveled, 0);
    user_ = before;
    return found;
  }

  bool finish() {
    UserState before = user_;
    bool found = (a_.sweepAt != 2 || sweep()) && a_.goalHolds(user_, w_);
    if (found)
      for (int o : waiting_) found = found && loc_[o] && w_.inRegion(*loc_[o], testing::kStorage);
    user_ = before;
    return found;
  }

  // The foreach: any remaining waiting object next, on any free, clear storage slot, then tag(o).
  bool objects(int robot, std::int64_t traveled, std::size_t count) {
    if (count == waiting_.size()) return finish();
    for (std::size_t i = 0; i < waiting_.size(); ++i) {
      int o = waiting_[i];
      if (done_[o]) continue;
      done_[o] = true;
      bool found = store(o, robot, traveled, count);
      done_[o] = false;
      if (found) return true;
    }
    return false;
  }

  // findPlace(?slot, storage); pickup; place; then tag(o): its `requires`, then its effects.
  bool store(int o, int robot, std::int64_t traveled, std::size_t count) {
    return pickAndPlace(o, testing::kStorage, robot, traveled, [&](int at, std::int64_t t) {
      if (!a_.tagAllowed(user_, o)) return false;
      UserState before = user_;
      user_.mark[o] = UserActions::valueOf(a_.tagValue, user_.mark[o]);
      user_.tally += a_.tagAdd;
      bool found = objects(at, t, count + 1);
      user_ = before;
      return found;
    });
  }

  const UserActions& a_;
  UserState user_;
  std::vector<bool> done_ = std::vector<bool>(w_.objects.size(), false);
};

testing::PlannerAnswer plan(const RandomWorld& w, const std::string& outlineText) {
  testing::RandomPlanRequest r;
  r.outlineText = outlineText;
  r.binds = {"storage=storage"};
  r.judge = testing::Judge::OutlineReplay;
  return testing::planRandomWorld(w, r);
}

}  // namespace

TEST_CASE("random user actions over user state: plans pass the outline-aware checker, verdicts agree with brute force") {
  const int worlds = testing::scaledCount(300);
  Rng rng(20261220);
  int found = 0, withSweep = 0, blockedByActions = 0;
  for (int i = 0; i < worlds; ++i) {
    RandomWorld w = testing::generate(rng);
    UserActions actions = UserActions::draw(rng);
    std::string outline = actions.outline();
    bool exists = UserActionBruteForce(w, actions).planExists();
    // Worlds where the moves alone have a plan and the user actions rule it out.
    blockedByActions += !exists && UserActionBruteForce(w, UserActions{}).planExists();
    testing::PlannerAnswer answer = plan(w, outline);
    CAPTURE(i);
    CAPTURE(w.text);
    CAPTURE(outline);
    CAPTURE(answer.problems);
    REQUIRE(answer.kind != runtime::PlanOutcome::Kind::Unknown);
    bool planned = answer.kind == runtime::PlanOutcome::Kind::Found;
    CHECK(planned == exists);
    if (planned) {
      ++found;
      withSweep += actions.sweepAt != 0;
      CHECK(answer.checkerAccepts);
    }
  }
  // Both verdicts often, plans with a sweep among them, and "no plan" because of the user
  // actions (not only the moves), or the agreement says little.
  CAPTURE(found);
  CAPTURE(blockedByActions);
  CHECK(found > worlds / 8);
  CHECK(found < worlds * 4 / 5);
  CHECK(withSweep > 0);
  CHECK(blockedByActions > worlds / 20);
}
