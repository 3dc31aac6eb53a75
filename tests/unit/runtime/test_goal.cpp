// The checker's goal evaluator (src/runtime/goal.h) against the grounder's
// (smt::GroundQuery::evaluate): on random closed, well-sorted formulas over random small worlds
// and replayed states, both give the same value (not only the same truth), so the checker's
// independent reading of `require final` is the language's. The test may use smt; the checker
// may not.
//
// The second test is issue 17's differential one: the same formulas, with `ground(t)`,
// `ground(simplify(t))`, the grounder's evaluation of both, and Z3's answer (the residual
// solver's node-by-node encoding, with parameters made holes) agreeing on every case, so the
// simplifier, grounding, Z3 and the checker share one meaning of undefined values.
//
// Worlds and formulas come from a fixed-seed splitmix64, so a failure reproduces exactly; its
// message prints the formula.
#include <doctest/doctest.h>

#include "test_rng.h"

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "frontend/builtins.h"
#include "runtime/checker.h"
#include "runtime/goal.h"
#include "runtime/state.h"
#include "smt/ground.h"
#include "smt/solver.h"
#include "test_checker_world.h"
#include "wp/print.h"
#include "wp/simplify.h"

using namespace tampc;
using runtime::GoalValue;
using wp::BaseSort;
using wp::Sort;
using wp::Term;

namespace {

using testing::Rng;

world::World randomWorld(Rng& rng) {
  using namespace world;
  Domain domain("random", {});
  int regions = rng.range(1, 3), areas = rng.range(0, 2), bases = rng.range(1, 4), slots = rng.range(1, 5);
  for (int i = 0; i < regions; ++i) domain.addRegion({"r" + std::to_string(i), std::nullopt, {}});
  for (int i = 0; i < areas; ++i) domain.addArea({"z" + std::to_string(i), {}});
  for (int i = 0; i < bases; ++i)
    domain.addBase({"b" + std::to_string(i), RegionId{static_cast<std::uint32_t>(rng.range(0, regions - 1))},
                    std::nullopt, {}});
  for (int i = 0; i < slots; ++i)
    domain.addSlot({"s" + std::to_string(i), BaseId{static_cast<std::uint32_t>(rng.range(0, bases - 1))},
                    std::nullopt, {}});
  for (int a = 0; a < bases; ++a)
    for (int b = a + 1; b < bases; ++b)
      if (rng.chance(60)) {
        std::vector<AreaId> crossed;
        for (int z = 0; z < areas; ++z)
          if (rng.chance(30)) crossed.push_back(AreaId{static_cast<std::uint32_t>(z)});
        domain.addPath({BaseId{static_cast<std::uint32_t>(a)}, BaseId{static_cast<std::uint32_t>(b)},
                        rng.range(1, 9), crossed, {}});
      }
  for (int a = 0; a < slots; ++a)
    for (int b = 0; b < slots; ++b)
      if (a != b && rng.chance(15))
        domain.addBlocking({SlotId{static_cast<std::uint32_t>(a)}, SlotId{static_cast<std::uint32_t>(b)}, {}});
  Scene scene("scene", "random", {});
  scene.setRobot(BaseId{0}, {});
  int objects = rng.range(0, std::min(4, slots));
  for (int i = 0; i < objects; ++i)
    scene.addObject({"o" + std::to_string(i), SlotId{static_cast<std::uint32_t>(i)}, rng.range(1, 5),
                     rng.chance(50), {}, {}});
  return World{std::move(domain), std::move(scene)};
}

runtime::ReplayedState randomState(Rng& rng, const world::World& w) {
  runtime::ReplayedState s;
  std::size_t objects = w.scene->objects().size();
  s.robot = world::BaseId{static_cast<std::uint32_t>(rng.range(0, static_cast<int>(w.domain.bases().size()) - 1))};
  if (objects > 0 && rng.chance(40)) s.holding = world::ObjectId{static_cast<std::uint32_t>(rng.range(0, static_cast<int>(objects) - 1))};
  s.loc.resize(objects);
  s.processedIn.resize(objects);
  for (std::size_t o = 0; o < objects; ++o) {
    if (!(s.holding && s.holding->index == o) && rng.chance(80))
      s.loc[o] = world::SlotId{static_cast<std::uint32_t>(rng.range(0, static_cast<int>(w.domain.slots().size()) - 1))};
    if (rng.chance(50)) s.processedIn[o].push_back(world::RegionId{0});
  }
  s.traveled = rng.chance(10) ? std::numeric_limits<std::int64_t>::max() - 1 : rng.range(0, 40);
  return s;
}

// The grounder's state for a replayed one: the stdlib's five symbols, as the planner keeps them.
runtime::State groundState(const runtime::ReplayedState& r, const smt::WorldView& view) {
  runtime::State state;
  using smt::Value;
  Sort object{BaseSort::Object, false};
  auto robot = state.add({"robot", {}, {BaseSort::Base, false}}, view, Value::entity(BaseSort::Base, r.robot.index));
  (void)robot;
  state.add({"holding", {}, {BaseSort::Object, true}}, view,
            r.holding ? Value::entity(BaseSort::Object, r.holding->index) : Value::none());
  auto loc = state.add({"loc", {object}, {BaseSort::Slot, true}}, view, Value::none());
  auto processed = state.add({"processed", {object}, {BaseSort::Bool, false}}, view, Value::boolean(false));
  state.add({"traveled", {}, {BaseSort::Int, false}}, view, Value::integer(r.traveled));
  for (std::uint32_t o = 0; o < r.loc.size(); ++o) {
    Value arg = Value::entity(BaseSort::Object, o);
    std::span<const Value> args(&arg, 1);
    state.write(loc, args, r.loc[o] ? Value::entity(BaseSort::Slot, r.loc[o]->index) : Value::none());
    state.write(processed, args, Value::boolean(r.processed(world::ObjectId{o})));
  }
  return state;
}

// Random well-sorted terms over the stdlib's state, the world functions, the parameters
// `m: Region`, `k: Int`, `here: Base` and the quantified variables in scope.
class Formulas {
 public:
  // Without areas no Area term can be made (no builtin yields one), so `crosses` is left out.
  // `division` adds `div` and `mod` (drawing from rng only then, so other tests' formulas stay).
  Formulas(Rng& rng, bool areas, bool division = false) : rng_(rng), areas_(areas), division_(division) {}

