// The drawing of a world as SVG (`tampc world --emit svg`, and the picture inside the HTML
// viewer, docs/viewer.md). The thesis's Qt window is the model: regions as dark rectangles,
// bases as light circles, slots as green circles, blocking as red rings with an arrow to the slot
// they block, the given paths in black with their lengths, the derived shortest routes in grey
// (hidden until asked for), objects as ellipses by size, the robot as a blue rectangle.
//
// Colour is never the only signal: every base, slot and object is labelled, a blocker has an
// arrow as well as its ring, the roles of regions (machine, storage) are written beside their
// names, and a region with a role has a double border. Labels are dark text on a white halo,
// which reads at WCAG AA contrast on every background of the drawing.
//
// Elements the viewer's script moves or highlights carry stable ids and data attributes:
// `#robot`, `#object-NAME` (`data-object`), `data-slot`, `data-base`, `data-region`; the layers
// are `#layer-routes` and `#layer-blocks`.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "world/print.h"

namespace tampc::world {

std::string escapeXml(std::string_view text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

namespace {

std::string escape(std::string_view text) { return escapeXml(text); }

constexpr const char* kStyle = R"(<style>
  .region rect { fill: #34495e; stroke: #1b2631; stroke-width: 2; }
  .region.role rect { stroke: #f5b041; stroke-width: 5; }
  .region.role rect.inner { fill: none; stroke: #1b2631; stroke-width: 2; }
  .label { font-family: sans-serif; fill: #111; paint-order: stroke; stroke: #fff; stroke-width: 3.5px; stroke-linejoin: round; }
  .region-label { font-family: sans-serif; font-weight: bold; }
  .path path { fill: none; stroke: #fff; stroke-width: 6; }
  .path path.core { stroke: #111; stroke-width: 2.5; }
  .path.crossing path.core { stroke-dasharray: 8 4; }
  .route line { stroke: #7f8c8d; stroke-width: 2; stroke-dasharray: 3 4; }
  .base circle { fill: #eaf2f8; stroke: #1b2631; stroke-width: 2; }
  .slot circle { fill: #27ae60; stroke: #0b3d20; stroke-width: 2; }
  .block circle { fill: none; stroke: #e74c3c; stroke-width: 3; }
  .block line { stroke: #e74c3c; stroke-width: 2; marker-end: url(#arrow); }
  .object ellipse { fill: #f9e79f; stroke: #7d6608; stroke-width: 2; }
  .object.processed ellipse { fill: #a9dfbf; stroke: #145a32; }
  #robot rect { fill: #2e86c1; stroke: #154360; stroke-width: 2; }
  .hidden { display: none; }
</style>
)";

constexpr std::size_t kMaxDerivedBases = 40;

struct Drawer {
  const World& world;
  const Routes& routes;
  const Layout& layout;
  const SvgOptions& options;
  std::string out;

  double r() const { return layout.radius; }

  void label(double x, double y, std::string_view text, const char* anchor = "middle") {
    out += fmt::format("<text class=\"label\" x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"{}\">{}</text>", x, y, anchor,
                       escape(text));
  }

  void regions() {
    const Domain& d = world.domain;
    out += "<g id=\"layer-regions\">\n";
    for (std::size_t i = 0; i < d.regions().size(); ++i) {
      const Rect& rect = layout.regions[i];
      if (rect.width == 0) continue;
      auto role = options.roles.find(static_cast<std::uint32_t>(i));
      bool hasRole = role != options.roles.end();
      out += fmt::format("<g class=\"region{}\" data-region=\"{}\">", hasRole ? " role" : "", escape(d.regions()[i].name));
      out += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" rx=\"8\"/>", rect.x, rect.y,
                         rect.width, rect.height);
      if (hasRole)
        out += fmt::format("<rect class=\"inner\" x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" rx=\"5\"/>",
                           rect.x + 4, rect.y + 4, rect.width - 8, rect.height - 8);
      std::string name = d.regions()[i].name;
      if (hasRole && role->second != name) name += " (" + role->second + ")";
      // Above the rectangle, so that no slot's label inside can cover it.
      out += fmt::format("<text class=\"label region-label\" x=\"{:.1f}\" y=\"{:.1f}\">{}</text></g>\n", rect.x + 4,
                         rect.y - 6, escape(name));
    }
    out += "</g>\n";
  }

  void line(Position a, Position b, const char* cls = nullptr) {
    out += fmt::format("<line{} x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\"/>",
                       cls ? fmt::format(" class=\"{}\"", cls) : "", a.x, a.y, b.x, b.y);
  }

  // Parallel paths (the same two bases) bend apart, so that each line and length stays readable.
  void paths() {
    const Domain& d = world.domain;
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::size_t>> between;
    for (std::size_t i = 0; i < d.paths().size(); ++i) {
      const auto& p = d.paths()[i];
      between[{std::min(p.a.index, p.b.index), std::max(p.a.index, p.b.index)}].push_back(i);
    }
    out += "<g id=\"layer-paths\">\n";
    for (const auto& [ends, indices] : between)
      for (std::size_t k = 0; k < indices.size(); ++k) {
        const auto& p = d.paths()[indices[k]];
        Position a = layout.bases[ends.first], b = layout.bases[ends.second];
        double dx = b.x - a.x, dy = b.y - a.y, len = std::max(1.0, std::hypot(dx, dy));
        double bend = (double(k) - double(indices.size() - 1) / 2) * 3.2 * r();
        Position mid{(a.x + b.x) / 2 - dy / len * bend, (a.y + b.y) / 2 + dx / len * bend};
        Position control{2 * mid.x - (a.x + b.x) / 2, 2 * mid.y - (a.y + b.y) / 2};
        out += fmt::format("<g class=\"path{}\" data-from=\"{}\" data-to=\"{}\">", p.crosses.empty() ? "" : " crossing",
                           escape(d.base(p.a).name), escape(d.base(p.b).name));
        std::string curve = fmt::format("M{:.1f},{:.1f} Q{:.1f},{:.1f} {:.1f},{:.1f}", a.x, a.y, control.x, control.y, b.x, b.y);
        out += fmt::format("<path d=\"{0}\"/><path class=\"core\" d=\"{0}\"/>", curve);
        std::string text = std::to_string(p.length);
        for (auto area : p.crosses) text += " \u00b7 crosses " + d.areas()[area.index].name;
        label(mid.x, mid.y - 4, text);
        out += "</g>\n";
      }
    out += "</g>\n";
  }

  // A derived route for every pair of bases that has one but no path of its own. There are n²
  // of them: beyond kMaxDerivedBases bases they would weigh megabytes and cover the drawing, so
  // the layer is left out (the viewer then says so).
  void derivedRoutes() {
    const Domain& d = world.domain;
    std::size_t n = d.bases().size();
    if (n > kMaxDerivedBases) return;
    std::vector<bool> direct(n * n, false);
    for (const auto& p : d.paths()) direct[p.a.index * n + p.b.index] = direct[p.b.index * n + p.a.index] = true;
    out += "<g id=\"layer-routes\" class=\"hidden\">\n";
    for (std::uint32_t i = 0; i < n; ++i)
      for (std::uint32_t j = i + 1; j < n; ++j) {
        if (direct[i * n + j]) continue;
        auto dist = routes.distance(BaseId{i}, BaseId{j});
        if (!dist) continue;
        Position a = layout.bases[i], b = layout.bases[j];
        out += "<g class=\"route\">";
        line(a, b);
        label((a.x + b.x) / 2, (a.y + b.y) / 2 + 14, std::to_string(*dist));
        out += "</g>\n";
      }
    out += "</g>\n";
  }

  void bases() {
    const Domain& d = world.domain;
    out += "<g id=\"layer-bases\">\n";
    for (std::size_t i = 0; i < d.bases().size(); ++i) {
      Position p = layout.bases[i];
      out += fmt::format("<g class=\"base\" data-base=\"{}\"><circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"{:.1f}\"/>",
                         escape(d.bases()[i].name), p.x, p.y, r());
      label(p.x, p.y + r() + 14, d.bases()[i].name);
      out += "</g>\n";
    }
    out += "</g>\n";
  }

  // A slot's label stands above it; where it would run into the label of a neighbour on the same
  // row, one line higher, alternately.
  std::vector<bool> raisedLabels() const {
    const Domain& d = world.domain;
    double font = std::max(10.0, r() * 0.95);
    std::vector<bool> raised(d.slots().size(), false);
    for (std::size_t i = 0; i < d.slots().size(); ++i)
      for (std::size_t j = 0; j < i; ++j) {
        Position a = layout.slots[i], b = layout.slots[j];
        double room = 0.3 * font * double(d.slots()[i].name.size() + d.slots()[j].name.size());
        if (!raised[j] && std::abs(a.y - b.y) < font && std::abs(a.x - b.x) < room) {
          raised[i] = true;
          break;
        }
      }
    return raised;
  }

  void slots() {
    const Domain& d = world.domain;
    std::vector<bool> raised = raisedLabels();
    out += "<g id=\"layer-slots\">\n";
    for (std::size_t i = 0; i < d.slots().size(); ++i) {
      Position p = layout.slots[i];
      out += fmt::format("<g class=\"slot\" data-slot=\"{}\"><circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"{:.1f}\"/>",
                         escape(d.slots()[i].name), p.x, p.y, r() * 0.7);
      label(p.x, p.y - r() * 0.7 - 5 - (raised[i] ? std::max(10.0, r() * 0.95) + 2 : 0), d.slots()[i].name);
      out += "</g>\n";
    }
    out += "</g>\n";
  }

  // A red ring around the blocker, and an arrow from it to the slot it blocks.
  void blocks() {
    const Domain& d = world.domain;
    out += "<g id=\"layer-blocks\">\n";
    for (const auto& b : d.blockings()) {
      Position from = layout.slots[b.blocker.index], to = layout.slots[b.blocked.index];
      out += fmt::format("<g class=\"block\" data-blocker=\"{}\" data-blocked=\"{}\">", escape(d.slot(b.blocker).name),
                         escape(d.slot(b.blocked).name));
      out += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"{:.1f}\"/>", from.x, from.y, r() * 1.05);
      double dx = to.x - from.x, dy = to.y - from.y, len = std::hypot(dx, dy);
      if (len > 2 * r()) {
        double ux = dx / len, uy = dy / len, gap = r() * 1.1;
        line({from.x + ux * gap, from.y + uy * gap}, {to.x - ux * gap, to.y - uy * gap});
      }
      out += "</g>\n";
    }
    out += "</g>\n";
  }

  // Objects at their initial slots (a held one on the robot); the viewer moves them.
  void scene() {
    if (!world.scene) return;
    const Scene& s = *world.scene;
    Position robot = layout.bases[s.robot().index];
    out += "<g id=\"layer-objects\">\n";
    for (const auto& o : s.objects()) {
      Position at = o.slot ? layout.slots[o.slot->index] : Position{robot.x, robot.y - r()};
      double rx = r() * (0.8 + 0.12 * double(std::min<std::int64_t>(std::max<std::int64_t>(o.size, 1), 6)));
      out += fmt::format("<g class=\"object\" id=\"object-{0}\" data-object=\"{0}\" data-size=\"{1}\" "
                         "transform=\"translate({2:.1f},{3:.1f})\"><ellipse rx=\"{4:.1f}\" ry=\"{5:.1f}\"/>",
                         escape(o.name), o.size, at.x, at.y, rx, r() * 0.6);
      label(0, r() * 0.6 + 13, o.name);
      out += "</g>\n";
    }
    out += "</g>\n";
    out += fmt::format("<g id=\"robot\" data-base=\"{}\" transform=\"translate({:.1f},{:.1f})\">",
                       escape(world.domain.base(s.robot()).name), robot.x, robot.y);
    out += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" rx=\"3\"/>", -r() * 1.1,
                       -r() * 0.8, r() * 2.2, r() * 1.6);
    label(0, -r() * 0.8 - 5, "robot");
    out += "</g>\n";
  }
};

}  // namespace

std::string formatSvg(const World& world, const Routes& routes, const Layout& layout, const SvgOptions& options) {
  Drawer drawer{world, routes, layout, options, {}};
  std::string& out = drawer.out;
  out += fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" id=\"world\" viewBox=\"0 0 {:.0f} {:.0f}\" role=\"img\" "
      "aria-label=\"domain {}{}\">\n",
      layout.width, layout.height, escape(world.domain.name()),
      world.scene ? ", scene " + escape(world.scene->name()) : std::string());
  out += kStyle;
  // Labels scale with the drawing's circles, so a dense world stays legible when zoomed.
  out += fmt::format("<style>.label {{ font-size: {:.1f}px; }} .region-label {{ font-size: {:.1f}px; }}</style>\n",
                     std::max(10.0, layout.radius * 0.95), std::max(12.0, layout.radius * 1.1));
  out += "<defs><marker id=\"arrow\" viewBox=\"0 0 10 10\" refX=\"9\" refY=\"5\" markerWidth=\"7\" markerHeight=\"7\" "
         "orient=\"auto-start-reverse\"><path d=\"M0,0 L10,5 L0,10 z\" fill=\"#e74c3c\"/></marker></defs>\n";
  drawer.regions();
  drawer.derivedRoutes();
  drawer.paths();
  drawer.bases();
  drawer.blocks();
  drawer.slots();
  drawer.scene();
  out += "</svg>\n";
  return out;
}

}  // namespace tampc::world
