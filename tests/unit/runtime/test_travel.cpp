// The least travel (runtime/travel.h): exact on a line of bases where it can be computed by hand,
// never more than the shortest plan the search finds on small random worlds, the two answers of
// travelExceeds at and below it, the requirement it gives a segment, and where it gives up.
#include <doctest/doctest.h>

#include "random_worlds.h"

#include <sstream>

#include "planner_parts_fixture.h"
#include "runtime/planner.h"
#include "runtime/travel.h"

using namespace tampc;
using testing::Parts;
using testing::Prepared;
using testing::walkAll;

namespace {

// b0 --1-- b1 --2-- b2 --3-- b3 (machine) --4-- b4 (storage); the robot at b0, o0 on s1 (b1),
// o1 on s2 (b2).
//
// pack_process_store by hand. Packing: o0 first drives 0->1 (1) and 1->3 (5), o1 first 0->2 (3)
// and 2->3 (3); after an iteration (the robot at b3) o0 costs 3->1->3 = 10, o1 3->2->3 = 6.
// The bound: 10 + 6 + min(6 - 10, 6 - 6) = 12, and o0 then o1 drives exactly 6 + 6 = 12 (the other
// order 16). Storing from b3: each object first 0 + 4, later (robot at b4) 4 + 4 = 8: 8 + 8 - 4
// = 12. Every plan drives at least 24, and the best drives 24.
const char* kLine = R"(domain line {
  region surface;
  region machine;
  region storage;
  base b0 in surface;
  base b1 in surface;
  base b2 in surface;
  base b3 in machine;
  base b4 in storage;
  slot s1 at b1;
  slot s2 at b2;
  slot m0 at b3;
  slot m1 at b3;
  slot t0 at b4;
  slot t1 at b4;
  path b0 -- b1 length 1;
  path b1 -- b2 length 2;
  path b2 -- b3 length 3;
  path b3 -- b4 length 4;
}
scene line of line {
  robot at b0;
  object o0 at s1 size 1 waiting;
  object o1 at s2 size 2 waiting;
}
)";

const char* kPack = "tests/unit/runtime/pack_process_store_plain.tp";

// The search on its own (no least-travel bound, so it tests the bound rather than uses it) finds
// a plan of exactly `best` under `max_length` = best, and none under best - 1.
void searchFindsExactly(const std::string& outline, const char* world, std::int64_t best, bool fromFile = false) {
  runtime::PlanOptions options;
  options.boundTravel = false;
  Prepared at(outline, world, best, fromFile), below(outline, world, best - 1, fromFile);
  auto found = at.plan(options);
  REQUIRE(found.kind == runtime::PlanOutcome::Kind::Found);
  CHECK(found.plan.totalLength() == best);
  CHECK(below.plan(options).kind == runtime::PlanOutcome::Kind::NoPlan);
}

smt::Value entity(const Prepared& p, wp::BaseSort sort, const std::string& name) {
  for (const auto& v : p.prepared->view->entities(sort))
    if (p.prepared->view->name(v) == name) return v;
  const std::string missing = "no entity " + name;
  FAIL(missing);
  return {};
}

// A while exists before the loops: the walk after it depends on the state.
const char* kWhileFirst = R"(outline while_first(machine: Region, max_length: Int) {
  require always traveled <= max_length;
  while exists ?x: Object. size(?x) > 100 {
    pickup(?x, ?q1);
    place(?x, ?s, ?q2);
  }
  foreach o in Object where waiting0(o) {
    findPlace(?slot, machine);
    pickup(o, ?p1);
    place(o, ?slot, ?p2);
  }
}
)";

// The same loop without the while exists, and without a bound.
const char* kLoopOnly = R"(outline loop_only(machine: Region, max_length: Int) {
  require always traveled <= max_length;
  foreach o in Object where waiting0(o) {
    findPlace(?slot, machine);
    pickup(o, ?p1);
    place(o, ?slot, ?p2);
  }
}
)";
const char* kNoBound = R"(outline no_bound(machine: Region) {
  foreach o in Object where waiting0(o) {
    findPlace(?slot, machine);
    pickup(o, ?p1);
    place(o, ?slot, ?p2);
  }
}
)";

}  // namespace