  Term of(Sort sort, int depth) {
    if (sort.optional) {
      if (rng_.chance(25)) return wp::noneConst(sort);
      if (sort.base == BaseSort::Slot && rng_.chance(60)) return loc(depth);
      if (sort.base == BaseSort::Object && rng_.chance(60)) return wp::stateVar("holding", sort);
      sort.optional = false;
    }
    switch (sort.base) {
      case BaseSort::Bool: return boolean(depth);
      case BaseSort::Int: return integer(depth);
      default: return entity(sort.base, depth);
    }
  }

  Term boolean(int depth) {
    if (depth <= 0) {
      switch (rng_.range(0, 3)) {
        case 0: return wp::boolConst(rng_.chance(50));
        case 1: return app(frontend::Builtin::Waiting0, {entity(BaseSort::Object, 0)}, wp::boolSort());
        case 2: return wp::app(wp::SymbolKind::State, "processed", {entity(BaseSort::Object, 0)}, wp::boolSort());
        default: return variableOr(wp::boolSort(), wp::boolConst(true));
      }
    }
    int d = depth - 1;
    switch (rng_.range(0, 13)) {
      case 0: return wp::mkNot(boolean(d));
      case 1: return wp::mkAnd({boolean(d), boolean(d), boolean(d)});
      case 2: return wp::mkOr({boolean(d), boolean(d)});
      case 3: return wp::implies(boolean(d), boolean(d));
      case 4: return wp::iff(boolean(d), boolean(d));
      case 5: {
        Sort s = anySort();
        auto op = static_cast<wp::Kind>(static_cast<int>(wp::Kind::Eq) + rng_.range(0, 1));
        return wp::compare(op, of(s, d), of(s, d));
      }
      case 6: {
        auto op = static_cast<wp::Kind>(static_cast<int>(wp::Kind::Eq) + rng_.range(0, 5));
        return wp::compare(op, integer(d), integer(d));
      }
      case 7: return app(frontend::Builtin::In, {of({BaseSort::Slot, true}, d), entity(BaseSort::Region, d)}, wp::boolSort());
      case 8: return app(frontend::Builtin::Blocks, {of({BaseSort::Slot, true}, d), of({BaseSort::Slot, true}, d)}, wp::boolSort());
      case 9:
        if (!areas_) return boolean(d);
        return app(frontend::Builtin::Crosses, {path(d), entity(BaseSort::Area, d)}, wp::boolSort());
      case 10: case 11: return quantified(d);
      case 12: return wp::ite(boolean(d), boolean(d), boolean(d));
      default: return wp::app(wp::SymbolKind::State, "processed", {of({BaseSort::Object, true}, d)}, wp::boolSort());
    }
  }

