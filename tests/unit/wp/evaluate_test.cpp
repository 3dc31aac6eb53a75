// The concrete evaluator (wp/evaluate.h), the conjunct split and the explanation of a failed
// obligation (wp/explain.h), on terms built directly and on states given by hand.
#include <doctest/doctest.h>

#include <map>

#include "wp/evaluate.h"
#include "wp/explain.h"

using namespace tampc::wp;

namespace {

Term v(const char* name) { return var(name, intSort()); }
Term n(std::int64_t k) { return intConst(k); }
Term a(Term index) { return app(SymbolKind::Function, "a", {std::move(index)}, intSort()); }

// Names from a map; the array `a` as a(k) = values[k] on 0..size-1, unknown elsewhere.
class Given : public Interpretation {
 public:
  std::map<std::string, Value> names;
  std::vector<std::int64_t> array;
  Value name(const Term& t) override {
    auto it = names.find(t.name());
    return it == names.end() ? Value::unknown() : it->second;
  }
  Value apply(const Term&, const std::vector<Value>& args) override {
    if (args[0].kind != Value::Kind::Int || args[0].number < 0 || args[0].number >= static_cast<std::int64_t>(array.size()))
      return Value::unknown();
    return Value::ofInt(array[static_cast<std::size_t>(args[0].number)]);
  }
};

}  // namespace

TEST_CASE("conjuncts flattens nested conjunctions, in order") {
  Term f = mkAnd(compare(Kind::Lt, v("i"), v("n")), mkAnd(compare(Kind::Ge, v("i"), n(0)), eq(v("s"), n(0))));
  auto parts = conjuncts(f);
  REQUIRE(parts.size() == 3);
  CHECK(parts[0] == compare(Kind::Lt, v("i"), v("n")));
  CHECK(parts[1] == compare(Kind::Ge, v("i"), n(0)));
  CHECK(parts[2] == eq(v("s"), n(0)));
  CHECK(conjuncts(eq(v("i"), n(1))).size() == 1);
}

TEST_CASE("evaluation is three-valued: a decisive argument decides, an unknown name does not") {
  Given g;
  g.names["i"] = Value::ofInt(3);
  Evaluator ev(g);
  CHECK(ev.eval(add(v("i"), n(4))) == Value::ofInt(7));
  CHECK(ev.eval(mkAnd(compare(Kind::Lt, v("i"), n(0)), compare(Kind::Lt, v("u"), n(0)))).isFalse());
  CHECK(ev.eval(mkOr(compare(Kind::Gt, v("i"), n(0)), compare(Kind::Lt, v("u"), n(0)))).isTrue());
  CHECK_FALSE(ev.eval(mkAnd(compare(Kind::Gt, v("i"), n(0)), compare(Kind::Lt, v("u"), n(0)))).known());
  CHECK(ev.eval(implies(compare(Kind::Lt, v("i"), n(0)), compare(Kind::Lt, v("u"), n(0)))).isTrue());
  // 64-bit overflow is no value (the evaluator reads ℤ and does not wrap).
  CHECK_FALSE(ev.eval(mul(n(INT64_MAX), n(2))).known());
}

