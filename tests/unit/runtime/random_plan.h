#pragma once
// Planning one outline on one random world (random_worlds.h) and judging the plan, for the
// property tests that compare the planner with a brute force (test_property.cpp,
// test_if_property.cpp, test_user_action_property.cpp). The outline is a file below the source
// root, or a generated text parsed after stdlib/tamp.tp; the plan is judged by the world rules
// (runtime/checker.h) or by the outline's own replay (runtime/replay.h).
#include <doctest/doctest.h>

#include <array>
#include <cstdint>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "frontend/frontend.h"
#include "random_worlds.h"
#include "runtime/checker.h"
#include "runtime/global.h"
#include "runtime/optimize.h"
#include "runtime/planner_setup.h"
#include "runtime/replay.h"
#include "world/loader.h"

namespace tampc::testing {

struct PlannerAnswer {
  runtime::PlanOutcome::Kind kind = runtime::PlanOutcome::Kind::Unknown;
  bool checkerAccepts = false;
  std::int64_t total = 0;
  std::optional<runtime::Optimality> optimality;  // with `optimize`
  std::string problems;  // diagnostics and checker violations, for the failure message
  std::array<std::size_t, runtime::kNogoodKinds> nogoods{};
};

enum class Judge { WorldRules, OutlineReplay };

struct RandomPlanRequest {
  std::string outlinePath;  // below the source root, or empty: outlineText after the stdlib
  std::string outlineText;
  std::vector<std::string> binds;
  Judge judge = Judge::WorldRules;
  runtime::PlanOptions options;
  bool optimize = false;  // `--optimize length` (optimize.h)
  bool global = false;    // `--strategy global` (global.h)
};

inline PlannerAnswer planRandomWorld(const RandomWorld& w, RandomPlanRequest r) {
  PlannerAnswer answer;
  frontend::SourceManager sources;
  std::ostringstream err;
  frontend::Diagnostics diags(sources, err);
  const std::string root = TAMPC_SOURCE_ROOT;
  std::optional<frontend::ast::Unit> unit;
  if (!r.outlinePath.empty()) {
    unit = frontend::loadUnit(root + "/" + r.outlinePath, sources, diags, {{}, root});
  } else {
    auto stdlib = frontend::readSource(root + "/stdlib/tamp.tp", sources, diags);
    REQUIRE(stdlib);
    unit.emplace();
    unit->modules.push_back(frontend::parseModule(*stdlib, sources, diags));
    unit->modules.push_back(frontend::parseModule(sources.add("generated.tp", r.outlineText), sources, diags));
    frontend::checkUnit(*unit, diags);
    if (diags.hasErrors()) unit.reset();
  }
  frontend::FileId file = sources.add("random.tp", w.text);
  auto world = world::loadWorld(file, file, sources, diags);
  frontend::ast::Decl* outline = unit ? runtime::findOutline(*unit, diags) : nullptr;
  std::optional<runtime::PreparedOutline> prepared;
  if (outline && world) {
    runtime::PlanRequest request;
    request.maxLength = w.maxLength;
    request.binds = r.binds;
    prepared = runtime::prepareOutline(*unit, *outline, *world, request, diags);
  }
  diags.flush();
  if (!prepared) {
    answer.problems = err.str();
    return answer;
  }
  // A hang is a failure with a message, not a stuck test; the limit is generous (a sanitizer
  // build on a loaded machine), never what decides a verdict.
  r.options.timeoutSeconds = 90;
  runtime::PlanFunction plan = r.global ? runtime::planGlobal : runtime::planIncremental;
  auto outcome = r.optimize ? runtime::optimizeLength(prepared->program, *prepared->view, prepared->initial,
                                                      prepared->bindings, r.options, sources, {}, plan)
                                  .outcome
                            : plan(prepared->program, *prepared->view, prepared->initial, prepared->bindings,
                                   r.options, sources);
  answer.kind = outcome.kind;
  answer.nogoods = outcome.stats.nogoods;
  if (outcome.kind != runtime::PlanOutcome::Kind::Found) return answer;
  answer.total = outcome.plan.totalLength();
  answer.optimality = outcome.plan.optimality;
  std::vector<runtime::Violation> violations;
  if (r.judge == Judge::WorldRules) {
    violations = runtime::checkPlan(outcome.plan, *world, runtime::checkOptionsFor(*prepared)).violations;
  } else {
    violations = runtime::checkOutlinePlan(outcome.plan, *unit, *outline, *world,
                                           runtime::checkParams(prepared->bindings), sources)
                     .violations;
  }
  answer.checkerAccepts = violations.empty();
  for (const auto& v : violations) answer.problems += v.describe() + "\n";
  return answer;
}

}  // namespace tampc::testing