 private:
  Term integer(int depth) {
    if (depth <= 0 || rng_.chance(30)) {
      switch (rng_.range(0, 4)) {
        case 0: return wp::intConst(rng_.chance(10) ? std::numeric_limits<std::int64_t>::max() : rng_.range(-3, 12));
        case 1: return wp::stateVar("traveled", wp::intSort());
        case 2: return wp::var("k", wp::intSort());
        default: return wp::intConst(rng_.range(0, 6));
      }
    }
    int d = depth - 1;
    if (division_ && rng_.chance(30)) {
      // Divisors near 0 often, so that a zero divisor (⊥) and INT64_MIN-style edges occur.
      bool isDiv = rng_.chance(50);
      Term a = integer(d), b = rng_.chance(50) ? wp::intConst(rng_.range(-2, 2)) : integer(d);
      return isDiv ? wp::intDiv(a, b) : wp::intMod(a, b);
    }
    switch (rng_.range(0, 6)) {
      case 0: return wp::add({integer(d), integer(d), integer(d)});
      case 1: return wp::sub(integer(d), integer(d));
      case 2: return wp::mul({integer(d), integer(d)});
      case 3: return wp::neg(integer(d));
      case 4: return app(frontend::Builtin::Size, {of({BaseSort::Object, true}, d)}, wp::intSort());
      case 5: return app(frontend::Builtin::Length, {path(d)}, wp::intSort());
      default: return wp::ite(boolean(d), integer(d), integer(d));
    }
  }

  Term path(int depth) {
    if (depth > 0 && rng_.chance(60))
      return app(frontend::Builtin::Route, {entity(BaseSort::Base, depth - 1), entity(BaseSort::Base, depth - 1)},
                 Sort{BaseSort::Path, false});
    return variableOr(Sort{BaseSort::Path, false},
                      app(frontend::Builtin::Route, {wp::stateVar("robot", {BaseSort::Base, false}),
                                                     wp::var("here", {BaseSort::Base, false})},
                          Sort{BaseSort::Path, false}));
  }

  // A term of a plain world sort (which may still be undefined: `base(loc(o))` of a held o).
  Term entity(BaseSort sort, int depth) {
    Sort s{sort, false};
    int d = depth - 1;
    switch (sort) {
      case BaseSort::Base:
        if (depth > 0 && rng_.chance(50)) return app(frontend::Builtin::BaseOf, {of({BaseSort::Slot, true}, d)}, s);
        if (rng_.chance(30)) return wp::var("here", s);
        return variableOr(s, wp::stateVar("robot", s));
      case BaseSort::Region:
        if (depth > 0 && rng_.chance(50)) return app(frontend::Builtin::RegionOf, {entity(BaseSort::Base, d)}, s);
        return variableOr(s, wp::var("m", s));
      case BaseSort::Path: return path(depth);
      case BaseSort::Area: return variableOr(s, wp::var("z", s));
      default: break;
    }
    Term fallback = sort == BaseSort::Slot ? loc(depth) : wp::stateVar("holding", {BaseSort::Object, true});
    return variableOr(s, fallback);
  }

  Term loc(int depth) {
    return wp::app(wp::SymbolKind::State, "loc", {entity(BaseSort::Object, depth - 1)}, {BaseSort::Slot, true});
  }

