#pragma once
// Loading a world: the domain file and the optional scene file, each in the thesis `.txt` format
// or in our own syntax, detected from the content and never from the file name
// (docs/world-format.md). Domain and scene may also share one file of our syntax.
//
// After loading, warnings point at parts of the world that no plan can use: a base the robot
// cannot reach (W0301) and a region without slots (W0302).
#include <optional>
#include <string>
#include <string_view>

#include "frontend/diagnostics.h"
#include "frontend/frontend.h"
#include "world/world.h"

namespace tampc::world {

enum class Format { Thesis, Native };

// Our syntax when the first thing in the file (after comments) is a declaration keyword; the
// thesis format when some line is (meant to be) a thesis section header; otherwise nothing.
std::optional<Format> detectFormat(std::string_view text);

struct WorldFiles {
  std::string domain;
  std::optional<std::string> scene;
  frontend::LoadOptions imports{};  // where a world file's `import` looks, after the importing file's folder
};

// Reads the files and loads the world. Returns nothing after reporting errors. A file in our
// syntax may `import` others, as outlines do (the same search path, cycle and error rules,
// frontend.h): its domain or scene may stand in an imported file, so scenes can share a domain.
std::optional<World> loadWorld(const WorldFiles& files, frontend::SourceManager& sources,
                               frontend::Diagnostics& diags);

// The same for files already registered in `sources` (the scene may be the domain's file).
std::optional<World> loadWorld(frontend::FileId domainFile, std::optional<frontend::FileId> sceneFile,
                               frontend::SourceManager& sources, frontend::Diagnostics& diags,
                               const frontend::LoadOptions& imports = {});

}  // namespace tampc::world
