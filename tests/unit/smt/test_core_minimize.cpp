// The unsat core of the finite decision (ground_solve.h): the conjuncts a refutation reports it
// used (`involved`) are unsatisfiable on their own, and minimizeCore, which skips the trials that
// hold an already refuted set, returns exactly the core of plain deletion (one decision per
// conjunct, minimize.h). Random conjunctions over three slot holes of a small world.
#include <doctest/doctest.h>

#include "../runtime/test_rng.h"
#include "ground_terms.h"

#include "frontend/builtins.h"
#include "smt/ground.h"
#include "smt/ground_solve.h"
#include "smt/minimize.h"
#include "wp/print.h"

using namespace tampc;
using smt::Value;
using testing::builtin;
using wp::BaseSort;
using wp::Term;

namespace {

// Two bases in two regions, five slots (s0, s1 at b0; s2-s4 at b1), s3 blocking s4, objects on
// s0 and s2.
struct World {
  world::World w;
  world::Routes routes;
  World() {
    auto& d = w.domain;
    auto table = d.addRegion({"table", {}, {}});
    auto shelf = d.addRegion({"shelf", {}, {}});
    auto b0 = d.addBase({"b0", table, {}, {}});
    auto b1 = d.addBase({"b1", shelf, {}, {}});
    for (int s = 0; s < 5; ++s) d.addSlot({"s" + std::to_string(s), s < 2 ? b0 : b1, {}, {}});
    d.addPath({b0, b1, 3, {}, {}});
    d.addBlocking({world::SlotId{3}, world::SlotId{4}, {}});
    world::Scene scene("scene", "d", {});
    scene.setRobot(b0, {});
    scene.addObject({"cup", world::SlotId{0}, 2, true, {}, {}});
    scene.addObject({"pan", world::SlotId{2}, 5, false, {}, {}});
    w.scene = std::move(scene);
    routes = world::Routes::compute(d);
  }
};

wp::Sort slotSort() { return wp::Sort{BaseSort::Slot, false}; }

// A random conjunct over the holes a, b, c: the shapes the planner's queries have (a slot rule,
// `free`, blocking, a base shared or not, a definition `?a == ?b`, a fixed slot), some negated or
// joined by `||`.
Term randomConjunct(testing::Rng& rng, const std::vector<Term>& holes) {
  auto pick = [&] { return holes[static_cast<std::size_t>(rng.range(0, static_cast<int>(holes.size()) - 1))]; };
  auto atom = [&]() -> Term {
    Term x = pick(), y = pick();
    switch (rng.range(0, 6)) {
      case 0: return builtin(frontend::Builtin::Blocks, {x, y}, wp::boolSort());
      case 1: return testing::free(x);
      case 2: {
        auto base = [&](Term t) { return builtin(frontend::Builtin::BaseOf, {t}, wp::Sort{BaseSort::Base, false}); };
        return wp::eq(base(x), base(y));
      }
      case 3: return wp::eq(x, y);
      case 4: return wp::compare(wp::Kind::Ne, x, y);
      case 5: return wp::eq(x, wp::var("k" + std::to_string(rng.range(0, 4)), slotSort()));  // a fixed slot
      default:
        return builtin(frontend::Builtin::In, {x, wp::var(rng.chance(50) ? "shelf" : "table", wp::Sort{BaseSort::Region, false})},
                       wp::boolSort());
    }
  };
  Term t = atom();
  if (rng.chance(25)) t = wp::mkNot(t);
  if (rng.chance(20)) t = wp::mkOr(t, atom());
  return t;
}

}  // namespace

TEST_CASE("minimizeCore: the core of plain deletion, and every refutation's involved set refuted on its own") {
  World f;
  smt::WorldView view(f.w, f.routes);
  testing::LocState state(f.w);
  testing::Rng rng(20261218);
  const std::vector<Term> holes = {wp::hole("a", slotSort()), wp::hole("b", slotSort()), wp::hole("c", slotSort())};
  constexpr std::size_t kEffort = 100000;
  int unsat = 0, skipped = 0;
  for (int round = 0; round < testing::scaledCount(600); ++round) {
    smt::GroundQuery q(view, state);
    for (const auto& h : holes) q.addHole(h.name(), slotSort());
    q.bindVar("table", Value::entity(BaseSort::Region, 0));
    q.bindVar("shelf", Value::entity(BaseSort::Region, 1));
    for (std::uint32_t k = 0; k < 5; ++k) q.bindVar("k" + std::to_string(k), Value::entity(BaseSort::Slot, k));
    int n = rng.range(2, 12);
    for (int i = 0; i < n; ++i) q.addConjunct(randomConjunct(rng, holes), static_cast<std::size_t>(i));
    std::vector<std::size_t> all(q.conjuncts().size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
    smt::GroundAnswer answer = smt::decideGround(q, all, kEffort);
    if (answer.status != smt::GroundAnswer::Status::Unsat) continue;
    ++unsat;
    CAPTURE(round);
    // Plain deletion, checking each refutation's involved set on the way.
    std::vector<std::size_t> plain = all;
    smt::minimizeByDeletion(plain, [&](const std::vector<std::size_t>& trial) {
      smt::GroundAnswer a = smt::decideGround(q, trial, kEffort);
      if (a.status != smt::GroundAnswer::Status::Unsat) return false;
      std::vector<std::size_t> involved;
      for (std::size_t i : a.involved) involved.push_back(trial[i]);
      CHECK(smt::decideGround(q, involved, kEffort).status == smt::GroundAnswer::Status::Unsat);
      return true;
    });
    std::vector<std::size_t> involved = answer.involved;
    CHECK(smt::decideGround(q, involved, kEffort).status == smt::GroundAnswer::Status::Unsat);
    skipped += static_cast<int>(involved.size() < all.size());
    CHECK(smt::minimizeCore(q, all, kEffort, involved) == plain);
    CHECK(smt::minimizeCore(q, all, kEffort) == plain);
  }
  MESSAGE(unsat << " unsat conjunctions, " << skipped << " refuted by fewer than all");
  CHECK(unsat >= testing::scaledCount(600) / 10);
  CHECK(skipped >= unsat / 4);
}
