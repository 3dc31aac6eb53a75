#include "world/routes.h"

#include <algorithm>
#include <functional>
#include <tuple>

namespace tampc::world {

EdgeFilter avoidingAreas(std::vector<AreaId> areas) {
  return [areas = std::move(areas)](const Path& path) {
    return std::none_of(areas.begin(), areas.end(), [&](AreaId area) { return path.crossesArea(area); });
  };
}

bool Route::crosses(const Domain& domain, AreaId area) const {
  return std::any_of(paths.begin(), paths.end(),
                     [&](PathId id) { return domain.path(id).crossesArea(area); });
}

Routes Routes::compute(const Domain& domain, const EdgeFilter& allowed) {
  Routes routes;
  const std::size_t n = domain.bases().size();
  routes.n_ = n;
  std::vector<Entry>& t = routes.table_;
  t.assign(n * n, Entry{});

  // The direct steps from each base, by neighbour in index order: the shortest allowed parallel
  // path to it, the first declared on ties.
  struct Step {
    std::uint32_t to;
    std::uint32_t path;
  };
  std::vector<std::vector<Step>> steps(n);
  const auto& paths = domain.paths();
  for (std::uint32_t p = 0; p < paths.size(); ++p) {
    const Path& path = paths[p];
    if (allowed && !allowed(path)) continue;
    steps[path.a.index].push_back({path.b.index, p});
    steps[path.b.index].push_back({path.a.index, p});
  }
  for (auto& from : steps) {
    std::stable_sort(from.begin(), from.end(), [&](const Step& x, const Step& y) {
      return x.to != y.to ? x.to < y.to : paths[x.path].length < paths[y.path].length;
    });
    from.erase(std::unique(from.begin(), from.end(), [](const Step& x, const Step& y) { return x.to == y.to; }),
               from.end());
  }

  // Rules 1 and 2: Dijkstra from every base over (length, hops) compared lexicographically. Every
  // path is longer than 0, so each step adds a positive pair. O(bases × paths × log bases), where
  // Floyd–Warshall took bases³ (a thousand-object world has 534 bases).
  using Item = std::tuple<std::int64_t, std::uint32_t, std::uint32_t>;  // length, hops, base
  std::vector<Item> heap;
  for (std::size_t i = 0; i < n; ++i) {
    Entry* row = &t[i * n];
    row[i] = Entry{0, 0, static_cast<std::uint32_t>(i), kNoIndex};
    heap.assign(1, Item{0, 0, static_cast<std::uint32_t>(i)});
    while (!heap.empty()) {
      std::pop_heap(heap.begin(), heap.end(), std::greater<>{});
      auto [length, hops, u] = heap.back();
      heap.pop_back();
      if (length != row[u].length || hops != row[u].hops) continue;  // a stale entry
      for (const Step& step : steps[u]) {
        // A step back along the route to u is not a simple path and may overflow; it is never
        // shorter, so it is skipped (every simple path fits, world.h).
        std::int64_t through = 0;
        if (__builtin_add_overflow(length, paths[step.path].length, &through)) continue;
        Entry& v = row[step.to];
        if (v.length == kNone || through < v.length || (through == v.length && hops + 1 < v.hops)) {
          v.length = through;
          v.hops = hops + 1;
          heap.emplace_back(through, hops + 1, step.to);
          std::push_heap(heap.begin(), heap.end(), std::greater<>{});
        }
      }
    }
  }

  // Reconstruction, rule 3: the route i -> j is i followed by the route n1 -> j, where n1 is the
  // smallest neighbour of i on some optimal route. Any optimal route's tail is itself optimal, so
  // choosing the smallest first step at every base yields the lexicographically smallest sequence.
  for (std::size_t i = 0; i < n; ++i) {
    for (const Step& s : steps[i]) {
      const std::size_t nb = s.to;
      const std::int64_t step = paths[s.path].length;
      for (std::size_t j = 0; j < n; ++j) {
        Entry& ij = t[i * n + j];
        const Entry& rest = t[nb * n + j];
        if (j == i || ij.next != kNoIndex || ij.length == kNone || rest.length == kNone) continue;
        // Written as a difference: both are positive, so it cannot overflow where a sum could.
        if (rest.length == ij.length - step && rest.hops + 1 == ij.hops) {
          ij.next = static_cast<std::uint32_t>(nb);
          ij.firstPath = s.path;
        }
      }
    }
  }
  return routes;
}

std::optional<std::int64_t> Routes::distance(BaseId from, BaseId to) const {
  const Entry& e = at(from, to);
  if (e.length == kNone) return std::nullopt;
  return e.length;
}

std::optional<std::uint32_t> Routes::hops(BaseId from, BaseId to) const {
  const Entry& e = at(from, to);
  if (e.length == kNone) return std::nullopt;
  return e.hops;
}

std::optional<BaseId> Routes::nextBase(BaseId from, BaseId to) const {
  const Entry& e = at(from, to);
  if (e.length == kNone || from == to) return std::nullopt;
  return BaseId{e.next};
}

std::optional<Route> Routes::route(BaseId from, BaseId to) const {
  const Entry& e = at(from, to);
  if (e.length == kNone) return std::nullopt;
  Route route;
  route.length = e.length;
  route.bases.reserve(e.hops + 1);
  route.paths.reserve(e.hops);
  route.bases.push_back(from);
  for (BaseId current = from; current != to;) {
    const Entry& step = at(current, to);
    route.paths.push_back(PathId{step.firstPath});
    current = BaseId{step.next};
    route.bases.push_back(current);
  }
  return route;
}

}  // namespace tampc::world
