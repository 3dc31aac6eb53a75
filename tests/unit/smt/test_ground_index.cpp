// Indexed grounding (smt/ground_index.cpp) against plain expansion: on random small worlds and
// states, every formula of the shapes the indexes answer (free, clear, their exists forms, the
// forms wp leaves after `loc(o) := V`, the thesis's slot and size rules) grounds with indexes to
// a formula with the same three-valued value as the expanded one under every full and partial
// assignment of its holes, and evaluates on concrete values to the same value.
#include <doctest/doctest.h>

#include <random>

#include "ground_terms.h"

#include "frontend/builtins.h"
#include "smt/ground.h"

using namespace tampc;
using smt::Value;
using testing::builtin;
using testing::loc;
using wp::BaseSort;

namespace {

wp::Sort sort(BaseSort b, bool optional = false) { return wp::Sort{b, optional}; }

// A random loc table: objects on distinct or shared slots, some held (none).
struct RandomLoc : smt::StateView {
  std::vector<Value> loc;
  Value read(std::size_t, std::span<const Value> args) const override {
    if (args[0].tag != Value::Tag::Entity || args[0].index() >= loc.size()) return Value::undefined();
    return loc[args[0].index()];
  }
  std::optional<std::size_t> symbolId(const std::string& name) const override {
    if (name == "loc") return 0;
    return std::nullopt;
  }
};

struct RandomCase {
  world::World w;
  world::Routes routes;
  RandomLoc state;
};

void generate(std::mt19937& rng, RandomCase& c) {
  auto pick = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  auto& d = c.w.domain;
  auto machine = d.addRegion({"machine", {}, {}});
  auto storage = d.addRegion({"storage", {}, {}});
  auto b0 = d.addBase({"b0", machine, {}, {}});
  auto b1 = d.addBase({"b1", storage, {}, {}});
  int slots = pick(2, 7);
  for (int s = 0; s < slots; ++s) d.addSlot({"s" + std::to_string(s), pick(0, 1) ? b0 : b1, {}, {}});
  d.addPath({b0, b1, 2, {}, {}});
  for (int a = 0; a < slots; ++a)
    for (int b = 0; b < slots; ++b)
      if (a != b && pick(0, 99) < 25)
        d.addBlocking({world::SlotId{static_cast<std::uint32_t>(a)}, world::SlotId{static_cast<std::uint32_t>(b)}, {}});
  world::Scene scene("scene", "d", {});
  scene.setRobot(b0, {});
  int objects = pick(1, 5);
  for (int o = 0; o < objects; ++o) {
    auto slot = world::SlotId{static_cast<std::uint32_t>(pick(0, slots - 1))};
    scene.addObject({"o" + std::to_string(o), slot, pick(1, 4), pick(0, 1) == 1, {}, {}});
    int held = pick(0, 9);
    c.state.loc.push_back(held == 0 ? Value::none() : Value::entity(BaseSort::Slot, slot.index));
  }
  c.w.scene = std::move(scene);
  c.routes = world::Routes::compute(d);
}

wp::Term objVar(const std::string& n) { return wp::var(n, sort(BaseSort::Object)); }
wp::Term slotVar(const std::string& n) { return wp::var(n, sort(BaseSort::Slot)); }
wp::Term blocks(wp::Term a, wp::Term b) { return builtin(frontend::Builtin::Blocks, {a, b}, sort(BaseSort::Bool)); }
wp::Term in(wp::Term s, wp::Term r) { return builtin(frontend::Builtin::In, {s, r}, sort(BaseSort::Bool)); }
wp::Term size(wp::Term o) { return builtin(frontend::Builtin::Size, {o}, sort(BaseSort::Int)); }

// The formulas, over holes ?s (Slot), ?t (Slot?) and ?o (Object).
std::vector<wp::Term> formulas() {
  const auto s = wp::hole("s", sort(BaseSort::Slot));
  const auto t = wp::hole("t", sort(BaseSort::Slot, true));
  const auto o = wp::hole("o", sort(BaseSort::Object));
  const auto x = objVar("x");
  const std::vector<wp::Binder> overX{{"x", sort(BaseSort::Object)}};
  const auto updated = wp::ite(wp::eq(x, o), wp::noneConst(sort(BaseSort::Slot, true)), loc(x));
  const auto movedTo = wp::ite(wp::eq(o, x), s, loc(x));
  const auto machine = wp::var("machine", sort(BaseSort::Region));
  const auto r = slotVar("r");
  const auto freeR = wp::forall(overX, wp::compare(wp::Kind::Ne, loc(x), r));
  std::vector<wp::Term> out = {
      wp::forall(overX, wp::compare(wp::Kind::Ne, loc(x), s)),
      wp::forall(overX, wp::compare(wp::Kind::Ne, t, loc(x))),
      wp::forall(overX, wp::mkNot(wp::eq(loc(x), loc(o)))),
      wp::exists(overX, wp::eq(loc(x), t)),
      wp::forall(overX, wp::mkNot(blocks(loc(x), s))),
      wp::forall(overX, wp::mkNot(blocks(loc(x), loc(o)))),
      wp::forall(overX, wp::mkNot(blocks(t, loc(x)))),
      wp::exists(overX, blocks(loc(x), t)),
      wp::forall(overX, wp::compare(wp::Kind::Ne, updated, s)),
      wp::forall(overX, wp::compare(wp::Kind::Ne, updated, t)),
      wp::forall(overX, wp::mkNot(blocks(updated, s))),
      wp::forall(overX, wp::mkNot(blocks(updated, t))),
      wp::forall(overX, wp::mkNot(blocks(s, updated))),
      wp::forall(overX, wp::compare(wp::Kind::Ne, movedTo, t)),
      wp::forall(overX, wp::mkNot(blocks(movedTo, t))),
      // the thesis's slot rule and size rule
      wp::forall({{"r", sort(BaseSort::Slot)}},
                 wp::implies(wp::mkAnd({in(r, machine), freeR, wp::compare(wp::Kind::Ne, r, s)}), wp::mkNot(blocks(s, r)))),
      wp::exists({{"r", sort(BaseSort::Slot)}}, wp::mkAnd({in(r, machine), freeR, blocks(r, s)})),
      wp::forall(overX, wp::implies(builtin(frontend::Builtin::Waiting0, {x}, sort(BaseSort::Bool)),
                                    wp::compare(wp::Kind::Le, size(x), size(o)))),
      wp::forall(overX, wp::compare(wp::Kind::Lt, size(o), wp::add(size(x), wp::intConst(1)))),
  };
  return out;
}

// Every assignment of the three holes, each hole possibly unassigned.
template <typename F>
void forEachAssignment(const smt::GroundQuery& q, F visit) {
  std::vector<std::optional<Value>> a(q.holes().size());
  std::function<void(std::size_t)> go = [&](std::size_t h) {
    if (h == a.size()) {
      visit(a);
      return;
    }
    a[h].reset();
    go(h + 1);
    for (const Value& v : q.holes()[h].domain) {
      a[h] = v;
      go(h + 1);
    }
    a[h].reset();
  };
  go(0);
}

}  // namespace

