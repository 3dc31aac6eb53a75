// Indexes kept between queries (smt::IndexKeeper, with runtime::State's history): on random
// worlds, a journaling state goes through random writes, undos to earlier marks, forgotten
// journals, unjournaled writes and copies, as a search's does; after each step every indexed
// quantifier shape grounds, through the kept index, to the same value as it does built afresh
// and as its plain expansion, under every assignment of its holes. A kept index that missed a
// change (an undo past its token, a write the journal did not see, another state's history)
// would show here as a different value.
#include <doctest/doctest.h>

#include <functional>

#include "frontend/builtins.h"
#include "runtime/state.h"
#include "smt/ground.h"
#include "test_rng.h"

using namespace tampc;
using smt::Value;
using wp::BaseSort;

namespace {

wp::Sort sortOf(BaseSort b, bool optional = false) { return wp::Sort{b, optional}; }

struct KeeperCase {
  world::World w;
  world::Routes routes;
  int slots = 0, objects = 0;
};

void generate(testing::Rng& rng, KeeperCase& c) {
  auto& d = c.w.domain;
  auto machine = d.addRegion({"machine", {}, {}});
  auto b0 = d.addBase({"b0", machine, {}, {}});
  c.slots = rng.range(2, 6);
  for (int s = 0; s < c.slots; ++s) d.addSlot({"s" + std::to_string(s), b0, {}, {}});
  for (int a = 0; a < c.slots; ++a)
    for (int b = 0; b < c.slots; ++b)
      if (a != b && rng.chance(25))
        d.addBlocking({world::SlotId{static_cast<std::uint32_t>(a)}, world::SlotId{static_cast<std::uint32_t>(b)}, {}});
  world::Scene scene("scene", "d", {});
  scene.setRobot(b0, {});
  c.objects = rng.range(1, 5);
  for (int o = 0; o < c.objects; ++o)
    scene.addObject({"o" + std::to_string(o), world::SlotId{0}, 1, true, {}, {}});
  c.w.scene = std::move(scene);
  c.routes = world::Routes::compute(d);
}

wp::Term loc(wp::Term o) { return wp::app(wp::SymbolKind::State, "loc", {o}, sortOf(BaseSort::Slot, true)); }
wp::Term blocks(wp::Term a, wp::Term b) {
  return wp::app(wp::SymbolKind::Builtin, std::string(frontend::builtinInfo(frontend::Builtin::Blocks).name), {a, b},
                 sortOf(BaseSort::Bool), static_cast<int>(frontend::Builtin::Blocks));
}

// Each shape ground_index.cpp answers from a set: the values, the slots they block, their
// blockers, the exists forms, and the form wp leaves after `loc(?o) := none`.
std::vector<wp::Term> shapes() {
  const auto s = wp::hole("s", sortOf(BaseSort::Slot));
  const auto t = wp::hole("t", sortOf(BaseSort::Slot, true));
  const auto o = wp::hole("o", sortOf(BaseSort::Object));
  const auto x = wp::var("x", sortOf(BaseSort::Object));
  const std::vector<wp::Binder> overX{{"x", sortOf(BaseSort::Object)}};
  const auto updated = wp::ite(wp::eq(x, o), wp::noneConst(sortOf(BaseSort::Slot, true)), loc(x));
  return {
      wp::forall(overX, wp::compare(wp::Kind::Ne, loc(x), s)),
      wp::exists(overX, wp::eq(loc(x), t)),
      wp::forall(overX, wp::mkNot(blocks(loc(x), s))),
      wp::forall(overX, wp::mkNot(blocks(s, loc(x)))),
      wp::exists(overX, blocks(loc(x), t)),
      wp::forall(overX, wp::compare(wp::Kind::Ne, updated, s)),
      wp::forall(overX, wp::mkNot(blocks(updated, t))),
  };
}

template <typename F>
void forEachFullAssignment(const smt::GroundQuery& q, F visit) {
  std::vector<std::optional<Value>> a(q.holes().size());
  std::function<void(std::size_t)> go = [&](std::size_t h) {
    if (h == a.size()) return visit(a);
    for (const Value& v : q.holes()[h].domain) {
      a[h] = v;
      go(h + 1);
    }
  };
  go(0);
}

}  // namespace

