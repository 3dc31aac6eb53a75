#pragma once
// Small random worlds of the thesis's shape, and a brute force over them, for the runtime's
// property tests (test_property.cpp, test_travel.cpp).
//
// The brute force shares nothing with the planner, the wp code or world::Routes: it computes
// shortest distances itself (Floyd–Warshall over the world's paths) and enumerates every order of
// the waiting objects and every slot choice in both phases, applying the outline's rules as
// stdlib/tamp.tp states them:
//   the put-down `if`    an object held at the start is placed first on any free, clear slot
//                        (both outlines begin so); without one held, nothing happens;
//   findPlace(?slot, r)  ?slot in r, free and clear, judged before the pickup (so the object in
//                        hand still counts where it stands);
//   pickup(o, ?p)        empty hand, o on a slot, that slot clear; the robot travels there;
//   place(o, ?slot, ?p)  ?slot free and clear once o is lifted; the robot travels there;
//   run(machine)         marks the objects standing in the machine processed;
//   require always traveled <= max_length after every step, and the final goal.
// thesis.tp adds its heuristics and a strict bound:
//   findPlace            ?slot blocks no other free slot of its region;
//   pickup (packing)     no waiting object outside the machine is larger than o;
//   require always traveled < max_length.
// The worlds are generated deterministically (test_rng.h), so a failure reproduces exactly.
#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "test_rng.h"

namespace tampc::testing {

constexpr std::int64_t kNoRoute = std::numeric_limits<std::int64_t>::max();
enum RegionKind { kMachine = 0, kStorage = 1, kSurface = 2 };

struct RandomObject {
  std::optional<int> slot;  // none = held
  int size = 1;
  bool waiting = false;
};

// One random world, kept both as our syntax (for the loader) and as plain tables (for the brute
// force).
struct RandomWorld {
  std::vector<int> baseRegion;                    // RegionKind per base
  std::vector<int> slotBase;
  std::vector<std::vector<bool>> blocks;          // blocks[blocker][blocked]
  std::vector<std::vector<std::int64_t>> dist;    // shortest distances, kNoRoute when none
  std::vector<RandomObject> objects;
  int robot = 0;
  std::int64_t maxLength = 0;
  std::string text;

