#pragma once
// Everything between a checked outline and the planner's first query: choosing the outline,
// binding its parameters (`--bind`, `--max-length`, defaults), the route filter its
// `require path` implies, the initial state, and the checker options that mirror the outline's
// own requirements. `tampc OUTLINE.tp` (src/cli/cmd_plan.cpp) and the tests share it.
//
// Binding rules: `--bind name=value` first; else the Int parameter `max_length` takes
// `--max-length`; else an entity named like the parameter; else the thesis's names for its two
// regions (`machine` = `masina_za_obradu`, `storage` = `skladiste`, thesis-configs/README.md).
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "frontend/diagnostics.h"
#include "runtime/checker.h"
#include "runtime/planner.h"
#include "runtime/replay.h"
#include "world/routes.h"

namespace tampc::runtime {

struct PlanRequest {
  std::vector<std::string> binds;          // `name=value`
  std::optional<std::int64_t> maxLength;  // `--max-length N`: the binding `max_length=N`
};

struct PreparedOutline {
  OutlineProgram program;
  std::map<std::string, smt::Value> bindings;
  std::vector<world::AreaId> avoided;     // areas a `require path` forbids crossing
  std::unique_ptr<world::Routes> routes;  // over the paths that avoid them
  std::unique_ptr<smt::WorldView> view;
  State initial;
  // What the checker replays against: the `require always traveled < X` (or `<=`) bound, if
  // the outline states one, and its `require final`.
  std::optional<std::int64_t> bound;
  bool strictBound = true;
};

// The outline to run: the root module's only outline (E0503 when there is none; the first
// when several, with a note naming it).
frontend::ast::Decl* findOutline(frontend::ast::Unit& unit, frontend::Diagnostics& diags);

// The value of every outline parameter, by the binding rules above; returns nothing after
// reporting E0501 or E0502 (also for `--max-length` given to an outline without an Int
// parameter `max_length`). `tampc check PLAN OUTLINE` binds with it too.
std::optional<std::map<std::string, smt::Value>> bindParameters(const frontend::ast::Decl& outline,
                                                                const world::World& world, const PlanRequest& request,
                                                                frontend::Diagnostics& diags);
// The bindings as the checker holds them (the same tags and encoding).
CheckValue checkValueOf(const smt::Value& v);
OutlineParams checkParams(const std::map<std::string, smt::Value>& bindings);

// Returns nothing after reporting errors: E0501, E0502 (bindings), E0510 (initial state) and
// E0506-E0509 (constructs the planner cannot ground, src/runtime/supported.h).
std::optional<PreparedOutline> prepareOutline(const frontend::ast::Unit& unit, const frontend::ast::Decl& outline,
                                              const world::World& world, const PlanRequest& request,
                                              frontend::Diagnostics& diags);

// The checker options for a plan of `prepared`: the bound, the allowed paths and the final goal.
CheckOptions checkOptionsFor(const PreparedOutline& prepared);

}  // namespace tampc::runtime
