#include "runtime/restriction.h"

#include <fmt/format.h>

#include <algorithm>

namespace tampc::runtime {

namespace {

void dropAssertsAt(wp::gcl::Block& block, frontend::Span span) {
  for (auto& command : block) {
    if (std::holds_alternative<wp::gcl::Assert>(command.node) && command.span == span) command.node = wp::gcl::Skip{};
    if (auto* call = std::get_if<wp::gcl::Call>(&command.node)) dropAssertsAt(call->body, span);
    if (auto* branching = std::get_if<wp::gcl::If>(&command.node))
      for (auto& branch : branching->branches) dropAssertsAt(branch.body, span);
    if (auto* loop = std::get_if<wp::gcl::Do>(&command.node))
      for (auto& branch : loop->branches) dropAssertsAt(branch.body, span);
  }
}

}  // namespace

OutlineProgram withoutAssertsAt(const OutlineProgram& program, frontend::Span span) {
  return rebuiltWith(program, [&](wp::gcl::Block& body) { dropAssertsAt(body, span); });
}

void tryRestriction(PlanOutcome& outcome, const OutlineProgram& program, const smt::WorldView& view,
                    const State& initial, const std::map<std::string, smt::Value>& bindings, const PlanOptions& options,
                    const frontend::SourceManager& sources) {
  auto restriction = std::move(outcome.noPlan.restriction);
  outcome.noPlan.restriction.reset();
  if (outcome.kind != PlanOutcome::Kind::NoPlan || !restriction || !restriction->source.valid()) return;
  // A second search that may do as much work as the first, and 100 queries or checks more:
  // enough to get past the conflict that ended the first when the restriction was its cause (the
  // shipped cases need 5 to 160), and a no-plan answer costs at most about twice its search.
  // Work is counted, not time: a clock-based bound made the answer depend on the machine's load
  // (the same no-plan named the restriction on a quiet machine and not on a busy one). Counting
  // backtracks instead let a search with few backtracks but long analyses run four times as long
  // as the first (the thesis's mutual-blocking case). Only the user's --timeout is a clock.
  PlanOptions without = options;
  without.keepLearned = nullptr;  // the program without the clause has more plans: nothing carries over
  without.triesRestrictions = false;
  std::uint64_t work = outcome.stats.queries + outcome.stats.checks + 100;
  without.maxWork = options.maxWork ? std::min(*options.maxWork, work) : work;
  if (options.timeoutSeconds) {
    double left = *options.timeoutSeconds - outcome.stats.seconds;
    if (left <= 0) return;
    without.timeoutSeconds = left;
  }
  OutlineProgram dropped = withoutAssertsAt(program, restriction->source);
  PlanOutcome other = planIncremental(dropped, view, initial, bindings, without, sources);
  std::string effect;
  if (other.kind == PlanOutcome::Kind::Found) effect = "without it the outline has a plan";
  else if (other.kind == PlanOutcome::Kind::NoPlan &&
           (other.noPlan.source != outcome.noPlan.source || other.noPlan.iteration != outcome.noPlan.iteration))
    effect = "without it the search fails elsewhere";
  else return;
  NoPlan& noPlan = outcome.noPlan;
  noPlan.reason = fmt::format("{} `{}` in {} leaves no way through {}; {}", restriction->origin,
                              restriction->requirement, restriction->where, restriction->after, effect);
  noPlan.requirement = restriction->requirement;
  noPlan.source = restriction->source;
  outcome.stats.backtracks += other.stats.backtracks;
  outcome.stats.queries += other.stats.queries;
  outcome.stats.checks += other.stats.checks;
}

}  // namespace tampc::runtime
