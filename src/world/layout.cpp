#include "world/layout.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tampc::world {

namespace {

constexpr double kMargin = 50;       // around the whole drawing (labels stand outside circles)
constexpr double kTarget = 900;      // the longer side of a drawing from coordinates
constexpr double kSlotGap = 90;      // automatic layout: between neighbouring slots (a label's width)
constexpr double kSlotRise = 80;     // automatic layout: from a base up to its slots' row
constexpr double kRegionPad = 28;    // around a region's contents

bool allCoordinates(const Domain& d) {
  for (const auto& b : d.bases())
    if (!b.at) return false;
  for (const auto& s : d.slots())
    if (!s.at) return false;
  return !d.bases().empty();
}

// The largest radius at which no two of `points` overlap, within readable bounds.
double radiusFor(const std::vector<Position>& points) {
  double nearest = std::numeric_limits<double>::infinity();
  // Quadratic, but only over drawn points; a world of kMaxBases bases and their slots draws in
  // well under a second, and nobody reads a drawing with more.
  for (std::size_t i = 0; i < points.size(); ++i)
    for (std::size_t j = i + 1; j < points.size(); ++j) {
      double d = std::hypot(points[i].x - points[j].x, points[i].y - points[j].y);
      if (d > 0) nearest = std::min(nearest, d);
    }
  if (!std::isfinite(nearest)) return 14;
  return std::clamp(nearest / 2.6, 4.0, 20.0);
}

void fromCoordinates(const Domain& d, Layout& out) {
  double minX = std::numeric_limits<double>::infinity(), minY = minX, maxX = -minX, maxY = -minX;
  auto extend = [&](const Point& p) {
    minX = std::min(minX, double(p.x)), maxX = std::max(maxX, double(p.x));
    minY = std::min(minY, double(p.y)), maxY = std::max(maxY, double(p.y));
  };
  for (const auto& b : d.bases()) extend(*b.at);
  for (const auto& s : d.slots()) extend(*s.at);
  double span = std::max({maxX - minX, maxY - minY, 1.0});
  double scale = kTarget / span;
  auto place = [&](const Point& p) {
    return Position{kMargin + (double(p.x) - minX) * scale, kMargin + (double(p.y) - minY) * scale};
  };
  for (const auto& b : d.bases()) out.bases.push_back(place(*b.at));
  for (const auto& s : d.slots()) out.slots.push_back(place(*s.at));
  out.width = 2 * kMargin + (maxX - minX) * scale;
  out.height = 2 * kMargin + (maxY - minY) * scale;
}

// Regions on a grid of equal cells; in a region, its bases on a row, each with its slots on a
// row above it.
void automatic(const Domain& d, Layout& out) {
  std::vector<std::vector<BaseId>> basesOf(d.regions().size());
  std::vector<std::vector<SlotId>> slotsOf(d.bases().size());
  for (std::uint32_t i = 0; i < d.bases().size(); ++i) basesOf[d.bases()[i].region.index].push_back(BaseId{i});
  for (std::uint32_t i = 0; i < d.slots().size(); ++i) slotsOf[d.slots()[i].base.index].push_back(SlotId{i});
  auto baseWidth = [&](BaseId b) { return std::max<double>(2, double(slotsOf[b.index].size())) * kSlotGap; };
  double cellW = 0;
  for (const auto& bases : basesOf) {
    double w = 0;
    for (auto b : bases) w += baseWidth(b);
    cellW = std::max(cellW, w);
  }
  cellW += 2 * kRegionPad + kMargin;
  // Room for the region's name, two rows of slot labels, the circles and the bases' labels.
  double cellH = kSlotRise + 4 * kRegionPad + kMargin + 90;
  auto columns = std::size_t(std::ceil(std::sqrt(double(std::max<std::size_t>(1, d.regions().size())))));
  out.bases.resize(d.bases().size());
  out.slots.resize(d.slots().size());
  for (std::size_t r = 0; r < basesOf.size(); ++r) {
    double left = kMargin + double(r % columns) * cellW + kRegionPad;
    double baseY = kMargin + double(r / columns) * cellH + 2 * kRegionPad + kSlotRise + 60;
    for (auto b : basesOf[r]) {
      double w = baseWidth(b);
      out.bases[b.index] = {left + w / 2, baseY};
      const auto& slots = slotsOf[b.index];
      for (std::size_t k = 0; k < slots.size(); ++k)
        out.slots[slots[k].index] = {left + w / 2 + (double(k) - double(slots.size() - 1) / 2) * kSlotGap,
                                     baseY - kSlotRise};
      left += w;
    }
  }
  auto rows = (d.regions().size() + columns - 1) / columns;
  out.width = 2 * kMargin + double(std::min(columns, std::max<std::size_t>(1, d.regions().size()))) * cellW;
  out.height = 2 * kMargin + double(std::max<std::size_t>(1, rows)) * cellH;
}

}  // namespace

Layout layoutDomain(const Domain& d) {
  Layout out;
  out.fromCoordinates = allCoordinates(d);
  if (out.fromCoordinates)
    fromCoordinates(d, out);
  else
    automatic(d, out);
  std::vector<Position> all = out.bases;
  all.insert(all.end(), out.slots.begin(), out.slots.end());
  out.radius = radiusFor(all);

  // A region's rectangle encloses its bases and slots with room for their circles and labels
  // (two lines of slot labels above, one of base labels below).
  double pad = out.radius * 1.8 + 6, font = std::max(10.0, out.radius * 0.95);
  double top = pad + 2 * font, bottom = pad + font;
  std::vector<bool> started(d.regions().size(), false);
  out.regions.assign(d.regions().size(), Rect{});
  auto extend = [&](RegionId r, Position p) {
    Rect& rect = out.regions[r.index];
    if (!started[r.index]) {
      rect = {p.x - pad, p.y - top, 2 * pad, top + bottom};
      started[r.index] = true;
      return;
    }
    double x1 = std::max(rect.x + rect.width, p.x + pad), y1 = std::max(rect.y + rect.height, p.y + bottom);
    rect.x = std::min(rect.x, p.x - pad), rect.y = std::min(rect.y, p.y - top);
    rect.width = x1 - rect.x, rect.height = y1 - rect.y;
  };
  for (std::size_t i = 0; i < d.bases().size(); ++i) extend(d.bases()[i].region, out.bases[i]);
  for (std::size_t i = 0; i < d.slots().size(); ++i) extend(d.base(d.slots()[i].base).region, out.slots[i]);
  // Rectangles (and the region names written above them) may reach past the margin: shift
  // everything so that they start inside the drawing, then grow it so that nothing is cut off.
  double minX = 0, minY = 0;
  for (const auto& rect : out.regions)
    if (rect.width > 0) minX = std::min(minX, rect.x - 8), minY = std::min(minY, rect.y - 30);
  for (auto& p : out.bases) p.x -= minX, p.y -= minY;
  for (auto& p : out.slots) p.x -= minX, p.y -= minY;
  out.width -= minX, out.height -= minY;
  for (auto& rect : out.regions) {
    if (rect.width == 0) continue;
    rect.x -= minX, rect.y -= minY;
    if (rect.width == 0) continue;
    out.width = std::max(out.width, rect.x + rect.width + 10);
    out.height = std::max(out.height, rect.y + rect.height + 10);
  }
  return out;
}

}  // namespace tampc::world
