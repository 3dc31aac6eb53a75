#pragma once
// The ways `tampc world` shows a world (docs/world-format.md): a readable summary, JSON for
// tools, our own syntax (`--emit tp`), which loads back into the same world, and a drawing
// (`--emit svg`, print_svg.cpp; the HTML viewer embeds it, docs/viewer.md).
#include <cstdint>
#include <map>
#include <string>
#include <string_view>

#include "world/layout.h"

#include "world/routes.h"
#include "world/world.h"

namespace tampc::world {

// Counts, each region with its bases and slots, paths, blocking pairs, shortest distances,
// objects and where they stand, and what the robot cannot reach.
std::string formatSummary(const World& world, const Routes& routes);

// `{"regions":[…], "areas":[…], "bases":[…], "slots":[…], "paths":[…], "blocks":[…],
// "objects":[…], "robot":"b0", "distance":{…}}`; `routes` gives the distances.
std::string formatJson(const World& world, const Routes& routes);

// The world in our syntax: a `domain` and, if there is one, its `scene`.
std::string formatTp(const World& world);

struct SvgOptions {
  // Regions that play a role in the outline (`machine`, `storage`): named beside the region and
  // drawn with a double border. Keyed by RegionId::index.
  std::map<std::uint32_t, std::string> roles;
};

// `text` with `&`, `<`, `>` and `"` escaped, for XML and HTML text and attribute values.
std::string escapeXml(std::string_view text);

// A standalone `<svg>` element (it needs no XML prolog) of the domain and, if there is one, the
// scene's initial state.
std::string formatSvg(const World& world, const Routes& routes, const Layout& layout, const SvgOptions& options);

}  // namespace tampc::world