TEST_CASE("an Int quantifier is evaluated over the range its guard gives") {
  Given g;
  g.names["i"] = Value::ofInt(3);
  g.names["key"] = Value::ofInt(7);
  g.array = {1, 2, 7, 9};
  Term j = v("j");
  auto before = [&](Term hi) {
    return forall({{"j", intSort()}}, implies(mkAnd(compare(Kind::Le, n(0), j), compare(Kind::Lt, j, hi)), compare(Kind::Ne, a(j), v("key"))));
  };
  Evaluator ev(g);
  CHECK(ev.eval(before(n(2))).isTrue());
  CHECK(ev.eval(before(v("i"))).isFalse());  // a(2) == 7
  // What it read, for the counterexample's array values.
  CHECK(std::find(ev.lookups().begin(), ev.lookups().end(), Lookup{"a", {Value::ofInt(2)}, Value::ofInt(7)}) != ev.lookups().end());
  // Without an upper bound the range is infinite: unknown, never a guess.
  Term open = forall({{"j", intSort()}}, implies(compare(Kind::Le, n(0), j), compare(Kind::Ne, a(j), v("key"))));
  CHECK_FALSE(ev.eval(open).known());
  // Two binders, the first bounded through the second (j <= k < 4): sortedness.
  Term k = v("k");
  Term sorted = forall({{"j", intSort()}, {"k", intSort()}},
                       implies(mkAnd({compare(Kind::Le, n(0), j), compare(Kind::Le, j, k), compare(Kind::Lt, k, n(4))}),
                               compare(Kind::Le, a(j), a(k))));
  CHECK(ev.eval(sorted).isTrue());
  g.array = {1, 5, 2, 9};
  CHECK(Evaluator(g).eval(sorted).isFalse());
}

TEST_CASE("a run of statements follows every enabled branch and stops at a loop") {
  using namespace tampc::wp::gcl;
  Given g;
  g.names["x"] = Value::ofInt(2);
  g.names["y"] = Value::ofInt(2);
  Block body{Command{{}, If{{Guarded{compare(Kind::Ge, v("x"), v("y")), {Command{{}, Assign{{v("m")}, {v("x")}}}}, {}},
                             Guarded{compare(Kind::Le, v("x"), v("y")), {Command{{}, Assign{{v("m")}, {add(v("y"), n(1))}}}}, {}}}}}};
  auto ends = run(body, g);
  REQUIRE(ends.size() == 2);
  CHECK(ends[0].kind == RunEnd::Kind::Normal);
  CHECK(Evaluator(ends[0].state).eval(v("m")) == Value::ofInt(2));
  CHECK(Evaluator(ends[1].state).eval(v("m")) == Value::ofInt(3));
  g.names["x"] = Value::ofInt(1);
  g.names["y"] = Value::ofInt(0);
  Block noGuard{Command{{}, If{{Guarded{compare(Kind::Lt, v("x"), v("y")), {}, {}}}}}};
  auto stuck = run(noGuard, g);
  REQUIRE(stuck.size() == 1);
  CHECK(stuck[0].kind == RunEnd::Kind::NoGuard);
  // Concurrent assignment: every right side in the state before.
  Block swap{Command{{}, Assign{{v("x"), v("y")}, {v("y"), v("x")}}}};
  auto swapped = run(swap, g);
  CHECK(Evaluator(swapped[0].state).eval(v("x")) == Value::ofInt(0));
  CHECK(Evaluator(swapped[0].state).eval(v("y")) == Value::ofInt(1));
}

TEST_CASE("framed, a run goes on from each state a nested loop may exit in") {
  using namespace tampc::wp::gcl;
  // wrong_nested_bound.tp's outer body: the inner loop, then i := i + 1.
  Do inner;
  inner.invariant = mkAnd({compare(Kind::Le, n(0), v("j")), compare(Kind::Le, v("j"), v("m")),
                           eq(v("c"), add(mul(v("i"), v("m")), v("j")))});
  inner.branches = {Guarded{compare(Kind::Lt, v("j"), v("m")),
                            {Command{{}, Assign{{v("j"), v("c")}, {add(v("j"), n(1)), add(v("c"), n(1))}}}}, {}}};
  inner.index = 2;
  Block body{Command{{}, Assign{{v("j")}, {n(0)}}}, Command{{}, inner}, Command{{}, Assign{{v("i")}, {add(v("i"), n(1))}}}};
  Given g;
  g.names = {{"i", Value::ofInt(1)}, {"m", Value::ofInt(2)}, {"c", Value::ofInt(2)}};
  auto stopped = run(body, g);
  REQUIRE(stopped.size() == 1);
  CHECK(stopped[0].kind == RunEnd::Kind::AtLoop);
  auto framed = run(body, g, true);
  REQUIRE(framed.size() == 1);  // j == m and c == i*m + j: one exit
  CHECK(framed[0].kind == RunEnd::Kind::Normal);
  CHECK(Evaluator(framed[0].state).eval(v("j")) == Value::ofInt(2));
  CHECK(Evaluator(framed[0].state).eval(v("c")) == Value::ofInt(4));
  CHECK(Evaluator(framed[0].state).eval(v("i")) == Value::ofInt(2));
  // The invariant false where the loop starts: the run ends there, framed or not.
  g.names["c"] = Value::ofInt(7);
  auto broken = run(body, g, true);
  REQUIRE(broken.size() == 1);
  CHECK(broken[0].kind == RunEnd::Kind::AtLoop);
}

