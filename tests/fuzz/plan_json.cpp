// Fuzz target `plan_json`: a stored plan through the plan reader (runtime/plan_reader.h, the
// one public entry `tampc check` uses, so the target follows the format as it grows), then, for a
// plan that reads, the plan checker and the JSON writer.
//
// The plan is read against each of the plan-checking goldens' worlds (tests/golden/plancheck/
// worlds), loaded once, so that the names in the seeds resolve. Expected: diagnostics or a plan;
// a plan the reader accepts is checked without crashing, and the JSON the writer makes of it reads
// back (a writer/reader disagreement aborts, so it is reported like a crash).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "fuzz_input.h"
#include "runtime/checker.h"
#include "runtime/plan_reader.h"
#include "runtime/plan_writer.h"
#include "world/loader.h"

namespace {

using namespace tampc;

std::vector<world::World> worlds;

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const std::string folder = std::string(TAMPC_SOURCE_ROOT) + "/tests/golden/plancheck/worlds/";
  for (const char* name : {"little", "primer"}) {
    frontend::SourceManager sources;
    frontend::Diagnostics diags(sources, std::cerr);
    auto world = world::loadWorld(world::WorldFiles{folder + name + ".domain", folder + name + ".scene"}, sources, diags);
    if (!world) std::abort();
    worlds.push_back(std::move(*world));
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  for (const auto& world : worlds) {
    frontend::SourceManager sources;
    frontend::Diagnostics diags(sources, fuzz::diagnosticStream());
    frontend::FileId file = sources.add("plan.json", text);
    auto stored = runtime::readPlanJson(file, sources, world, diags);
    diags.flush();
    if (!stored) continue;
    runtime::CheckReport report = runtime::checkPlan(stored->plan, world, runtime::CheckOptions{});
    (void)report;
    std::string written = runtime::writePlanJson(stored->plan, world);
    frontend::SourceManager againSources;
    frontend::Diagnostics againDiags(againSources, fuzz::diagnosticStream());
    frontend::FileId again = againSources.add("written.json", written);
    if (!runtime::readPlanJson(again, againSources, world, againDiags)) {
      std::fprintf(stderr, "a plan the reader accepted was written as JSON it rejects:\n%s\n", written.c_str());
      std::abort();
    }
  }
  return 0;
}
