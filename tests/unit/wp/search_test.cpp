// The small-state search (wp/search.h): it finds the small counterexample of a false claim over
// recursive axioms, every state it returns makes the claim false, and it returns nothing for a
// valid claim or one it cannot evaluate.
#include <doctest/doctest.h>

#include "wp/search.h"

using namespace tampc::wp;

namespace {

Term v(const char* name) { return var(name, intSort()); }
Term n(std::int64_t k) { return intConst(k); }
Term fib(Term x) { return app(SymbolKind::Function, "fib", {std::move(x)}, intSort()); }

std::vector<Term> fibAxioms() {
  Term m = v("m");
  return {eq(fib(n(0)), n(0)), eq(fib(n(1)), n(1)),
          forall({{"m", intSort()}}, implies(compare(Kind::Ge, m, n(2)), eq(fib(m), add(fib(sub(m, n(1))), fib(sub(m, n(2)))))))};
}

// fib's preserve with the wrong conjunct a < b.
Term brokenPreserve() {
  Term inv = mkAnd({compare(Kind::Le, n(0), v("i")), compare(Kind::Le, v("i"), v("n")), eq(v("a"), fib(v("i"))),
                    eq(v("b"), fib(add(v("i"), n(1)))), compare(Kind::Lt, v("a"), v("b"))});
  Term after = mkAnd({compare(Kind::Le, n(0), add(v("i"), n(1))), compare(Kind::Le, add(v("i"), n(1)), v("n")),
                      eq(v("b"), fib(add(v("i"), n(1)))), eq(add(v("a"), v("b")), fib(add(add(v("i"), n(1)), n(1)))),
                      compare(Kind::Lt, v("b"), add(v("a"), v("b")))});
  return implies(mkAnd(inv, compare(Kind::Lt, v("i"), v("n"))), after);
}

}  // namespace

TEST_CASE("definitions compute a recursive function and refuse where no axiom applies") {
  Definitions d(fibAxioms());
  CHECK(d.defines("fib"));
  CHECK(d.recursive());
  CHECK(d.value("fib", {Value::ofInt(10)}) == Value::ofInt(55));
  CHECK_FALSE(d.value("fib", {Value::ofInt(-1)}).known());
  // Two axioms that disagree at a point leave it without a value.
  std::vector<Term> clash = fibAxioms();
  clash.push_back(eq(fib(n(1)), n(2)));
  CHECK_FALSE(Definitions(clash).value("fib", {Value::ofInt(1)}).known());
}

TEST_CASE("the search finds fib's small counterexample, and it falsifies the claim") {
  Term claim = brokenPreserve();
  REQUIRE(searchHelps(claim, fibAxioms()));
  auto found = searchSmallCounterexample(claim, fibAxioms());
  REQUIRE(found.has_value());
  SmallStateInterpretation state(*found, fibAxioms());
  CHECK(Evaluator(state).eval(claim).isFalse());
  CHECK(Evaluator(state).eval(v("i")) == Value::ofInt(0));
  CHECK(Evaluator(state).eval(v("b")) == Value::ofInt(1));
}

TEST_CASE("the search reports nothing for a valid claim, nor for one over a constrained function") {
  // The right invariant: no state falsifies it.
  Term inv = mkAnd({compare(Kind::Le, n(0), v("i")), eq(v("a"), fib(v("i"))), eq(v("b"), fib(add(v("i"), n(1))))});
  Term good = implies(inv, eq(add(v("a"), v("b")), fib(add(v("i"), n(2)))));
  CHECK_FALSE(searchSmallCounterexample(good, fibAxioms(), SearchLimits{8, 200000}).has_value());
  // g is constrained by an axiom that is no definition, and cannot be computed: no state.
  Term g = app(SymbolKind::Function, "g", {v("x")}, intSort());
  std::vector<Term> axioms = fibAxioms();
  axioms.push_back(forall({{"x", intSort()}}, compare(Kind::Ge, app(SymbolKind::Function, "g", {v("x")}, intSort()), fib(v("x")))));
  CHECK_FALSE(searchSmallCounterexample(compare(Kind::Gt, g, n(100)), axioms).has_value());
}