TEST_CASE("least travel: exact on a line of bases, per loop and per element") {
  Prepared p(kPack, kLine, 100, true);
  Parts parts(p);
  auto travel = runtime::measureLeastTravel(parts.context, p.initial());
  REQUIRE(travel);
  CHECK(travel->bound.symbol == "traveled");
  REQUIRE(travel->bound.bounds.size() == 1);
  CHECK(travel->total == 24);

  REQUIRE(travel->loops.size() == 2);
  const auto* packing = std::get_if<runtime::ForeachNode>(&p.program().body[0].node);
  const auto* storing = std::get_if<runtime::ForeachNode>(&p.program().body[2].node);
  REQUIRE(packing);
  REQUIRE(storing);
  REQUIRE(travel->loops.count(packing));
  REQUIRE(travel->loops.count(storing));
  smt::Value o0 = entity(p, wp::BaseSort::Object, "o0"), o1 = entity(p, wp::BaseSort::Object, "o1");
  using Costs = std::vector<std::pair<smt::Value, std::int64_t>>;
  CHECK(travel->loops.at(packing).later == Costs{{o0, 10}, {o1, 6}});
  CHECK(travel->loops.at(packing).after == 12);
  CHECK(travel->loops.at(storing).later == Costs{{o0, 8}, {o1, 8}});
  CHECK(travel->loops.at(storing).after == 0);
  // The one straight segment, `run(machine)`: the storing is still to come.
  auto walk = walkAll(parts.walker, p.initial());
  REQUIRE(walk.segments.size() == 5);
  REQUIRE(travel->afterSegment.size() == 1);
  REQUIRE(travel->afterSegment.count(walk.segments[2].position));
  CHECK(travel->afterSegment.at(walk.segments[2].position) == 12);

  // The best plan drives exactly the bound.
  searchFindsExactly(kPack, kLine, 24, true);
}

// kLine with a slot at b0, a third slot in the machine and the storage, and o2 held at the start:
// the shipped outline's put-down `place(?held, ?spot, ?p0) where ?held == holding` writes
// `loc(?held)`, a cell a hole picks. Only o2 can be it, so o0 and o1 stay where they are and o2
// may lie on any free, clear slot (s0 for nothing, the machine for 6, the storage for 10; the
// bound takes the least of each part apart). Packing: o0 later 3->1->3 = 10, o1 6, o2 0 (it may
// already lie in the machine); the first from b0 is o0 at 1 + 5, 4 less: 12. Storing, 3 objects:
// 8 each, the first 4 less: 20. Bound 32; the best plan drives 42 (o2 to s0, then o2 first:
// 6 + 10 + 6; or o2 straight into the machine: 6 + 10 + 6). Taking every `loc` cell as unknown
// instead, as before, gave every packing iteration 0.
const char* kLineHeld = R"(domain line {
  region surface;
  region machine;
  region storage;
  base b0 in surface;
  base b1 in surface;
  base b2 in surface;
  base b3 in machine;
  base b4 in storage;
  slot s0 at b0;
  slot s1 at b1;
  slot s2 at b2;
  slot m0 at b3;
  slot m1 at b3;
  slot m2 at b3;
  slot t0 at b4;
  slot t1 at b4;
  slot t2 at b4;
  path b0 -- b1 length 1;
  path b1 -- b2 length 2;
  path b2 -- b3 length 3;
  path b3 -- b4 length 4;
}
scene line of line {
  robot at b0;
  object o0 at s1 size 1 waiting;
  object o1 at s2 size 2 waiting;
  object o2 held size 3 waiting;
}
)";

