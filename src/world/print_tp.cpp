#include <fmt/format.h>

#include "world/print.h"

namespace tampc::world {

namespace {
std::string pointText(const std::optional<Point>& at) {
  return at ? fmt::format("({}, {})", at->x, at->y) : std::string();
}
}  // namespace

std::string formatTp(const World& world) {
  const Domain& d = world.domain;
  std::string out = fmt::format("domain {} {{\n", d.name());
  for (const auto& r : d.regions())
    out += fmt::format("  region {}{}{};\n", r.name, r.at ? " at " : "", pointText(r.at));
  for (const auto& a : d.areas()) out += fmt::format("  area {};\n", a.name);
  for (const auto& b : d.bases())
    out += fmt::format("  base {} in {}{}{};\n", b.name, d.region(b.region).name, b.at ? " at " : "", pointText(b.at));
  for (const auto& s : d.slots())
    out += fmt::format("  slot {} at {}{}{};\n", s.name, d.base(s.base).name, s.at ? " " : "", pointText(s.at));
  for (const auto& p : d.paths()) {
    out += fmt::format("  path {} -- {} length {}", d.base(p.a).name, d.base(p.b).name, p.length);
    for (std::size_t i = 0; i < p.crosses.size(); ++i)
      out += fmt::format("{}{}", i == 0 ? " crosses " : ", ", d.area(p.crosses[i]).name);
    out += ";\n";
  }
  for (const auto& b : d.blockings())
    out += fmt::format("  blocks {} -> {};\n", d.slot(b.blocker).name, d.slot(b.blocked).name);
  out += "}\n";
  if (!world.scene) return out;

  const Scene& scene = *world.scene;
  out += fmt::format("\nscene {} of {} {{\n  robot at {};\n", scene.name(), d.name(), d.base(scene.robot()).name);
  for (const auto& o : scene.objects()) {
    out += fmt::format("  object {} {} size {}", o.name, o.slot ? "at " + d.slot(*o.slot).name : "held", o.size);
    if (o.waiting) out += " waiting";
    for (const auto& attr : o.attributes) out += fmt::format(" {} {}", attr.name, attr.value);
    out += ";\n";
  }
  out += "}\n";
  return out;
}

}  // namespace tampc::world