  Term quantified(int depth) {
    std::vector<wp::Binder> binders;
    int count = rng_.range(1, 2);
    for (int i = 0; i < count; ++i) binders.push_back({"x" + std::to_string(next_++), anyQuantifiable()});
    std::size_t mark = scope_.size();
    for (const auto& b : binders) scope_.push_back(b);
    Term body = boolean(depth);
    scope_.resize(mark);
    return wp::quantified(rng_.chance(50) ? wp::Kind::Forall : wp::Kind::Exists, std::move(binders), std::move(body));
  }

  Term variableOr(Sort sort, Term fallback) {
    std::vector<const wp::Binder*> fits;
    for (const auto& b : scope_)
      if (b.sort.base == sort.base) fits.push_back(&b);
    if (fits.empty() || rng_.chance(25)) return fallback;
    const wp::Binder* b = fits[static_cast<std::size_t>(rng_.range(0, static_cast<int>(fits.size()) - 1))];
    return wp::var(b->name, b->sort);
  }

  Sort anyQuantifiable() {
    static const BaseSort sorts[] = {BaseSort::Object, BaseSort::Slot, BaseSort::Base, BaseSort::Region,
                                     BaseSort::Area,   BaseSort::Path, BaseSort::Bool};
    return Sort{sorts[rng_.range(0, 6)], false};
  }
  Sort anySort() {
    Sort s = anyQuantifiable();
    if (s.base == BaseSort::Area) s.base = BaseSort::Int;  // an Area term is a variable at best
    if ((s.base == BaseSort::Slot || s.base == BaseSort::Object) && rng_.chance(50)) s.optional = true;
    return s;
  }

  Term app(frontend::Builtin b, std::vector<Term> args, Sort result) {
    return wp::app(wp::SymbolKind::Builtin, std::string(frontend::builtinInfo(b).name), std::move(args), result,
                   static_cast<int>(b));
  }

  Rng& rng_;
  bool areas_;
  bool division_;
  std::vector<wp::Binder> scope_;
  int next_ = 0;
};

GoalValue fromSmt(const smt::Value& v) {
  switch (v.tag) {
    case smt::Value::Tag::Undefined: return GoalValue::undefined();
    case smt::Value::Tag::None: return GoalValue::none();
    case smt::Value::Tag::Bool: return GoalValue::boolean(v.isTrue());
    case smt::Value::Tag::Int: return GoalValue::integer(v.v);
    case smt::Value::Tag::Entity: return GoalValue::entity(v.sort, v.index());
  }
  return GoalValue::undefined();
}

std::string show(const GoalValue& v) {
  return std::to_string(static_cast<int>(v.tag)) + "/" + std::to_string(static_cast<int>(v.sort)) + "/" +
         std::to_string(v.v);
}

}  // namespace

TEST_CASE("the checker's goal evaluator agrees with the grounder on random formulas") {
  Rng rng(20240611);
  int cases = 0, trueCases = 0;
  for (int w = 0; w < 60; ++w) {
    world::World world = randomWorld(rng);
    std::vector<world::AreaId> avoided;
    if (!world.domain.areas().empty() && rng.chance(40)) avoided.push_back(world::AreaId{0});
    world::EdgeFilter filter = avoided.empty() ? world::EdgeFilter{} : world::avoidingAreas(avoided);
    world::Routes routes = world::Routes::compute(world.domain, filter);
    smt::WorldView view(world, routes);
    runtime::GoalEvaluator evaluator(world, filter);
    for (int s = 0; s < 3; ++s) {
      runtime::ReplayedState replayed = randomState(rng, world);
      runtime::State state = groundState(replayed, view);
      smt::Value m = smt::Value::entity(BaseSort::Region, static_cast<std::uint32_t>(
                                                             rng.range(0, static_cast<int>(world.domain.regions().size()) - 1)));
      smt::Value here = smt::Value::entity(BaseSort::Base, static_cast<std::uint32_t>(
                                                               rng.range(0, static_cast<int>(world.domain.bases().size()) - 1)));
      smt::Value k = smt::Value::integer(rng.range(-2, 30));
      smt::Value z = smt::Value::entity(BaseSort::Area, 0);  // only used when the world has areas
      runtime::GoalParams params{{"m", fromSmt(m)}, {"here", fromSmt(here)}, {"k", fromSmt(k)}, {"z", fromSmt(z)}};
      for (int f = 0; f < 4; ++f) {
        Formulas formulas(rng, !world.domain.areas().empty());
        Term formula = formulas.boolean(rng.range(1, 5));
        REQUIRE_MESSAGE(runtime::unjudgeable(formula, params).empty(), wp::print(formula));
        smt::GroundQuery query(view, state);
        query.bindVar("m", m);
        query.bindVar("here", here);
        query.bindVar("k", k);
        query.bindVar("z", z);
        GoalValue expected = fromSmt(query.evaluate(formula));
        GoalValue got = evaluator.evaluate(formula, replayed, params);
        INFO("world ", w, " formula ", wp::print(formula));
        CHECK_MESSAGE(got == expected, "checker ", show(got), ", grounder ", show(expected));
        ++cases;
        trueCases += expected.isTrue() ? 1 : 0;
      }
    }
  }
  CHECK(cases == 720);
  // Both outcomes are exercised, not one trivially.
  CHECK(trueCases > 100);
  CHECK(cases - trueCases > 100);
}

