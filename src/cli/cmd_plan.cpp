// `tampc OUTLINE.tp --domain D --scene S [--bind name=entity] [--max-length N]
//        [--max-backtracks N] [--emit text|json|html] [-o FILE] [--timeout SEC] [--ground-memory MB]`:
// plan with the incremental strategy (src/runtime/planner.h) or, with `--strategy global`, by
// one query of the whole outline (src/runtime/global.h), check the plan (replay.h), and print it. Exit 0 plan, 1 no plan, 2 bad input, 3 unknown/timeout/memory budget, 4 the
// checker rejected the plan (a bug in tampc, never printed as a plan).
#include <algorithm>
#include <charconv>
#include <chrono>
#include <type_traits>
#include <iostream>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include "cli/commands.h"
#include "cli/html.h"
#include "cli/progress.h"
#include "frontend/frontend.h"
#include "runtime/global.h"
#include "runtime/optimize.h"
#include "runtime/plan_writer.h"
#include "runtime/replay.h"
#include "runtime/planner_setup.h"
#include "world/loader.h"
#include "wp/limits.h"

namespace tampc::cli {
namespace {

// The search has ended and freed its memory, but glibc keeps freed chunks in the arena of the
// thread that ran it, scattered among the few still in use, and the replay checker then adds
// its own on top (the 1000-object bench world: a peak of 106 MB instead of the search's 90).
// Handing the free pages back makes the search's peak the process's.
void returnFreedMemory() {
#ifdef __GLIBC__
  malloc_trim(0);
#endif
}

bool usage(const std::string& message) {
  std::cerr << "tampc: error: " << message << " [E0601]\n";
  return false;
}

template <typename T>
bool numberOption(const Args& args, const char* name, std::optional<T>& out) {
  auto text = args.value(name);
  if (!text) return true;
  T value{};
  auto [end, error] = std::from_chars(text->data(), text->data() + text->size(), value);
  bool negative = false;
  if constexpr (std::is_signed_v<T>) negative = value < 0;
  if (error != std::errc() || end != text->data() + text->size() || negative)
    return usage(fmt::format("`--{} {}` is not a non-negative integer", name, *text));
  out = value;
  return true;
}

// `--optimize length`: each better plan on stderr as it comes (not with `--quiet`), the rounds
// with `--stats`.
runtime::PlanOutcome optimizeLength(const Args& args, const runtime::PreparedOutline& prepared,
                                    const runtime::PlanOptions& options, const frontend::SourceManager& sources,
                                    ProgressLine& progress, runtime::PlanFunction plan) {
  bool quiet = args.has("quiet");
  auto report = [&](std::int64_t length, double seconds) {
    progress.erase();
    if (!quiet) std::cerr << fmt::format("tampc: a plan of length {} after {:.3f} s\n", length, seconds);
  };
  auto optimum = runtime::optimizeLength(prepared.program, *prepared.view, prepared.initial, prepared.bindings, options,
                                         sources, report, plan);
  if (args.has("stats"))
    std::cerr << fmt::format("tampc: optimize: {} rounds, {} plans, {} proofs\n", optimum.stats.rounds,
                             optimum.stats.plans, optimum.stats.proofs);
  return std::move(optimum.outcome);
}

}  // namespace

int runPlan(const Args& args) {
  // `--timeout` counts from here: loading and preparing a large world (2 s at 2000 objects) are
  // part of what the user waits for, so the search gets what they left.
  const auto started = std::chrono::steady_clock::now();
  if (args.positional.size() != 1) return usage("give exactly one outline file"), kExitBadInput;
  auto domainPath = args.value("domain");
  auto scenePath = args.value("scene");
  if (!domainPath || !scenePath) return usage("planning needs `--domain FILE` and `--scene FILE`"), kExitBadInput;
  std::string format = args.value("emit").value_or("text");
  if (format != "text" && format != "json" && format != "html")
    return usage(fmt::format("`--emit {}` is not available; use `text`, `json` or `html`", format)), kExitBadInput;
  std::string strategy = args.value("strategy").value_or("incremental");
  if (strategy != "incremental" && strategy != "global")
    return usage(fmt::format("strategy `{}` is not available; use `incremental` or `global`", strategy)), kExitBadInput;
  runtime::PlanFunction plan = strategy == "global" ? runtime::planGlobal : runtime::planIncremental;
  std::optional<std::string> optimize = args.value("optimize");
  if (optimize && *optimize != "length")
    return usage(fmt::format("`--optimize {}` is not available; use `length`", *optimize)), kExitBadInput;

  runtime::PlanRequest request;
  request.binds = args.values("bind");
  std::optional<std::int64_t> maxLength;
  std::optional<std::uint64_t> maxBacktracks;
  std::optional<double> timeout;
  std::string timeoutError;
  if (!numberOption(args, "max-length", maxLength) || !numberOption(args, "max-backtracks", maxBacktracks))
    return kExitBadInput;
  if (!secondsOption(args, "timeout", timeout, timeoutError)) return usage(timeoutError), kExitBadInput;
  std::optional<std::size_t> groundMemory;
  if (!numberOption(args, "ground-memory", groundMemory)) return kExitBadInput;
  // In MB; shifted into bytes, so bounded well below the overflow (4 TB).
  if (groundMemory && (*groundMemory == 0 || *groundMemory > (std::size_t{1} << 22)))
    return usage(fmt::format("`--ground-memory {}` is not a number of megabytes from 1 to 4194304", *groundMemory)),
           kExitBadInput;
  request.maxLength = maxLength;

  frontend::SourceManager sources;
  frontend::Diagnostics diags(sources, std::cerr);
  frontend::LoadOptions loadOptions{args.values("include"), bundledRoot()};
  auto unit = frontend::loadUnit(args.positional.front(), sources, diags, loadOptions);
  diags.flush();
  if (!unit || diags.hasErrors()) return kExitBadInput;
  auto world = world::loadWorld(world::WorldFiles{*domainPath, scenePath, loadOptions}, sources, diags);
  diags.flush();
  if (!world) return kExitBadInput;
  frontend::ast::Decl* outline = runtime::findOutline(*unit, diags);
  diags.flush();
  if (!outline) return kExitBadInput;

  std::optional<runtime::PreparedOutline> prepared;
  runtime::PlanOutcome outcome;
  runtime::PlanOptions options;
  options.maxBacktracks = maxBacktracks;
  options.timeoutSeconds = timeout;
  if (groundMemory) options.solver.groundMemoryMB = *groundMemory;
  // Below kNoTimeLimit seconds, so the milliseconds fit; at least 1, since 0 means none.
  if (timeout) options.solver.timeoutMs = std::max(1u, static_cast<unsigned>(*timeout * 1000));
  ProgressLine progress(args, sources);
  if (progress.enabled()) options.progress = [&](const runtime::Progress& p) { progress.update(p); };
  try {
    prepared = runtime::prepareOutline(*unit, *outline, *world, request, diags);
    diags.flush();
    if (!prepared) return kExitBadInput;
    if (timeout) {
      // At least a millisecond: a search given none stops at once with the time-limit answer.
      double left = *timeout - std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      options.timeoutSeconds = std::max(left, 1e-3);
      options.solver.timeoutMs = std::max(1u, static_cast<unsigned>(*options.timeoutSeconds * 1000));
    }
    if (strategy == "global")
      if (auto unsupported = runtime::globalUnsupported(prepared->program)) {
        diags.report(frontend::DiagKind::PlanGlobalUnsupported, unsupported->span,
                     fmt::format("`--strategy global` cannot plan {}: {}; use `--strategy incremental`",
                                 unsupported->construct, unsupported->why));
        diags.flush();
        return kExitBadInput;
      }
    if (optimize) {
      if (!runtime::measuresTravel(prepared->initial))
        return usage(fmt::format("`--optimize length` minimises the stdlib's `traveled`, which outline `{}` "
                                 "does not have (import \"stdlib/tamp.tp\")",
                                 outline->name)),
               kExitBadInput;
      outcome = optimizeLength(args, *prepared, options, sources, progress, plan);
    } else {
      outcome = plan(prepared->program, *prepared->view, prepared->initial, prepared->bindings,
                                         options, sources);
    }
    progress.erase();
    returnFreedMemory();
  } catch (const wp::TermTooDeep& e) {
    progress.erase();
    wp::reportTooDeep(e, diags);
    diags.flush();
    return kExitBadInput;
  } catch (const smt::GroundError& e) {
    progress.erase();
    // prepareOutline refuses what the grounder cannot evaluate (runtime/supported.h), so a
    // GroundError here is a construct that check let through: a bug in tampc, not in the input.
    diags.flush();
    std::cerr << "tampc: internal error: the planner cannot ground outline `" << outline->name << "`: " << e.what()
              << "\n";
    return kExitInternal;
  }

  if (args.has("stats")) {
    const auto& st = outcome.stats;
    std::cerr << fmt::format("tampc: search: {} segments executed, {} queries and {} analysis checks ({} reached Z3), "
                             "{} backtracks, {} nogoods learned, {:.3f} s\n",
                             st.segments, st.queries, st.checks, st.z3Queries, st.backtracks, st.learned, st.seconds);
  }
  if (outcome.kind != runtime::PlanOutcome::Kind::Found) {
    std::string text = format == "json" ? runtime::writeNoPlanJson(outcome.noPlan, sources)
                                        : runtime::writeNoPlanText(outcome.noPlan, sources);
    if (format == "html") text = planPage(*world, *prepared, {}, outcome.noPlan, sources);
    if (!writeResult(args, text)) return kExitBadInput;
    return outcome.kind == runtime::PlanOutcome::Kind::NoPlan ? kExitNo : kExitUnknown;
  }
  // Every plan is replayed by the outline-aware checker (runtime/replay.h) before it is printed:
  // the outline's own actions and requirements, evaluated on the AST, not on the wp lowering or
  // the grounding the search used.
  runtime::OutlineReport report = runtime::checkOutlinePlan(outcome.plan, *unit, *outline, *world,
                                                            runtime::checkParams(prepared->bindings), sources);
  if (!report.valid()) {
    // A requirement the checker cannot judge is a limit of the checker, not a wrong plan; either
    // way the plan is not printed unchecked.
    bool unjudged = std::any_of(report.violations.begin(), report.violations.end(),
                                [](const runtime::Violation& v) { return v.rule == runtime::Rule::Unsupported; });
    std::cerr << "tampc: internal error: "
              << (unjudged ? "the checker cannot judge the plan found for outline `"
                           : "the plan found for outline `")
              << outline->name << (unjudged ? "`" : "` fails the checker") << "; it is not printed:\n";
    for (const auto& v : report.violations) std::cerr << "  " << v.describe() << "\n";
    return kExitInternal;
  }
  std::string text = format == "json"   ? runtime::writePlanJson(outcome.plan, *world)
                     : format == "html" ? planPage(*world, *prepared, &outcome.plan, {}, sources)
                                        : runtime::writePlanText(outcome.plan, *world);
  return writeResult(args, text) ? kExitOk : kExitBadInput;
}

}  // namespace tampc::cli
