#include <fmt/format.h>

#include <algorithm>

#include "world/print.h"

namespace tampc::world {

namespace {

// Beyond this many bases a distance matrix no longer fits a terminal; JSON has all of them.
constexpr std::size_t kMaxMatrixBases = 16;
constexpr std::size_t kLineWidth = 96;

std::string plural(std::size_t count, const char* singular, const char* pluralForm) {
  return fmt::format("{} {}", count, count == 1 ? singular : pluralForm);
}

std::string atText(const std::optional<Point>& at) {
  return at ? fmt::format(" at ({}, {})", at->x, at->y) : std::string();
}

// Names separated by spaces, wrapped below `indent` when the line gets long.
std::string wrapped(const std::vector<std::string>& names, std::size_t used, std::size_t indent) {
  std::string out;
  std::size_t column = used;
  for (const auto& name : names) {
    if (column + 1 + name.size() > kLineWidth && column > indent) {
      out += "\n" + std::string(indent, ' ');
      column = indent;
    } else if (!out.empty()) {
      out += ' ';
      ++column;
    }
    out += name;
    column += name.size();
  }
  return out;
}

void appendDistances(std::string& out, const Domain& d, const Routes& routes) {
  const std::size_t n = d.bases().size();
  if (n == 0) return;
  if (n > kMaxMatrixBases) {
    out += fmt::format("\nshortest distances: {} bases, too many to show; see `--emit json`\n", n);
    return;
  }
  std::vector<std::vector<std::string>> cells(n, std::vector<std::string>(n));
  std::size_t width = 1;
  for (std::uint32_t i = 0; i < n; ++i) {
    width = std::max(width, d.bases()[i].name.size());
    for (std::uint32_t j = 0; j < n; ++j) {
      auto length = routes.distance(BaseId{i}, BaseId{j});
      cells[i][j] = length ? std::to_string(*length) : "-";
      width = std::max(width, cells[i][j].size());
    }
  }
  out += "\nshortest distances (- = no route)\n  " + std::string(width, ' ');
  for (const auto& base : d.bases()) out += fmt::format(" {:>{}}", base.name, width);
  out += "\n";
  for (std::uint32_t i = 0; i < n; ++i) {
    out += fmt::format("  {:<{}}", d.bases()[i].name, width);
    for (std::uint32_t j = 0; j < n; ++j) out += fmt::format(" {:>{}}", cells[i][j], width);
    out += "\n";
  }
}

// Without a scene: which bases the paths connect, as groups.
void appendComponents(std::string& out, const Domain& d, const Routes& routes) {
  std::vector<bool> seen(d.bases().size(), false);
  std::vector<std::vector<std::string>> parts;
  for (std::uint32_t i = 0; i < d.bases().size(); ++i) {
    if (seen[i]) continue;
    parts.emplace_back();
    for (std::uint32_t j = i; j < d.bases().size(); ++j) {
      if (!seen[j] && routes.reachable(BaseId{i}, BaseId{j})) {
        seen[j] = true;
        parts.back().push_back(d.bases()[j].name);
      }
    }
  }
  if (parts.size() <= 1) {
    out += "\nthe paths connect all bases\n";
    return;
  }
  out += fmt::format("\nthe paths split the bases into {} groups:\n", parts.size());
  for (const auto& part : parts) out += "  {" + wrapped(part, 3, 3) + "}\n";
}

}  // namespace

std::string formatSummary(const World& world, const Routes& routes) {
  const Domain& d = world.domain;
  std::string out = fmt::format("domain {}: {}, {}, {}, {}, {}, {}\n", d.name(),
                                plural(d.regions().size(), "region", "regions"),
                                plural(d.areas().size(), "area", "areas"), plural(d.bases().size(), "base", "bases"),
                                plural(d.slots().size(), "slot", "slots"), plural(d.paths().size(), "path", "paths"),
                                plural(d.blockings().size(), "blocking pair", "blocking pairs"));

  out += "\nregions\n";
  for (std::uint32_t r = 0; r < d.regions().size(); ++r) {
    const Region& region = d.regions()[r];
    out += fmt::format("  {}{}: {}, {}\n", region.name, atText(region.at),
                       plural(d.basesIn(RegionId{r}).size(), "base", "bases"),
                       plural(d.slotsIn(RegionId{r}).size(), "slot", "slots"));
    for (BaseId b : d.basesIn(RegionId{r})) {
      std::string head = fmt::format("    {}{}:", d.base(b).name, atText(d.base(b).at));
      std::vector<std::string> names;
      for (SlotId s : d.slotsAt(b)) names.push_back(d.slot(s).name);
      out += head + (names.empty() ? " no slots" : " " + wrapped(names, head.size() + 1, 6)) + "\n";
    }
  }
  if (!d.areas().empty()) {
    std::vector<std::string> names;
    for (const auto& area : d.areas()) names.push_back(area.name);
    out += "\nareas\n  " + wrapped(names, 2, 2) + "\n";
  }

  out += "\npaths\n";
  if (d.paths().empty()) out += "  none\n";
  for (const auto& p : d.paths()) {
    out += fmt::format("  {} -- {} length {}", d.base(p.a).name, d.base(p.b).name, p.length);
    for (std::size_t i = 0; i < p.crosses.size(); ++i)
      out += fmt::format("{}{}", i == 0 ? ", crosses " : ", ", d.area(p.crosses[i]).name);
    out += "\n";
  }

  out += "\nblocking (an object on the first slot is in the way of the second)\n";
  if (d.blockings().empty()) out += "  none\n";
  for (const auto& b : d.blockings())
    out += fmt::format("  {} -> {}\n", d.slot(b.blocker).name, d.slot(b.blocked).name);

  appendDistances(out, d, routes);
  if (!world.scene) {
    appendComponents(out, d, routes);
    return out;
  }

  const Scene& scene = *world.scene;
  const auto waiting = std::count_if(scene.objects().begin(), scene.objects().end(),
                                     [](const Object& o) { return o.waiting; });
  out += fmt::format("\nscene {} of {}: robot at {}, {} ({} waiting), {}\n", scene.name(), scene.domainName(),
                     d.base(scene.robot()).name, plural(scene.objects().size(), "object", "objects"), waiting,
                     scene.held() ? "holding " + scene.object(*scene.held()).name : std::string("holding nothing"));
  out += "\nobjects\n";
  if (scene.objects().empty()) out += "  none\n";
  for (const auto& o : scene.objects()) {
    std::string where = o.slot ? fmt::format("at {} (base {}, region {})", d.slot(*o.slot).name,
                                             d.base(d.slot(*o.slot).base).name, d.region(d.regionOf(*o.slot)).name)
                               : std::string("held by the robot");
    out += fmt::format("  {} {}, size {}{}", o.name, where, o.size, o.waiting ? ", waiting" : "");
    for (const auto& attr : o.attributes) out += fmt::format(", {} {}", attr.name, attr.value);
    out += "\n";
  }

  std::vector<std::string> unreachable;
  for (std::uint32_t b = 0; b < d.bases().size(); ++b)
    if (!routes.reachable(scene.robot(), BaseId{b})) unreachable.push_back(d.bases()[b].name);
  std::string head = fmt::format("\nunreachable from the robot's base {}:", d.base(scene.robot()).name);
  out += head + (unreachable.empty() ? " none" : " " + wrapped(unreachable, head.size(), 2)) + "\n";
  return out;
}

}  // namespace tampc::world
