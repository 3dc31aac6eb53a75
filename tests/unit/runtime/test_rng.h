#pragma once
// The random numbers of the runtime's property tests: splitmix64, tiny and the same on every
// platform (<random>'s distributions differ between standard libraries), so a failing seed
// reproduces exactly.
#include <cstdint>

namespace tampc::testing {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  int range(int lo, int hi) { return lo + static_cast<int>(next() % static_cast<std::uint64_t>(hi - lo + 1)); }
  bool chance(int percent) { return range(1, 100) <= percent; }

 private:
  std::uint64_t state_;
};

// How many random cases a property test runs: `n` in a normal build, a fifth in a sanitizer
// build. Memory errors and undefined behaviour show on a sample; the full counts, at the
// sanitizers' slowdown, would take most of CI's half hour (the normal build runs them all).
constexpr int scaledCount(int n) {
#if defined(__SANITIZE_ADDRESS__)
  return n / 5;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
  return n / 5;
#else
  return n;
#endif
#else
  return n;
#endif
}

// Whether this build runs the smaller counts: checks that a sample may miss by chance (that some
// rare event occurred at all) hold only for the full counts.
inline constexpr bool kScaledDown = scaledCount(100) != 100;

}  // namespace tampc::testing
