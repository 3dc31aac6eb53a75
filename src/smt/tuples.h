#pragma once
// The cartesian product of a list of finite domains, visited one tuple at a time: the loop that
// expands quantifiers, tabulates a conjunct over its holes, and lists a state symbol's cells.
//
//   forEachIndexTuple(n, sizeOf, visit)   visit(std::span<const std::size_t> at)
//   forEachTuple(n, domainOf, visit)      visit(std::span<const T> tuple)
//   forEachTuple(domains, visit)          the same over a container of domains
//   tupleCount(n, sizeOf, limit)          how many tuples there are, if at most `limit`
//
// Expects: position i's domain has sizeOf(i) elements (domainOf(i) is a random-access range of
// T, such as a std::vector<T> or std::span<const T>); domains do not change while visited.
// `visit` returns void or bool; false stops the enumeration.
//
// Guarantees:
//   - odometer order: the last position changes fastest, so index tuples come in lexicographic
//     order, (0,0), (0,1), .., (1,0), ..; grounding's instance order, and with it the node
//     order, the search order and the goldens, depend on this;
//   - a product with an empty domain has no tuple: visit is never called; the product of zero
//     domains has one tuple, the empty one: visit is called once;
//   - the functions return false when visit stopped them, true otherwise;
//   - the spans passed to visit are valid only during that call; their contents change
//     in place between calls (only the positions that changed are rewritten);
//   - nothing is allocated for up to kInlineArity positions (every quantifier, symbol and
//     conjunct of the stdlib), and never per tuple: grounding runs this loop for every instance
//     of every quantifier.
#include <array>
#include <cstddef>
#include <iterator>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <type_traits>

namespace tampc::smt {

inline constexpr std::size_t kInlineArity = 8;

namespace tuples_detail {

// n elements on the stack up to kInlineArity, else on the heap. Small, since the callers' frames
// hold one or two of these and some callers recurse.
template <typename T>
class Buffer {
 public:
  explicit Buffer(std::size_t n)
      : heap_(n > kInlineArity ? std::make_unique<T[]>(n) : nullptr), data_(heap_ ? heap_.get() : inline_.data()) {}
  Buffer(const Buffer&) = delete;  // data_ may point into this object
  Buffer& operator=(const Buffer&) = delete;

  T* data() { return data_; }

 private:
  std::array<T, kInlineArity> inline_{};
  std::unique_ptr<T[]> heap_;
  T* data_;
};

// Calls visit and says whether to go on: a void visit always goes on.
template <typename Visit, typename Arg>
bool proceed(Visit& visit, Arg arg) {
  if constexpr (std::is_void_v<std::invoke_result_t<Visit&, Arg>>) {
    visit(arg);
    return true;
  } else {
    return static_cast<bool>(visit(arg));
  }
}

// The odometer itself. `moved(i, index)` is told each position's new index before the visit that
// sees it, so that callers keep their own view of the tuple up to date incrementally. Sizes are
// asked for again rather than stored: sizeOf is cheap for every caller, stack space is not.
template <typename SizeOf, typename Moved, typename Visit>
bool odometer(std::size_t n, SizeOf& sizeOf, Moved&& moved, Visit&& visit) {
  auto size = [&](std::size_t i) { return static_cast<std::size_t>(sizeOf(i)); };
  for (std::size_t i = 0; i < n; ++i)
    if (size(i) == 0) return true;
  Buffer<std::size_t> buffer(n);
  std::size_t* at = buffer.data();
  for (std::size_t i = 0; i < n; ++i) moved(i, at[i] = 0);
  while (true) {
    if (!visit(std::span<const std::size_t>(at, n))) return false;
    std::size_t i = n;
    while (i > 0 && at[i - 1] + 1 == size(i - 1)) --i;  // the positions about to wrap
    if (i == 0) return true;
    moved(i - 1, ++at[i - 1]);
    for (std::size_t j = i; j < n; ++j) moved(j, at[j] = 0);
  }
}

}  // namespace tuples_detail

// Every index tuple (at[0] < sizeOf(0), .., at[n-1] < sizeOf(n-1)) in odometer order.
template <typename SizeOf, typename Visit>
bool forEachIndexTuple(std::size_t n, SizeOf&& sizeOf, Visit&& visit) {
  return tuples_detail::odometer(
      n, sizeOf, [](std::size_t, std::size_t) {},
      [&](std::span<const std::size_t> at) { return tuples_detail::proceed(visit, at); });
}

// Every tuple (domainOf(0)[at[0]], .., domainOf(n-1)[at[n-1]]) in odometer order.
template <typename DomainOf, typename Visit>
bool forEachTuple(std::size_t n, DomainOf&& domainOf, Visit&& visit) {
  using T = std::remove_cvref_t<decltype(domainOf(std::size_t{0})[0])>;
  tuples_detail::Buffer<T> buffer(n);
  T* tuple = buffer.data();
  auto sizeOf = [&](std::size_t i) { return std::size(domainOf(i)); };
  return tuples_detail::odometer(
      n, sizeOf, [&](std::size_t i, std::size_t index) { tuple[i] = domainOf(i)[index]; },
      [&](std::span<const std::size_t>) { return tuples_detail::proceed(visit, std::span<const T>(tuple, n)); });
}

// The same over a random-access container of domains (std::vector<std::vector<Value>>, ...).
template <typename Domains, typename Visit>
bool forEachTuple(const Domains& domains, Visit&& visit) {
  return forEachTuple(
      std::size(domains), [&](std::size_t i) -> const auto& { return domains[i]; }, visit);
}

// The number of tuples, or nothing when it exceeds `limit`. The sizes are multiplied in order and
// the first empty domain makes the count 0 at once, so a prefix whose product already exceeds
// `limit` gives nothing even when a later domain is empty: callers that cap a table before
// building it see the cap in the order they would build it. The empty product is 1, whatever
// `limit` is.
template <typename SizeOf>
std::optional<std::size_t> tupleCount(std::size_t n, SizeOf&& sizeOf,
                                      std::size_t limit = std::numeric_limits<std::size_t>::max()) {
  std::size_t product = 1;
  for (std::size_t i = 0; i < n; ++i) {
    auto size = static_cast<std::size_t>(sizeOf(i));
    if (size == 0) return 0;
    if (product > limit / size) return std::nullopt;
    product *= size;
  }
  return product;
}

}  // namespace tampc::smt
