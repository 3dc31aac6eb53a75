#pragma once
// The three ways `tampc world` shows a world (docs/world-format.md): a readable summary, JSON
// for tools, and our own syntax (`--emit tp`), which loads back into the same world.
#include <string>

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

}  // namespace tampc::world
