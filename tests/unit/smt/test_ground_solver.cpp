// The grounder and the solver: grounding decides what the world and state decide, propagation
// and the finite search agree with Z3, and unsat cores name the conflicting conjuncts.
#include <doctest/doctest.h>

#include "ground_terms.h"

#include "frontend/builtins.h"
#include "smt/ground.h"
#include "smt/ground_solve.h"
#include "smt/solver.h"
#include "wp/print.h"

using namespace tampc;
using smt::Value;
using testing::builtin;
using testing::free;
using testing::loc;
using testing::LocState;
using wp::BaseSort;

namespace {

// Two regions, two bases joined by a path of length 3, three slots, two objects on s0 and s2.
struct Fixture {
  world::World w;
  world::Routes routes;
  Fixture() {
    auto& d = w.domain;
    auto table = d.addRegion({"table", {}, {}});
    auto shelf = d.addRegion({"shelf", {}, {}});
    auto b0 = d.addBase({"b0", table, {}, {}});
    auto b1 = d.addBase({"b1", shelf, {}, {}});
    d.addSlot({"s0", b0, {}, {}});
    d.addSlot({"s1", b1, {}, {}});
    d.addSlot({"s2", b1, {}, {}});
    d.addPath({b0, b1, 3, {}, {}});
    d.addBlocking({world::SlotId{2}, world::SlotId{1}, {}});
    world::Scene scene("scene", "d", {});
    scene.setRobot(b0, {});
    scene.addObject({"cup", world::SlotId{0}, 2, true, {}, {}});
    scene.addObject({"pan", world::SlotId{2}, 5, false, {}, {}});
    w.scene = std::move(scene);
    routes = world::Routes::compute(d);
  }
};

wp::Sort sort(BaseSort b, bool optional = false) { return wp::Sort{b, optional}; }
wp::Term slotHole() { return wp::hole("s", sort(BaseSort::Slot)); }
// `in(?s, region)`, the region a variable that bindRegions binds.
wp::Term slotIn(const char* region) {
  return builtin(frontend::Builtin::In, {slotHole(), wp::var(region, sort(BaseSort::Region))}, wp::boolSort());
}
void bindRegions(smt::GroundQuery& q) {
  q.bindVar("shelf", Value::entity(BaseSort::Region, 1));
  q.bindVar("table", Value::entity(BaseSort::Region, 0));
}

}  // namespace

TEST_CASE("grounding evaluates world and state and decides closed formulas") {
  Fixture f;
  smt::WorldView view(f.w, f.routes);
  LocState state(f.w);
  smt::GroundQuery q(view, state);
  CHECK_THROWS_AS(q.evaluate(free(wp::var("x", sort(BaseSort::Slot)))), smt::GroundError);  // unbound
  q.bindVar("x", Value::entity(BaseSort::Slot, 1));
  CHECK(q.evaluate(free(wp::var("x", sort(BaseSort::Slot)))).isTrue());
  q.bindVar("x", Value::entity(BaseSort::Slot, 2));
  CHECK_FALSE(q.evaluate(free(wp::var("x", sort(BaseSort::Slot)))).isTrue());
  // A route that does not exist makes its atom false: b0 -> b0 exists, lengths add up.
  wp::Term b0 = wp::var("b0", sort(BaseSort::Base));
  wp::Term b1 = wp::var("b1", sort(BaseSort::Base));
  q.bindVar("b0", Value::entity(BaseSort::Base, 0));
  q.bindVar("b1", Value::entity(BaseSort::Base, 1));
  wp::Term len = builtin(frontend::Builtin::Length, {builtin(frontend::Builtin::Route, {b0, b1}, sort(BaseSort::Path))},
                         wp::intSort());
  CHECK(q.evaluate(len).v == 3);
}

