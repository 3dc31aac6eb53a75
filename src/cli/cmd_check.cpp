// `tampc check PLAN.json [OUTLINE.tp] --domain D --scene S [--bind NAME=VALUE ...] [--max-length N]
// [--machine R] [--storage R]`: replay a stored plan and report every violation at its step in
// the JSON file. Exit 0 when the plan is valid, 1 when it breaks a rule, 2 when the plan, the
// outline, the world or the command line cannot be read.
//
// With an outline, the outline-aware check (src/runtime/replay.h): the plan is replayed against
// the outline's own actions and requirements; parameters are bound as `tampc OUTLINE.tp` binds
// them (runtime::bindParameters: `--bind`, `--max-length` for `max_length`, entity names, the
// thesis's region names), and the travel bound is the outline's own `require always`.
//
// Without one, the world rules (src/runtime/checker.h) and the thesis task's goal
// (pack_process_store.tp's `require final`): every waiting object processed by a run of the
// machine region and standing in the storage region at the end; the bound is the thesis's
// strict `total < max_length`.
#include <charconv>
#include <iostream>

#include "cli/commands.h"
#include "frontend/frontend.h"
#include "runtime/checker.h"
#include "runtime/plan_reader.h"
#include "runtime/planner_setup.h"
#include "runtime/replay.h"
#include "runtime/stdlib_symbols.h"
#include "world/loader.h"

