#pragma once
// All-pairs shortest routes between bases (thesis 6.1.1.2, DESIGN.md §3): Dijkstra from every
// base with route reconstruction, over the whole placement graph or over the paths an
// EdgeFilter allows (a path invariant such as `!crosses(?p, food_prep)` removes the paths that
// cross the area).
//
// Which route is "the" shortest route, when several are equally short, is fixed:
//   1. the smallest total length;
//   2. among those, the fewest paths (fewer moves of the robot);
//   3. among those, the lexicographically smallest sequence of base ids (declaration order).
// Between parallel paths joining the same two bases, a route uses the shortest allowed one, and
// the one declared first among equally short ones.
//
// Lengths are int64. A loaded Domain keeps the sum of all lengths within int64 (world.h), and a
// shortest route is a simple path, so every route length fits; a candidate that would overflow
// (possible only for a walk that is not simple) is skipped, which is exact.
//
// Cost: O(n · m log n) to compute for n bases and m paths (Dijkstra from every base), plus
// O(n² · d) to pick the first steps (d the most paths at one base), and n² table entries;
// distance() and hops() are O(1), route() is O(number of paths on the route).
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "world/world.h"

namespace tampc::world {

// True when the robot may use the path.
using EdgeFilter = std::function<bool(const Path&)>;

// Allows the paths that cross none of `areas`.
EdgeFilter avoidingAreas(std::vector<AreaId> areas);

struct Route {
  std::int64_t length = 0;
  std::vector<BaseId> bases;  // from first to last; one base for the empty route a -> a
  std::vector<PathId> paths;  // bases.size() - 1 entries; paths[i] joins bases[i] and bases[i+1]

  bool crosses(const Domain& domain, AreaId area) const;
};

class Routes {
 public:
  Routes() = default;
  // An empty filter allows every path.
  static Routes compute(const Domain& domain, const EdgeFilter& allowed = {});

  std::size_t baseCount() const { return n_; }
  bool reachable(BaseId from, BaseId to) const { return at(from, to).length != kNone; }
  std::optional<std::int64_t> distance(BaseId from, BaseId to) const;
  // The number of paths on the route, if there is one.
  std::optional<std::uint32_t> hops(BaseId from, BaseId to) const;
  std::optional<Route> route(BaseId from, BaseId to) const;
  // The base after `from` on the route (nothing when from == to or there is no route).
  std::optional<BaseId> nextBase(BaseId from, BaseId to) const;

 private:
  static constexpr std::int64_t kNone = -1;
  static constexpr std::uint32_t kNoIndex = UINT32_MAX;

  struct Entry {
    std::int64_t length = kNone;      // kNone = unreachable
    std::uint32_t hops = 0;
    std::uint32_t next = kNoIndex;    // next base on the route
    std::uint32_t firstPath = kNoIndex;  // the path from `from` to `next`
  };

  const Entry& at(BaseId from, BaseId to) const { return table_[from.index * n_ + to.index]; }

  std::size_t n_ = 0;
  std::vector<Entry> table_;  // row-major, n_ × n_
};

}  // namespace tampc::world