TEST_CASE("indexed grounding has the value of the expansion on random worlds") {
  std::mt19937 rng(14);
  const auto all = formulas();
  std::size_t compared = 0, indexedSmaller = 0;
  for (int round = 0; round < 150; ++round) {
    RandomCase c;
    generate(rng, c);
    smt::WorldView view(c.w, c.routes);
    for (std::size_t f = 0; f < all.size(); ++f) {
      CAPTURE(round);
      CAPTURE(f);
      smt::GroundQuery indexed(view, c.state), expanded(view, c.state);
      expanded.setIndexing(false);
      for (auto* q : {&indexed, &expanded}) {
        q->addHole("s", sort(BaseSort::Slot));
        q->addHole("t", sort(BaseSort::Slot, true));
        q->addHole("o", sort(BaseSort::Object));
        q->bindVar("machine", Value::entity(BaseSort::Region, 0));
        q->addConjunct(all[f], 0);
      }
      indexedSmaller += indexed.nodeCount() < expanded.nodeCount() ? 1 : 0;
      const smt::GId ri = indexed.conjuncts()[0].root, re = expanded.conjuncts()[0].root;
      forEachAssignment(indexed, [&](const std::vector<std::optional<Value>>& a) {
        auto vi = indexed.eval(ri, a);
        auto ve = expanded.eval(re, a);
        // A partial assignment may decide one form where the other still waits (the indexed
        // form of an update at ?o tests that point apart), never to a different value; full
        // assignments decide both, so the search finds the same first solution.
        bool full = std::all_of(a.begin(), a.end(), [](const auto& v) { return v.has_value(); });
        if (vi && ve) REQUIRE(*vi == *ve);
        if (full) {
          REQUIRE(vi.has_value());
          REQUIRE(ve.has_value());
          REQUIRE(*vi == *ve);
        }
        ++compared;
        // Concrete values, as execution evaluates: fix every assigned hole and evaluate.
        if (!full) return;
        smt::GroundQuery fi(view, c.state), fe(view, c.state);
        fe.setIndexing(false);
        for (auto* q : {&fi, &fe}) {
          q->fixHole("s", *a[0]);
          q->fixHole("t", *a[1]);
          q->fixHole("o", *a[2]);
          q->bindVar("machine", Value::entity(BaseSort::Region, 0));
        }
        REQUIRE(fi.evaluate(all[f]) == fe.evaluate(all[f]));
        REQUIRE(fi.evaluate(all[f]) == *ve);
      });
    }
  }
  CHECK(compared > 10000);
  CHECK(indexedSmaller > 100);  // the indexes were used, not only the fallback
}
