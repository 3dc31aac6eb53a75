// The facts about blocks (runtime/block_facts.h), on the segments of outlines/pack_process_store.tp
// as the cursor yields them and on guarded-command blocks built by hand: what a block writes and
// reads, its effects alone, how a requirement depends on `traveled`, the element of an iteration,
// and the assert sites the cache gives two iterations.
#include <doctest/doctest.h>

#include <algorithm>

#include "planner_parts_fixture.h"
#include "runtime/block_facts.h"
#include "wp/print.h"

using namespace tampc;
using testing::Parts;
using testing::Prepared;
using testing::walkAll;
namespace gcl = wp::gcl;
using wp::Term;

namespace {

const char* kWorld = R"(domain line {
  region surface;
  region machine;
  region storage;
  base b0 in surface;
  base b1 in surface;
  base b3 in machine;
  base b4 in storage;
  slot s1 at b1;
  slot s2 at b1;
  slot s3 at b0;
  slot s4 at b0;
  slot m0 at b3;
  slot m1 at b3;
  slot m2 at b3;
  slot t0 at b4;
  slot t1 at b4;
  slot t2 at b4;
  path b0 -- b1 length 1;
  path b1 -- b3 length 3;
  path b3 -- b4 length 4;
}
scene line of line {
  robot at b0;
  object o0 at s1 size 1 waiting;
  object o1 at s2 size 2 waiting;
  object o2 at s3 size 3 waiting;
  object o3 at s4 size 2;
}
)";

// pack_process_store walked on the initial state: 3 packing iterations, run, 3 storing.
struct Pack {
  Prepared p{"tests/unit/runtime/pack_process_store_plain.tp", kWorld, 100, true};
  Parts parts{p};
  std::vector<runtime::Segment> segments;
  Pack() {
    auto walk = walkAll(parts.walker, p.initial());
    segments = std::move(walk.segments);
    REQUIRE(segments.size() == 7);
    REQUIRE(segments[0].loop);
  }
  const std::string& remaining() const { return segments[0].loop->remaining; }
};

const wp::Sort kObject{wp::BaseSort::Object, false};
const wp::Sort kSlot{wp::BaseSort::Slot, false};
const wp::Sort kSlotOpt{wp::BaseSort::Slot, true};
const wp::Sort kInt = wp::intSort();

Term traveled() { return wp::stateVar("traveled", kInt); }
Term loc(Term o) { return wp::app(wp::SymbolKind::State, "loc", {std::move(o)}, kSlotOpt); }
Term lt(Term a, Term b) { return wp::compare(wp::Kind::Lt, std::move(a), std::move(b)); }
Term le(Term a, Term b) { return wp::compare(wp::Kind::Le, std::move(a), std::move(b)); }
Term gt(Term a, Term b) { return wp::compare(wp::Kind::Gt, std::move(a), std::move(b)); }
Term n(std::int64_t v) { return wp::intConst(v); }
Term pathLength() {
  return wp::app(wp::SymbolKind::Builtin, "length", {wp::hole("p", wp::Sort{wp::BaseSort::Path, false})}, kInt);
}

gcl::Command cmd(decltype(gcl::Command{}.node) node) { return gcl::Command{frontend::Span{}, std::move(node)}; }
gcl::Command assign(Term target, Term value) { return cmd(gcl::Assign{{std::move(target)}, {std::move(value)}}); }
gcl::Command check(Term condition) { return cmd(gcl::Assert{gcl::AssertKind::Requires, std::move(condition), "test"}); }

std::vector<std::string> printed(const std::vector<Term>& terms) {
  std::vector<std::string> out;
  for (const auto& t : terms) out.push_back(wp::print(t));
  return out;
}

}  // namespace

