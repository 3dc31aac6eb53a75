#pragma once
// Checked 64-bit integer arithmetic: the one place that decides what `+`, `-`, `*` and unary `-`
// of the language give on Int values, shared by the simplifier (src/wp/simplify.cpp), the
// grounder (src/smt/ground.cpp) and the runtime's sums of lengths.
//
// Ints are 64-bit two's complement and there is no wrapping: a result outside
// [INT64_MIN, INT64_MAX] has no value. Each caller decides what "no value" means for it: the
// simplifier leaves the term unfolded, the grounder makes it undefined (so every atom over it is
// false), a sum of lengths reports an overflow.
//
// Guarantees: every function is total (no undefined behaviour for any input, including
// INT64_MIN / -1 style edges) and returns exactly the mathematical result whenever it fits.
// `div` and `mod` are Euclidean (Gries, Kaldewaij, SMT-LIB): a == b*(a div b) + a mod b with
// 0 <= a mod b < |b|; both have no value when b == 0, and `INT64_MIN div -1` overflows.
#include <cstdint>
#include <optional>

#include "wp/formula.h"

namespace tampc::wp {

inline std::optional<std::int64_t> checkedAdd(std::int64_t a, std::int64_t b) {
  std::int64_t r = 0;
  if (__builtin_add_overflow(a, b, &r)) return std::nullopt;
  return r;
}

inline std::optional<std::int64_t> checkedSub(std::int64_t a, std::int64_t b) {
  std::int64_t r = 0;
  if (__builtin_sub_overflow(a, b, &r)) return std::nullopt;
  return r;
}

inline std::optional<std::int64_t> checkedMul(std::int64_t a, std::int64_t b) {
  std::int64_t r = 0;
  if (__builtin_mul_overflow(a, b, &r)) return std::nullopt;
  return r;
}

// -a; nothing for INT64_MIN, whose negation does not fit.
inline std::optional<std::int64_t> checkedNeg(std::int64_t a) {
  if (a == INT64_MIN) return std::nullopt;
  return -a;
}

// Euclidean division and remainder; nothing for b == 0 and for the one quotient that overflows.
// C++'s `/` and `%` truncate towards zero (and `INT64_MIN % -1` is undefined behaviour), so the
// remainder is moved into [0, |b|) by hand: the quotient then moves by one, which cannot overflow
// because |b| >= 2 there.
inline std::optional<std::int64_t> checkedDiv(std::int64_t a, std::int64_t b) {
  if (b == 0) return std::nullopt;
  if (b == -1) return checkedNeg(a);
  std::int64_t q = a / b, r = a % b;
  if (r < 0) q += b > 0 ? -1 : 1;
  return q;
}

inline std::optional<std::int64_t> checkedMod(std::int64_t a, std::int64_t b) {
  if (b == 0) return std::nullopt;
  if (b == -1 || b == 1) return 0;
  std::int64_t r = a % b;
  if (r < 0) r = b > 0 ? r + b : r - b;  // r - b, not r + -b: -INT64_MIN overflows
  return r;
}

// `a op b` for op Add, Sub, Mul, Div or Mod (the binary Int operators of wp::Kind); nothing when
// it has no value (an overflow, a zero divisor), and nothing for any other kind.
inline std::optional<std::int64_t> checkedArith(Kind op, std::int64_t a, std::int64_t b) {
  switch (op) {
    case Kind::Add: return checkedAdd(a, b);
    case Kind::Sub: return checkedSub(a, b);
    case Kind::Mul: return checkedMul(a, b);
    case Kind::Div: return checkedDiv(a, b);
    case Kind::Mod: return checkedMod(a, b);
    default: return std::nullopt;
  }
}

// Adds `x` to a running sum: false, with `total` unchanged, when the sum would overflow. For
// loops that accumulate lengths and give up on overflow:
//   if (!addTo(least, step)) return std::nullopt;
[[nodiscard]] inline bool addTo(std::int64_t& total, std::int64_t x) {
  auto sum = checkedAdd(total, x);
  if (!sum) return false;
  total = *sum;
  return true;
}

}  // namespace tampc::wp
