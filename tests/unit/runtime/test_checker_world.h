#pragma once
// A small hand-built world for the checker and plan I/O tests, so they depend on no loader.
//
//   regions  table (b0: s0 s1), masina_za_obradu (b1: s2 s3), skladiste (b2: s4 s5 s6), island (b3)
//   area     food
//   paths    b0 -- b1 length 3 crosses food; b0 -- b1 length 5; b1 -- b2 length 4 crosses food
//   blocks   s1 -> s0 (an object on s1 is in the way of s0), s3 -> s2
//   scene    robot at b0; o0 on s1 waiting; o2 on s0 waiting; o1 on s5 (already stored)
#include <string>

#include "runtime/plan.h"
#include "world/world.h"

namespace tampc::runtime::test {

inline world::World checkerWorld() {
  using namespace world;
  Domain domain("little", {});
  RegionId table = domain.addRegion({"table", std::nullopt, {}});
  RegionId machine = domain.addRegion({"masina_za_obradu", std::nullopt, {}});
  RegionId storage = domain.addRegion({"skladiste", std::nullopt, {}});
  RegionId island = domain.addRegion({"island", std::nullopt, {}});
  AreaId food = domain.addArea({"food", {}});
  BaseId b0 = domain.addBase({"b0", table, std::nullopt, {}});
  BaseId b1 = domain.addBase({"b1", machine, std::nullopt, {}});
  BaseId b2 = domain.addBase({"b2", storage, std::nullopt, {}});
  domain.addBase({"b3", island, std::nullopt, {}});
  SlotId s0 = domain.addSlot({"s0", b0, std::nullopt, {}});
  SlotId s1 = domain.addSlot({"s1", b0, std::nullopt, {}});
  SlotId s2 = domain.addSlot({"s2", b1, std::nullopt, {}});
  SlotId s3 = domain.addSlot({"s3", b1, std::nullopt, {}});
  domain.addSlot({"s4", b2, std::nullopt, {}});
  SlotId s5 = domain.addSlot({"s5", b2, std::nullopt, {}});
  domain.addSlot({"s6", b2, std::nullopt, {}});
  domain.addPath({b0, b1, 3, {food}, {}});
  domain.addPath({b0, b1, 5, {}, {}});
  domain.addPath({b1, b2, 4, {food}, {}});
  domain.addBlocking({s1, s0, {}});
  domain.addBlocking({s3, s2, {}});

  Scene scene("three", "little", {});
  scene.setRobot(b0, {});
  scene.addObject({"o0", s1, 2, true, {}, {}});
  scene.addObject({"o1", s5, 1, false, {}, {}});
  scene.addObject({"o2", s0, 3, true, {}, {}});
  return World{std::move(domain), std::move(scene)};
}

// Steps by entity name, so that tests read like plans.
class Steps {
 public:
  explicit Steps(const world::World& world) : world_(world) {}

  Step move(std::initializer_list<const char*> route, std::int64_t length) const {
    MoveStep step;
    for (const char* base : route) step.route.push_back(*world_.domain.findBase(base));
    step.length = length;
    return Step{step};
  }
  Step pickup(const char* object, const char* slot) const {
    return Step{PickupStep{*world_.scene->findObject(object), *world_.domain.findSlot(slot)}};
  }
  Step place(const char* object, const char* slot) const {
    return Step{PlaceStep{*world_.scene->findObject(object), *world_.domain.findSlot(slot)}};
  }
  Step run(const char* region) const { return Step{RunStep{*world_.domain.findRegion(region)}}; }

 private:
  const world::World& world_;
};

// The shortest plan that processes o0 and o2 and stores them: o0 goes to s2 first, so that
// o2 on s3 (which blocks s2) can leave the machine before o0 does. Total length 21.
inline Plan validPlan(const world::World& world) {
  Steps s(world);
  Plan plan;
  plan.outline = "pack_process_store";
  plan.strategy = "incremental";
  plan.steps = {s.pickup("o0", "s1"), s.move({"b0", "b1"}, 3), s.place("o0", "s2"),
                s.move({"b1", "b0"}, 3),  s.pickup("o2", "s0"), s.move({"b0", "b1"}, 3),
                s.place("o2", "s3"),      s.run("masina_za_obradu"),
                s.pickup("o2", "s3"),     s.move({"b1", "b2"}, 4), s.place("o2", "s4"),
                s.move({"b2", "b1"}, 4),  s.pickup("o0", "s2"), s.move({"b1", "b2"}, 4),
                s.place("o0", "s6")};
  return plan;
}

}  // namespace tampc::runtime::test
