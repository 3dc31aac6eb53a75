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
