#pragma once
// The least travel of a random world (random_worlds.h) by dynamic programming over the states
// the outline's rules reach, for worlds of five to eight objects, where BruteForce's enumeration
// of every order and every slot (orders × slots^objects per phase) takes hours.
//
// The rules are BruteForce's (random_worlds.h's header lists them), applied to the same
// Placement; only the search differs: the least travel still to come depends on the phase, the
// objects done in it, where every object stands and where the robot is, not on how the run got
// there, so it is computed once per such state (stateKey: objects that no rule tells apart count
// by their slots alone). The bound `require always traveled <= max_length`
// (thesis.tp: `<`) is checked on the least total: travel only grows, so a plan keeps it after
// every step exactly when it keeps it at its end. Shares nothing with the planner.
#include <algorithm>
#include <map>
#include <optional>
#include <vector>

#include "random_worlds.h"

namespace tampc::testing {

class LeastTravelDp : Placement {
 public:
  LeastTravelDp(const RandomWorld& w, Outline outline) : Placement(w), thesis_(outline == Outline::Thesis) {}

  // The least travel of every plan, or none when there is none.
  std::optional<std::int64_t> leastTravel() {
    std::int64_t least = kNoRoute;
    if (auto held = heldAtStart()) {
      // The outlines' first `if`: the held object goes down on some free, clear slot.
      for (int s = 0; s < slots(); ++s) {
        if (occupied(s) || !clear(s) || w_.dist[w_.robot][w_.slotBase[s]] == kNoRoute) continue;
        loc_[*held] = s;
        least = std::min(least, add(w_.dist[w_.robot][w_.slotBase[s]], rest(kMachine, 0, w_.slotBase[s])));
        loc_[*held].reset();
      }
    } else {
      least = rest(kMachine, 0, w_.robot);
    }
    if (least == kNoRoute || !(thesis_ ? least < w_.maxLength : least <= w_.maxLength)) return std::nullopt;
    return least;
  }

 private:
  static std::int64_t add(std::int64_t a, std::int64_t b) { return a == kNoRoute || b == kNoRoute ? kNoRoute : a + b; }

  // The least travel from here to the end: the phase `region`, the waiting objects `done` in it
  // (a bit each, by their place in waiting_), the robot at base `robot`, the objects as loc_ says.
  std::int64_t rest(int region, unsigned done, int robot) {
    const unsigned all = (1u << waiting_.size()) - 1;
    if (done == all) return region == kStorage ? 0 : rest(kStorage, 0, robot);
    std::vector<int> key = stateKey(region, done, robot);
    if (auto it = memo_.find(key); it != memo_.end()) return it->second;
    std::int64_t least = kNoRoute;
    for (std::size_t i = 0; i < waiting_.size(); ++i) {
      if (done & (1u << i)) continue;
      int o = waiting_[i];
      auto from = loc_[o];
      if (!from || !clear(*from)) continue;                               // pickup
      if (thesis_ && region == kMachine && !largestOutside(o)) continue;  // thesis.tp's size rule
      int pickupBase = w_.slotBase[*from];
      if (w_.dist[robot][pickupBase] == kNoRoute) continue;
      for (int s = 0; s < slots(); ++s) {
        // findPlace, before the pickup.
        if (!w_.inRegion(s, region) || occupied(s) || !clear(s)) continue;
        if (thesis_ && !blocksNoFreeSlot(s, region)) continue;
        loc_[o].reset();
        // place, once o is lifted
        if (!occupied(s) && clear(s) && w_.dist[pickupBase][w_.slotBase[s]] != kNoRoute) {
          loc_[o] = s;
          std::int64_t legs = w_.dist[robot][pickupBase] + w_.dist[pickupBase][w_.slotBase[s]];
          least = std::min(least, add(legs, rest(region, done | (1u << i), w_.slotBase[s])));
        }
        loc_[o] = from;
      }
    }
    memo_.emplace(std::move(key), least);
    return least;
  }
  // The state as far as the travel still to come depends on it. The objects done in this phase
  // count only by the slots they stand on: no rule of the rest of the run reads which object
  // stands where once it is done (the size rule reads only waiting objects outside the
  // machine). In the storing phase the objects still to do count by their slots too, since no
  // rule there reads an object's size or start. Objects that do not wait never move after the
  // put-down, but where the put-down left one differs between the runs the memo serves.
  std::vector<int> stateKey(int region, unsigned done, int robot) const {
    std::vector<int> doneSlots, todoSlots;
    for (std::size_t i = 0; i < waiting_.size(); ++i) {
      const auto& l = loc_[waiting_[i]];
      ((done & (1u << i)) ? doneSlots : todoSlots).push_back(l ? *l : -1);
    }
    std::sort(doneSlots.begin(), doneSlots.end());
    std::vector<int> key{region, robot};
    if (region == kStorage) {
      std::sort(todoSlots.begin(), todoSlots.end());
    } else {
      key.push_back(static_cast<int>(done));  // which objects are still to do, each at its start
    }
    key.insert(key.end(), todoSlots.begin(), todoSlots.end());
    key.push_back(-2);
    key.insert(key.end(), doneSlots.begin(), doneSlots.end());
    key.push_back(-2);
    for (std::size_t o = 0; o < w_.objects.size(); ++o)  // where the put-down left the held one
      if (!w_.objects[o].waiting) key.push_back(loc_[o] ? *loc_[o] : -1);
    return key;
  }

  bool thesis_ = false;
  std::map<std::vector<int>, std::int64_t> memo_;
};

}  // namespace tampc::testing
