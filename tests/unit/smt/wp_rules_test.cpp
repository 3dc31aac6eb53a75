// Each wp rule, checked by Z3 equivalence with the formula the rule should give; the
// obligations of Euclid's algorithm (thesis example 2.1.4) built directly as IR.
#include <doctest/doctest.h>

#include <algorithm>

#include "smt/validity.h"
#include "wp_builders.h"
#include "wp/obligations.h"
#include "wp/print.h"
#include "wp/wp.h"

using namespace tampc::wp;
using tampc::smt::ValidityChecker;
using tampc::smt::Verdict;

namespace {

using namespace tampc::test;

const Sort kObject{BaseSort::Object, false};

}  // namespace

TEST_CASE("skip and abort") {
  Term r = lt(iv("x"), intConst(5));
  CHECK(equivalent(wpOf({cmd(gcl::Skip{})}, r), r));
  CHECK(equivalent(wpOf({cmd(gcl::Abort{})}, r), falseTerm()));
}

TEST_CASE("assignment: the thesis's example 2.1.2") {
  Term y = iv("y");
  Term result = wpOf({assign(y, mul(intConst(2), y))}, lt(y, intConst(5)));
  CHECK(print(result) == "2*y < 5");
  CHECK(equivalent(result, lt(mul(intConst(2), y), intConst(5))));
}

TEST_CASE("concurrent assignment is simultaneous") {
  Term x = iv("x"), y = iv("y");
  Term result = wpOf({cmd(gcl::Assign{{x, y}, {y, x}})}, lt(x, y));
  CHECK(equivalent(result, lt(y, x)));
  CHECK_FALSE(equivalent(result, lt(x, y)));
}

TEST_CASE("sequence composes backwards") {
  Term x = iv("x"), y = iv("y");
  Term result = wpOf({assign(x, add(x, intConst(1))), assign(y, x)}, gt(y, intConst(0)));
  CHECK(equivalent(result, gt(add(x, intConst(1)), intConst(0))));
}

TEST_CASE("if: BB and each guard's branch") {
  Term x = iv("x"), y = iv("y"), m = iv("m");
  gcl::If maxOf{{{ge(x, y), {assign(m, x)}, {}}, {ge(y, x), {assign(m, y)}, {}}}};
  Term post = mkAnd(mkAnd(ge(m, x), ge(m, y)), mkOr(eq(m, x), eq(m, y)));
  CHECK(equivalent(wpOf({cmd(maxOf)}, post), trueTerm()));
  // With a guard missing, wp requires the remaining guard.
  gcl::If half{{{gt(x, y), {assign(m, x)}, {}}}};
  Term r = wpOf({cmd(half)}, post);
  CHECK(equivalent(r, gt(x, y)));
}

TEST_CASE("function update: every f(t) becomes ite(t = a, E, f(t))") {
  Term a = iv("a"), b = iv("b");
  auto f = [](Term t) { return app(SymbolKind::State, "f", {std::move(t)}, intSort()); };
  Term result = wpOf({assign(f(a), intConst(1))}, eq(f(b), intConst(1)));
  CHECK(equivalent(result, mkOr(eq(b, a), eq(f(b), intConst(1)))));
  // The argument of an updated application is itself updated: f(f(b)) after f(a) := a.
  Term nested = wpOf({assign(f(a), a)}, eq(f(f(b)), a));
  Term fb = ite(eq(b, a), a, f(b));
  CHECK(equivalent(nested, eq(ite(eq(fb, a), a, f(fb)), a)));
}

TEST_CASE("a guarded forall update is the parallel function update") {
  Term o = var("o", kObject), q = var("q", kObject);
  auto processed = [](Term t) { return app(SymbolKind::State, "processed", {std::move(t)}, boolSort()); };
  auto inMachine = [](Term t) { return app(SymbolKind::Function, "inMachine", {std::move(t)}, boolSort()); };
  gcl::ForallUpdate run{{{"o", kObject}}, inMachine(o), processed(o), trueTerm()};
  Term post = forall({{"q", kObject}}, processed(q));
  Term result = wpOf({cmd(run)}, post);
  CHECK(equivalent(result, forall({{"q", kObject}}, mkOr(inMachine(q), processed(q)))));
}

TEST_CASE("assert conjoins; holes stay free") {
  Term p = hole("p", intSort());
  Term c = gt(p, intConst(0));
  Term result = wpOf({cmd(gcl::HoleIntro{{{"p", intSort()}}}), cmd(gcl::Assert{gcl::AssertKind::Requires, c, ""})},
                     lt(p, intConst(3)));
  CHECK(equivalent(result, mkAnd(c, lt(p, intConst(3)))));
  REQUIRE(holes(result).size() == 1);
}

TEST_CASE("assignment under a binder avoids capture") {
  // wp(x := y, forall y. x < y + 1) is forall z. y < z + 1, not forall y. y < y + 1.
  Term x = iv("x"), y = iv("y");
  Term result = wpOf({assign(x, y)}, forall({{"y", intSort()}}, lt(x, add(y, intConst(1)))));
  Term z = iv("z");
  CHECK(equivalent(result, forall({{"z", intSort()}}, lt(y, add(z, intConst(1))))));
  CHECK_FALSE(equivalent(result, trueTerm()));
}