TEST_CASE("writtenSymbols and writeTargets of pack_process_store's segments") {
  Pack pack;
  const auto& first = pack.segments[0];
  std::set<std::string> written;
  runtime::writtenSymbols(first.block, written);
  CHECK(written == std::set<std::string>{pack.remaining(), "holding", "loc", "robot", "traveled"});

  std::vector<Term> assigned;
  std::set<std::string> updated;
  runtime::writeTargets(first.block, assigned, updated);
  std::string o = first.holes.front().name;  // the element hole
  CHECK(printed(assigned) == std::vector<std::string>{pack.remaining() + "(?" + o + ")", "traveled", "robot",
                                                       "holding", "loc(?" + o + ")"});
  CHECK(updated == std::set<std::string>{pack.remaining()});  // the set, fixed in the first iteration

  // A later iteration no longer fixes the set.
  assigned.clear();
  updated.clear();
  runtime::writeTargets(pack.segments[1].block, assigned, updated);
  CHECK(assigned.size() == 5);
  CHECK(updated.empty());

  // `run(machine)` updates `processed` for every object at once and assigns no cell.
  written.clear();
  runtime::writtenSymbols(pack.segments[3].block, written);
  CHECK(written == std::set<std::string>{"processed"});
  assigned.clear();
  runtime::writeTargets(pack.segments[3].block, assigned, updated);
  CHECK(assigned.empty());
  CHECK(updated == std::set<std::string>{"processed"});
}

TEST_CASE("writtenSymbols and writeTargets look into calls and `if` branches, not asserts") {
  Term o = wp::hole("o", kObject);
  gcl::Block inner{assign(wp::stateVar("robot", wp::Sort{wp::BaseSort::Base, false}), wp::stateVar("robot", wp::Sort{wp::BaseSort::Base, false}))};
  gcl::If branches;
  branches.branches.push_back(gcl::Guarded{wp::trueTerm(), {assign(loc(o), wp::noneConst(kSlotOpt))}, frontend::Span{}});
  gcl::Block block{check(wp::eq(wp::stateVar("holding", wp::Sort{wp::BaseSort::Object, true}), wp::noneConst(wp::Sort{wp::BaseSort::Object, true}))),
                   cmd(gcl::Call{"go", {}, inner}), cmd(branches), assign(loc(o), wp::noneConst(kSlotOpt))};
  std::set<std::string> written;
  runtime::writtenSymbols(block, written);
  CHECK(written == std::set<std::string>{"loc", "robot"});
  std::vector<Term> assigned;
  std::set<std::string> updated;
  runtime::writeTargets(block, assigned, updated);
  CHECK(printed(assigned) == std::vector<std::string>{"robot", "loc(?o)"});  // each cell once
  CHECK(updated.empty());
}

TEST_CASE("effectsOf drops asserts and inlines calls, in order") {
  Term x = wp::stateVar("x", kInt), y = wp::stateVar("y", kInt), z = wp::stateVar("z", kInt);
  gcl::Block deeper{check(lt(y, n(3))), assign(y, n(1))};
  gcl::Block body{check(lt(x, n(5))), assign(x, n(2)), cmd(gcl::Call{"inner", {}, deeper})};
  gcl::Block block{check(wp::trueTerm()), cmd(gcl::Call{"outer", {}, body}),
                   cmd(gcl::HoleIntro{{{"h", kInt}}}), assign(z, n(3))};
  gcl::Block expected{assign(x, n(2)), assign(y, n(1)), cmd(gcl::HoleIntro{{{"h", kInt}}}), assign(z, n(3))};
  CHECK(runtime::effectsOf(block) == expected);

  // On a real iteration: no assert and no call is left, every assignment is.
  Pack pack;
  auto effects = runtime::effectsOf(pack.segments[0].block);
  auto count = [](const gcl::Block& b, auto pred) { return std::count_if(b.begin(), b.end(), pred); };
  CHECK(count(effects, [](const gcl::Command& c) { return std::holds_alternative<gcl::Assert>(c.node); }) == 0);
  CHECK(count(effects, [](const gcl::Command& c) { return std::holds_alternative<gcl::Call>(c.node); }) == 0);
  std::vector<Term> fromBlock, fromEffects;
  std::set<std::string> u1, u2;
  runtime::writeTargets(pack.segments[0].block, fromBlock, u1);
  runtime::writeTargets(effects, fromEffects, u2);
  CHECK(fromBlock == fromEffects);
  CHECK(u1 == u2);
}

