#pragma once
// A concrete plan: the physical steps the robot performs, in order. The planner (planner.h)
// produces it from an outline's actions; the checker (checker.h) replays it against the world
// rules independently of how it was found; writers (plan_writer.h) print it as text or JSON
// (docs/plan-format.md) and the JSON reader turns a stored plan back into this form.
//
// The physical actions are those of stdlib/tamp.tp: `pickup(o, ?p)` and `place(o, s, ?p)` each
// become a `move` along their route followed by the pickup or place (an empty route, when the
// robot is already there, gives no move); `run(m)` becomes a run; `findPlace` and any other
// action without a physical effect give no step.
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "world/world.h"

namespace tampc::runtime {

struct MoveStep {
  std::vector<world::BaseId> route;  // from the robot's base to the target, at least two bases
  std::int64_t length = 0;
};
struct PickupStep {
  world::ObjectId object;
  world::SlotId slot;
};
struct PlaceStep {
  world::ObjectId object;
  world::SlotId slot;
};
struct RunStep {
  world::RegionId region;
};

struct Step {
  std::variant<MoveStep, PickupStep, PlaceStep, RunStep> action;
};

struct Plan {
  std::string outline;   // the outline's name
  std::string strategy;  // "incremental" or "global"
  std::vector<Step> steps;

  // The sum of the stated move lengths, saturated at the int64 limits (plan.cpp says why).
  std::int64_t totalLength() const;
};

}  // namespace tampc::runtime
