// `tampc check PLAN.json --domain D --scene S [--max-length N] [--machine R] [--storage R]`:
// replay a stored plan against the world rules (src/runtime/checker.h) and report every
// violation at its step in the JSON file. Exit 0 when the plan is valid, 1 when it breaks a rule,
// 2 when the plan, the world or the command line cannot be read.
//
// With no outline at hand, the goal is the thesis task's (pack_process_store.tp's
// `require final`): every waiting object processed by a run of the machine region and standing
// in the storage region at the end; the bound is the thesis's strict `total < max_length`.
#include <charconv>
#include <iostream>

#include "cli/commands.h"
#include "frontend/frontend.h"
#include "runtime/checker.h"
#include "runtime/plan_reader.h"
#include "runtime/stdlib_symbols.h"
#include "world/loader.h"

namespace tampc::cli {
namespace {

// The thesis's region names (thesis-configs/README.md), which its files use unchanged.

frontend::DiagKind diagnosticFor(runtime::Rule rule) {
  switch (rule) {
    case runtime::Rule::Bound: return frontend::DiagKind::PlanOverBound;
    case runtime::Rule::Goal:
    case runtime::Rule::Unsupported: return frontend::DiagKind::PlanGoalNotMet;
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

}  // namespace

int runCheck(const Args& args) {
  if (args.positional.size() != 1) {
    std::cerr << "tampc: error: `check` takes exactly one plan file [E0601]\n";
    return kExitBadInput;
  }
  auto domainPath = args.value("domain");
  auto scenePath = args.value("scene");
  if (!domainPath || !scenePath) {
    std::cerr << "tampc: error: `check` needs `--domain FILE` and `--scene FILE` [E0601]\n";
    return kExitBadInput;
  }
  runtime::CheckOptions options;
  if (auto text = args.value("max-length")) {
    std::int64_t bound = 0;
    auto [end, error] = std::from_chars(text->data(), text->data() + text->size(), bound);
    if (error != std::errc() || end != text->data() + text->size() || bound < 0) {
      std::cerr << "tampc: error: `--max-length " << *text
                << "` is not a non-negative 64-bit integer [E0601]\n";
      return kExitBadInput;
    }
    options.maxLength = bound;
  }

  frontend::SourceManager sources;
  frontend::Diagnostics diags(sources, std::cerr);
  auto world = world::loadWorld(world::WorldFiles{*domainPath, scenePath, frontend::LoadOptions{{}, bundledRoot()}}, sources, diags);
  diags.flush();
  if (!world) return kExitBadInput;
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
  for (const auto& violation : report.violations) {
    frontend::Span span = violation.step == runtime::kFinalState ? stored->steps : stored->stepSpans[violation.step - 1];
    diags.report(diagnosticFor(violation.rule), span, violation.describe());
  }
  diags.flush();
  if (!report.valid()) return kExitNo;

  std::cout << args.positional.front() << ": valid plan for outline " << stored->plan.outline << ": "
            << stored->plan.steps.size() << " steps, total length " << report.final.traveled;
  if (options.maxLength) std::cout << ", below the bound " << *options.maxLength;
  std::cout << "\n";
  return kExitOk;
}

}  // namespace tampc::cli
