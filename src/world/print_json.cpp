#include <nlohmann/json.hpp>

#include "world/print.h"

namespace tampc::world {

namespace {

using Json = nlohmann::ordered_json;

Json pointJson(const Point& at) { return Json::array({at.x, at.y}); }

// One element per line, so that diffs of large worlds stay readable.
void appendArray(std::string& out, const char* key, const std::vector<Json>& items, bool last) {
  out += "  " + Json(key).dump() + ": [";
  for (std::size_t i = 0; i < items.size(); ++i) out += (i == 0 ? "\n    " : ",\n    ") + items[i].dump();
  out += items.empty() ? "]" : "\n  ]";
  out += last ? "\n" : ",\n";
}

}  // namespace

std::string formatJson(const World& world, const Routes& routes) {
  const Domain& d = world.domain;
  std::vector<Json> regions, areas, bases, slots, paths, blocks, objects;
  for (const auto& r : d.regions()) {
    Json j = {{"name", r.name}};
    if (r.at) j["at"] = pointJson(*r.at);
    regions.push_back(std::move(j));
  }
  for (const auto& a : d.areas()) areas.push_back(Json(a.name));
  for (const auto& b : d.bases()) {
    Json j = {{"name", b.name}, {"region", d.region(b.region).name}};
    if (b.at) j["at"] = pointJson(*b.at);
    bases.push_back(std::move(j));
  }
  for (const auto& s : d.slots()) {
    Json j = {{"name", s.name}, {"base", d.base(s.base).name}};
    if (s.at) j["at"] = pointJson(*s.at);
    slots.push_back(std::move(j));
  }
  for (const auto& p : d.paths()) {
    Json crosses = Json::array();
    for (AreaId area : p.crosses) crosses.push_back(d.area(area).name);
    paths.push_back(Json{{"from", d.base(p.a).name}, {"to", d.base(p.b).name}, {"length", p.length}, {"crosses", crosses}});
  }
  for (const auto& b : d.blockings()) blocks.push_back(Json::array({d.slot(b.blocker).name, d.slot(b.blocked).name}));

  if (world.scene) {
    for (const auto& o : world.scene->objects()) {
      Json j = {{"name", o.name}, {"slot", o.slot ? Json(d.slot(*o.slot).name) : Json(nullptr)}, {"size", o.size},
                {"waiting", o.waiting}};
      if (o.held()) j["held"] = true;
      if (!o.attributes.empty()) {
        Json attrs = Json::object();
        for (const auto& attr : o.attributes) attrs[attr.name] = attr.value;
        j["attributes"] = std::move(attrs);
      }
      objects.push_back(std::move(j));
    }
  }

  std::string out = "{\n";
  appendArray(out, "regions", regions, false);
  appendArray(out, "areas", areas, false);
  appendArray(out, "bases", bases, false);
  appendArray(out, "slots", slots, false);
  appendArray(out, "paths", paths, false);
  appendArray(out, "blocks", blocks, false);
  if (world.scene) {
    appendArray(out, "objects", objects, false);
    out += "  \"robot\": " + Json(d.base(world.scene->robot()).name).dump() + ",\n";
  }
  out += "  \"distance\": {";
  for (std::uint32_t from = 0; from < d.bases().size(); ++from) {
    Json row = Json::object();
    for (std::uint32_t to = 0; to < d.bases().size(); ++to)
      if (auto length = routes.distance(BaseId{from}, BaseId{to})) row[d.bases()[to].name] = *length;
    out += (from == 0 ? "\n    " : ",\n    ") + Json(d.bases()[from].name).dump() + ": " + row.dump();
  }
  out += d.bases().empty() ? "}\n}\n" : "\n  }\n}\n";
  return out;
}

}  // namespace tampc::world
