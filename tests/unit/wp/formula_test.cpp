// Structure, substitution and printing of wp terms, built directly (no parser).
#include <doctest/doctest.h>

#include "wp/formula.h"
#include "wp/print.h"
#include "wp/simplify.h"
#include "wp/subst.h"

using namespace tampc::wp;

namespace {
const Sort kObject{BaseSort::Object, false};
const Sort kSlotOpt{BaseSort::Slot, true};
Term x() { return var("x", intSort()); }
Term y() { return var("y", intSort()); }
}  // namespace

TEST_CASE("terms compare structurally and hash consistently") {
  Term a = add(x(), intConst(1));
  Term b = add(var("x", intSort()), intConst(1));
  CHECK(a == b);
  CHECK(a.hash() == b.hash());
  CHECK(a != add(y(), intConst(1)));
  CHECK(var("x", intSort()) != var("x", boolSort()));
  CHECK_FALSE(a < b);
  CHECK(((a < add(y(), intConst(1))) != (add(y(), intConst(1)) < a)));
}

TEST_CASE("free variables and holes skip bound names") {
  Term f = forall({{"x", intSort()}}, mkAnd(compare(Kind::Lt, x(), y()), eq(hole("p", intSort()), x())));
  auto free = freeVars(f);
  REQUIRE(free.size() == 1);
  CHECK(free[0].name == "y");
  auto hs = holes(f);
  REQUIRE(hs.size() == 1);
  CHECK(hs[0].name == "p");
  CHECK(occursFree("y", f));
  CHECK_FALSE(occursFree("x", f));
}

TEST_CASE("substitution is simultaneous") {
  Substitution s;
  s.bindVar("x", y());
  s.bindVar("y", x());
  CHECK(s.apply(compare(Kind::Lt, x(), y())) == compare(Kind::Lt, y(), x()));
}

TEST_CASE("substitution does not touch bound variables") {
  Term f = forall({{"x", intSort()}}, compare(Kind::Gt, x(), intConst(0)));
  CHECK(substituteVar(f, "x", intConst(5)) == f);
}

TEST_CASE("substitution renames a binder that would capture") {
  // (forall y. x < y)[x := y + 1] must not become forall y. y + 1 < y
  Term f = forall({{"y", intSort()}}, compare(Kind::Lt, x(), y()));
  Term g = substituteVar(f, "x", add(y(), intConst(1)));
  REQUIRE(g.kind() == Kind::Forall);
  const std::string renamed = g.binders()[0].name;
  CHECK(renamed != "y");
  CHECK(g.body() == compare(Kind::Lt, add(y(), intConst(1)), var(renamed, intSort())));
  CHECK(print(g) == "forall " + renamed + ": Int. y + 1 < " + renamed);
}

TEST_CASE("a binder that captures nothing keeps its name") {
  Term f = forall({{"y", intSort()}}, compare(Kind::Lt, y(), intConst(3)));
  CHECK(substituteVar(f, "x", y()) == f);
}

TEST_CASE("a quantifier the substitution does not reach is kept, node and all") {
  Term f = forall({{"y", intSort()}}, compare(Kind::Lt, y(), intConst(3)));
  Substitution s;
  s.bindHole("h", intConst(1));
  s.bindVar("z", intConst(2));
  s.update(StateUpdate{"traveled", {}, {}, Term{}, intConst(0)});
  CHECK(s.apply(f).node() == f.node());
  // A hole under the binder is still replaced.
  Term g = forall({{"y", intSort()}}, compare(Kind::Lt, y(), hole("h", intSort())));
  CHECK(s.apply(g) == forall({{"y", intSort()}}, compare(Kind::Lt, y(), intConst(1))));
}

TEST_CASE("function update replaces every application by an ite") {
  Term o = var("o", kObject);
  Term p = var("p", kObject);
  Term loc = app(SymbolKind::State, "loc", {p}, kSlotOpt);
  Substitution s;
  s.update(StateUpdate{"loc", {}, {o}, Term{}, noneConst(kSlotOpt)});
  Term r = s.apply(eq(loc, noneConst(kSlotOpt)));
  CHECK(print(r) == "ite(p == o, none, loc(p)) == none");
  CHECK(print(simplify(r)) == "ite(p == o, none, loc(p)) == none");
}

TEST_CASE("a guarded forall update instantiates its guard at each application") {
  Term o = var("o", kObject);
  Term q = var("q", kObject);
  Term processed = [](Term arg) { return app(SymbolKind::State, "processed", {std::move(arg)}, boolSort()); }(q);
  Term waiting = app(SymbolKind::Builtin, "waiting0", {o}, boolSort(), 5);
  Substitution s;
  s.update(StateUpdate{"processed", {{"o", kObject}}, {o}, waiting, trueTerm()});
  Term r = s.apply(forall({{"q", kObject}}, processed));
  CHECK(print(r) == "forall q: Object. ite(waiting0(q), true, processed(q))");
  CHECK(print(simplify(r)) == "forall q: Object. waiting0(q) || processed(q)");
}