TEST_CASE("splitConjuncts, readsSymbol, readsIntState, readsOtherElements") {
  Term a = lt(traveled(), n(3)), b = wp::eq(loc(wp::hole("o", kObject)), wp::noneConst(kSlotOpt)), c = wp::boolConst(false);
  std::vector<Term> parts;
  runtime::splitConjuncts(wp::mkAnd({a, wp::mkAnd(b, wp::trueTerm()), c}), parts);
  CHECK(parts == std::vector<Term>{a, b, c});

  Term free = wp::forall({wp::Binder{"x", kObject}}, wp::compare(wp::Kind::Ne, loc(wp::var("x", kObject)), wp::hole("s", kSlotOpt)));
  CHECK(runtime::readsSymbol(free, "loc"));
  CHECK_FALSE(runtime::readsSymbol(free, "robot"));
  CHECK(runtime::readsSymbol(wp::mkNot(a), "traveled"));
  CHECK_FALSE(runtime::readsSymbol(wp::var("traveled", kInt), "traveled"));  // a variable, not the state

  CHECK(runtime::readsIntState(lt(wp::add(traveled(), n(1)), n(5))));
  CHECK_FALSE(runtime::readsIntState(b));
  Term size = wp::app(wp::SymbolKind::Builtin, "size", {wp::hole("o", kObject)}, kInt);
  CHECK_FALSE(runtime::readsIntState(gt(size, n(3))));  // a world function, not state

  Term element = wp::hole("o#2", kObject);
  CHECK(runtime::readsOtherElements(free, wp::BaseSort::Object, element));
  CHECK_FALSE(runtime::readsOtherElements(wp::eq(loc(element), wp::noneConst(kSlotOpt)), wp::BaseSort::Object, element));
  CHECK_FALSE(runtime::readsOtherElements(free, wp::BaseSort::Slot, wp::hole("s", kSlot)));
}

TEST_CASE("growsWith: sums of `traveled` and of terms that do not read it") {
  CHECK(runtime::growsWith(traveled(), "traveled"));
  CHECK(runtime::growsWith(wp::add(traveled(), pathLength()), "traveled"));
  CHECK(runtime::growsWith(wp::add({n(2), traveled(), traveled()}), "traveled"));
  CHECK(runtime::growsWith(n(5), "traveled"));  // reads it not at all
  CHECK_FALSE(runtime::growsWith(wp::mul(traveled(), n(2)), "traveled"));
  CHECK_FALSE(runtime::growsWith(wp::sub(n(0), traveled()), "traveled"));
  CHECK_FALSE(runtime::growsWith(wp::neg(traveled()), "traveled"));
  CHECK_FALSE(runtime::growsWith(wp::add(n(1), wp::sub(traveled(), n(1))), "traveled"));
}

TEST_CASE("antiMonotone: only upper bounds on a growing side") {
  Term max = wp::var("max_length", kInt);
  CHECK(runtime::antiMonotone(lt(wp::add(traveled(), pathLength()), max), "traveled"));
  CHECK(runtime::antiMonotone(le(traveled(), n(5)), "traveled"));
  CHECK(runtime::antiMonotone(gt(max, traveled()), "traveled"));
  CHECK(runtime::antiMonotone(wp::mkNot(gt(traveled(), n(3))), "traveled"));
  CHECK(runtime::antiMonotone(wp::implies(gt(traveled(), n(3)), wp::falseTerm()), "traveled"));
  CHECK(runtime::antiMonotone(wp::mkAnd(le(traveled(), n(5)), lt(wp::add(traveled(), n(2)), max)), "traveled"));
  CHECK(runtime::antiMonotone(wp::eq(loc(wp::hole("o", kObject)), wp::noneConst(kSlotOpt)), "traveled"));  // no read

  CHECK_FALSE(runtime::antiMonotone(gt(traveled(), n(3)), "traveled"));
  CHECK_FALSE(runtime::antiMonotone(lt(wp::mul(traveled(), n(2)), n(7)), "traveled"));
  CHECK_FALSE(runtime::antiMonotone(wp::mkNot(lt(traveled(), n(3))), "traveled"));
  CHECK_FALSE(runtime::antiMonotone(wp::eq(traveled(), n(3)), "traveled"));
  CHECK_FALSE(runtime::antiMonotone(lt(traveled(), wp::add(traveled(), n(1))), "traveled"));
  CHECK_FALSE(runtime::antiMonotone(wp::mkOr(le(traveled(), n(5)), gt(traveled(), n(9))), "traveled"));
  CHECK_FALSE(runtime::antiMonotone(wp::implies(le(traveled(), n(3)), wp::falseTerm()), "traveled"));
  // At negative polarity an upper bound is a lower bound.
  CHECK_FALSE(runtime::antiMonotone(le(traveled(), n(5)), "traveled", false));
  CHECK(runtime::antiMonotone(gt(traveled(), n(3)), "traveled", false));
}

