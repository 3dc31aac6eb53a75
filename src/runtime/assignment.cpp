#include "runtime/assignment.h"

#include <limits>

namespace tampc::runtime {

namespace {

constexpr std::int64_t kInf = std::numeric_limits<std::int64_t>::max() / 4;
constexpr std::size_t kNone = static_cast<std::size_t>(-1);

// The cheapest move of one assigned element from class a to class b, as the change of its cost,
// and which element makes it (kInf and kNone where none can).
struct Moves {
  std::size_t k = 0;
  std::vector<std::int64_t> cost;
  std::vector<std::size_t> who;
  std::int64_t at(std::size_t a, std::size_t b) const { return cost[a * k + b]; }
};

Moves movesOf(const std::vector<std::vector<std::int64_t>>& costs, const std::vector<std::size_t>& of, std::size_t k) {
  Moves m{k, std::vector<std::int64_t>(k * k, kInf), std::vector<std::size_t>(k * k, kNone)};
  for (std::size_t e = 0; e < of.size(); ++e) {
    std::size_t a = of[e];
    if (a == kNone) continue;
    for (std::size_t b = 0; b < k; ++b) {
      if (b == a || costs[e][b] == kNoClass) continue;
      std::int64_t d = costs[e][b] - costs[e][a];
      if (d < m.cost[a * k + b]) {
        m.cost[a * k + b] = d;
        m.who[a * k + b] = e;
      }
    }
  }
  return m;
}

// Bellman-Ford over the classes: dist[b] = min(dist[b], dist[a] + move(a, b)), recording the
// move that last improved each class. There is no negative cycle (the assignment is optimal),
// so k rounds reach the fixpoint; false if they do not, which would mean a broken invariant.
struct Pred {
  std::size_t from = kNone, element = kNone;
};
bool relax(std::vector<std::int64_t>& dist, std::vector<Pred>& pred, const Moves& m) {
  for (std::size_t round = 0; round <= m.k; ++round) {
    bool changed = false;
    for (std::size_t a = 0; a < m.k; ++a) {
      if (dist[a] >= kInf) continue;
      for (std::size_t b = 0; b < m.k; ++b) {
        if (m.at(a, b) >= kInf || dist[a] + m.at(a, b) >= dist[b]) continue;
        dist[b] = dist[a] + m.at(a, b);
        pred[b] = {a, m.who[a * m.k + b]};
        changed = true;
      }
    }
    if (!changed) return true;
  }
  return false;
}

}  // namespace

std::optional<Assignment> leastAssignment(const std::vector<std::vector<std::int64_t>>& costs,
                                          const std::vector<std::size_t>& capacity) {
  const std::size_t k = capacity.size();
  Assignment out;
  out.of.assign(costs.size(), kNone);
  std::vector<std::size_t> load(k, 0);
  // Elements are added one at a time, each by the cheapest path into a class with room: it
  // enters some class, and a chain of moves passes the displaced elements on. Each step keeps
  // the assignment of the elements so far optimal.
  for (std::size_t i = 0; i < costs.size(); ++i) {
    Moves m = movesOf(costs, out.of, k);
    std::vector<std::int64_t> dist(k, kInf);
    std::vector<Pred> pred(k);
    for (std::size_t b = 0; b < k; ++b)
      if (costs[i][b] != kNoClass) dist[b] = costs[i][b];
    if (!relax(dist, pred, m)) return std::nullopt;
    std::size_t best = kNone;
    for (std::size_t b = 0; b < k; ++b)
      if (load[b] < capacity[b] && dist[b] < kInf && (best == kNone || dist[b] < dist[best])) best = b;
    if (best == kNone) return std::nullopt;  // no class has room for it
    ++load[best];
    out.total += dist[best];
    std::size_t at = best;
    for (std::size_t steps = 0; pred[at].from != kNone; ++steps) {
      if (steps > k) return std::nullopt;  // a cycle: the invariant broke
      out.of[pred[at].element] = at;
      at = pred[at].from;
    }
    out.of[i] = at;
  }
  // The chains of moves that fill a class freed by removing one element.
  out.refill.assign(k, 0);
  std::vector<Pred> unused(k);
  if (!relax(out.refill, unused, movesOf(costs, out.of, k))) return std::nullopt;
  return out;
}

}  // namespace tampc::runtime