TEST_CASE("a state variable update is a plain replacement") {
  Term traveled = stateVar("traveled", intSort());
  Substitution s;
  s.update(StateUpdate{"traveled", {}, {}, Term{}, add(traveled, intConst(3))});
  CHECK(print(s.apply(compare(Kind::Le, traveled, intConst(10)))) == "traveled + 3 <= 10");
}

TEST_CASE("text printing uses the language's precedence") {
  CHECK(print(compare(Kind::Lt, mul(intConst(2), y()), intConst(5))) == "2*y < 5");
  CHECK(print(mul(add(x(), y()), intConst(2))) == "(x + y)*2");
  CHECK(print(sub(x(), sub(y(), intConst(1)))) == "x - (y - 1)");
  CHECK(print(sub(sub(x(), y()), intConst(1))) == "x - y - 1");
  Term a = var("a", boolSort()), b = var("b", boolSort()), c = var("c", boolSort());
  CHECK(print(implies(implies(a, b), c)) == "(a ==> b) ==> c");
  CHECK(print(implies(a, implies(b, c))) == "a ==> b ==> c");
  CHECK(print(mkAnd(mkOr(a, b), c)) == "(a || b) && c");
  CHECK(print(mkNot(mkAnd(a, b))) == "!(a && b)");
  CHECK(print(neg(neg(x()))) == "-(-x)");
  CHECK(print(mkAnd(forall({{"z", intSort()}}, a), b)) == "(forall z: Int. a) && b");
  // A quantifier extends as far right as it can, so as an operand it is always parenthesized.
  CHECK(print(implies(a, forall({{"z", intSort()}}, b))) == "a ==> (forall z: Int. b)");
  CHECK(print(hole("slot", kSlotOpt)) == "?slot");
}

TEST_CASE("unicode and latex printing") {
  Term a = var("a", boolSort());
  Term f = forall({{"x", intSort()}}, implies(mkAnd(a, compare(Kind::Ne, x(), y())), compare(Kind::Le, x(), y())));
  CHECK(print(f, Format::Unicode) == "∀x: Int. a ∧ x ≠ y ⇒ x ≤ y");
  CHECK(print(f, Format::Latex) ==
        "\\forall x{:}\\,\\mathrm{Int}.\\; a \\land x \\neq y \\Rightarrow x \\leq y");
  // Plain parentheses: `\left( \right)` is a box TeX cannot break inside.
  CHECK(print(app(SymbolKind::Function, "gcd", {x(), y()}, intSort()), Format::Latex) == "\\mathit{gcd}(x, y)");
  // A hole is one symbol: a bare `?` after `\land` is set as punctuation ("∧?path1").
  Term path = hole("path1", kSlotOpt);
  CHECK(print(mkAnd(a, compare(Kind::Eq, path, path)), Format::Latex) ==
        "a \\land \\mathord{?}\\mathit{path1} = \\mathord{?}\\mathit{path1}");
  CHECK(print(path, Format::Text) == "?path1");
}

TEST_CASE("simplifier: folding, absorption, flattening") {
  Term a = var("a", boolSort()), b = var("b", boolSort());
  CHECK(simplify(add(intConst(2), intConst(3))) == intConst(5));
  CHECK(simplify(mkAnd({a, trueTerm(), mkAnd(b, a)})) == mkAnd(a, b));
  CHECK(simplify(mkOr(a, mkNot(a))).isTrue());
  CHECK(simplify(mkAnd(a, mkNot(a))).isFalse());
  CHECK(simplify(implies(falseTerm(), a)).isTrue());
  CHECK(simplify(implies(a, falseTerm())) == mkNot(a));
  CHECK(simplify(eq(x(), x())).isTrue());
  CHECK(simplify(compare(Kind::Lt, x(), x())).isFalse());
  CHECK(simplify(ite(trueTerm(), x(), y())) == x());
  CHECK(simplify(ite(a, x(), x())) == x());
  CHECK(simplify(mkNot(compare(Kind::Lt, x(), y()))) == compare(Kind::Ge, x(), y()));
  CHECK(simplify(mul({intConst(2), intConst(3), x()})) == mul(intConst(6), x()));
  CHECK(simplify(mul(intConst(0), x())) == intConst(0));
  CHECK(simplify(add({x(), intConst(0)})) == x());
  // Overflowing constants are left alone rather than wrapped.
  Term big = simplify(add(intConst(INT64_MAX), intConst(1)));
  CHECK(big.kind() == Kind::Add);
  CHECK(big.arity() == 2);
  // forall over a world sort with a false body is not false (the sort may be empty).
  Term f = forall({{"o", kObject}}, falseTerm());
  CHECK(simplify(f) == f);
}
