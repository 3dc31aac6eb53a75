// `div` and `mod` below the frontend: the Z3 encoding agrees with wp/arith.h on every small
// pair, the Euclidean laws hold where the divisor is not 0 (and only there), the simplifier folds
// only what is exact and keeps the meaning of random formulas with divisions, the definedness
// assert of teaching programs says `b != 0`, and the printers spell them.
#include <doctest/doctest.h>

#include <random>
#include <utility>

#include "smt/validity.h"
#include "wp_builders.h"
#include "wp/arith.h"
#include "wp/defined.h"
#include "wp/print.h"
#include "wp/simplify.h"
#include "wp/smt2.h"

using namespace tampc::wp;
using tampc::smt::ValidityChecker;
using tampc::smt::Verdict;

namespace {

using namespace tampc::test;

Verdict verdict(const Term& claim, Arithmetic arithmetic = Arithmetic::Mathematical) {
  ValidityChecker checker(5000, arithmetic);
  return checker.check(claim).verdict;
}

}  // namespace

TEST_CASE("Z3's div and mod are the checked Euclidean ones of arith.h, and undefined at 0") {
  ValidityChecker checker(5000, Arithmetic::Machine);
  for (std::int64_t a = -7; a <= 7; ++a)
    for (std::int64_t b = -3; b <= 3; ++b) {
      INFO(a << " div/mod " << b);
      // Through a variable, so that the simplifier's folding is not what is tested.
      Term x = iv("x");
      Term at = eq(x, intConst(a));
      if (b == 0) {
        CHECK_FALSE(checkedDiv(a, b).has_value());
        CHECK(checker.check(implies(at, eq(intDiv(x, intConst(b)), intDiv(x, intConst(b))))).verdict == Verdict::Fails);
        continue;
      }
      CHECK(checker.check(implies(at, eq(intDiv(x, intConst(b)), intConst(*checkedDiv(a, b))))).verdict == Verdict::Valid);
      CHECK(checker.check(implies(at, eq(intMod(x, intConst(b)), intConst(*checkedMod(a, b))))).verdict == Verdict::Valid);
    }
}

TEST_CASE("the Euclidean laws hold exactly where the divisor is not 0") {
  Term x = iv("x"), y = iv("y");
  Term q = intDiv(x, y), r = intMod(x, y);
  Term laws = mkAnd({eq(x, add(mul(y, q), r)), le(intConst(0), r), mkOr(lt(r, y), lt(r, neg(y)))});
  CHECK(verdict(implies(ne(y, intConst(0)), laws)) == Verdict::Valid);
  // Without `y != 0`: at y = 0 the comparisons over x div y and x mod y are false.
  CHECK(verdict(laws) == Verdict::Fails);
  CHECK(verdict(le(intConst(0), r)) == Verdict::Fails);
  // 64 bits: INT64_MIN div -1 has no value, so `x div -1 == -x` fails there; in ℤ it holds.
  Term negated = eq(intDiv(x, intConst(-1)), neg(x));
  CHECK(verdict(negated, Arithmetic::Mathematical) == Verdict::Valid);
  CHECK(verdict(negated, Arithmetic::Machine) == Verdict::Fails);
}

TEST_CASE("the simplifier folds division only where it is exact") {
  CHECK(simplify(intDiv(intConst(7), intConst(-2))) == intConst(-3));
  CHECK(simplify(intMod(intConst(7), intConst(-2))) == intConst(1));
  CHECK(simplify(intDiv(intConst(-7), intConst(2))) == intConst(-4));
  CHECK(simplify(intMod(intConst(-7), intConst(2))) == intConst(1));
  Term x = iv("x");
  CHECK(simplify(intDiv(x, intConst(0))) == intDiv(x, intConst(0)));
  CHECK(simplify(intDiv(intConst(INT64_MIN), intConst(-1))) == intDiv(intConst(INT64_MIN), intConst(-1)));
  CHECK(simplify(intDiv(x, intConst(1))) == x);
  CHECK(simplify(intMod(x, x)) == intMod(x, x));  // 0 only where x != 0
  CHECK(simplify(intMod(x, intConst(1))) == intMod(x, intConst(1)));  // ⊥ mod 1 is ⊥
  // `x div y == x div y` is not true: it is false at y = 0.
  CHECK_FALSE(simplify(eq(intDiv(x, iv("y")), intDiv(x, iv("y")))).isTrue());
  // A literal divisor other than 0 and -1 is defined, so there it is.
  CHECK(simplify(eq(intDiv(x, intConst(2)), intDiv(x, intConst(2)))).isTrue());
}