TEST_CASE("every state the search returns falsifies its claim (random linear claims over an array)") {
  // Claims `c1*x + c2*y + a(x) <= c3 ==> ...` over small coefficients; each found state is
  // evaluated again by hand.
  int found = 0;
  for (int c1 = -2; c1 <= 2; ++c1)
    for (int c2 = -2; c2 <= 2; ++c2)
      for (int c3 = -3; c3 <= 3; c3 += 3) {
        Term ax = app(SymbolKind::Function, "a", {v("x")}, intSort());
        Term claim = implies(compare(Kind::Le, add({mul(n(c1), v("x")), mul(n(c2), v("y")), ax}), n(c3)),
                             compare(Kind::Lt, add(v("x"), v("y")), n(c1 + c2 + 2)));
        auto s = searchSmallCounterexample(claim, {}, SearchLimits{4, 100000});
        if (!s) continue;
        ++found;
        std::int64_t x = 0, y = 0, axv = 0;
        for (const auto& [name, value] : s->names) (name.name() == "x" ? x : y) = value.number;
        for (const auto& p : s->points) axv = p.value.number;
        CHECK(c1 * x + c2 * y + axv <= c3);
        CHECK_FALSE(x + y < c1 + c2 + 2);
      }
  CHECK(found > 0);
}

namespace {

Term pow(Term b, Term e) { return app(SymbolKind::Function, "pow", {std::move(b), std::move(e)}, intSort()); }

// fast_power.tp's axioms: a base case, `pow(b, e + 1)` and `pow(b, 2*e)`, whose argument
// patterns are solved for e.
std::vector<Term> powAxioms() {
  Term b = v("b"), e = v("e");
  std::vector<Binder> be{{"b", intSort()}, {"e", intSort()}};
  return {forall({{"b", intSort()}}, eq(pow(b, n(0)), n(1))),
          forall(be, implies(compare(Kind::Ge, e, n(0)), eq(pow(b, add(e, n(1))), mul(b, pow(b, e))))),
          forall(be, implies(compare(Kind::Ge, e, n(0)), eq(pow(b, mul(n(2), e)), pow(mul(b, b), e))))};
}

std::int64_t power(std::int64_t b, std::int64_t e) {
  std::int64_t r = 1;
  while (e-- > 0) r *= b;
  return r;
}

}  // namespace

TEST_CASE("definitions invert argument patterns and agree with brute force") {
  Definitions d(powAxioms());
  CHECK(d.defines("pow"));
  CHECK(d.recursive());
  CHECK(d.others().empty());
  // Every rule that applies is computed and must agree: pow(0, 0) meets itself through
  // `pow(b, 2*e) == pow(b*b, e)` at e = 0 and is checked against the base case.
  for (std::int64_t b = -4; b <= 4; ++b)
    for (std::int64_t e = 0; e <= 12; ++e) {
      INFO("pow(" << b << ", " << e << ")");
      CHECK(d.value("pow", {Value::ofInt(b), Value::ofInt(e)}) == Value::ofInt(power(b, e)));
    }
  CHECK_FALSE(d.value("pow", {Value::ofInt(2), Value::ofInt(-1)}).known());
  CHECK_FALSE(d.contradicted());
  // A rule that disagrees with the others where both apply: no value, and the axioms are
  // marked as contradicting each other.
  std::vector<Term> wrong = powAxioms();
  wrong.push_back(forall({{"e", intSort()}}, eq(pow(n(3), sub(v("e"), n(1))), v("e"))));
  Definitions w(wrong);
  CHECK_FALSE(w.value("pow", {Value::ofInt(3), Value::ofInt(2)}).known());
  CHECK(w.contradicted());
  // A binder no argument solves (`pow(b, e*e)`) makes the axiom a lemma, not a rule.
  Definitions lemma({forall({{"e", intSort()}}, eq(pow(n(1), mul(v("e"), v("e"))), n(1)))});
  CHECK_FALSE(lemma.defines("pow"));
  CHECK(lemma.others().size() == 1);
}

TEST_CASE("the search refutes fast power's wrong bound, and not the right one") {
  // decrease with the bound y div 2 (the odd branch: y - 1): false at y = 1.
  Term inv = mkAnd({eq(mul(v("r"), pow(v("x"), v("y"))), pow(v("X"), v("Y"))), compare(Kind::Ge, v("y"), n(0)),
                    compare(Kind::Ne, v("y"), n(0)), eq(intMod(v("y"), n(2)), n(1))});
  Term wrong = implies(inv, compare(Kind::Lt, intDiv(sub(v("y"), n(1)), n(2)), intDiv(v("y"), n(2))));
  REQUIRE(searchHelps(wrong, powAxioms()));
  auto found = searchSmallCounterexample(wrong, powAxioms());
  REQUIRE(found.has_value());
  SmallStateInterpretation state(*found, powAxioms());
  CHECK(Evaluator(state).eval(wrong).isFalse());
  CHECK(Evaluator(state).eval(v("y")) == Value::ofInt(1));
  Term right = implies(inv, compare(Kind::Lt, sub(v("y"), n(1)), v("y")));
  CHECK_FALSE(searchSmallCounterexample(right, powAxioms(), SearchLimits{6, 100000}).has_value());
}