  bool inRegion(int slot, int region) const { return baseRegion[slotBase[slot]] == region; }
};

// `objects` bounds the number of objects (at least one free slot stays for each above four).
// `split`: the machine and the storage have two bases each with one or two slots, and the
// objects start on a fifth base (a surface), so a region's nearest base often cannot take every
// object (the least travel's assignment to bases, travel.cpp).
struct ObjectCount {
  int least = 1, most = 3;
  bool split = false;
};

inline RandomWorld generate(Rng& rng, ObjectCount count = {}) {
  static const char* const kRegionNames[] = {"machine", "storage", "surface"};
  RandomWorld w;
  int bases = count.split ? 5 : rng.range(2, 4);
  for (int b = 0; b < bases; ++b) w.baseRegion.push_back(count.split ? (b < 4 ? b % 2 : 2) : b < 2 ? b : rng.range(0, 2));
  if (count.split) {
    for (int b = 0; b < 4; ++b)
      for (int k = rng.range(1, 2); k > 0; --k) w.slotBase.push_back(b);
    for (int k = 0; k < count.most; ++k) w.slotBase.push_back(4);
  }
  int slots = count.split ? static_cast<int>(w.slotBase.size())
              : count.most <= 3 ? rng.range(4, 8)
                                : rng.range(2 * count.most + 1, 2 * count.most + 2);
  // With more than three objects the machine (b0) and the storage (b1) get a slot per object
  // first, or few worlds have room for them all.
  for (int s = static_cast<int>(w.slotBase.size()); s < slots; ++s)
    w.slotBase.push_back(count.most > 3 && s < 2 * count.most ? s % 2 : rng.range(0, bases - 1));

  std::ostringstream text;
  text << "domain random {\n";
  for (const char* name : kRegionNames) text << "  region " << name << ";\n";
  for (int b = 0; b < bases; ++b) text << "  base b" << b << " in " << kRegionNames[w.baseRegion[b]] << ";\n";
  for (int s = 0; s < slots; ++s) text << "  slot s" << s << " at b" << w.slotBase[s] << ";\n";

  w.dist.assign(bases, std::vector<std::int64_t>(bases, kNoRoute));
  for (int b = 0; b < bases; ++b) w.dist[b][b] = 0;
  for (int a = 0; a < bases; ++a)
    for (int b = a + 1; b < bases; ++b)
      // With more than three objects the bases form a chain at least, or few worlds have a plan.
      for (int copies = 0;
           copies < 2 && ((copies == 0 && (count.most > 3 || count.split) && b == a + 1) || rng.chance(copies == 0 ? 65 : 15));
           ++copies) {  // parallel paths too
        int length = rng.range(1, 5);
        text << "  path b" << a << " -- b" << b << " length " << length << ";\n";
        w.dist[a][b] = w.dist[b][a] = std::min<std::int64_t>(w.dist[a][b], length);
      }
  for (int k = 0; k < bases; ++k)
    for (int i = 0; i < bases; ++i)
      for (int j = 0; j < bases; ++j)
        if (w.dist[i][k] != kNoRoute && w.dist[k][j] != kNoRoute)
          w.dist[i][j] = std::min(w.dist[i][j], w.dist[i][k] + w.dist[k][j]);

  w.blocks.assign(slots, std::vector<bool>(slots, false));
  for (int a = 0; a < slots; ++a)
    for (int b = 0; b < slots; ++b)
      if (a != b && rng.chance(count.most <= 3 && !count.split ? 12 : 5)) {
        w.blocks[a][b] = true;
        text << "  blocks s" << a << " -> s" << b << ";\n";
      }
  text << "}\n\nscene random of random {\n";

  w.robot = rng.range(0, bases - 1);
  text << "  robot at b" << w.robot << ";\n";
  std::vector<int> freeSlots(slots);
  for (int s = 0; s < slots; ++s) freeSlots[s] = s;
  int objects = rng.range(count.least, count.most);
  bool someoneHeld = false;
  for (int o = 0; o < objects; ++o) {
    RandomObject object;
    object.size = rng.range(1, 5);
    object.waiting = rng.chance(80);
    text << "  object o" << o;
    if (!someoneHeld && rng.chance(4)) {
      someoneHeld = true;
      text << " held";
    } else {
      // Split worlds start the objects on the surface base, whose slots are the last.
      int from = count.split ? slots - count.most : 0;
      auto pick = freeSlots.begin() + rng.range(std::min(from, static_cast<int>(freeSlots.size()) - 1),
                                                static_cast<int>(freeSlots.size()) - 1);
      object.slot = *pick;
      freeSlots.erase(pick);
      text << " at s" << *object.slot;
    }
    text << " size " << object.size << (object.waiting ? " waiting" : "") << ";\n";
    w.objects.push_back(object);
  }
  text << "}\n";
  // Up to three objects the bound is often too tight (both verdicts); more need room to move.
  w.maxLength = count.most <= 3 && !count.split ? rng.range(0, 36) : rng.range(10 * count.most, 30 * count.most);
  w.text = text.str();
  return w;
}

// Which outline the brute force follows.
enum class Outline { PackProcessStore, Thesis };

// What every brute force keeps of the physical state: where each object stands (none: in the
// hand), the waiting objects, and the rules of stdlib/tamp.tp that read it.
class Placement {
 public:
  explicit Placement(const RandomWorld& w) : w_(w) {
    for (std::size_t o = 0; o < w.objects.size(); ++o) {
      loc_.push_back(w.objects[o].slot);
      if (w.objects[o].waiting) waiting_.push_back(static_cast<int>(o));
    }
  }