TEST_CASE("solutions of an exists: ranges from comparisons and equations, in order") {
  Given g;
  g.names["n"] = Value::ofInt(3);
  // exists x, y. 0 <= x && x < n && y == 2*x: three solutions.
  Term e = exists({{"x", intSort()}, {"y", intSort()}},
                  mkAnd({compare(Kind::Le, n(0), v("x")), compare(Kind::Lt, v("x"), v("n")), eq(v("y"), mul(n(2), v("x")))}));
  auto found = Evaluator(g).solutions(e, 8);
  REQUIRE(found.has_value());
  REQUIRE(found->size() == 3);
  CHECK((*found)[2] == std::vector<Value>{Value::ofInt(2), Value::ofInt(4)});
  CHECK(Evaluator(g).solutions(e, 2)->size() == 2);
  // y unbounded (no equation): no finite enumeration.
  Term open = exists({{"x", intSort()}, {"y", intSort()}}, mkAnd(compare(Kind::Le, n(0), v("x")), compare(Kind::Lt, v("x"), v("y"))));
  CHECK_FALSE(Evaluator(g).solutions(open, 8).has_value());
  // A forall whose guard fixes its binder by an equation is evaluated at that one point.
  Term one = forall({{"x", intSort()}}, implies(eq(v("x"), add(v("n"), n(1))), compare(Kind::Gt, v("x"), n(3))));
  CHECK(Evaluator(g).eval(one).isTrue());
}

TEST_CASE("the explanation names the false conjunct after the body and both states") {
  using namespace tampc::wp::gcl;
  // countdown's wrong invariant s + i == n && i > 0, body i, s := i - 1, s + 1, at i = 1.
  Term inv = mkAnd(eq(add(v("s"), v("i")), v("n")), compare(Kind::Gt, v("i"), n(0)));
  Obligation o{"loop1.preserve", "2.60", "the body keeps the invariant", trueTerm(), {}, {}, 1};
  o.parts.hypothesis = mkAnd(inv, compare(Kind::Gt, v("i"), n(0)));
  o.parts.body = {Command{{}, Assign{{v("i"), v("s")}, {sub(v("i"), n(1)), add(v("s"), n(1))}}}};
  o.parts.goal = inv;
  o.parts.what = "the invariant";
  o.formula = implies(o.parts.hypothesis, trueTerm());
  Given g;
  g.names = {{"s", Value::ofInt(0)}, {"i", Value::ofInt(1)}, {"n", Value::ofInt(1)}};
  Explanation e = explain(o, g, Format::Text, [](Span) { return std::string("line 9"); });
  CHECK(e.failing == "conjunct 2 of the invariant (line 9), `i > 0`, is false after the body");
  CHECK(e.before == std::vector<std::pair<std::string, std::string>>{{"s", "0"}, {"i", "1"}, {"n", "1"}});
  CHECK(e.after == std::vector<std::pair<std::string, std::string>>{{"s", "1"}, {"i", "0"}, {"n", "1"}});
}
