#pragma once
// A concrete plan: the action calls the outline executes, in order, with the robot's moves. The
// planner (planner.h, step_recorder.h) produces it from an outline's actions; the checker
// (checker.h) replays it against the world rules independently of how it was found; writers
// (plan_writer.h) print it as text or JSON (docs/plan-format.md) and the JSON reader turns a
// stored plan back into this form.
//
// Every executed action call with an effect is a step (docs/plan-format.md, "Steps"):
//   - a call that drives the robot (assigns the stdlib's `robot` along a route) is preceded by a
//     `move` along that route (an empty route, when the robot is already there, gives no move);
//   - the stdlib's own actions (stdlib/tamp.tp, recognised by name *and* signature through
//     stdlib_symbols.h, also when a library such as a battery variant redefines them with extra
//     effects) keep their readable forms: `pickup(o, ?p)` is a PickupStep, `place(o, s, ?p)` a
//     PlaceStep, `run(m)` a RunStep; their arguments follow from the step and the move before
//     it, so the outline-aware checker can replay the outline's own definition of the action;
//   - any other action with an effect is a CallStep naming the action and all its arguments,
//     out-holes included;
//   - a call that assigns nothing (`findPlace`: no `:=` or `forall` update in its effects) gives
//     no step.
// All step types compare by value (`==`), so a written and re-read plan can be compared whole.
#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "world/world.h"

namespace tampc::runtime {

struct MoveStep {
  std::vector<world::BaseId> route;  // from the robot's base to the target, at least two bases
  std::int64_t length = 0;
  bool operator==(const MoveStep&) const = default;
};
struct PickupStep {
  world::ObjectId object;
  world::SlotId slot;
  bool operator==(const PickupStep&) const = default;
};
struct PlaceStep {
  world::ObjectId object;
  world::SlotId slot;
  bool operator==(const PlaceStep&) const = default;
};
struct RunStep {
  world::RegionId region;
  bool operator==(const RunStep&) const = default;
};

// The value of one argument of a CallStep. Entities are dense world indices of their kind; a
// Path value is its route as a list of bases (one base: the empty route from a base to itself).
struct ArgValue {
  enum class Kind : std::uint8_t { None, Bool, Int, Entity, Route };
  Kind kind = Kind::None;
  world::EntityKind entity = world::EntityKind::Object;  // Entity only
  std::int64_t number = 0;                               // Bool (0 or 1), Int, Entity index
  std::vector<world::BaseId> route;                      // Route only
  bool operator==(const ArgValue&) const = default;
};

struct CallArg {
  std::string param;  // as declared; an out-hole with its `?` (`?slot`)
  ArgValue value;
  bool operator==(const CallArg&) const = default;
};

// A call of an action that is not one of the stdlib's readable forms.
struct CallStep {
  std::string action;
  std::vector<CallArg> args;  // in parameter order, out-holes included
  bool operator==(const CallStep&) const = default;
};

struct Step {
  std::variant<MoveStep, PickupStep, PlaceStep, RunStep, CallStep> action;
  bool operator==(const Step&) const = default;
};

// What `--optimize length` knows of a plan: every plan under the outline travels at least
// `lowerBound`; `optimal` when that is the plan's own length (optimize.h).
struct Optimality {
  bool optimal = false;
  std::int64_t lowerBound = 0;
};

struct Plan {
  std::string outline;   // the outline's name
  std::string strategy;  // "incremental" or "global"
  std::vector<Step> steps;
  std::optional<Optimality> optimality;  // only from `--optimize length`

  // The sum of the stated move lengths, saturated at the int64 limits (plan.cpp says why).
  std::int64_t totalLength() const;
};

}  // namespace tampc::runtime
