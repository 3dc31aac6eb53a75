#include "runtime/final_check.h"

#include <fmt/format.h>

#include <algorithm>
#include <optional>

namespace tampc::runtime {

namespace {

// HOOK (issue 18): the outline-aware replay of a plan with CallSteps. When
// `checkOutlinePlan` (helper `replay`, src/runtime/replay*.h) lands, call it here with the
// unit, the outline, the prepared bindings and the plan, and return its report; until then
// there is no checker for such a plan, and nothing answers.
std::optional<CheckReport> replayAgainstOutline(const frontend::ast::Unit& /*unit*/,
                                                const frontend::ast::Decl& /*outline*/,
                                                const PreparedOutline& /*prepared*/, const Plan& /*plan*/) {
  return std::nullopt;
}

FinalCheck verdictOf(CheckReport report) {
  FinalCheck out;
  if (report.valid()) return out;
  bool unjudged = std::any_of(report.violations.begin(), report.violations.end(),
                              [](const Violation& v) { return v.rule == Rule::Unsupported; });
  out.kind = unjudged ? FinalCheck::Kind::Unjudged : FinalCheck::Kind::Rejected;
  out.violations = std::move(report.violations);
  return out;
}

}  // namespace

FinalCheck checkFoundPlan(const frontend::ast::Unit& unit, const frontend::ast::Decl& outline,
                          const PreparedOutline& prepared, const Plan& plan) {
  auto call = std::find_if(plan.steps.begin(), plan.steps.end(),
                           [](const Step& s) { return std::holds_alternative<CallStep>(s.action); });
  if (call == plan.steps.end()) {
    const world::World& world = prepared.view->world();
    return verdictOf(checkPlan(plan, world, checkOptionsFor(prepared)));
  }
  if (auto report = replayAgainstOutline(unit, outline, prepared, plan)) return verdictOf(std::move(*report));
  FinalCheck out;
  out.kind = FinalCheck::Kind::Unchecked;
  out.reason = fmt::format(
      "step {} calls `{}`, an action of the outline that the plan checker cannot replay without the outline's "
      "definitions (the outline-aware checker is not part of this build)",
      static_cast<std::size_t>(call - plan.steps.begin()) + 1, std::get<CallStep>(call->action).action);
  return out;
}

}  // namespace tampc::runtime