TEST_CASE("evaluating a closed term gives what grounding folds it to, undefined values included") {
  Fixture f;
  smt::WorldView view(f.w, f.routes);
  LocState state(f.w);
  smt::GroundQuery q(view, state);
  q.addHole("s", sort(BaseSort::Slot));  // slotHole(), fixed as an earlier query chose it
  q.fixHole("s", Value::entity(BaseSort::Slot, 2));
  wp::Term o = wp::var("o", sort(BaseSort::Object));
  wp::Term s = wp::var("s", sort(BaseSort::Slot));
  wp::Term none = wp::noneConst(sort(BaseSort::Slot, true));
  wp::Term inShelf = builtin(frontend::Builtin::In, {s, wp::var("shelf", sort(BaseSort::Region))}, wp::boolSort());
  wp::Term blocksNone = builtin(frontend::Builtin::Blocks, {none, s}, wp::boolSort());  // undefined
  wp::Term sizeOf = builtin(frontend::Builtin::Size, {o}, wp::intSort());
  q.bindVar("o", Value::entity(BaseSort::Object, 1));
  q.bindVar("s", Value::entity(BaseSort::Slot, 1));
  q.bindVar("shelf", Value::entity(BaseSort::Region, 1));
  const std::vector<wp::Term> formulas{
      free(slotHole()),
      free(s),
      wp::mkAnd(inShelf, blocksNone),                   // an undefined part decides an `and`
      wp::mkOr(blocksNone, inShelf),
      wp::implies(inShelf, blocksNone),
      wp::mkNot(blocksNone),
      wp::forall({{"x", sort(BaseSort::Slot)}}, builtin(frontend::Builtin::Blocks, {none, wp::var("x", sort(BaseSort::Slot))}, wp::boolSort())),
      wp::exists({{"x", sort(BaseSort::Object)}}, wp::eq(loc(wp::var("x", sort(BaseSort::Object))), slotHole())),
      wp::compare(wp::Kind::Ge, wp::add(sizeOf, wp::intConst(1)), wp::intConst(6)),
      wp::compare(wp::Kind::Lt, wp::mul(sizeOf, wp::intConst(INT64_MAX)), wp::intConst(0)),  // overflow
      wp::iff(inShelf, wp::eq(wp::ite(inShelf, s, slotHole()), s)),
      wp::compare(wp::Kind::Eq, wp::neg(wp::sub(sizeOf, wp::intConst(5))), wp::intConst(0)),
  };
  for (const auto& formula : formulas) {
    CAPTURE(wp::print(formula));
    q.addConjunct(formula, 0);
    const smt::GNode& folded = q.node(q.conjuncts().back().root);
    REQUIRE(folded.kind == smt::GKind::Const);
    CHECK(q.evaluate(formula) == folded.value);
  }
  // A Bool function at `none` is false, not undefined, so a formula always has a truth value
  // (docs/language.md, "Undefined values").
  CHECK(q.evaluate(wp::mkAnd(inShelf, blocksNone)) == smt::Value::boolean(false));
}

TEST_CASE("unary facts decide a slot without Z3; cores name the conflict") {
  Fixture f;
  smt::WorldView view(f.w, f.routes);
  LocState state(f.w);
  for (bool z3 : {false, true}) {
    smt::SolverOptions options;
    options.alwaysZ3 = z3;
    smt::Solver solver(options);
    {
      smt::GroundQuery q(view, state);
      q.addHole("s", sort(BaseSort::Slot));
      q.bindVar("shelf", Value::entity(BaseSort::Region, 1));
      q.addConjunct(free(slotHole()), 0);
      q.addConjunct(slotIn("shelf"), 1);
      auto r = solver.solve(q);
      REQUIRE(r.status == smt::Status::Sat);
      CHECK(r.model[0] == Value::entity(BaseSort::Slot, 1));  // s1: free and on the shelf
      CHECK_FALSE(r.usedZ3);
    }
    {
      // Also on the table: conflicts with the shelf; the third conjunct is irrelevant.
      smt::GroundQuery q(view, state);
      q.addHole("s", sort(BaseSort::Slot));
      bindRegions(q);
      q.addConjunct(slotIn("shelf"), 7);
      q.addConjunct(wp::trueTerm(), 8);
      q.addConjunct(slotIn("table"), 9);
      auto r = solver.solve(q);
      REQUIRE(r.status == smt::Status::Unsat);
      std::sort(r.core.begin(), r.core.end());
      CHECK(r.core == std::vector<std::size_t>{7, 9});
    }
  }
}

