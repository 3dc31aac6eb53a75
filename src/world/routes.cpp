#include "world/routes.h"

#include <algorithm>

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

  // The direct step between two bases: the shortest allowed parallel path, the first on ties.
  // `direct` is kept apart from `t` because Floyd–Warshall overwrites t with multi-path routes.
  std::vector<std::uint32_t> direct(n * n, kNoIndex);
  const auto& paths = domain.paths();
  for (std::uint32_t p = 0; p < paths.size(); ++p) {
    const Path& path = paths[p];
    if (allowed && !allowed(path)) continue;
    for (auto [u, v] : {std::pair{path.a.index, path.b.index}, std::pair{path.b.index, path.a.index}}) {
      std::uint32_t& best = direct[u * n + v];
      if (best == kNoIndex || path.length < paths[best].length) best = p;
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    t[i * n + i] = Entry{0, 0, static_cast<std::uint32_t>(i), kNoIndex};
    for (std::size_t j = 0; j < n; ++j) {
      if (std::uint32_t p = direct[i * n + j]; p != kNoIndex) {
        t[i * n + j].length = paths[p].length;
        t[i * n + j].hops = 1;
      }
    }
  }

  // Floyd–Warshall over (length, hops) compared lexicographically: rules 1 and 2.
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t i = 0; i < n; ++i) {
      const Entry& ik = t[i * n + k];
      if (ik.length == kNone) continue;
      for (std::size_t j = 0; j < n; ++j) {
        const Entry& kj = t[k * n + j];
        if (kj.length == kNone) continue;
        std::int64_t length = 0;
        if (__builtin_add_overflow(ik.length, kj.length, &length)) continue;
        std::uint32_t hops = ik.hops + kj.hops;
        Entry& ij = t[i * n + j];
        if (ij.length == kNone || length < ij.length || (length == ij.length && hops < ij.hops)) {
          ij.length = length;
          ij.hops = hops;
        }
      }
    }
  }

  // Reconstruction, rule 3: the route i -> j is i followed by the route n1 -> j, where n1 is the
  // smallest neighbour of i on some optimal route. Any optimal route's tail is itself optimal, so
  // choosing the smallest first step at every base yields the lexicographically smallest sequence.
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t nb = 0; nb < n; ++nb) {
      std::uint32_t p = direct[i * n + nb];
      if (p == kNoIndex) continue;
      const std::int64_t step = paths[p].length;
      for (std::size_t j = 0; j < n; ++j) {
        Entry& ij = t[i * n + j];
        const Entry& rest = t[nb * n + j];
        if (j == i || ij.next != kNoIndex || ij.length == kNone || rest.length == kNone) continue;
        // Written as a difference: both are positive, so it cannot overflow where a sum could.
        if (rest.length == ij.length - step && rest.hops + 1 == ij.hops) {
          ij.next = static_cast<std::uint32_t>(nb);
          ij.firstPath = p;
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
