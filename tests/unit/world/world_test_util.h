#pragma once
// Helpers for the world unit tests: load worlds from text without touching the disk.
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "frontend/diagnostics.h"
#include "world/loader.h"

namespace tampc::world::test {

// One load: its own sources and diagnostics, so every test case starts clean.
struct Load {
  frontend::SourceManager sources;
  std::ostringstream stream;
  frontend::Diagnostics diags{sources, stream};
  std::optional<World> world;

  std::vector<std::string> codes() const {
    std::vector<std::string> result;
    for (const auto& d : diags.reported()) result.emplace_back(frontend::diagInfo(d.kind).code);
    return result;
  }
  std::string text() {
    diags.flush();
    return stream.str();
  }
};

inline std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

inline std::string thesisPath(const std::string& name) {
  return std::string(TAMPC_SOURCE_ROOT) + "/examples/thesis/" + name;
}

// Loads `domainText` (and `sceneText`, if given) registered under the given names.
inline void loadTexts(Load& load, const std::string& domainName, const std::string& domainText,
                      const std::optional<std::string>& sceneName = std::nullopt,
                      const std::string& sceneText = "") {
  auto domain = load.sources.add(domainName, domainText);
  std::optional<frontend::FileId> scene;
  if (sceneName) scene = load.sources.add(*sceneName, sceneText);
  load.world = loadWorld(domain, scene, load.sources, load.diags);
}

}  // namespace tampc::world::test