TEST_CASE("least travel: a held object's put-down writes only its own cell") {
  const char* shipped = "outlines/pack_process_store.tp";
  Prepared p(shipped, kLineHeld, 100, true);
  Parts parts(p);
  auto travel = runtime::measureLeastTravel(parts.context, p.initial());
  REQUIRE(travel);
  CHECK(travel->total == 32);
  const auto* packing = std::get_if<runtime::ForeachNode>(&p.program().body[1].node);
  REQUIRE(packing);
  REQUIRE(travel->loops.count(packing));
  smt::Value o0 = entity(p, wp::BaseSort::Object, "o0"), o1 = entity(p, wp::BaseSort::Object, "o1"),
             o2 = entity(p, wp::BaseSort::Object, "o2");
  using Costs = std::vector<std::pair<smt::Value, std::int64_t>>;
  CHECK(travel->loops.at(packing).later == Costs{{o0, 10}, {o1, 6}, {o2, 0}});
  CHECK(travel->loops.at(packing).firstExtra == -4);

  // Sound: the search on its own (no bound) finds 42 and nothing under it.
  searchFindsExactly(shipped, kLineHeld, 42, true);
}

// Storing with an action of the outline's own that puts an object down without `free`: both
// objects may end on the one slot of the near storage base b1, so the assignment to bases must
// not apply (its question whether iterations end apart says no). o0 and o1 on b0: heap o0 on
// t0 (0 + 1), fetch o1 (1) and heap it on t0 too (1): 3. Were no two on one slot, the second
// would have to go on to b2 (5 more), and a bound of 3 would be "no plan".
const char* kHeaping = R"(action heap(o: Object, s: Slot, out ?p: Path)
  requires holding == o && clear(s)
  requires ?p == route(robot, base(s))
{
  traveled := traveled + length(?p);
  robot := base(s);
  holding := none;
  loc(o) := s;
}
outline heaping(storage: Region, max_length: Int) {
  require always traveled <= max_length;
  foreach o in Object where waiting0(o) {
    pickup(o, ?p1);
    heap(o, ?slot, ?p2) where in(?slot, storage);
  }
}
)";
const char* kNearFull = R"(domain near_full {
  region surface;
  region storage;
  base b0 in surface;
  base b1 in storage;
  base b2 in storage;
  slot s0 at b0;
  slot s1 at b0;
  slot t0 at b1;
  slot u0 at b2;
  slot u1 at b2;
  path b0 -- b1 length 1;
  path b1 -- b2 length 5;
}
scene near_full of near_full {
  robot at b0;
  object o0 at s0 size 1 waiting;
  object o1 at s1 size 1 waiting;
}
)";

TEST_CASE("least travel: no assignment to bases where two objects may end on one slot") {
  Prepared p(kHeaping, kNearFull, 3);
  REQUIRE(p.prepared);
  Parts parts(p);
  auto travel = runtime::measureLeastTravel(parts.context, p.initial());
  REQUIRE(travel);
  CHECK(travel->total == 3);
  for (const auto& [loop, costs] : travel->loops) CHECK(costs.ends.empty());
  CHECK_FALSE(runtime::travelExceeds(parts.context, *travel, p.initial()));
  auto outcome = p.plan();
  REQUIRE(outcome.kind == runtime::PlanOutcome::Kind::Found);
  CHECK(outcome.plan.totalLength() == 3);
}

// The same storing with the stdlib's `findPlace` and `place`: no two objects on one slot, so one
// object goes to b2. As later iterations, an object costs 2 ending on t0 (b1 -> b0 -> b1) and 7
// on b2 (b1 -> b0 -> b2): the assignment is 9. The first goes from b0 to t0 for 1, so the
// others cost at least 9 - 2: bound 8 (each element's own least gave 1 + 2 = 3), and the best
// plan drives 8 (o0 on t0, then o1 to b2).
const char* kPlacing = R"(outline placing(storage: Region, max_length: Int) {
  require always traveled <= max_length;
  foreach o in Object where waiting0(o) {
    findPlace(?slot, storage);
    pickup(o, ?p1);
    place(o, ?slot, ?p2);
  }
}
)";