TEST_CASE("simplify keeps the meaning of random formulas with div and mod") {
  std::mt19937 rng(20261218);
  auto pick = [&](int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng); };
  auto term = [&](auto& self, int depth) -> Term {
    if (depth <= 0) return pick(2) ? intConst(pick(5) - 2) : iv(pick(2) ? "x" : "y");
    switch (pick(5)) {
      case 0: return intDiv(self(self, depth - 1), self(self, depth - 1));
      case 1: return intMod(self(self, depth - 1), self(self, depth - 1));
      case 2: return add(self(self, depth - 1), self(self, depth - 1));
      case 3: return sub(self(self, depth - 1), self(self, depth - 1));
      default: return self(self, 0);
    }
  };
  auto formula = [&](auto& self, int depth) -> Term {
    if (depth <= 0 || pick(3) == 0) {
      Term a = term(term, 2), b = term(term, 1);
      return compare(static_cast<Kind>(static_cast<int>(Kind::Eq) + pick(6)), a, b);
    }
    switch (pick(3)) {
      case 0: return mkNot(self(self, depth - 1));
      case 1: { Term a = self(self, depth - 1); return mkAnd(a, self(self, depth - 1)); }
      default: { Term a = self(self, depth - 1); return mkOr(a, mkNot(a)); }
    }
  };
  ValidityChecker checker(5000, Arithmetic::Machine);
  int changed = 0, undecided = 0;
  for (int i = 0; i < 150; ++i) {
    Term f = formula(formula, 3);
    Term s = simplify(f);
    changed += s != f;
    INFO("formula: " << print(f));
    INFO("simplified: " << print(s));
    auto result = checker.equivalent(f, s);
    CHECK(result.verdict != Verdict::Fails);
    undecided += result.verdict == Verdict::Unknown;
  }
  CHECK(changed > 30);
  CHECK(undecided <= 5);
}

TEST_CASE("a division is defined where its divisor is not 0, read left to right") {
  Term x = iv("x"), y = iv("y"), z = iv("z");
  CHECK(verdict(iff(divisorsNonZero(compare(Kind::Gt, add(intDiv(x, y), intConst(1)), intConst(0))), ne(y, intConst(0)))) ==
        Verdict::Valid);
  CHECK(simplify(divisorsNonZero(eq(intMod(x, intConst(2)), intConst(1)))).isTrue());
  // `y != 0 && x mod y == 0` (Gries's cand) needs nothing; the other order needs y != 0.
  CHECK(simplify(divisorsNonZero(mkAnd(ne(y, intConst(0)), eq(intMod(x, y), intConst(0))))).isTrue());
  CHECK(verdict(iff(divisorsNonZero(mkAnd(eq(intMod(x, y), intConst(0)), ne(y, intConst(0)))), ne(y, intConst(0)))) ==
        Verdict::Valid);
  // Nested: x div (y div z) needs z != 0 and y div z != 0.
  Term nested = divisorsNonZero(eq(intDiv(x, intDiv(y, z)), intConst(0)));
  CHECK(verdict(iff(nested, mkAnd(ne(z, intConst(0)), ne(intDiv(y, z), intConst(0))))) == Verdict::Valid);
  CHECK(divisorsNonZero(add(x, y)).isTrue());
}

TEST_CASE("div and mod in the four formats") {
  Term x = iv("x"), y = iv("y"), z = iv("z");
  CHECK(print(intDiv(x, mul(y, z))) == "x div (y*z)");
  CHECK(print(mul(intDiv(x, y), z)) == "(x div y)*z");
  CHECK(print(intMod(mul(x, y), z)) == "x*y mod z");
  CHECK(print(intDiv(intDiv(x, y), z)) == "x div y div z");
  CHECK(print(intDiv(x, intDiv(y, z))) == "x div (y div z)");
  CHECK(print(eq(intMod(x, intConst(2)), intConst(1)), Format::Unicode) == "x mod 2 = 1");
  CHECK(print(intDiv(x, intConst(2)), Format::Latex) == "x \\mathbin{\\mathrm{div}} 2");
  CHECK(print(neg(intMod(x, y))) == "-(x mod y)");
  CHECK(smt2Term(intMod(x, intConst(2))) == "(mod x 2)");
  CHECK(smt2Term(intDiv(x, y)) == "(div x y)");
}
