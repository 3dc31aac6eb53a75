#pragma once
// Where each part of a placement graph is drawn (the SVG of print_svg.cpp and the HTML viewer
// built on it, docs/viewer.md).
//
// Expects: a loaded Domain. Guarantees: every base and slot gets a position and every region a
// rectangle that encloses its bases and slots, all inside `width` x `height` with y growing
// downwards (as in the thesis's Qt window and in SVG). When every base and every slot carries
// coordinates (`at (x, y)` in our syntax, the thesis's files always do), those are used, scaled
// to fit; otherwise the layout is automatic for all of them, since half-given coordinates
// would mix two scales: regions on a grid in declaration order, a region's bases on a row, each
// base's slots on an arc above it. `radius` is the radius of a base's circle, chosen so that no
// two circles overlap; slots are drawn at 0.7 of it.
#include <vector>

#include "world/world.h"

namespace tampc::world {

struct Position {
  double x = 0;
  double y = 0;
};

struct Rect {
  double x = 0, y = 0, width = 0, height = 0;
};

struct Layout {
  std::vector<Position> bases;  // by BaseId::index
  std::vector<Position> slots;  // by SlotId::index
  std::vector<Rect> regions;    // by RegionId::index; empty rect for a region with nothing in it
  double width = 0;
  double height = 0;
  double radius = 0;
  bool fromCoordinates = false;  // the input's coordinates, not the automatic layout
};

Layout layoutDomain(const Domain& domain);

}  // namespace tampc::world