TEST_CASE("least travel: the assignment to bases when the near base has one slot for two objects") {
  Prepared p(kPlacing, kNearFull, 100);
  REQUIRE(p.prepared);
  Parts parts(p);
  auto travel = runtime::measureLeastTravel(parts.context, p.initial());
  REQUIRE(travel);
  CHECK(travel->total == 8);
  REQUIRE(travel->loops.size() == 1);
  const auto& costs = travel->loops.begin()->second;
  REQUIRE(costs.ends.size() == 2);
  CHECK(costs.endsLeast == 2 + 7);
  std::string terms = runtime::travelTerms(parts.context, *travel, 0);
  CHECK(terms.find("by its element and the base it ends at, with no two on one slot (1 slot at b1, 2 at b2)") !=
        std::string::npos);
  searchFindsExactly(kPlacing, kNearFull, 8);
}

TEST_CASE("travelExceeds: no plan below the least travel, nothing at it") {
  for (std::int64_t max : {23, 24, 25, 5}) {
    CAPTURE(max);
    Prepared p(kPack, kLine, max, true);
    Parts parts(p);
    auto travel = runtime::measureLeastTravel(parts.context, p.initial());
    REQUIRE(travel);
    CHECK(travel->total == 24);  // the bound does not depend on max_length
    auto exceeds = runtime::travelExceeds(parts.context, *travel, p.initial());
    if (max >= 24) {
      CHECK_FALSE(exceeds);
      continue;
    }
    REQUIRE(exceeds);
    CHECK(exceeds->kind == runtime::NoPlan::Kind::Unsat);
    CHECK(exceeds->outline == "pack_process_store");
    CHECK(exceeds->requirement == "traveled <= max_length");
    CHECK(exceeds->reason ==
          "`require always` `traveled <= max_length` cannot hold: every plan ends with `traveled` at least 24: "
          "12 in the 2 iterations of `foreach o in Object where waiting0(o)` (line 13), each at least 6 to 10 by its "
          "element, the first 4 less; 12 in the 2 iterations of `foreach o in Object where waiting0(o)` (line 19), "
          "each at least 8, the first 4 less");
    // The terms named add up to the bound: 10 + 6 - 4 and 8 + 8 - 4.
    std::int64_t sum = 0;
    for (const auto& part : travel->parts) sum += part.least;
    CHECK(sum == travel->total);
  }
}

TEST_CASE("travelRequirements: after `run`, the storing's 12 must still fit") {
  Prepared p(kPack, kLine, 30, true);
  Parts parts(p);
  auto travel = runtime::measureLeastTravel(parts.context, p.initial());
  REQUIRE(travel);
  auto walk = walkAll(parts.walker, p.initial());
  REQUIRE(walk.segments.size() == 5);
  auto reqs = runtime::travelRequirements(parts.context, *travel, walk.segments[2]);
  REQUIRE(reqs.size() == 1);
  const std::size_t traveled = *p.initial().symbolId("traveled");
  runtime::State at = p.initial();
  at.write(traveled, {}, smt::Value::integer(18));
  CHECK(runtime::holdsOn(reqs[0].term, *p.prepared->view, at, p.prepared->bindings));  // 18 + 12 <= 30
  at.write(traveled, {}, smt::Value::integer(19));
  CHECK_FALSE(runtime::holdsOn(reqs[0].term, *p.prepared->view, at, p.prepared->bindings));
  CHECK(parts.labels[reqs[0].label].span == travel->bound.bounds.front().second);

  // In the packing loop: each remaining object's later cost, and the 12 after the loop.
  auto inLoop = runtime::travelRequirements(parts.context, *travel, walk.segments[0]);
  CHECK(inLoop.size() == 1);
}

TEST_CASE("least travel gives up: a `while exists`, or no bound on an Int") {
  {
    Prepared p(kWhileFirst, kLine, 100);
    Parts parts(p);
    CHECK_FALSE(runtime::measureLeastTravel(parts.context, p.initial()));
  }
  {
    Prepared p(kNoBound, kLine, 100);
    Parts parts(p);
    CHECK_FALSE(runtime::measureLeastTravel(parts.context, p.initial()));
  }
  {  // the control: the same loop alone is measured (one loop: 12)
    Prepared p(kLoopOnly, kLine, 100);
    Parts parts(p);
    auto travel = runtime::measureLeastTravel(parts.context, p.initial());
    REQUIRE(travel);
    CHECK(travel->total == 12);
  }
}