 protected:
  int slots() const { return static_cast<int>(w_.slotBase.size()); }
  bool occupied(int slot) const {
    return std::any_of(loc_.begin(), loc_.end(), [&](const auto& l) { return l && *l == slot; });
  }
  bool clear(int slot) const {
    return std::none_of(loc_.begin(), loc_.end(), [&](const auto& l) { return l && w_.blocks[*l][slot]; });
  }
  // thesis.tp's findPlace rule: the slot blocks no other free slot of its region.
  bool blocksNoFreeSlot(int slot, int region) const {
    for (int s = 0; s < slots(); ++s)
      if (s != slot && w_.inRegion(s, region) && !occupied(s) && w_.blocks[slot][s]) return false;
    return true;
  }
  // thesis.tp's packing rule: no waiting object outside the machine is larger than o (one held
  // is outside: `in(none, machine)` is false).
  bool largestOutside(int o) const {
    for (std::size_t o2 = 0; o2 < w_.objects.size(); ++o2) {
      bool inMachine = loc_[o2] && w_.inRegion(*loc_[o2], kMachine);
      if (w_.objects[o2].waiting && !inMachine && w_.objects[o2].size > w_.objects[o].size) return false;
    }
    return true;
  }
  // The object in the hand at the start, if any (the scenes the outlines' put-down `if` is for).
  std::optional<int> heldAtStart() const {
    for (std::size_t o = 0; o < w_.objects.size(); ++o)
      if (!w_.objects[o].slot) return static_cast<int>(o);
    return std::nullopt;
  }
  // Drives from base `from` to base `to`; false when no route joins them.
  bool drive(int from, int to, std::int64_t& traveled) const {
    if (w_.dist[from][to] == kNoRoute) return false;
    traveled += w_.dist[from][to];
    return true;
  }
  // The same within `require always traveled <= max_length`.
  bool driveWithin(int from, int to, std::int64_t& traveled) const {
    return drive(from, to, traveled) && traveled <= w_.maxLength;
  }
  // findPlace(?slot, region); pickup(o, ?p1); place(o, ?slot, ?p2), under `traveled <=
  // max_length`, for every slot: `next(robot, traveled)` with o on the slot, until one is true.
  template <typename Next>
  bool pickAndPlace(int o, int region, int robot, std::int64_t traveled, Next next) {
    auto from = loc_[o];
    if (!from || !clear(*from)) return false;
    for (int s = 0; s < slots(); ++s) {
      if (!w_.inRegion(s, region) || occupied(s) || !clear(s)) continue;  // findPlace, before the pickup
      std::int64_t t = traveled;
      int pickupBase = w_.slotBase[*from];
      if (!driveWithin(robot, pickupBase, t)) continue;
      loc_[o].reset();
      bool found = !occupied(s) && clear(s) && driveWithin(pickupBase, w_.slotBase[s], t);
      if (found) {
        loc_[o] = s;
        found = next(w_.slotBase[s], t);
      }
      loc_[o] = from;
      if (found) return true;
    }
    return false;
  }

  const RandomWorld& w_;
  std::vector<std::optional<int>> loc_;
  std::vector<int> waiting_;
};

// The brute force: depth-first over objects and slots, both phases.
class BruteForce : Placement {
 public:
  BruteForce(const RandomWorld& w, Outline outline)
      : Placement(w), thesis_(outline == Outline::Thesis), holding_(heldAtStart().has_value()) {}

  // The least travel of every plan, or none when there is none: the same enumeration, which
  // goes on past each plan and prunes where the travel reaches the best so far.
  std::optional<std::int64_t> leastTravel() {
    std::optional<std::int64_t> best;
    best_ = &best;
    planExists();
    best_ = nullptr;
    return best;
  }

  bool planExists() {
    std::vector<bool> done(waiting_.size(), false);
    if (!holding_) return phase(kMachine, done, 0, w_.robot, 0);
    // The outlines' first `if`: the held object goes down on some free, clear slot.
    std::size_t held = 0;
    while (loc_[held]) ++held;
    holding_ = false;
    bool found = false;
    for (int s = 0; s < static_cast<int>(w_.slotBase.size()) && !found; ++s) {
      std::int64_t t = 0;
      if (occupied(s) || !clear(s) || !travel(w_.robot, w_.slotBase[s], t)) continue;
      loc_[held] = s;
      found = phase(kMachine, done, 0, w_.slotBase[s], t);
      loc_[held].reset();
    }
    holding_ = true;
    return found;
  }
  // Whether the robot holds an object at the start (the scenes the put-down `if` is for).
  bool startsHolding() const { return holding_; }

 private:
  bool travel(int from, int to, std::int64_t& traveled) const {
    return drive(from, to, traveled) && withinBound(traveled) && (!best_ || !*best_ || traveled < **best_);
  }
  bool withinBound(std::int64_t traveled) const { return thesis_ ? traveled < w_.maxLength : traveled <= w_.maxLength; }