TEST_CASE("the finite search and Z3 agree on two-hole queries") {
  Fixture f;
  smt::WorldView view(f.w, f.routes);
  LocState state(f.w);
  smt::SolverOptions z3Only, structural;
  z3Only.alwaysZ3 = true;
  structural.alwaysZ3 = structural.alwaysStructural = true;
  smt::Solver bySearch, byZ3(z3Only), byStructure(structural);
  wp::Term a = wp::hole("a", sort(BaseSort::Slot));
  wp::Term b = wp::hole("b", sort(BaseSort::Slot));
  auto blocks = [&](wp::Term x, wp::Term y) { return builtin(frontend::Builtin::Blocks, {x, y}, wp::boolSort()); };
  auto base = [&](wp::Term x) { return builtin(frontend::Builtin::BaseOf, {x}, sort(BaseSort::Base)); };
  std::vector<std::vector<wp::Term>> cases = {
      {blocks(a, b)},
      {blocks(a, b), free(a)},                          // s2 is taken
      {wp::compare(wp::Kind::Ne, a, b), wp::eq(base(a), base(b)), free(a), free(b)},  // needs two free slots at one base
      {wp::compare(wp::Kind::Ne, a, b), wp::eq(base(a), base(b))},
      {wp::mkOr(blocks(a, b), blocks(b, a)), wp::mkNot(blocks(a, b))},
  };
  for (const auto& conjuncts : cases) {
    smt::GroundQuery q1(view, state), q2(view, state), q3(view, state);
    for (auto* q : {&q1, &q2, &q3}) {
      q->addHole("a", sort(BaseSort::Slot));
      q->addHole("b", sort(BaseSort::Slot));
      for (std::size_t i = 0; i < conjuncts.size(); ++i) q->addConjunct(conjuncts[i], i);
    }
    auto r1 = bySearch.solve(q1);
    auto r2 = byZ3.solve(q2);
    auto r3 = byStructure.solve(q3);
    CHECK(r1.status == r2.status);
    CHECK(r1.status == r3.status);
    if (r1.status == smt::Status::Sat) {
      // Each model satisfies every conjunct.
      for (auto* r : {&r1, &r2, &r3}) {
        std::vector<std::optional<Value>> assignment(r->model.begin(), r->model.end());
        for (const auto& c : q1.conjuncts()) CHECK(q1.eval(c.root, assignment)->isTrue());
      }
    }
  }
  CHECK(byZ3.stats().z3Queries > 0);
  CHECK(byStructure.stats().z3Queries > 0);
}

