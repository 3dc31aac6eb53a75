// Fuzz targets `world_thesis` and `world_native` (one source, two corpora): a domain and an
// optional scene through the world loader, as `tampc world --domain D --scene S --emit ...`
// takes them, in either format (the loader tells them apart by content, so one target could do
// both; two corpora keep the fuzzer near each format's grammar).
//
// Input: the domain text, then optionally a `%%` line and the scene text (fuzz_input.h). With no
// scene part only the domain file is given, as `tampc world --domain D` does (a scene in it,
// which our syntax allows, is loaded too).
// A world that loads is printed in all three forms, and its `--emit tp` text must load back into
// a world that prints the same (docs/world-format.md promises that); a difference aborts, so it
// is reported like a crash.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>

#include "fuzz_input.h"
#include "world/loader.h"
#include "world/print.h"

namespace {

using namespace tampc;

std::optional<world::World> load(frontend::SourceManager& sources, frontend::Diagnostics& diags,
                                 const std::string& domainPath, const std::string& domain,
                                 const std::optional<std::string>& scene) {
  frontend::FileId domainFile = sources.add(domainPath, domain);
  std::optional<frontend::FileId> sceneFile;
  if (scene) sceneFile = sources.add("scene", *scene);
  auto result = world::loadWorld(domainFile, sceneFile, sources, diags);
  diags.flush();
  return result;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto parts = fuzz::splitInput(data, size);
  std::optional<std::string> scene;
  if (parts.size() > 1) scene = parts[1];

  frontend::SourceManager sources;
  frontend::Diagnostics diags(sources, fuzz::diagnosticStream());
  auto world = load(sources, diags, "domain", parts[0], scene);
  if (!world) return 0;
  world::Routes routes = world::Routes::compute(world->domain);
  std::string summary = world::formatSummary(*world, routes);
  std::string json = world::formatJson(*world, routes);
  std::string tp = world::formatTp(*world);

  frontend::SourceManager againSources;
  frontend::Diagnostics againDiags(againSources, fuzz::diagnosticStream());
  auto again = load(againSources, againDiags, "printed.tp", tp, std::nullopt);
  if (!again || againDiags.hasErrors() || world::formatTp(*again) != tp) {
    std::fprintf(stderr, "world printed with --emit tp does not load back the same:\n%s\n", tp.c_str());
    std::abort();
  }
  return 0;
}
