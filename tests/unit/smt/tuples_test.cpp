// The tuple enumerator (smt/tuples.h): odometer order, empty and zero domains, early stop, the
// capped count, and no dependence on the inline capacity.
#include <doctest/doctest.h>

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "smt/ground.h"
#include "smt/tuples.h"

using namespace tampc;
using smt::Value;

namespace {

std::vector<std::vector<int>> allTuples(const std::vector<std::vector<int>>& domains) {
  std::vector<std::vector<int>> out;
  bool done = smt::forEachTuple(domains, [&](std::span<const int> t) { out.emplace_back(t.begin(), t.end()); });
  CHECK(done);
  return out;
}

std::vector<std::vector<std::size_t>> allIndexTuples(const std::vector<std::size_t>& sizes) {
  std::vector<std::vector<std::size_t>> out;
  bool done = smt::forEachIndexTuple(sizes.size(), [&](std::size_t i) { return sizes[i]; },
                                     [&](std::span<const std::size_t> at) { out.emplace_back(at.begin(), at.end()); });
  CHECK(done);
  return out;
}

}  // namespace

TEST_CASE("tuples come in odometer order, the last position fastest") {
  using T = std::vector<std::vector<int>>;
  CHECK(allTuples({{1, 2}, {7, 8, 9}}) == T{{1, 7}, {1, 8}, {1, 9}, {2, 7}, {2, 8}, {2, 9}});
  CHECK(allTuples({{5}, {1, 2}, {3}}) == T{{5, 1, 3}, {5, 2, 3}});
  CHECK(allTuples({{4, 5, 6}}) == T{{4}, {5}, {6}});
  using I = std::vector<std::vector<std::size_t>>;
  CHECK(allIndexTuples({2, 2}) == I{{0, 0}, {0, 1}, {1, 0}, {1, 1}});
  CHECK(allIndexTuples({1, 3}) == I{{0, 0}, {0, 1}, {0, 2}});
}

TEST_CASE("an empty domain gives no tuple, zero domains one empty tuple") {
  using T = std::vector<std::vector<int>>;
  CHECK(allTuples({{1, 2}, {}, {3}}).empty());
  CHECK(allTuples(T{std::vector<int>{}}).empty());
  CHECK(allTuples({{1, 2}, {3}, {}}).empty());
  CHECK(allTuples(T{}) == T{std::vector<int>{}});
  CHECK(allIndexTuples({3, 0}).empty());
  CHECK(allIndexTuples({}) == std::vector<std::vector<std::size_t>>{std::vector<std::size_t>{}});
}

TEST_CASE("visit returning false stops at once") {
  std::vector<std::vector<int>> domains{{1, 2, 3}, {4, 5}};
  std::vector<std::vector<int>> seen;
  bool done = smt::forEachTuple(domains, [&](std::span<const int> t) {
    seen.emplace_back(t.begin(), t.end());
    return seen.size() < 3;
  });
  CHECK_FALSE(done);
  CHECK(seen == std::vector<std::vector<int>>{{1, 4}, {1, 5}, {2, 4}});
  std::size_t calls = 0;
  CHECK_FALSE(smt::forEachIndexTuple(2, [](std::size_t) { return 4; }, [&](std::span<const std::size_t>) {
    ++calls;
    return false;
  }));
  CHECK(calls == 1);
  CHECK(smt::forEachTuple(domains, [](std::span<const int>) { return true; }));
}

TEST_CASE("domains given by a function, of values, past the inline capacity") {
  // Ten positions of two values each: 1024 tuples, counted in binary.
  const std::vector<Value> bits{Value::boolean(false), Value::boolean(true)};
  std::size_t count = 0;
  bool ordered = true;
  smt::forEachTuple(
      10, [&](std::size_t) -> const std::vector<Value>& { return bits; },
      [&](std::span<const Value> t) {
        std::size_t n = 0;
        for (const Value& v : t) n = n * 2 + (v.isTrue() ? 1 : 0);
        ordered = ordered && n == count;
        ++count;
      });
  CHECK(count == 1024);
  CHECK(ordered);
  // Domains of different types: spans over strings.
  std::vector<std::string> a{"x", "y"}, b{"0"};
  std::vector<std::span<const std::string>> spans{a, b};
  std::vector<std::string> joined;
  smt::forEachTuple(spans, [&](std::span<const std::string> t) { joined.push_back(t[0] + t[1]); });
  CHECK(joined == std::vector<std::string>{"x0", "y0"});
}

TEST_CASE("tupleCount caps in order and stops at the first empty domain") {
  auto count = [](std::vector<std::size_t> sizes, std::size_t limit) {
    return smt::tupleCount(sizes.size(), [&](std::size_t i) { return sizes[i]; }, limit);
  };
  CHECK(count({2, 3, 4}, 24) == std::size_t{24});
  CHECK(count({2, 3, 4}, 23) == std::nullopt);
  CHECK(count({2, 0, 100}, 2) == std::size_t{0});
  CHECK(count({100, 0}, 10) == std::nullopt);  // the prefix is over the cap already
  CHECK(count({}, 0) == std::size_t{1});
  CHECK(count({5}, 0) == std::nullopt);
  std::size_t huge = std::size_t{1} << 40;
  CHECK(smt::tupleCount(2, [&](std::size_t) { return huge; }) == std::nullopt);  // no wrap-around
}
