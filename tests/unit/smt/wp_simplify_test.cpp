// The simplifier never changes the meaning: random formulas against Z3 equivalence.
#include <doctest/doctest.h>

#include <random>
#include <tuple>
#include <utility>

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
      case 2: { auto [a, b] = two(depth - 1); return mkOr(a, b); }
      case 3: { auto [a, b] = two(depth - 1); return implies(a, b); }
      case 4: { auto [a, b] = two(depth - 1); return iff(a, b); }
      case 5: { auto [c, a, b] = std::tuple<Term, Term, Term>{formula(depth - 1), formula(depth - 1), formula(depth - 1)}; return ite(c, a, b); }
      case 6: { Kind k = comparison(); auto [a, b] = twoTerms(depth - 1); return compare(k, a, b); }
      case 7: return forall({{"x", intSort()}}, formula(depth - 1));
      case 8: return exists({{"y", intSort()}}, formula(depth - 1));
      case 9: {  // the same subformula twice, so duplicates and a ∧ ¬a occur
        Term f = formula(depth - 1);
        return pick(2) ? mkAnd(f, mkNot(f)) : mkOr(f, f);
      }
      default: { Term a = formula(depth - 1); return eq(a, boolConst(pick(2) != 0)); }
    }
  }

 private:
  int pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng_); }
  // Subterms drawn left to right: braced lists are evaluated in order, function arguments in an
  // order each compiler chooses (GCC and clang differ), which made the formulas, and so the
  // test, depend on the compiler.
  std::pair<Term, Term> two(int depth) { return {formula(depth), formula(depth)}; }
  std::pair<Term, Term> twoTerms(int depth) { return {term(depth), term(depth)}; }
  Kind comparison() { return static_cast<Kind>(static_cast<int>(Kind::Eq) + pick(6)); }

  Term atom() {
    switch (pick(4)) {
      case 0: return boolConst(pick(2) != 0);
      case 1: return var(pick(2) ? "a" : "b", boolSort());
      default: { Kind k = comparison(); auto [a, b] = std::pair<Term, Term>{term(1), term(0)}; return compare(k, a, b); }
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
    switch (pick(8)) {
      case 6: {  // the same subterm twice, so `a - a` occurs over terms that may be ⊥
        Term a = term(depth - 1);
        return pick(2) ? sub(a, a) : add(a, neg(a));
      }
      case 0: return add({term(depth - 1), term(depth - 1), term(depth - 1)});
      case 1: { auto [a, b] = twoTerms(depth - 1); return sub(a, b); }
      case 2: { auto [a, b] = twoTerms(depth - 1); return mul(a, b); }
      case 3: return neg(term(depth - 1));
      case 4: { auto [c, a, b] = std::tuple<Term, Term, Term>{formula(depth - 1), term(depth - 1), term(depth - 1)}; return ite(c, a, b); }
      case 5: return app(SymbolKind::Function, "f", {term(depth - 1)}, intSort());
      default: return term(0);
    }
  }

  std::mt19937 rng_;
};

}  // namespace

TEST_CASE("simplify is an equivalence and never grows a formula") {
  RandomFormulas gen(20260412);
  // Under the rules the simplifier must keep (wp/defined.h): 64-bit arithmetic, ⊥ on overflow.
  ValidityChecker checker(5000, tampc::wp::Arithmetic::Machine);
  int changed = 0, undecided = 0;
  for (int i = 0; i < 600; ++i) {
    Term f = gen.formula(3 + i % 3);
    Term s = simplify(f);
    if (s != f) ++changed;
    INFO("formula: " << print(f));
    INFO("simplified: " << print(s));
    CHECK(termSize(s) <= termSize(f));
    // Z3 may not decide a quantified equivalence in time: that is no counterexample, and it
    // must stay rare; a counterexample (Fails) is a wrong rewrite.
    auto result = checker.equivalent(f, s);
    CHECK(result.verdict != Verdict::Fails);
    undecided += result.verdict == Verdict::Unknown;
    CHECK(simplify(s) == simplify(simplify(s)));
  }
  // The generator must exercise the simplifier, or the test proves nothing.
  CHECK(changed > 400);
  CHECK(undecided <= 6);
}

TEST_CASE("the traced simplification of --steps: same result, and every row is an equivalent formula") {
  RandomFormulas gen(20261218);
  ValidityChecker checker(5000, tampc::wp::Arithmetic::Machine);
  int rows = 0, unnamed = 0, fallbacks = 0;
  for (int i = 0; i < 150; ++i) {
    Term f = gen.formula(3 + i % 2);
    std::vector<SimplifyRewrite> rewrites;
    Term s = simplify(f, &rewrites);
    INFO("formula: " << print(f));
    CHECK(s == simplify(f));
    std::vector<SimplifyRow> steps = simplificationRows(f, s, rewrites);
    if (s == f) {
      CHECK(steps.empty());
      continue;
    }
    REQUIRE_FALSE(steps.empty());
    CHECK(steps.back().formula == s);
    Term previous = f;
    for (const auto& row : steps) {
      INFO("row: " << print(row.formula));
      ++rows;
      unnamed += row.rules.empty();
      CHECK(row.formula != previous);
      CHECK(checker.equivalent(f, row.formula).verdict != Verdict::Fails);
      previous = row.formula;
    }
    // The generic last row appears only where replacing the rewritten nodes missed.
    fallbacks += !rewrites.empty() && steps.back().rules.empty();
  }
  CHECK(rows > 200);
  CHECK(unnamed <= rows / 20);
  CHECK(fallbacks <= 3);
}
