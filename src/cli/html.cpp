#include "cli/html.h"

#include <nlohmann/json.hpp>

#include "cli/viewer_page.h"

namespace tampc::cli {

namespace {

using Json = nlohmann::ordered_json;

std::string scriptSafe(const std::string& json) {
  std::string out;
  out.reserve(json.size());
  for (char c : json) {
    if (c == '<') out += "\\u003c";
    else out += c;
  }
  return out;
}

// Positions by name, as the script looks them up.
Json layoutJson(const world::Domain& d, const world::Layout& layout) {
  Json bases = Json::object(), slots = Json::object();
  for (std::size_t i = 0; i < d.bases().size(); ++i)
    bases[d.bases()[i].name] = Json::array({layout.bases[i].x, layout.bases[i].y});
  for (std::size_t i = 0; i < d.slots().size(); ++i)
    slots[d.slots()[i].name] = Json::array({layout.slots[i].x, layout.slots[i].y});
  return {{"radius", layout.radius}, {"bases", bases}, {"slots", slots}};
}

void replaceOnce(std::string& text, const std::string& marker, const std::string& with) {
  auto at = text.find(marker);
  if (at != std::string::npos) text.replace(at, marker.size(), with);
}

}  // namespace

std::string viewerPage(const world::World& world, const world::Routes& routes, const ViewerInput& input) {
  world::Layout layout = world::layoutDomain(world.domain);
  Json worldJson = Json::parse(world::formatJson(world, routes));
  worldJson.erase("distance");  // n² entries the page never reads; the drawing has the routes it shows
  Json data = {{"world", std::move(worldJson)},
               {"layout", layoutJson(world.domain, layout)},
               {"plan", input.planJson.empty() ? Json() : Json::parse(input.planJson)},
               {"noplan", input.noPlanJson.empty() ? Json() : Json::parse(input.noPlanJson)},
               {"message", input.noPlanMessage},
               {"bound", input.bound ? Json(*input.bound) : Json()}};
  std::string page(kViewerPage);
  // The data goes in last, so that no marker text inside it is ever replaced.
  std::string title = world::escapeXml(input.title);
  replaceOnce(page, "@TITLE@", title);
  replaceOnce(page, "@TITLE@", title);
  replaceOnce(page, "@SVG@", world::formatSvg(world, routes, layout, input.svg));
  replaceOnce(page, "@DATA@", scriptSafe(data.dump()));
  return page;
}

std::string planPage(const world::World& world, const runtime::PreparedOutline& prepared, const runtime::Plan* plan,
                     const runtime::NoPlan& noPlan, const frontend::SourceManager& sources) {
  ViewerInput input;
  std::string outline = plan ? plan->outline : noPlan.outline;
  input.title = "outline " + outline + " on domain " + world.domain.name() +
                (world.scene ? ", scene " + world.scene->name() : std::string());
  if (plan) {
    input.planJson = runtime::writePlanJson(*plan, world);
  } else {
    input.noPlanJson = runtime::writeNoPlanJson(noPlan, sources);
    input.noPlanMessage = runtime::writeNoPlanText(noPlan, sources);
  }
  input.bound = prepared.bound;
  for (const auto& [name, value] : prepared.bindings)
    if (value.tag == smt::Value::Tag::Entity && value.sort == smt::BaseSort::Region) {
      auto& role = input.svg.roles[value.index()];
      role += (role.empty() ? "" : ", ") + name;
    }
  world::Routes routes = world::Routes::compute(world.domain);
  return viewerPage(world, routes, input);
}

}  // namespace tampc::cli