  bool phase(int region, std::vector<bool>& done, std::size_t count, int robot, std::int64_t traveled) {
    if (count == waiting_.size()) {
      // run(machine) is a step, so `require always` holds after it (which only a strict bound
      // can break: at 0, thesis.tp has no plan even without objects); every waiting object
      // stands in the machine now, so all are processed; after storing, the goal holds by
      // construction.
      if (region == kStorage) {
        if (!best_) return true;
        if (!*best_ || traveled < **best_) *best_ = traveled;
        return false;
      }
      if (!withinBound(traveled)) return false;
      std::vector<bool> again(waiting_.size(), false);
      return phase(kStorage, again, 0, robot, traveled);
    }
    for (std::size_t i = 0; i < waiting_.size(); ++i) {
      if (done[i]) continue;
      int o = waiting_[i];
      for (int s = 0; s < static_cast<int>(w_.slotBase.size()); ++s) {
        // findPlace, before the pickup.
        if (!w_.inRegion(s, region) || occupied(s) || !clear(s)) continue;
        if (thesis_ && !blocksNoFreeSlot(s, region)) continue;
        // pickup
        auto from = loc_[o];
        if (!from || !clear(*from)) continue;
        if (thesis_ && region == kMachine && !largestOutside(o)) continue;
        std::int64_t t = traveled;
        int pickupBase = w_.slotBase[*from];
        if (!travel(robot, pickupBase, t)) continue;
        loc_[o].reset();
        // place
        bool ok = !occupied(s) && clear(s) && travel(pickupBase, w_.slotBase[s], t);
        if (ok) {
          loc_[o] = s;
          done[i] = true;
          bool found = phase(region, done, count + 1, w_.slotBase[s], t);
          done[i] = false;
          if (found) {
            loc_[o] = from;
            return true;
          }
        }
        loc_[o] = from;
      }
    }
    return false;
  }

  bool thesis_ = false;
  bool holding_ = false;
  std::optional<std::int64_t>* best_ = nullptr;  // while leastTravel runs
};


// The requirements of thesis.tp (and the stdlib's actions) that a blame can name, each of which
// ProgressBruteForce can drop: the action's `requires` everywhere, a `where` clause in its loop.
enum class Rule {
  FindPlace,        // requires in(?slot, r) && free(?slot) && clear(?slot)
  PickupHand,       // requires holding == none && loc(o) != none && clear(loc(o))
  PickupRoute,      // requires ?p == route(robot, base(loc(o)))
  PlaceSlot,        // requires holding == o && free(s) && clear(s)
  PlaceRoute,       // requires ?p == route(robot, base(s))
  SlotRulePacking,  // the packing loop's findPlace `where`
  SizeRule,         // the packing loop's pickup `where`
  SlotRuleStoring,  // the storing loop's findPlace `where`
  Always,           // require always traveled < max_length
  Final,            // require final
  // Not a clause of its own: the `in(?slot, r)` conjunct of FindPlace's clause, FindPlace itself
  // being the rest (`free(?slot) && clear(?slot)`); dropping the clause drops both. A minimal
  // cause may hold only the region (`place`'s route with the machine's region, where the
  // machine's base has no path), so the brute force can keep it alone.
  FindPlaceRegion,
};
inline constexpr int kRules = static_cast<int>(Rule::FindPlaceRegion) + 1;

// thesis.tp as a brute force that also says how far a run gets: the iterations some run
// completes (by phase and element), and whether a plan exists, with one rule dropped. For worlds
// where no object is held. A route
// requirement dropped lets ?p be any path, so the robot may take the empty route of its own base:
// the move is free and needs no route.
class ProgressBruteForce {
 public:
  ProgressBruteForce(const RandomWorld& w, std::optional<Rule> dropped)
      : ProgressBruteForce(w, dropped ? std::vector<Rule>{*dropped} : std::vector<Rule>{}) {}
  ProgressBruteForce(const RandomWorld& w, std::vector<Rule> dropped) : w_(w), dropped_(std::move(dropped)) {
    for (std::size_t o = 0; o < w.objects.size(); ++o) {
      loc_.push_back(w.objects[o].slot);
      if (w.objects[o].waiting) waiting_.push_back(static_cast<int>(o));
    }
    std::vector<bool> done(waiting_.size(), false);
    plan_ = phase(kMachine, done, 0, w.robot, 0);
  }

  bool planExists() const { return plan_; }
  // Whether some run completes iteration k (1-based) of the phase (kMachine: packing).
  bool completes(int region, std::size_t k) const { return furthest_[region == kMachine ? 0 : 1] >= k; }
  // Whether some run completes the iteration of the phase that takes object o.
  bool completesElement(int region, int o) const {
    return std::find(doneElements_.begin(), doneElements_.end(), std::pair{region, o}) != doneElements_.end();
  }
  std::array<std::size_t, 2> furthest() const { return furthest_; }
  std::vector<std::pair<int, int>> doneElements() const {
    auto out = doneElements_;
    std::sort(out.begin(), out.end());
    return out;
  }

