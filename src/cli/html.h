#pragma once
// The HTML viewer (docs/viewer.md): one self-contained page, the world's drawing
// (world/print_svg.cpp) with the plan's steps animated over it, or with a no-plan answer and the
// entities it names marked. Nothing in the page is fetched from the network; its script and
// styles come from src/cli/viewer.html, compiled into the binary.
//
// Expects: the JSON texts the other emitters write (world/print.h's formatJson, and
// plan_writer.h's plan or no-plan JSON). Guarantees: the data is embedded so that no text in it
// can end the script element or open markup (every `<` is written `\u003c`).
#include <optional>
#include <string>

#include "runtime/plan_writer.h"
#include "runtime/planner_setup.h"
#include "world/print.h"

namespace tampc::cli {

struct ViewerInput {
  std::string title;          // the page's heading
  std::string planJson;       // a plan (docs/plan-format.md), or empty
  std::string noPlanJson;     // a no-plan answer, when there is no plan
  std::string noPlanMessage;  // its text form, shown as written
  std::optional<std::int64_t> bound;  // the travel bound, if the outline has one
  world::SvgOptions svg;
};

std::string viewerPage(const world::World& world, const world::Routes& routes, const ViewerInput& input);

// The page of a planning run: `plan` when one was found, else `noPlan`. The outline's Region
// parameters are the regions' roles in the drawing, and its travel bound is shown.
std::string planPage(const world::World& world, const runtime::PreparedOutline& prepared, const runtime::Plan* plan,
                     const runtime::NoPlan& noPlan, const frontend::SourceManager& sources);

}  // namespace tampc::cli