namespace {

// `t` with the parameters `m` and `here` made holes, so that the solver has to choose them (no
// binder of the generated formulas is named so). With two holes in one conjunct, propagation
// cannot decide it by filtering one domain, and the search goes to Z3. (An Int hole for `k`
// would too, but the residual solver answers unknown on those in node-by-node mode: left for
// later.)
Term withParameterHoles(const Term& t) {
  if (t.kind() == wp::Kind::Var && (t.name() == "m" || t.name() == "here")) return wp::hole(t.name(), t.sort());
  if (t.args().empty()) return t;
  std::vector<Term> args;
  for (const auto& a : t.args()) args.push_back(withParameterHoles(a));
  return wp::withArgs(t, std::move(args));
}

// What ground() folds a closed formula to (a constant: nothing in it is open).
bool groundTruth(const smt::WorldView& view, const runtime::State& state, const Term& formula,
                 const std::vector<std::pair<std::string, smt::Value>>& vars) {
  smt::GroundQuery query(view, state);
  for (const auto& [name, value] : vars) query.bindVar(name, value);
  query.addConjunct(formula, 0);
  const smt::GNode& root = query.node(query.conjuncts()[0].root);
  REQUIRE(root.kind == smt::GKind::Const);
  return root.value.isTrue();
}

// What one run of the agreement check below counted.
struct Tally {
  int cases = 0, trueCases = 0, simplified = 0, divisions = 0, z3Cases = 0;
};

// Random formulas over random partial worlds: the checker's evaluation is the reference, and
// ground (before and after simplify, evaluated and folded) and the solver with m and here open
// (told to leave every search to Z3 node by node) must agree with it. `divMod` lets the
// formulas divide; `k` draws the Int parameter (extremes included, to reach overflow).
Tally checkAgreement(Rng& rng, int worlds, int statesPerWorld, bool divMod,
                     const std::function<std::int64_t(Rng&)>& k) {
  smt::SolverOptions z3Only;
  z3Only.alwaysZ3 = true;
  z3Only.alwaysStructural = true;
  smt::Solver solver(z3Only);
  Tally tally;
  for (int w = 0; w < worlds; ++w) {
    world::World world = randomWorld(rng);
    world::Routes routes = world::Routes::compute(world.domain, {});
    smt::WorldView view(world, routes);
    runtime::GoalEvaluator evaluator(world, {});
    for (int s = 0; s < statesPerWorld; ++s) {
      runtime::ReplayedState replayed = randomState(rng, world);
      runtime::State state = groundState(replayed, view);
      auto pick = [&](BaseSort sort, std::size_t count) {
        return smt::Value::entity(sort, static_cast<std::uint32_t>(rng.range(0, static_cast<int>(count) - 1)));
      };
      smt::Value m = pick(BaseSort::Region, world.domain.regions().size());
      smt::Value here = pick(BaseSort::Base, world.domain.bases().size());
      smt::Value kv = smt::Value::integer(k(rng));
      smt::Value z = smt::Value::entity(BaseSort::Area, 0);
      std::vector<std::pair<std::string, smt::Value>> vars{{"m", m}, {"here", here}, {"k", kv}, {"z", z}};
      runtime::GoalParams params{{"m", fromSmt(m)}, {"here", fromSmt(here)}, {"k", fromSmt(kv)}, {"z", fromSmt(z)}};
      for (int f = 0; f < 5; ++f) {
        Formulas formulas(rng, !world.domain.areas().empty(), divMod);
        Term formula = formulas.boolean(rng.range(1, 5));
        bool divides = false;
        wp::walk(formula, [&](const Term& t) {
          divides = divides || t.kind() == wp::Kind::Div || t.kind() == wp::Kind::Mod;
          return !divides;
        });
        Term simple = wp::simplify(formula);
        INFO("world ", w, " formula ", wp::print(formula), " simplified ", wp::print(simple));
        bool checker = evaluator.evaluate(formula, replayed, params).isTrue();
        smt::GroundQuery query(view, state);
        for (const auto& [name, value] : vars) query.bindVar(name, value);
        CHECK(query.evaluate(formula).isTrue() == checker);
        CHECK(query.evaluate(simple).isTrue() == checker);
        CHECK(groundTruth(view, state, formula, vars) == checker);
        CHECK(groundTruth(view, state, simple, vars) == checker);
        CHECK(evaluator.evaluate(simple, replayed, params).isTrue() == checker);
        // Sat exactly when the checker finds the formula true for some region and base.
        Term open = withParameterHoles(simple);
        auto openHoles = wp::holes(open);
        if (!openHoles.empty()) {
          smt::GroundQuery z3Query(view, state);
          for (const auto& [name, value] : vars)
            if (name != "m" && name != "here") z3Query.bindVar(name, value);
          for (const auto& h : openHoles) z3Query.addHole(h.name, h.sort);
          z3Query.addConjunct(open, 0);
          smt::SolveResult r = solver.solve(z3Query);
          REQUIRE_MESSAGE(r.status != smt::Status::Unknown, r.reason);
          bool some = false;
          for (std::size_t mi = 0; mi < world.domain.regions().size() && !some; ++mi)
            for (std::size_t bi = 0; bi < world.domain.bases().size() && !some; ++bi) {
              runtime::GoalParams at = params;
              at["m"] = fromSmt(smt::Value::entity(BaseSort::Region, static_cast<std::uint32_t>(mi)));
              at["here"] = fromSmt(smt::Value::entity(BaseSort::Base, static_cast<std::uint32_t>(bi)));
              some = evaluator.evaluate(simple, replayed, at).isTrue();
            }
          CHECK((r.status == smt::Status::Sat) == some);
          tally.z3Cases += r.usedZ3 ? 1 : 0;
        }
        ++tally.cases;
        tally.trueCases += checker ? 1 : 0;
        tally.simplified += simple != formula ? 1 : 0;
        tally.divisions += divides ? 1 : 0;
      }
    }
  }
  return tally;
}

}  // namespace