TEST_CASE("the `require always` of pack_process_store, as written and regressed, is anti-monotone") {
  Pack pack;
  std::vector<std::pair<Term, frontend::Span>> always;
  runtime::alwaysConditions(pack.segments[0].block, always);
  REQUIRE(always.size() == 1);  // asserted after every step, listed once
  CHECK(wp::print(always.front().first) == "traveled <= max_length");
  CHECK(runtime::antiMonotone(always.front().first, "traveled"));
  // Every site of the iteration that reads `traveled` (the bound after each of its three steps,
  // regressed through the drives before it) still only bounds it from above.
  std::size_t reading = 0;
  for (const auto& site : pack.parts.asserts.of(pack.segments[0].block)) {
    if (!runtime::readsSymbol(site.term, "traveled")) continue;
    // The effects' no-overflow requirements (`traveled + length(?p1) == ...`, wp.md) read it
    // too; they fail only for a larger `traveled`, but not in the syntactic form checked here.
    if (site.kind == gcl::AssertKind::Requires && site.origin.find("must not overflow") != std::string::npos) continue;
    ++reading;
    CAPTURE(wp::print(site.term));
    CHECK(site.kind == gcl::AssertKind::Always);
    CHECK(runtime::antiMonotone(site.term, "traveled"));
  }
  CHECK(reading == 3);
}

TEST_CASE("writesOnlyAtElement and iterationElement on pack_process_store's iterations") {
  Pack pack;
  const auto& first = pack.segments[0];
  auto element = runtime::iterationElement(first.block, pack.remaining());
  REQUIRE(element);
  CHECK(element->kind() == wp::Kind::Hole);
  CHECK(element->name() == first.holes.front().name);
  CHECK(element->name().rfind("o#", 0) == 0);
  auto second = runtime::iterationElement(pack.segments[1].block, pack.remaining());
  REQUIRE(second);
  CHECK(second->name() != element->name());
  CHECK_FALSE(runtime::iterationElement(first.block, pack.segments[4].loop->remaining));  // another loop's set
  CHECK_FALSE(runtime::iterationElement(pack.segments[3].block, pack.remaining()));       // `run`

  std::set<std::string> written;
  CHECK(runtime::writesOnlyAtElement(first.block, *element, pack.remaining(), written));
  CHECK(written == std::set<std::string>{"holding", "loc", "robot", "traveled"});

  // A body that also moves another object writes another element's cell.
  gcl::Block moves = first.block;
  moves.push_back(assign(loc(wp::hole("other", kObject)), wp::noneConst(kSlotOpt)));
  written.clear();
  CHECK_FALSE(runtime::writesOnlyAtElement(moves, *element, pack.remaining(), written));
  // So does one that updates every object's cell, or one inside a call.
  gcl::Block all = first.block;
  all.push_back(cmd(gcl::ForallUpdate{{wp::Binder{"x", kObject}}, wp::trueTerm(), loc(wp::var("x", kObject)),
                                      wp::noneConst(kSlotOpt)}));
  CHECK_FALSE(runtime::writesOnlyAtElement(all, *element, pack.remaining(), written));
  gcl::Block nested{cmd(gcl::Call{"move", {}, {assign(loc(wp::hole("other", kObject)), wp::noneConst(kSlotOpt))}})};
  CHECK_FALSE(runtime::writesOnlyAtElement(nested, *element, pack.remaining(), written));
  // The element's own cell, and cells of other sorts, are fine.
  gcl::Block own{assign(loc(*element), wp::noneConst(kSlotOpt)), assign(traveled(), n(0))};
  written.clear();
  CHECK(runtime::writesOnlyAtElement(own, *element, pack.remaining(), written));
  CHECK(written == std::set<std::string>{"loc", "traveled"});
}

