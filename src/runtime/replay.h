#pragma once
// The outline-aware plan checker (docs/plan-format.md, "The checker"): replays a plan against an
// outline's own action definitions and requirements, by direct evaluation of the checked AST
// (replay_eval.h) over concrete values — independent of wp, grounding and search, so that none
// of their bugs can make a wrong plan pass. `tampc check PLAN OUTLINE` runs it, and the planner
// runs it on every plan it finds before printing it.
//
// What a plan means (plan.h): every step but a move is one executed call of an action:
//   - a CallStep is a call of the action it names with its arguments;
//   - a PickupStep, PlaceStep or RunStep is a call of the outline's `pickup(o, ?p)`,
//     `place(o, s, ?p)` or `run(m)` (stdlib_symbols.h: by name and signature, so a library's own
//     pickup with extra effects is replayed with its own effects), whose Path argument is the
//     route of the move just before it, or the robot's empty route when there is none;
//   - a move is the robot driving along the route of the call that follows it.
// For every call, in order: the call fits the action (rule `call`: the action exists, the
// arguments match its parameters in number, names and sorts, entities exist, a route argument
// is a Path value of the outline: the shortest route between its ends over the paths its
// `require path` leaves); the move before it obeys the physical rules (`move`, `length`: the
// functions of checker.h) and ends where the effects leave the stdlib's `robot`; every
// `requires` of the action holds (`requires`); `require path` holds on the route of each
// out-parameter of sort Path (`path`); the effects are applied in order (each statement's right
// sides in the state before that statement; a `forall` update writes all its cells at once);
// then every `require always` holds (`always`). At the end every `require final` holds (`goal`).
//
// Not checked, because the plan does not record it: that the calls follow the outline's body
// (its loops, `where` clauses, handlers), and the `requires` of calls that print no step (a
// `findPlace` with no effects), whose out-holes the plan does not contain. Never guessed: an
// expression the checker cannot evaluate exactly (a `function` without a body, a quantifier
// over Int) is an `unsupported` violation where it would be needed.
//
// One mistake should give one message: a call that does not fit its action is not executed; a
// violated `requires` still lets the effects run, so later steps are judged on what the plan
// means.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "frontend/ast.h"
#include "frontend/source.h"
#include "runtime/check_value.h"
#include "runtime/checker.h"
#include "runtime/plan.h"
#include "world/world.h"

namespace tampc::runtime {

using OutlineParams = std::map<std::string, CheckValue>;  // every outline parameter's value

struct OutlineReport {
  std::vector<Violation> violations;
  std::int64_t traveled = 0;  // the length the moves drive (saturated at the int64 limit)

  bool valid() const { return violations.empty(); }
};

// The areas the outline's `require path` forbids every route to cross: its top-level
// `!crosses(?p, A)` conjuncts with A a parameter bound to an area. Path values are the shortest
// routes over the paths that cross none of them (DESIGN.md §3), for the planner and the checker.
std::vector<world::AreaId> avoidedAreas(const frontend::ast::OutlineDecl& outline, const OutlineParams& params);

// `outline` is an outline declaration of `unit`, which passed the frontend's checks; `world`
// has a scene; `sources` holds the unit's files (messages name `file:line:col`).
OutlineReport checkOutlinePlan(const Plan& plan, const frontend::ast::Unit& unit, const frontend::ast::Decl& outline,
                               const world::World& world, const OutlineParams& params,
                               const frontend::SourceManager& sources);

}  // namespace tampc::runtime