TEST_CASE("ground, ground after simplify, Z3 and the checker agree on random formulas over partial worlds") {
  Rng rng(20261217);
  Tally t = checkAgreement(rng, 120, 5, false, [](Rng& r) -> std::int64_t {
    return r.chance(20) ? std::numeric_limits<std::int64_t>::max() - r.range(0, 3) : r.range(-2, 30);
  });
  CHECK(t.cases == 3000);
  CHECK(t.trueCases > 500);
  CHECK(t.cases - t.trueCases > 500);
  CHECK(t.simplified > 500);  // the simplifier did rewrite, not only pass formulas through
  // Z3 is really asked: 32 of the 3000 with this seed (none while only `m` was open, which
  // propagation decides by filtering its domain); the first of them found a wrong encoding of
  // Bool functions at undefined arguments in the residual solver.
  CAPTURE(t.z3Cases);
  CHECK(t.z3Cases >= 20);
}

TEST_CASE("with div and mod: the checker, ground, ground after simplify and Z3 agree, a zero divisor is undefined") {
  Rng rng(20261218);
  Tally t = checkAgreement(rng, 50, 4, true, [](Rng& r) -> std::int64_t {
    return r.chance(20) ? std::numeric_limits<std::int64_t>::min() + r.range(0, 1) : r.range(-5, 30);
  });
  CHECK(t.cases == 1000);
  CHECK(t.trueCases > 150);
  CHECK(t.cases - t.trueCases > 150);
  CHECK(t.divisions > 60);  // 83 of the 1000 with this seed: Int terms are a small part of the formulas
  CAPTURE(t.z3Cases);
  CHECK(t.z3Cases >= 5);
}