TEST_CASE("an index kept between queries has the value of one built afresh, through writes, undos and copies") {
  testing::Rng rng(1414);
  const auto all = shapes();
  std::size_t compared = 0, steps = 0;
  for (int round = 0; round < testing::scaledCount(60); ++round) {
    KeeperCase c;
    generate(rng, c);
    smt::WorldView view(c.w, c.routes);
    runtime::State state;
    const auto locId = state.add({"loc", {{BaseSort::Object, false}}, {BaseSort::Slot, true}}, view, Value::none());
    auto randomSlot = [&] {
      return rng.chance(20) ? Value::none()
                            : Value::entity(BaseSort::Slot, static_cast<std::uint32_t>(rng.range(0, c.slots - 1)));
    };
    auto writeSome = [&](runtime::State& st) {
      for (int k = rng.range(1, 3); k > 0; --k) {
        Value o = Value::entity(BaseSort::Object, static_cast<std::uint32_t>(rng.range(0, c.objects - 1)));
        st.write(locId, std::span<const Value>(&o, 1), randomSlot());
      }
    };
    writeSome(state);
    state.setJournaling(true);
    std::vector<std::size_t> marks;
    smt::IndexKeeper keeper;
    for (int step = 0; step < 25; ++step, ++steps) {
      CAPTURE(round);
      CAPTURE(step);
      switch (rng.range(0, 9)) {
        case 0:  // back to an earlier mark, as a backtrack does
          if (!marks.empty()) {
            std::size_t m = marks[static_cast<std::size_t>(rng.range(0, static_cast<int>(marks.size()) - 1))];
            state.undoTo(m);
            std::erase_if(marks, [&](std::size_t x) { return x > m; });
          }
          break;
        case 1:  // a write the journal does not record
          state.setJournaling(false);
          writeSome(state);
          state.setJournaling(true);
          break;
        case 2:  // the journal forgotten at a mark, its writes kept
          if (!marks.empty()) {
            state.dropJournal(marks.front());
            marks.resize(1);
          }
          break;
        case 3: {  // another state, a copy that then differs, queried with the same keeper
          runtime::State copy = state;
          writeSome(copy);
          smt::GroundQuery q(view, copy);
          q.setIndexKeeper(&keeper);
          q.addHole("s", sortOf(BaseSort::Slot));
          q.addConjunct(all[0], 0);
          break;
        }
        default:
          marks.push_back(state.mark());
          writeSome(state);
      }
      // Some steps query nothing, so that several changes (an undo and new writes past the
      // last token) come between two queries, as between a search's.
      if (rng.chance(40)) continue;
      for (std::size_t f = 0; f < all.size(); ++f) {
        CAPTURE(f);
        smt::GroundQuery kept(view, state), fresh(view, state), expanded(view, state);
        kept.setIndexKeeper(&keeper);
        expanded.setIndexing(false);
        for (auto* q : {&kept, &fresh, &expanded}) {
          q->addHole("s", sortOf(BaseSort::Slot));
          q->addHole("t", sortOf(BaseSort::Slot, true));
          q->addHole("o", sortOf(BaseSort::Object));
          q->addConjunct(all[f], 0);
        }
        const smt::GId rk = kept.conjuncts()[0].root, rf = fresh.conjuncts()[0].root, re = expanded.conjuncts()[0].root;
        forEachFullAssignment(kept, [&](const std::vector<std::optional<Value>>& a) {
          auto vk = kept.eval(rk, a), vf = fresh.eval(rf, a), ve = expanded.eval(re, a);
          REQUIRE(vk.has_value());
          REQUIRE(vf.has_value());
          REQUIRE(ve.has_value());
          CHECK(*vk == *vf);
          CHECK(*vk == *ve);
          ++compared;
        });
      }
    }
  }
  CHECK(steps > 0);
  CHECK(compared > 1000);
}