TEST_CASE("an open state cell is an unknown: a conflict over it holds whatever its value") {
  Fixture f;
  smt::WorldView view(f.w, f.routes);
  LocState state(f.w);
  wp::Term cup = wp::var("cup", sort(BaseSort::Object));
  wp::Term pan = wp::var("pan", sort(BaseSort::Object));
  wp::Term s1 = wp::var("s1", sort(BaseSort::Slot));
  auto decide = [&](bool open, std::vector<wp::Term> conjuncts) {
    smt::GroundQuery q(view, state);
    q.bindVar("cup", Value::entity(BaseSort::Object, 0));
    q.bindVar("pan", Value::entity(BaseSort::Object, 1));
    q.bindVar("s1", Value::entity(BaseSort::Slot, 1));
    if (open) q.openCell(0, {Value::entity(BaseSort::Object, 0)}, q.addHole("cell", sort(BaseSort::Slot, true)));
    q.addHole("o", sort(BaseSort::Object));
    for (std::size_t i = 0; i < conjuncts.size(); ++i) q.addConjunct(conjuncts[i], i);
    std::vector<std::size_t> all(conjuncts.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
    auto status = smt::decideGround(q, all, 10000).status;
    // Z3's node-by-node encoding of the open cells agrees.
    smt::SolverOptions structural;
    structural.alwaysZ3 = structural.alwaysStructural = true;
    smt::Solver z3(structural);
    auto byZ3 = z3.solve(q).status;
    CHECK(byZ3 == (status == smt::GroundAnswer::Status::Sat ? smt::Status::Sat : smt::Status::Unsat));
    return status;
  };
  using S = smt::GroundAnswer::Status;
  wp::Term o = wp::hole("o", sort(BaseSort::Object));
  // The cup stands on s0: `loc(cup) == s1` is false, but not with the cell open.
  CHECK(decide(false, {wp::eq(loc(cup), s1)}) == S::Unsat);
  CHECK(decide(true, {wp::eq(loc(cup), s1)}) == S::Sat);
  // Through a hole-dependent lookup too: some ?o on s1 exists only if the cup may stand there.
  CHECK(decide(false, {wp::eq(loc(o), s1)}) == S::Unsat);
  CHECK(decide(true, {wp::eq(loc(o), s1)}) == S::Sat);
  // A conflict that does not depend on the open cell stays a conflict.
  CHECK(decide(true, {wp::eq(loc(o), s1), wp::eq(o, pan)}) == S::Unsat);
}

TEST_CASE("an Int hole that no conjunct of the subset reads is no empty sort") {
  // The finite search leaves Int holes to Z3, so a subset without their conjuncts has any number
  // as their value. Taken for an empty sort, every such subset was "unsat", and a minimised
  // core dropped the conjuncts that conflict (the global strategy's frames of Int state).
  Fixture f;
  smt::WorldView view(f.w, f.routes);
  LocState state(f.w);
  smt::GroundQuery q(view, state);
  q.addHole("s", sort(BaseSort::Slot));
  q.addHole("n", wp::intSort());
  bindRegions(q);
  wp::Term n = wp::hole("n", wp::intSort());
  q.addConjunct(wp::compare(wp::Kind::Ge, n, wp::intConst(3)), 4);
  q.addConjunct(slotIn("shelf"), 5);
  q.addConjunct(slotIn("table"), 6);
  CHECK(smt::decideGround(q, {}, 1000).status == smt::GroundAnswer::Status::Sat);
  CHECK(smt::decideGround(q, {1}, 1000).status == smt::GroundAnswer::Status::Sat);
  CHECK(smt::decideGround(q, {1, 2}, 1000).status == smt::GroundAnswer::Status::Unsat);
  smt::Solver solver;
  auto r = solver.solve(q);
  REQUIRE(r.status == smt::Status::Unsat);
  std::sort(r.core.begin(), r.core.end());
  CHECK(r.core == std::vector<std::size_t>{5, 6});
}

TEST_CASE("a Z3 check cut by its time limit leaves the solver usable for the next query") {
  // The watchdog interrupts the context (z3/watchdog.h); the next check on the same solver must
  // start uninterrupted and decide.
  Fixture f;
  smt::WorldView view(f.w, f.routes);
  LocState state(f.w);
  smt::Solver solver;
  wp::Term x = wp::hole("x", wp::intSort());
  wp::Term y = wp::hole("y", wp::intSort());
  {
    // Factoring a product of two primes near 10^6 in nonlinear integer arithmetic.
    smt::GroundQuery q(view, state);
    q.addHole("x", wp::intSort());
    q.addHole("y", wp::intSort());
    q.addConjunct(wp::compare(wp::Kind::Gt, x, wp::intConst(1)), 0);
    q.addConjunct(wp::compare(wp::Kind::Gt, y, wp::intConst(1)), 1);
    q.addConjunct(wp::compare(wp::Kind::Eq, wp::mul(x, y), wp::intConst(std::int64_t{1000003} * 999983)), 2);
    auto status = solver.check(q, 0, 0, 20);
    CHECK(status == smt::Status::Unknown);  // cut: Z3 takes seconds to factor it
  }
  smt::GroundQuery easy(view, state);
  easy.addHole("x", wp::intSort());
  easy.addConjunct(wp::compare(wp::Kind::Ge, x, wp::intConst(3)), 0);
  CHECK(solver.check(easy, 0, 0, 5000) == smt::Status::Sat);
}
