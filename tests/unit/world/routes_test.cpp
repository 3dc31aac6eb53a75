// The routes (Dijkstra from every base, with reconstruction), checked against an independent
// Dijkstra (lengths and hop counts) on a few hundred random graphs, and against exhaustive
// enumeration of simple paths on small graphs (the tie-breaking rule of routes.h, including the
// base sequence).
#include <doctest/doctest.h>

#include <algorithm>
#include <queue>
#include <random>
#include <tuple>

#include "world/routes.h"

namespace tampc::world {
namespace {

struct RandomGraph {
  Domain domain;
  AreaId forbidden;
};

// `n` bases, random paths with lengths from a small range (many ties), parallel paths, some
// isolated bases, and paths that cross area `forbidden` at random.
RandomGraph randomGraph(std::mt19937& rng, std::uint32_t n, std::uint32_t pathCount, std::int64_t maxLength) {
  RandomGraph g;
  RegionId region = g.domain.addRegion(Region{"r", std::nullopt, {}});
  g.forbidden = g.domain.addArea(Area{"zone", {}});
  for (std::uint32_t i = 0; i < n; ++i) g.domain.addBase(Base{"b" + std::to_string(i), region, std::nullopt, {}});
  std::uniform_int_distribution<std::uint32_t> pick(0, n - 1);
  std::uniform_int_distribution<std::int64_t> length(1, maxLength);
  std::bernoulli_distribution crosses(0.25);
  // Leave the last quarter of the bases out of most paths, so that some are unreachable.
  std::uniform_int_distribution<std::uint32_t> pickMain(0, std::max<std::uint32_t>(1, n * 3 / 4) - 1);
  for (std::uint32_t p = 0; p < pathCount; ++p) {
    std::uint32_t a = p % 5 == 0 ? pick(rng) : pickMain(rng);
    std::uint32_t b = p % 5 == 0 ? pick(rng) : pickMain(rng);
    if (a == b) continue;
    std::vector<AreaId> areas;
    if (crosses(rng)) areas.push_back(g.forbidden);
    g.domain.addPath(Path{BaseId{a}, BaseId{b}, length(rng), areas, {}});
    if (p % 7 == 0) g.domain.addPath(Path{BaseId{a}, BaseId{b}, length(rng), {}, {}});  // a parallel path
  }
  return g;
}

struct DistHops {
  std::int64_t length = -1;
  std::uint32_t hops = 0;
};

// Dijkstra over (length, hops), lexicographically, from one source.
std::vector<DistHops> dijkstra(const Domain& domain, const EdgeFilter& allowed, BaseId source) {
  const std::size_t n = domain.bases().size();
  std::vector<std::vector<std::pair<std::uint32_t, std::int64_t>>> adjacent(n);
  for (const auto& path : domain.paths()) {
    if (allowed && !allowed(path)) continue;
    adjacent[path.a.index].push_back({path.b.index, path.length});
    adjacent[path.b.index].push_back({path.a.index, path.length});
  }
  std::vector<DistHops> best(n);
  using Item = std::tuple<std::int64_t, std::uint32_t, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  best[source.index] = {0, 0};
  queue.push({0, 0, source.index});
  while (!queue.empty()) {
    auto [length, hops, u] = queue.top();
    queue.pop();
    if (length != best[u].length || hops != best[u].hops) continue;
    for (auto [v, w] : adjacent[u]) {
      DistHops candidate{length + w, hops + 1};
      if (best[v].length < 0 || std::tie(candidate.length, candidate.hops) < std::tie(best[v].length, best[v].hops)) {
        best[v] = candidate;
        queue.push({candidate.length, candidate.hops, v});
      }
    }
  }
  return best;
}

// Checks that `route` really is a route of the filtered graph with the claimed length, using for
// each step the shortest allowed parallel path (the first on ties).
void checkRouteShape(const Domain& domain, const EdgeFilter& allowed, const Route& route, BaseId from, BaseId to) {
  REQUIRE(!route.bases.empty());
  CHECK(route.bases.front() == from);
  CHECK(route.bases.back() == to);
  REQUIRE(route.paths.size() + 1 == route.bases.size());
  std::int64_t total = 0;
  for (std::size_t i = 0; i < route.paths.size(); ++i) {
    const Path& path = domain.path(route.paths[i]);
    CHECK((!allowed || allowed(path)));
    BaseId u = route.bases[i], v = route.bases[i + 1];
    CHECK(((path.a == u && path.b == v) || (path.a == v && path.b == u)));
    for (std::uint32_t p = 0; p < domain.paths().size(); ++p) {
      const Path& other = domain.paths()[p];
      bool parallel = (other.a == u && other.b == v) || (other.a == v && other.b == u);
      if (!parallel || (allowed && !allowed(other))) continue;
      CHECK(std::make_pair(path.length, route.paths[i].index) <= std::make_pair(other.length, p));
    }
    total += path.length;
  }
  CHECK(total == route.length);
}

void compareWithDijkstra(const Domain& domain, const EdgeFilter& allowed) {
  Routes routes = Routes::compute(domain, allowed);
  const auto n = static_cast<std::uint32_t>(domain.bases().size());
  for (std::uint32_t s = 0; s < n; ++s) {
    auto expected = dijkstra(domain, allowed, BaseId{s});
    for (std::uint32_t t = 0; t < n; ++t) {
      auto route = routes.route(BaseId{s}, BaseId{t});
      if (expected[t].length < 0) {
        CHECK(!route);
        CHECK(!routes.distance(BaseId{s}, BaseId{t}));
        continue;
      }
      REQUIRE(route);
      CHECK(route->length == expected[t].length);
      CHECK(*routes.distance(BaseId{s}, BaseId{t}) == expected[t].length);
      CHECK(*routes.hops(BaseId{s}, BaseId{t}) == expected[t].hops);
      CHECK(route->paths.size() == expected[t].hops);
      checkRouteShape(domain, allowed, *route, BaseId{s}, BaseId{t});
    }
  }
}

// The best route by exhaustive search over simple paths: (length, hops, base sequence).
std::optional<std::tuple<std::int64_t, std::size_t, std::vector<std::uint32_t>>> bruteForce(
    const Domain& domain, const EdgeFilter& allowed, std::uint32_t from, std::uint32_t to) {
  const std::size_t n = domain.bases().size();
  std::vector<std::vector<std::int64_t>> w(n, std::vector<std::int64_t>(n, -1));
  for (const auto& p : domain.paths()) {
    if (allowed && !allowed(p)) continue;
    for (auto [u, v] : {std::pair{p.a.index, p.b.index}, std::pair{p.b.index, p.a.index}})
      if (w[u][v] < 0 || p.length < w[u][v]) w[u][v] = p.length;
  }
  std::optional<std::tuple<std::int64_t, std::size_t, std::vector<std::uint32_t>>> best;
  std::vector<std::uint32_t> seq{from};
  std::vector<bool> used(n, false);
  used[from] = true;
  auto search = [&](auto&& self, std::int64_t length) -> void {
    std::uint32_t u = seq.back();
    if (u == to) {
      auto candidate = std::make_tuple(length, seq.size() - 1, seq);
      if (!best || candidate < *best) best = candidate;
      return;
    }
    for (std::uint32_t v = 0; v < n; ++v) {
      if (used[v] || w[u][v] < 0) continue;
      used[v] = true;
      seq.push_back(v);
      self(self, length + w[u][v]);
      seq.pop_back();
      used[v] = false;
    }
  };
  search(search, 0);
  return best;
}

TEST_CASE("the routes agree with Dijkstra on random graphs, with and without a filter") {
  std::mt19937 rng(20240611);
  for (int round = 0; round < 300; ++round) {
    std::uint32_t n = 2 + round % 30;
    std::uint32_t paths = n + static_cast<std::uint32_t>(rng() % (2 * n + 1));
    RandomGraph g = randomGraph(rng, n, paths, round % 3 == 0 ? 3 : 20);
    compareWithDijkstra(g.domain, {});
    compareWithDijkstra(g.domain, avoidingAreas({g.forbidden}));
  }
}

TEST_CASE("ties are broken by fewest paths, then by the smallest base sequence") {
  std::mt19937 rng(7);
  for (int round = 0; round < 250; ++round) {
    std::uint32_t n = 2 + round % 6;
    RandomGraph g = randomGraph(rng, n, n + static_cast<std::uint32_t>(rng() % (2 * n)), 2);
    for (const EdgeFilter& filter : {EdgeFilter{}, avoidingAreas({g.forbidden})}) {
      Routes routes = Routes::compute(g.domain, filter);
      for (std::uint32_t s = 0; s < n; ++s) {
        for (std::uint32_t t = 0; t < n; ++t) {
          auto expected = bruteForce(g.domain, filter, s, t);
          auto route = routes.route(BaseId{s}, BaseId{t});
          REQUIRE(expected.has_value() == route.has_value());
          if (!route) continue;
          std::vector<std::uint32_t> seq;
          for (BaseId b : route->bases) seq.push_back(b.index);
          CHECK(std::make_tuple(route->length, route->paths.size(), seq) == *expected);
        }
      }
    }
  }
}

TEST_CASE("a worked tie: two equally long routes, and a longer one with fewer paths") {
  Domain d;
  RegionId r = d.addRegion(Region{"r", std::nullopt, {}});
  for (int i = 0; i < 5; ++i) d.addBase(Base{"b" + std::to_string(i), r, std::nullopt, {}});
  auto path = [&](std::uint32_t a, std::uint32_t b, std::int64_t length) {
    return d.addPath(Path{BaseId{a}, BaseId{b}, length, {}, {}});
  };
  path(0, 3, 1);
  path(3, 4, 1);
  path(0, 2, 1);
  path(2, 4, 1);
  path(0, 1, 1);
  path(1, 4, 2);  // b0 b1 b4 is as long, with as many paths, and lexicographically smallest
  path(0, 4, 3);  // one path, but longer
  Routes routes = Routes::compute(d);
  auto route = routes.route(BaseId{0}, BaseId{4});
  REQUIRE(route);
  CHECK(route->length == 2);
  CHECK(route->bases == std::vector<BaseId>{BaseId{0}, BaseId{2}, BaseId{4}});
  auto back = routes.route(BaseId{4}, BaseId{0});
  REQUIRE(back);
  CHECK(back->bases == std::vector<BaseId>{BaseId{4}, BaseId{2}, BaseId{0}});
  CHECK(routes.nextBase(BaseId{0}, BaseId{4}) == BaseId{2});
  auto self = routes.route(BaseId{3}, BaseId{3});
  REQUIRE(self);
  CHECK(self->length == 0);
  CHECK(self->bases == std::vector<BaseId>{BaseId{3}});
  CHECK(self->paths.empty());
}

TEST_CASE("lengths do not wrap: 2000000000 + 2000000000 and sums near the int64 limit") {
  Domain d;
  RegionId r = d.addRegion(Region{"r", std::nullopt, {}});
  for (int i = 0; i < 4; ++i) d.addBase(Base{"b" + std::to_string(i), r, std::nullopt, {}});
  d.addPath(Path{BaseId{0}, BaseId{1}, 2000000000, {}, {}});
  d.addPath(Path{BaseId{1}, BaseId{2}, 2000000000, {}, {}});
  Routes routes = Routes::compute(d);
  CHECK(routes.distance(BaseId{0}, BaseId{2}) == std::int64_t{4000000000});
  CHECK(routes.route(BaseId{2}, BaseId{0})->length == std::int64_t{4000000000});
  CHECK(!routes.reachable(BaseId{0}, BaseId{3}));

  // Two paths of almost half the range each: the route over both fits exactly; the
  // walk b0->b1->b0->b1 would overflow and must simply be skipped.
  Domain big;
  RegionId rb = big.addRegion(Region{"r", std::nullopt, {}});
  for (int i = 0; i < 3; ++i) big.addBase(Base{"b" + std::to_string(i), rb, std::nullopt, {}});
  const std::int64_t half = INT64_MAX / 2;
  CHECK(big.fitsLength(half));
  big.addPath(Path{BaseId{0}, BaseId{1}, half, {}, {}});
  CHECK(big.fitsLength(half));
  big.addPath(Path{BaseId{1}, BaseId{2}, half, {}, {}});
  CHECK(!big.fitsLength(2));
  Routes bigRoutes = Routes::compute(big);
  CHECK(bigRoutes.distance(BaseId{0}, BaseId{2}) == 2 * half);
  CHECK(bigRoutes.distance(BaseId{0}, BaseId{1}) == half);
  CHECK(bigRoutes.route(BaseId{2}, BaseId{0})->bases.size() == 3);
}

TEST_CASE("a filter removes the paths through an area; a parallel path takes over") {
  Domain d;
  RegionId r = d.addRegion(Region{"r", std::nullopt, {}});
  AreaId food = d.addArea(Area{"food_prep", {}});
  for (int i = 0; i < 3; ++i) d.addBase(Base{"b" + std::to_string(i), r, std::nullopt, {}});
  PathId shortCut = d.addPath(Path{BaseId{0}, BaseId{1}, 1, {food}, {}});
  PathId detour = d.addPath(Path{BaseId{0}, BaseId{1}, 4, {}, {}});
  d.addPath(Path{BaseId{1}, BaseId{2}, 1, {food}, {}});

  Routes all = Routes::compute(d);
  CHECK(all.route(BaseId{0}, BaseId{1})->paths == std::vector<PathId>{shortCut});
  CHECK(all.route(BaseId{0}, BaseId{2})->crosses(d, food));

  Routes clean = Routes::compute(d, avoidingAreas({food}));
  auto route = clean.route(BaseId{0}, BaseId{1});
  REQUIRE(route);
  CHECK(route->length == 4);
  CHECK(route->paths == std::vector<PathId>{detour});
  CHECK(!route->crosses(d, food));
  CHECK(!clean.reachable(BaseId{0}, BaseId{2}));
}

}  // namespace
}  // namespace tampc::world