namespace tampc::cli {
namespace {

frontend::DiagKind diagnosticFor(runtime::Rule rule) {
  switch (rule) {
    case runtime::Rule::Bound: return frontend::DiagKind::PlanOverBound;
    case runtime::Rule::Goal:
    case runtime::Rule::Unsupported: return frontend::DiagKind::PlanGoalNotMet;
    case runtime::Rule::Call: return frontend::DiagKind::PlanBadCall;
    case runtime::Rule::Requires: return frontend::DiagKind::PlanRequiresBroken;
    case runtime::Rule::Always: return frontend::DiagKind::PlanAlwaysBroken;
    case runtime::Rule::Path: return frontend::DiagKind::PlanPathBroken;
    case runtime::Rule::Move:
    case runtime::Rule::Length:
    case runtime::Rule::Pickup:
    case runtime::Rule::Place:
    case runtime::Rule::Entity: break;
  }
  return frontend::DiagKind::PlanStepViolation;
}

// The region an option names (or its default), or nothing after saying what is wrong.
// The default is the thesis's name for the region (stdlib_symbols.h).
std::optional<world::RegionId> regionOption(const Args& args, const char* option, const char* role,
                                            const world::Domain& domain) {
  std::string name = args.value(option).value_or(std::string(runtime::thesisRegionName(option).value_or("")));
  if (auto region = domain.findRegion(name)) return region;
  std::cerr << "tampc: error: domain `" << domain.name() << "` has no region `" << name << "` to serve as the "
            << role << "; name one with `--" << option << "` [E0601]\n";
  return std::nullopt;
}

bool usage(const std::string& message) {
  std::cerr << "tampc: error: " << message << " [E0601]\n";
  return false;
}

void reportViolations(const std::vector<runtime::Violation>& violations, const runtime::StoredPlan& stored,
                      frontend::Diagnostics& diags) {
  for (const auto& violation : violations) {
    frontend::Span span = violation.step == runtime::kFinalState || violation.step > stored.stepSpans.size()
                              ? stored.steps
                              : stored.stepSpans[violation.step - 1];
    diags.report(diagnosticFor(violation.rule), span, violation.describe());
  }
  diags.flush();
}

// The outline-aware check: the outline is loaded and bound before the plan is read, so that its
// errors come first, as in `tampc OUTLINE.tp`.
int checkWithOutline(const Args& args, const world::World& world, std::optional<std::int64_t> maxLength,
                     frontend::SourceManager& sources, frontend::Diagnostics& diags) {
  frontend::LoadOptions loadOptions{args.values("include"), bundledRoot()};
  auto unit = frontend::loadUnit(args.positional[1], sources, diags, loadOptions);
  diags.flush();
  if (!unit || diags.hasErrors()) return kExitBadInput;
  frontend::ast::Decl* outline = runtime::findOutline(*unit, diags);
  diags.flush();
  if (!outline) return kExitBadInput;
  runtime::PlanRequest request{args.values("bind"), maxLength};
  auto bindings = runtime::bindParameters(*outline, world, request, diags);
  diags.flush();
  if (!bindings) return kExitBadInput;

  auto file = frontend::readSource(args.positional.front(), sources, diags);
  std::optional<runtime::StoredPlan> stored;
  if (file) stored = runtime::readPlanJson(*file, sources, world, diags);
  diags.flush();
  if (!stored) return kExitBadInput;

  runtime::OutlineReport report =
      runtime::checkOutlinePlan(stored->plan, *unit, *outline, world, runtime::checkParams(*bindings), sources);
  reportViolations(report.violations, *stored, diags);
  if (!report.valid()) return kExitNo;
  std::cout << args.positional.front() << ": valid plan for outline " << outline->name << ": "
            << stored->plan.steps.size() << " steps, total length " << report.traveled << "\n";
  return kExitOk;
}

}  // namespace

int runCheck(const Args& args) {
  if (args.positional.empty() || args.positional.size() > 2)
    return usage("`check` takes a plan file and, optionally, the outline it was planned for"), kExitBadInput;
  auto domainPath = args.value("domain");
  auto scenePath = args.value("scene");
  if (!domainPath || !scenePath) return usage("`check` needs `--domain FILE` and `--scene FILE`"), kExitBadInput;
  bool withOutline = args.positional.size() == 2;
  if (withOutline && (args.has("machine") || args.has("storage")))
    return usage("`--machine` and `--storage` name the thesis goal's regions; with an outline, its `require final` "
                 "is the goal and `--bind` binds its parameters"),
           kExitBadInput;
  if (!withOutline && args.has("bind"))
    return usage("`--bind` binds an outline's parameters; give the outline after the plan"), kExitBadInput;
  std::optional<std::int64_t> maxLength;
  if (auto text = args.value("max-length")) {
    std::int64_t bound = 0;
    auto [end, error] = std::from_chars(text->data(), text->data() + text->size(), bound);
    if (error != std::errc() || end != text->data() + text->size() || bound < 0)
      return usage("`--max-length " + *text + "` is not a non-negative 64-bit integer"), kExitBadInput;
    maxLength = bound;
  }

  frontend::SourceManager sources;
  frontend::Diagnostics diags(sources, std::cerr);
  auto world = world::loadWorld(world::WorldFiles{*domainPath, scenePath, frontend::LoadOptions{{}, bundledRoot()}}, sources, diags);
  diags.flush();
  if (!world) return kExitBadInput;
  if (withOutline) return checkWithOutline(args, *world, maxLength, sources, diags);

  runtime::CheckOptions options;
  options.maxLength = maxLength;
  auto machine = regionOption(args, "machine", "machine", world->domain);
  auto storage = regionOption(args, "storage", "storage", world->domain);
  if (!machine || !storage) return kExitBadInput;

  auto file = frontend::readSource(args.positional.front(), sources, diags);
  std::optional<runtime::StoredPlan> stored;
  if (file) stored = runtime::readPlanJson(*file, sources, *world, diags);
  diags.flush();
  if (!stored) return kExitBadInput;

  options.goal = runtime::processedAndStored(*world, *machine, *storage);
  runtime::CheckReport report = runtime::checkPlan(stored->plan, *world, options);
  reportViolations(report.violations, *stored, diags);
  if (!report.valid()) return kExitNo;

  std::cout << args.positional.front() << ": valid plan for outline " << stored->plan.outline << ": "
            << stored->plan.steps.size() << " steps, total length " << report.final.traveled;
  if (options.maxLength) std::cout << ", below the bound " << *options.maxLength;
  std::cout << "\n";
  return kExitOk;
}

}  // namespace tampc::cli