TEST_CASE("a goal the checker cannot judge is reported, never evaluated") {
  world::World world = runtime::test::checkerWorld();
  Term own = wp::stateVar("visits", wp::intSort());  // an outline's own state, not replayed
  Term budget = wp::app(wp::SymbolKind::Function, "budget", {wp::intConst(3)}, wp::intSort());
  Term wrongLoc = wp::app(wp::SymbolKind::State, "loc", {wp::var("o", {BaseSort::Object, false})}, wp::intSort());
  Term goal = wp::mkAnd({wp::compare(wp::Kind::Lt, own, budget),
                         wp::forall({{"n", wp::intSort()}}, wp::compare(wp::Kind::Le, wp::var("n", wp::intSort()), wp::var("q", wp::intSort()))),
                         wp::forall({{"o", {BaseSort::Object, false}}}, wp::compare(wp::Kind::Eq, wrongLoc, wp::intConst(1)))});
  auto problems = runtime::unjudgeable(goal, {});
  REQUIRE(problems.size() == 5);
  CHECK(problems[0] == "it reads state `visits`, which the checker does not replay");
  CHECK(problems[1] == "function `budget` has no definition the checker can evaluate");
  CHECK(problems[2] == "its quantifier over `n: Int` has no finite range");
  CHECK(problems[3] == "`q` has no value");
  CHECK(problems[4] == "it reads state `loc`, which the checker does not replay");

  runtime::OutlineGoal outline = runtime::outlineGoal(goal, {}, world, {});
  CHECK(!outline.check);
  runtime::CheckOptions options;
  options.goal = outline.check;
  options.goalUnsupported = outline.unsupported;
  auto report = runtime::checkPlan(runtime::test::validPlan(world), world, options);
  REQUIRE(report.violations.size() == 5);
  CHECK(report.violations[0].rule == runtime::Rule::Unsupported);
  CHECK(report.violations[0].describe() ==
        "final state: cannot be judged: it reads state `visits`, which the checker does not replay");
}

TEST_CASE("the checker judges pack_process_store's goal on its own replay") {
  world::World world = runtime::test::checkerWorld();
  Sort object{BaseSort::Object, false};
  Term o = wp::var("o", object);
  Term loc = wp::app(wp::SymbolKind::State, "loc", {o}, {BaseSort::Slot, true});
  Term stored = wp::app(wp::SymbolKind::Builtin, "in", {loc, wp::var("storage", {BaseSort::Region, false})}, wp::boolSort(),
                        static_cast<int>(frontend::Builtin::In));
  Term goal = wp::forall({{"o", object}},
                         wp::implies(wp::app(wp::SymbolKind::Builtin, "waiting0", {o}, wp::boolSort(),
                                             static_cast<int>(frontend::Builtin::Waiting0)),
                                     wp::mkAnd(wp::app(wp::SymbolKind::State, "processed", {o}, wp::boolSort()), stored)));
  runtime::GoalParams params{{"storage", GoalValue::entity(BaseSort::Region, world.domain.findRegion("skladiste")->index)}};
  runtime::CheckOptions options;
  options.goal = runtime::outlineGoal(goal, params, world, {}).check;
  runtime::Plan plan = runtime::test::validPlan(world);
  CHECK(runtime::checkPlan(plan, world, options).valid());
  plan.steps.pop_back();  // o0 stays in the hand
  auto report = runtime::checkPlan(plan, world, options);
  REQUIRE(report.violations.size() == 1);
  CHECK(report.violations[0].rule == runtime::Rule::Goal);
}
