// Deletion-based minimisation (smt/minimize.h): the deletion order, and a minimal result for
// monotone properties, checked against a brute force over every subset of small random sets.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include "smt/minimize.h"

using tampc::smt::minimizeByDeletion;

namespace {

using Items = std::vector<int>;

// Upward closed: `items` contains every element of one of the witnesses.
bool containsWitness(const Items& items, const std::vector<Items>& witnesses) {
  return std::any_of(witnesses.begin(), witnesses.end(), [&](const Items& w) {
    return std::all_of(w.begin(), w.end(),
                       [&](int x) { return std::find(items.begin(), items.end(), x) != items.end(); });
  });
}

}  // namespace

TEST_CASE("items are tried from the last to the first, each once") {
  Items items{10, 20, 30, 40};
  std::vector<Items> trials;
  minimizeByDeletion(items, [&](const Items& trial) {
    trials.push_back(trial);
    return trial.size() >= 2 && std::find(trial.begin(), trial.end(), 20) != trial.end();
  });
  CHECK(trials == std::vector<Items>{{10, 20, 30}, {10, 20}, {10}, {20}});
  CHECK(items == Items{10, 20});
}

TEST_CASE("where there is a choice the earliest items stay") {
  // Two minimal sets, {1, 2} and {3, 4}: deletion from the back drops 4 first.
  Items items{1, 2, 3, 4};
  std::vector<Items> witnesses{{1, 2}, {3, 4}};
  minimizeByDeletion(items, [&](const Items& trial) { return containsWitness(trial, witnesses); });
  CHECK(items == Items{1, 2});
  Items none;
  std::size_t calls = 0;
  minimizeByDeletion(none, [&](const Items&) {
    ++calls;
    return true;
  });
  CHECK(none.empty());
  CHECK(calls == 0);
}

TEST_CASE("the result is minimal for monotone properties (brute force)") {
  std::mt19937 random(12345);
  for (int round = 0; round < 300; ++round) {
    const int n = static_cast<int>(random() % 9);
    Items items;
    for (int i = 0; i < n; ++i) items.push_back(i * 3 + static_cast<int>(random() % 3));
    std::vector<Items> witnesses;
    for (int k = static_cast<int>(random() % 3) + 1; k > 0; --k) {
      Items w;
      for (int x : items)
        if (random() % 3 == 0) w.push_back(x);
      witnesses.push_back(w);
    }
    const Items input = items;
    REQUIRE(containsWitness(items, witnesses));  // the property holds on entry
    minimizeByDeletion(items, [&](const Items& trial) { return containsWitness(trial, witnesses); });
    CHECK(containsWitness(items, witnesses));
    CHECK(std::includes(input.begin(), input.end(), items.begin(), items.end()));  // a subsequence
    // No proper subset of the result has the property.
    const std::uint32_t full = (std::uint32_t{1} << items.size()) - 1;
    for (std::uint32_t mask = 0; mask < full; ++mask) {
      Items subset;
      for (std::size_t i = 0; i < items.size(); ++i)
        if (mask & (std::uint32_t{1} << i)) subset.push_back(items[i]);
      CHECK_FALSE(containsWitness(subset, witnesses));
    }
  }
}