TEST_CASE("Euclid's algorithm: every obligation of example 2.1.4 is valid") {
  Term x = iv("x"), y = iv("y"), X = iv("X"), Y = iv("Y");
  auto gcd = [](Term a, Term b) { return app(SymbolKind::Function, "gcd", {std::move(a), std::move(b)}, intSort()); };
  Term a = iv("a"), b = iv("b");
  std::vector<Term> axioms = {
      forall({{"a", intSort()}, {"b", intSort()}},
             implies(mkAnd(gt(a, b), gt(b, intConst(0))), eq(gcd(a, b), gcd(sub(a, b), b)))),
      forall({{"a", intSort()}, {"b", intSort()}},
             implies(mkAnd(gt(b, a), gt(a, intConst(0))), eq(gcd(a, b), gcd(a, sub(b, a))))),
      forall({{"a", intSort()}}, implies(gt(a, intConst(0)), eq(gcd(a, a), a))),
  };
  Term invariant = mkAnd({eq(gcd(x, y), gcd(X, Y)), lt(intConst(0), x), le(x, X), lt(intConst(0), y), le(y, Y)});
  gcl::If body{{{gt(x, y), {assign(x, sub(x, y))}, {}}, {lt(x, y), {assign(y, sub(y, x))}, {}}}};
  gcl::Do loop{{{compare(Kind::Ne, x, y), {cmd(body)}, {}}}, invariant, add(x, y), {}, {}, 1};
  ProgramSpec program{mkAnd({gt(X, intConst(0)), gt(Y, intConst(0)), compare(Kind::Ne, X, Y)}),
                      mkAnd(eq(x, y), eq(x, gcd(X, Y))),
                      {assign(x, X), assign(y, Y), cmd(loop)},
                      {}, {}, {}};
  auto obligations = programObligations(program, false);
  std::vector<std::string> names;
  for (const auto& o : obligations) names.push_back(o.name);
  CHECK(names == std::vector<std::string>{"init", "loop1.exit", "loop1.preserve.guards", "loop1.preserve.1",
                                          "loop1.preserve.2", "loop1.bound", "loop1.decrease"});
  ValidityChecker checker;
  for (const auto& ax : axioms) checker.addAxiom(ax);
  for (const auto& o : obligations) {
    INFO(o.name << ": " << print(o.formula));
    CHECK(checker.check(o.formula).verdict == Verdict::Valid);
  }

  SUBCASE("a wrong invariant fails with a counterexample") {
    gcl::Do wrong = loop;
    wrong.invariant = mkAnd(eq(gcd(x, y), gcd(X, Y)), lt(x, X));  // x < X fails at entry (x = X)
    program.body.back() = cmd(wrong);
    auto bad = programObligations(program, false);
    REQUIRE(bad.front().name == "init");
    auto result = checker.check(bad.front().formula);
    CHECK(result.verdict == Verdict::Fails);
    CHECK_FALSE(result.counterexample.empty());
  }
}

TEST_CASE("a loop nested in a decrease keeps what it does not assign (its frame)") {
  // do i < n -> j := 0; do j < m -> j := j + 1 od; i := i + 1 od, bound n - i: the inner loop
  // assigns j only, so the ghost t0 = n - i survives it and the outer decrease is valid.
  Term i = iv("i"), j = iv("j"), n = iv("n"), m = iv("m");
  gcl::Do inner{{{lt(j, m), {assign(j, add(j, intConst(1)))}, {}}},
                mkAnd({le(intConst(0), j), le(j, m), le(intConst(0), i), lt(i, n)}), sub(m, j), {}, {}, 2};
  gcl::Do outer{{{lt(i, n), {assign(j, intConst(0)), cmd(inner), assign(i, add(i, intConst(1)))}, {}}},
                mkAnd({le(intConst(0), i), le(i, n), ge(m, intConst(0))}), sub(n, i), {}, {}, 1};
  ProgramSpec program{mkAnd(ge(n, intConst(0)), ge(m, intConst(0))), trueTerm(), {assign(i, intConst(0)), cmd(outer)},
                      {}, {}, {}};
  auto obligations = programObligations(program, false);
  std::vector<std::string> names;
  for (const auto& o : obligations) names.push_back(o.name);
  CHECK(names == std::vector<std::string>{"init", "loop1.exit", "loop1.preserve", "loop1.bound", "loop1.decrease",
                                          "loop2.exit", "loop2.preserve", "loop2.bound", "loop2.decrease"});
  ValidityChecker checker;
  for (const auto& o : obligations) {
    INFO(o.name << ": " << print(o.formula));
    CHECK(checker.check(o.formula).verdict == Verdict::Valid);
  }

  SUBCASE("the framed form quantifies exactly what the loop assigns") {
    Term framed = framedLoop(inner, lt(sub(n, add(i, intConst(1))), iv("t0")));
    Term expected = mkAnd(inner.invariant,
                          forall({{"j", intSort()}}, implies(mkAnd(inner.invariant, mkNot(lt(j, m))),
                                                             lt(sub(n, add(i, intConst(1))), iv("t0")))));
    CHECK(equivalent(framed, expected));
    CHECK(occursFree("t0", framed));
    CHECK(occursFree("i", framed));
  }

  SUBCASE("a bound that does not drop still fails") {
    gcl::Do wrong = outer;
    wrong.bound = sub(n, j);  // j is m after every inner loop
    program.body.back() = cmd(wrong);
    auto bad = programObligations(program, false);
    auto decrease = std::find_if(bad.begin(), bad.end(), [](const Obligation& o) { return o.name == "loop1.decrease"; });
    REQUIRE(decrease != bad.end());
    CHECK(checker.check(decrease->formula).verdict == Verdict::Fails);
  }
}
