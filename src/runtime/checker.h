#pragma once
// The plan checker (DESIGN.md §4, docs/plan-format.md): an independent replay of a plan's
// physical steps from the scene's initial state against the world rules. It shares no code with
// the wp, smt or planner paths, so a bug there cannot hide itself here: every plan the planner
// finds goes through checkPlan before it is printed, and `tampc check` runs it on stored plans.
//
// The rules, one per Rule value (ruleName gives the stable name used in messages and docs):
//   move      a route names at least two bases, starts where the robot stands, and every pair
//             of consecutive bases is joined by a path (one the `allowedPaths` filter allows);
//   length    the stated length of a move equals the sum, over its hops, of the shortest path
//             joining the two bases of the hop (parallel paths: the shortest allowed one);
//   pickup    the robot stands at the slot's base, its hand is empty, the object stands on that
//             slot, and the slot is clear (no blocker of the slot holds an object);
//   place     the robot holds the object, stands at the slot's base, and the slot is free and
//             clear;
//   bound     the running total of travel stays below `maxLength` (`<` when `strict`, `<=`
//             otherwise) after every move;
//   goal      the final state satisfies the caller's goal;
//   entity    every id in the plan names an entity of the world (a hand-built Plan may not);
//   unsupported  the goal is one the checker cannot judge (goal.h: it reads state the replay
//             does not track, or calls a function without a definition); the plan is then not
//             accepted, since the checker never guesses.
// The outline-aware check (replay.h) adds:
//   call      the step is a call of one of the outline's actions: the action exists, the
//             arguments fit its parameters (number, names, sorts, entities of the world), a
//             move is followed by the call that drives along it, and the robot ends where the
//             move does;
//   requires  every `requires` of the called action holds on the replayed state;
//   always    every `require always` holds after the call;
//   path      every `require path` holds on the route of each out-parameter of sort Path;
// and judges `goal` by the outline's `require final`.
// An outline's `require final` is judged by the checker's own evaluator (goal.h), not by the
// planner's grounding.
// A run of a region has no precondition: it processes every object standing on a slot of that
// region at that moment, as `run(m)` in stdlib/tamp.tp does.
//
// One mistake should give one message: after a violated step the replay still applies the
// step's effect as far as it can (a move ends at the route's last base; a pickup with an empty
// hand takes the object from wherever it stands; a place puts the held object down, even onto a
// taken slot, which is why `loc` may then give one slot to two objects), so later steps are
// judged against what the plan means rather than failing in a cascade.
//
// Lengths are summed in 64 bits with overflow checks; an overflowing total is a `bound`
// violation (no bound could admit it) and the replay stops there.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "runtime/plan.h"
#include "world/routes.h"
#include "world/world.h"

namespace tampc::runtime {

enum class Rule { Move, Length, Pickup, Place, Bound, Goal, Entity, Unsupported, Call, Requires, Always, Path };
const char* ruleName(Rule rule);  // "move", "length", ...

// The state the replay tracks, named as in stdlib/tamp.tp so that a goal built from an outline's
// `require final` can read it directly. Vectors are indexed by ObjectId::index.
struct ReplayedState {
  world::BaseId robot;
  std::optional<world::ObjectId> holding;
  std::vector<std::optional<world::SlotId>> loc;  // empty while held
  // The regions whose runs found the object inside, in run order, without repeats. The
  // stdlib's `processed(o)` is "not empty"; the built-in goal also asks which region it was.
  std::vector<std::vector<world::RegionId>> processedIn;
  std::int64_t traveled = 0;

  bool processed(world::ObjectId object) const { return !processedIn[object.index].empty(); }
  std::optional<world::ObjectId> objectAt(world::SlotId slot) const;
};

// The final goal, judged on the state after the last step. It returns one message per way the
// goal fails (empty: the goal holds), worded as the rest of a sentence that starts "the final
// state", e.g. "leaves o2 outside `skladiste`".
using GoalCheck = std::function<std::vector<std::string>(const ReplayedState&)>;

// The goal `tampc check` uses when no outline states one (the thesis task, pack_process_store.tp's
// `require final`): every object that was waiting in the scene has been processed by a run of
// `machine` and stands on a slot of `storage` at the end.
GoalCheck processedAndStored(const world::World& world, world::RegionId machine,
                             world::RegionId storage);

struct CheckOptions {
  // The travel bound (an outline's `max_length`); none = unbounded. `strict` chooses between
  // the thesis's `traveled < max_length` (default) and `traveled <= max_length`, because the
  // outline decides which of the two it requires.
  std::optional<std::int64_t> maxLength;
  bool strict = true;
  // The paths a move may use (a `require path` that forbids crossing an area); empty = all.
  world::EdgeFilter allowedPaths;
  // The final goal; empty = no goal is checked.
  GoalCheck goal;
  // Why the goal cannot be judged (OutlineGoal::unsupported in goal.h); each reason is an
  // `unsupported` violation of the final state, and `goal` is not called.
  std::vector<std::string> goalUnsupported;
};

inline constexpr std::size_t kFinalState = 0;  // Violation::step of a violation of the goal

struct Violation {
  std::size_t step = kFinalState;  // 1-based step number, or kFinalState
  Rule rule = Rule::Goal;
  // Lowercase, without the step prefix, entities by name, e.g.
  // "pickup of o3 from s7, but the robot stands at b2 and s7 is reached from b1".
  std::string message;

  // "step 4: pickup of o3 ..." or "final state: ...".
  std::string describe() const;
};

struct CheckReport {
  std::vector<Violation> violations;
  ReplayedState final;  // the state after the replay (as far as it got)

  bool valid() const { return violations.empty(); }
};

// The `move` and `length` rules for one move by a robot standing at `robot`, over the paths
// `allowed` allows (empty: all). `travel` is what the robot drives: the real length of the route
// when every hop has a path, else the stated one. `unknownBase`: the route names a base the
// domain does not have (an `entity` violation; nothing else is judged). `overflow`: the route's
// length overflows (a `bound` violation; the replay must stop).
struct MoveCheck {
  std::vector<std::pair<Rule, std::string>> violations;
  std::int64_t travel = 0;
  bool unknownBase = false;
  bool overflow = false;
};
MoveCheck checkMove(const world::Domain& domain, world::BaseId robot, const MoveStep& move,
                    const world::EdgeFilter& allowed);

// Replays `plan` from the scene's initial state. A world without a scene has no initial state:
// the report then holds one `entity` violation and a default state.
CheckReport checkPlan(const Plan& plan, const world::World& world, const CheckOptions& options);

}  // namespace tampc::runtime
