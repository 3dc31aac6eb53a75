#pragma once
// The least-cost assignment of elements to classes of limited capacity (a transportation
// problem), the relaxation behind the least travel of a loop whose iterations each take a slot
// of their own (travel.cpp): element i costs costs[i][j] when it ends in class j (a base), and
// at most capacity[j] elements end in class j.
//
// Expects: every row has capacity.size() entries; kNoClass marks a class an element cannot end
// in; costs and capacities small enough that sums of a few thousand fit in int64. Guarantees:
// `total` is the least sum over every assignment that respects the capacities (successive
// shortest augmenting paths over the classes, each path of element moves between classes found
// by Bellman-Ford, which is exact because an optimal assignment leaves no negative cycle of
// moves); nothing when no assignment exists. `refill[j]` is the least cost (at most 0) of a
// chain of moves that ends in class j, so that removing element f from the assignment costs at
// least `total - costs[f][of[f]] + refill[of[f]]` for the others (travel.cpp's first iteration).
// Time O(n (n k + k^3)) for n elements and k classes.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace tampc::runtime {

inline constexpr std::int64_t kNoClass = -1;

struct Assignment {
  std::int64_t total = 0;
  std::vector<std::size_t> of;        // per element: its class
  std::vector<std::int64_t> refill;   // per class: the least chain of moves into it, <= 0
};

std::optional<Assignment> leastAssignment(const std::vector<std::vector<std::int64_t>>& costs,
                                          const std::vector<std::size_t>& capacity);

}  // namespace tampc::runtime