 private:
  bool on(Rule r) const { return std::find(dropped_.begin(), dropped_.end(), r) == dropped_.end(); }
  bool occupied(int slot) const {
    return std::any_of(loc_.begin(), loc_.end(), [&](const auto& l) { return l && *l == slot; });
  }
  bool clear(int slot) const {
    return std::none_of(loc_.begin(), loc_.end(), [&](const auto& l) { return l && w_.blocks[*l][slot]; });
  }
  bool travel(int from, int to, std::int64_t& traveled, Rule route) const {
    if (!on(route)) return withinBound(traveled);  // ?p = the empty route, of length 0
    if (w_.dist[from][to] == kNoRoute) return false;
    traveled += w_.dist[from][to];
    return withinBound(traveled);
  }
  bool withinBound(std::int64_t traveled) const { return !on(Rule::Always) || traveled < w_.maxLength; }
  bool blocksNoFreeSlot(int slot, int region) const {
    for (int s = 0; s < static_cast<int>(w_.slotBase.size()); ++s)
      if (s != slot && w_.inRegion(s, region) && !occupied(s) && w_.blocks[slot][s]) return false;
    return true;
  }
  bool largestOutside(int o) const {
    for (std::size_t o2 = 0; o2 < w_.objects.size(); ++o2) {
      bool inMachine = loc_[o2] && w_.inRegion(*loc_[o2], kMachine);
      if (w_.objects[o2].waiting && !inMachine && w_.objects[o2].size > w_.objects[o].size) return false;
    }
    return true;
  }
  bool finalHolds() const {
    if (!on(Rule::Final)) return true;
    for (int o : waiting_)
      if (!loc_[o] || !w_.inRegion(*loc_[o], kStorage) || !processed_[o]) return false;
    return true;
  }
  void reached(int region, std::size_t count, int o) {
    auto& f = furthest_[region == kMachine ? 0 : 1];
    f = std::max(f, count);
    if (!completesElement(region, o)) doneElements_.push_back({region, o});
  }

  // Every run is explored (no early return on a plan), so the progress it records is complete.
  bool phase(int region, std::vector<bool>& done, std::size_t count, int robot, std::int64_t traveled) {
    if (count == waiting_.size()) {
      if (region == kStorage) return finalHolds();
      if (!withinBound(traveled)) return false;
      processed_.assign(w_.objects.size(), false);
      for (std::size_t o = 0; o < w_.objects.size(); ++o) processed_[o] = loc_[o] && w_.inRegion(*loc_[o], kMachine);
      std::vector<bool> again(waiting_.size(), false);
      return phase(kStorage, again, 0, robot, traveled);
    }
    bool any = false;
    for (std::size_t i = 0; i < waiting_.size(); ++i) {
      if (done[i]) continue;
      int o = waiting_[i];
      for (int s = 0; s < static_cast<int>(w_.slotBase.size()); ++s) {
        if (on(Rule::FindPlaceRegion) && !w_.inRegion(s, region)) continue;
        if (on(Rule::FindPlace) && (occupied(s) || !clear(s))) continue;
        Rule slotRule = region == kMachine ? Rule::SlotRulePacking : Rule::SlotRuleStoring;
        if (on(slotRule) && !blocksNoFreeSlot(s, region)) continue;
        auto from = loc_[o];
        if (on(Rule::PickupHand) && (!from || !clear(*from))) continue;
        if (region == kMachine && on(Rule::SizeRule) && !largestOutside(o)) continue;
        if (!from) continue;  // the brute force cannot follow an object lifted from nowhere
        std::int64_t t = traveled;
        int pickupBase = w_.slotBase[*from];
        if (!travel(robot, pickupBase, t, Rule::PickupRoute)) continue;
        int at = pickupBase;  // `robot := base(loc(o))` whatever the route
        loc_[o].reset();
        bool ok = (!on(Rule::PlaceSlot) || (!occupied(s) && clear(s))) && travel(at, w_.slotBase[s], t, Rule::PlaceRoute);
        if (ok) {
          int after = w_.slotBase[s];
          loc_[o] = s;
          done[i] = true;
          // The last storing iteration also carries `require final`.
          if (region == kMachine || count + 1 < waiting_.size() || finalHolds()) reached(region, count + 1, o);
          any = phase(region, done, count + 1, after, t) || any;
          done[i] = false;
        }
        loc_[o] = from;
      }
    }
    return any;
  }

  const RandomWorld& w_;
  std::vector<Rule> dropped_;
  std::vector<std::optional<int>> loc_;
  std::vector<bool> processed_;
  std::vector<int> waiting_;
  bool plan_ = false;
  std::array<std::size_t, 2> furthest_{0, 0};
  std::vector<std::pair<int, int>> doneElements_;
};

}  // namespace tampc::testing
