// The least-cost assignment of elements to classes of limited capacity (runtime/assignment.h)
// against brute force over every assignment: the same least total, an assignment that respects
// the capacities and costs it, and the bound it gives for the others when one element is removed.
#include <doctest/doctest.h>

#include "test_rng.h"

#include <limits>

#include "runtime/assignment.h"

using tampc::runtime::kNoClass;

namespace {

using Costs = std::vector<std::vector<std::int64_t>>;
constexpr std::int64_t kNo = std::numeric_limits<std::int64_t>::max();

// The least total over every assignment of the elements not `skip`; kNo when none fits.
std::int64_t bruteForce(const Costs& costs, const std::vector<std::size_t>& capacity, std::size_t skip) {
  std::int64_t best = kNo;
  std::vector<std::size_t> of(costs.size(), 0), load(capacity.size(), 0);
  auto go = [&](auto&& self, std::size_t i, std::int64_t sum) -> void {
    if (i == costs.size()) {
      best = std::min(best, sum);
      return;
    }
    if (i == skip) return self(self, i + 1, sum);
    for (std::size_t j = 0; j < capacity.size(); ++j) {
      if (costs[i][j] == kNoClass || load[j] == capacity[j]) continue;
      ++load[j];
      self(self, i + 1, sum + costs[i][j]);
      --load[j];
    }
  };
  go(go, 0, 0);
  return best;
}

}  // namespace

TEST_CASE("leastAssignment: the brute force's least total, and a bound for the others without one") {
  tampc::testing::Rng rng(20261218);
  int solved = 0, infeasible = 0;
  for (int round = 0; round < tampc::testing::scaledCount(3000); ++round) {
    std::size_t n = static_cast<std::size_t>(rng.range(1, 7)), k = static_cast<std::size_t>(rng.range(1, 4));
    Costs costs(n, std::vector<std::int64_t>(k));
    for (auto& row : costs)
      for (auto& c : row) c = rng.chance(15) ? kNoClass : rng.range(0, 12);
    std::vector<std::size_t> capacity(k);
    for (auto& c : capacity) c = static_cast<std::size_t>(rng.range(0, 4));
    CAPTURE(round);
    auto got = tampc::runtime::leastAssignment(costs, capacity);
    std::int64_t want = bruteForce(costs, capacity, n);
    if (want == kNo) {
      CHECK_FALSE(got);
      ++infeasible;
      continue;
    }
    REQUIRE(got);
    ++solved;
    CHECK(got->total == want);
    std::int64_t sum = 0;
    std::vector<std::size_t> load(k, 0);
    for (std::size_t i = 0; i < n; ++i) {
      REQUIRE(got->of[i] < k);
      REQUIRE(costs[i][got->of[i]] != kNoClass);
      sum += costs[i][got->of[i]];
      ++load[got->of[i]];
    }
    CHECK(sum == got->total);
    for (std::size_t j = 0; j < k; ++j) {
      CHECK(load[j] <= capacity[j]);
      CHECK(got->refill[j] <= 0);
    }
    // Without element f the others cost at least the total less f's cost plus the refill of
    // f's class (travel.cpp's bound when f goes first).
    for (std::size_t f = 0; f < n; ++f)
      CHECK(bruteForce(costs, capacity, f) >= got->total - costs[f][got->of[f]] + got->refill[got->of[f]]);
  }
  MESSAGE(solved << " solved, " << infeasible << " without an assignment");
  CHECK(solved >= tampc::testing::scaledCount(3000) / 3);
  CHECK(infeasible >= 10);
}
