// Checked 64-bit arithmetic (wp/arith.h): exact results where they fit, nothing at every
// overflow edge, and the simplifier's folding follows it.
#include <doctest/doctest.h>

#include <cstdint>
#include <optional>

#include "wp/arith.h"
#include "wp/simplify.h"

using namespace tampc::wp;

namespace {
constexpr std::int64_t kMin = INT64_MIN;
constexpr std::int64_t kMax = INT64_MAX;
const std::optional<std::int64_t> kNothing;
}  // namespace

TEST_CASE("checked addition and subtraction at the edges") {
  CHECK(checkedAdd(2, 3) == 5);
  CHECK(checkedAdd(kMax, 0) == kMax);
  CHECK(checkedAdd(kMax, 1) == kNothing);
  CHECK(checkedAdd(kMin, -1) == kNothing);
  CHECK(checkedAdd(kMin, kMax) == -1);
  CHECK(checkedAdd(kMax, kMax) == kNothing);
  CHECK(checkedAdd(kMin, kMin) == kNothing);
  CHECK(checkedSub(kMin, 1) == kNothing);
  CHECK(checkedSub(kMax, -1) == kNothing);
  CHECK(checkedSub(0, kMin) == kNothing);
  CHECK(checkedSub(-1, kMin) == kMax);
  CHECK(checkedSub(kMin, kMin) == 0);
  CHECK(checkedSub(0, kMax) == kMin + 1);
}

TEST_CASE("checked multiplication and negation at the edges") {
  CHECK(checkedMul(-4, 5) == -20);
  CHECK(checkedMul(kMin, 1) == kMin);
  CHECK(checkedMul(kMin, -1) == kNothing);
  CHECK(checkedMul(-1, kMin) == kNothing);
  CHECK(checkedMul(kMax, -1) == kMin + 1);
  CHECK(checkedMul(kMin, 0) == 0);
  CHECK(checkedMul(kMax, 2) == kNothing);
  CHECK(checkedMul(std::int64_t{1} << 32, std::int64_t{1} << 31) == kNothing);
  CHECK(checkedMul(std::int64_t{1} << 31, std::int64_t{1} << 31) == std::int64_t{1} << 62);
  CHECK(checkedMul(-(std::int64_t{1} << 31), std::int64_t{1} << 32) == kMin);
  CHECK(checkedNeg(kMin) == kNothing);
  CHECK(checkedNeg(kMax) == kMin + 1);
  CHECK(checkedNeg(kMin + 1) == kMax);
  CHECK(checkedNeg(0) == 0);
}

TEST_CASE("checkedArith dispatches on the binary Int kinds only") {
  CHECK(checkedArith(Kind::Add, kMax, 1) == kNothing);
  CHECK(checkedArith(Kind::Add, 40, 2) == 42);
  CHECK(checkedArith(Kind::Sub, 40, 2) == 38);
  CHECK(checkedArith(Kind::Mul, 40, 2) == 80);
  CHECK(checkedArith(Kind::Mul, kMin, -1) == kNothing);
  CHECK(checkedArith(Kind::Neg, 1, 2) == kNothing);
  CHECK(checkedArith(Kind::Lt, 1, 2) == kNothing);
}

TEST_CASE("addTo keeps the total on overflow") {
  std::int64_t total = kMax - 3;
  CHECK(addTo(total, 2));
  CHECK(total == kMax - 1);
  CHECK_FALSE(addTo(total, 2));
  CHECK(total == kMax - 1);
  CHECK(addTo(total, kMin));
  CHECK(total == -2);
  total = kMin;
  CHECK_FALSE(addTo(total, -1));
  CHECK(total == kMin);
}

TEST_CASE("the simplifier folds exactly what fits") {
  CHECK(simplify(add(intConst(kMax), intConst(-1))) == intConst(kMax - 1));
  CHECK(simplify(sub(intConst(kMin), intConst(1))) == sub(intConst(kMin), intConst(1)));
  CHECK(simplify(neg(intConst(kMin))) == neg(intConst(kMin)));
  CHECK(simplify(neg(intConst(kMax))) == intConst(kMin + 1));
  CHECK(simplify(mul(intConst(kMin), intConst(-1))).kind() == Kind::Mul);
}

TEST_CASE("checked div and mod are Euclidean: brute force over small pairs, and the edges") {
  for (std::int64_t a = -30; a <= 30; ++a)
    for (std::int64_t b = -9; b <= 9; ++b) {
      INFO(a << " div/mod " << b);
      if (b == 0) {
        CHECK(checkedDiv(a, b) == kNothing);
        CHECK(checkedMod(a, b) == kNothing);
        continue;
      }
      auto q = checkedDiv(a, b), r = checkedMod(a, b);
      REQUIRE(q.has_value());
      REQUIRE(r.has_value());
      CHECK(a == b * *q + *r);
      CHECK(0 <= *r);
      CHECK(*r < (b > 0 ? b : -b));
      // The unique such pair: no other remainder in [0, |b|) gives a.
      for (std::int64_t other = 0; other < (b > 0 ? b : -b); ++other)
        if (other != *r) CHECK((a - other) % b != 0);
    }
  CHECK(checkedDiv(kMin, -1) == kNothing);
  CHECK(checkedMod(kMin, -1) == 0);
  CHECK(checkedDiv(kMin, 1) == kMin);
  CHECK(checkedDiv(kMin, 2) == kMin / 2);
  CHECK(checkedMod(kMin, kMax) == kMax - 1);
  CHECK(checkedDiv(kMin, kMax) == -2);
  CHECK(checkedMod(kMax, kMin) == kMax);
  CHECK(checkedDiv(kMax, kMin) == 0);
  CHECK(checkedDiv(-1, kMin) == 1);
  CHECK(checkedMod(-1, kMin) == kMax);
  CHECK(checkedArith(Kind::Div, 7, 2) == 3);
  CHECK(checkedArith(Kind::Mod, -7, 2) == 1);
}