TEST_CASE("AssertCache: two iterations get the same sites up to the names of their holes") {
  Pack pack;
  const auto& first = pack.segments[0];
  // The second and third packing iterations have the same shape (the first also fixes the set).
  const auto& a = pack.segments[1];
  const auto& b = pack.segments[2];
  REQUIRE(a.holes.size() == b.holes.size());
  auto sitesA = pack.parts.asserts.of(a.block);
  auto sitesB = pack.parts.asserts.of(b.block);  // from the cache, renamed
  runtime::AssertCache fresh;
  auto sitesBFresh = fresh.of(b.block);  // computed anew
  REQUIRE(sitesA.size() == sitesB.size());
  REQUIRE(sitesB.size() == sitesBFresh.size());
  CHECK(sitesA.size() >= 6);
  runtime::Renaming aToB;
  for (std::size_t i = 0; i < a.holes.size(); ++i) aToB.holes[a.holes[i].name] = wp::hole(b.holes[i].name, b.holes[i].sort);
  for (std::size_t i = 0; i < sitesA.size(); ++i) {
    CAPTURE(i);
    CHECK(sitesB[i].term == sitesBFresh[i].term);
    CHECK(runtime::rename(sitesA[i].term, aToB) == sitesB[i].term);
    CHECK(sitesA[i].kind == sitesB[i].kind);
    CHECK(sitesA[i].span == sitesB[i].span);
    CHECK(sitesA[i].origin == sitesB[i].origin);
    // Each site names its own iteration's holes, never the cache's placeholders.
    CHECK(wp::print(sitesB[i].term).find('%') == std::string::npos);
    for (const auto& h : wp::holes(sitesB[i].term))
      CHECK(std::any_of(b.holes.begin(), b.holes.end(), [&](const wp::NameSort& x) { return x.name == h.name; }));
  }
  // The iteration's element first, then findPlace's requirement.
  CHECK(sitesB.front().kind == gcl::AssertKind::Element);
  CHECK(sitesB[1].kind == gcl::AssertKind::Requires);
  CHECK(sitesB[1].origin.find("findPlace") != std::string::npos);
  // Asking again for the same block gives the same answer.
  auto again = pack.parts.asserts.of(first.block);
  auto once = fresh.of(first.block);
  REQUIRE(again.size() == once.size());
  for (std::size_t i = 0; i < again.size(); ++i) CHECK(again[i].term == once[i].term);
}

// A search drops a committed segment's requirements and rebuilds them when it backtracks to it
// (planner.cpp, Node): the rebuilt ones must be the same terms under the same labels, or a
// nogood's or a core's label would name another requirement after the backtrack.
TEST_CASE("Labels::requirementsAgain rebuilds a segment's requirements with the labels they had") {
  Pack pack;
  runtime::Labels labels;
  for (std::size_t k = 0; k < pack.segments.size(); ++k) {
    CAPTURE(k);
    const auto& segment = pack.segments[k];
    labels.nextSegment(k);
    auto sites = pack.parts.asserts.of(segment.block);
    auto first = labels.requirementsOf(sites, segment.where, segment.iteration);
    labels.add(runtime::Label{});  // a label made between, by analysis
    auto again = labels.requirementsAgain(pack.parts.asserts.of(segment.block),
                                          first.empty() ? 0 : first.front().label);
    REQUIRE(again.size() == first.size());
    for (std::size_t i = 0; i < first.size(); ++i) {
      CHECK(again[i].term == first[i].term);
      CHECK(again[i].label == first[i].label);
      CHECK(labels[again[i].label].span == labels[first[i].label].span);
    }
    if (k > 0) CHECK(!first.empty());
  }
}
