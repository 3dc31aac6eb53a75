// The simplifier never changes the meaning: random formulas against Z3 equivalence.
#include <doctest/doctest.h>

#include <random>

#include "smt/validity.h"
#include "wp/print.h"
#include "wp/simplify.h"

using namespace tampc::wp;
using tampc::smt::ValidityChecker;
using tampc::smt::Verdict;

namespace {

class RandomFormulas {
 public:
  explicit RandomFormulas(unsigned seed) : rng_(seed) {}

  Term formula(int depth) {
    if (depth <= 0) return atom();
    switch (pick(11)) {
      case 0: return mkNot(formula(depth - 1));
      case 1: return mkAnd({formula(depth - 1), formula(depth - 1), formula(depth - 2)});
      case 2: return mkOr(formula(depth - 1), formula(depth - 1));
      case 3: return implies(formula(depth - 1), formula(depth - 1));
      case 4: return iff(formula(depth - 1), formula(depth - 1));
      case 5: return ite(formula(depth - 1), formula(depth - 1), formula(depth - 1));
      case 6: return compare(static_cast<Kind>(static_cast<int>(Kind::Eq) + pick(6)), term(depth - 1), term(depth - 1));
      case 7: return forall({{"x", intSort()}}, formula(depth - 1));
      case 8: return exists({{"y", intSort()}}, formula(depth - 1));
      case 9: {  // the same subformula twice, so duplicates and a ∧ ¬a occur
        Term f = formula(depth - 1);
        return pick(2) ? mkAnd(f, mkNot(f)) : mkOr(f, f);
      }
      default: return eq(formula(depth - 1), boolConst(pick(2) != 0));
    }
  }

 private:
  int pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng_); }

  Term atom() {
    switch (pick(4)) {
      case 0: return boolConst(pick(2) != 0);
      case 1: return var(pick(2) ? "a" : "b", boolSort());
      default: return compare(static_cast<Kind>(static_cast<int>(Kind::Eq) + pick(6)), term(1), term(0));
    }
  }

  Term term(int depth) {
    if (depth <= 0) {
      switch (pick(3)) {
        case 0: return intConst(pick(7) - 3);
        case 1: return var(pick(2) ? "x" : "y", intSort());
        default: return var("z", intSort());
      }
    }
    switch (pick(7)) {
      case 0: return add({term(depth - 1), term(depth - 1), term(depth - 1)});
      case 1: return sub(term(depth - 1), term(depth - 1));
      case 2: return mul(term(depth - 1), term(depth - 1));
      case 3: return neg(term(depth - 1));
      case 4: return ite(formula(depth - 1), term(depth - 1), term(depth - 1));
      case 5: return app(SymbolKind::Function, "f", {term(depth - 1)}, intSort());
      default: return term(0);
    }
  }

  std::mt19937 rng_;
};

}  // namespace

TEST_CASE("simplify is an equivalence and never grows a formula") {
  RandomFormulas gen(20260412);
  ValidityChecker checker(5000);
  int changed = 0;
  for (int i = 0; i < 600; ++i) {
    Term f = gen.formula(3 + i % 3);
    Term s = simplify(f);
    if (s != f) ++changed;
    INFO("formula: " << print(f));
    INFO("simplified: " << print(s));
    CHECK(termSize(s) <= termSize(f));
    auto result = checker.equivalent(f, s);
    CHECK(result.verdict == Verdict::Valid);
    CHECK(simplify(s) == simplify(simplify(s)));
  }
  // The generator must exercise the simplifier, or the test proves nothing.
  CHECK(changed > 400);
}
