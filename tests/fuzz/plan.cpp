// Fuzz target `plan`: the planner on a fuzzed world with a fixed outline
// (outlines/pack_process_store.tp, the thesis task), as `tampc OUTLINE.tp --domain D --scene S
// --max-length 300` runs it, with small effort limits so that one input takes at most about a
// second: a 1 s deadline, 10 backtracks, 200 ms per Z3 query, a tenth of the finite search's
// default effort and 100 rounds of a `while exists`.
//
// Input: a world as the `world_*` targets take it (domain, then optionally `%%` and the scene;
// without a scene part the domain's file must hold the scene too).
// The outline's `machine` and `storage` bind as on the command line (an entity of that name, or
// the thesis's region names); a world with neither gets its first and last region, so that any
// world with regions is planned on. Expected: a plan that the checker accepts, "no plan", or
// "unknown"; a plan the checker rejects (the CLI's exit 4) aborts, as do a crash, a sanitizer
// report, an escaping exception (such as smt::GroundError) or a hang.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>

#include "frontend/frontend.h"
#include "fuzz_input.h"
#include "runtime/checker.h"
#include "runtime/planner_setup.h"
#include "world/loader.h"

namespace {

using namespace tampc;

const std::string kOutline = std::string(TAMPC_SOURCE_ROOT) + "/outlines/pack_process_store.tp";

// `--bind parameter=REGION` unless the world has a region the parameter binds to by itself.
void bindRegion(const world::World& world, const char* parameter, const char* thesisName, bool first,
                std::vector<std::string>& binds) {
  const auto& regions = world.domain.regions();
  if (regions.empty()) return;
  for (const auto& r : regions)
    if (r.name == parameter || r.name == thesisName) return;
  binds.push_back(std::string(parameter) + "=" + (first ? regions.front() : regions.back()).name);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto parts = fuzz::splitInput(data, size);
  frontend::SourceManager sources;
  frontend::Diagnostics diags(sources, fuzz::diagnosticStream());
  // The outline is loaded each time (a few milliseconds) so that its spans and the world's share
  // one source manager, as in a tampc run.
  auto unit = frontend::loadUnit(kOutline, sources, diags, frontend::LoadOptions{{}, TAMPC_SOURCE_ROOT});
  if (!unit || diags.hasErrors()) std::abort();
  frontend::FileId domainFile = sources.add("domain", parts[0]);
  // Planning needs a scene (the CLI requires `--scene`): with no scene part, the domain's file is
  // given as the scene too, as `--domain F --scene F` does.
  frontend::FileId sceneFile = parts.size() > 1 ? sources.add("scene", parts[1]) : domainFile;
  auto world = world::loadWorld(domainFile, sceneFile, sources, diags);
  diags.flush();
  if (!world) return 0;
  frontend::ast::Decl* outline = runtime::findOutline(*unit, diags);
  if (outline == nullptr) std::abort();

  runtime::PlanRequest request;
  request.maxLength = 300;
  bindRegion(*world, "machine", "masina_za_obradu", true, request.binds);
  bindRegion(*world, "storage", "skladiste", false, request.binds);
  auto prepared = runtime::prepareOutline(*unit, *outline, *world, request, diags);
  diags.flush();
  if (!prepared) return 0;

  runtime::PlanOptions options;
  options.timeoutSeconds = 1.0;
  options.maxBacktracks = 10;
  options.solver.timeoutMs = 200;
  options.solver.effortLimit = 20000;
  options.whileLimit = 100;
  runtime::PlanOutcome outcome = runtime::planIncremental(prepared->program, *prepared->view, prepared->initial,
                                                          prepared->bindings, options, sources);
  if (outcome.kind != runtime::PlanOutcome::Kind::Found) {
    std::string text = runtime::writeNoPlanText(outcome.noPlan, sources);
    if (fuzz::verbose()) std::cerr << text;
    return 0;
  }
  runtime::CheckReport report = runtime::checkPlan(outcome.plan, *world, runtime::checkOptionsFor(*prepared));
  if (!report.valid()) {
    std::fprintf(stderr, "the planner's plan fails the checker (tampc would exit 4):\n");
    for (const auto& v : report.violations) std::fprintf(stderr, "  %s\n", v.describe().c_str());
    std::abort();
  }
  std::string text = runtime::writePlanText(outcome.plan, *world);
  if (fuzz::verbose()) std::cerr << text;
  return 0;
}