using testing::BruteForce;
using testing::generate;
using testing::Outline;
using testing::RandomWorld;
using testing::Rng;

namespace {

// The bound must not exceed the brute force's least travel (random_worlds.h, independent of the
// planner), and at a max_length that admits that plan it must not say "no plan". With
// thesis.tp, whose size rule picks the first element of the packing, the first iteration is
// measured under it (travel.cpp, firstGrowth).
void boundNeverAboveOptimum(Outline outline, const std::string& path, std::uint64_t seed, int& compared, int& tight,
                            int& matched, testing::ObjectCount count = {}, int worlds = 80) {
  constexpr std::int64_t kFar = 1000000;
  Rng rng(seed);
  for (int i = 0; i < worlds; ++i) {
    RandomWorld w = generate(rng, count);
    w.maxLength = kFar;
    auto least = BruteForce(w, outline).leastTravel();
    if (!least) continue;
    CAPTURE(i);
    CAPTURE(w.text);
    CAPTURE(*least);
    // thesis.tp's bound is strict: the least plan fits under least + 1.
    Prepared p(path, w.text, outline == Outline::Thesis ? *least + 1 : *least, true);
    Parts parts(p);
    auto travel = runtime::measureLeastTravel(parts.context, p.initial());
    if (!travel) continue;
    ++compared;
    for (const auto& [loop, costs] : travel->loops) matched += !costs.ends.empty();
    CHECK(travel->total >= 0);
    CHECK(travel->total <= *least);
    CHECK_FALSE(runtime::travelExceeds(parts.context, *travel, p.initial()));
    tight += travel->total == *least;
  }
}

}  // namespace

TEST_CASE("least travel on random worlds: never more than the shortest plan the brute force finds") {
  // With this seed 21 of the 80 worlds have a plan and are measured, with every outline; the
  // bound equals the shortest plan on 18 (pack_process_store without its put-down), 19 (the
  // shipped one) and 17 (thesis.tp; 16 before the first iteration was measured under the size
  // rule) of them.
  int compared = 0, tight = 0, matched = 0;
  boundNeverAboveOptimum(Outline::PackProcessStore, kPack, 20261219, compared, tight, matched);
  CAPTURE(tight);
  CHECK(compared >= 20);
  CHECK(tight >= compared / 2);
  // The shipped outline begins with the put-down of a held object (a cell a hole picks).
  compared = tight = 0;
  boundNeverAboveOptimum(Outline::PackProcessStore, "outlines/pack_process_store.tp", 20261219, compared, tight,
                         matched);
  CAPTURE(tight);
  CHECK(compared >= 20);
  CHECK(tight >= compared / 2);
  compared = tight = 0;
  boundNeverAboveOptimum(Outline::Thesis, "outlines/thesis.tp", 20261219, compared, tight, matched);
  CAPTURE(tight);
  CHECK(compared >= 20);
  CHECK(tight >= 17);
}

TEST_CASE("least travel on random split worlds: the assignment to bases, never more than the shortest plan") {
  // Two machine and two storage bases of one or two slots each: a loop's nearest base often
  // cannot take every object, and the assignment of elements to bases (matchedLeast) raises the
  // bound. It must stay at or below the brute force's shortest plan.
  for (auto [outline, path] : {std::pair{Outline::PackProcessStore, "outlines/pack_process_store.tp"},
                               std::pair{Outline::Thesis, "outlines/thesis.tp"}}) {
    int compared = 0, tight = 0, matched = 0;
    boundNeverAboveOptimum(outline, path, 20261230, compared, tight, matched, {2, 3, true}, testing::scaledCount(60));
    MESSAGE(std::string(path) << ": " << compared << " measured, " << tight << " tight, " << matched << " loops by assignment");
    CHECK(compared >= testing::scaledCount(60) / 3);
    CHECK(matched >= compared / 4);
  }
}
