// The program cursor (runtime/cursor.h) on small outlines, walked over the initial state with
// nothing chosen: the segments and their order, their positions, hole names that a copied cursor
// repeats, the end of the walk, and the two ways a `while exists` ends (no solution, or the limit).
#include <doctest/doctest.h>

#include <algorithm>

#include "planner_parts_fixture.h"
#include "wp/print.h"

using namespace tampc;
using testing::callsOf;
using testing::namesOf;
using testing::Parts;
using testing::Prepared;
using testing::walkAll;
using Kind = runtime::Advance::Kind;

namespace {

// A line of bases b0 -- b1 -- b2 -- b3 (machine) -- b4 (storage) and three waiting objects.
const char* kWorld = R"(domain line {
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
  slot s3 at b2;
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
  object o2 at s3 size 3 waiting;
}
)";

// Line 3 is the foreach.
const char* kStepsLoopSteps = R"(outline steps_loop_steps(machine: Region, storage: Region) {
  run(storage);
  foreach o in Object where waiting0(o) {
    findPlace(?slot, machine);
    pickup(o, ?p1);
    place(o, ?slot, ?p2);
  }
  run(machine);
}
)";

const char* kHandler = R"(outline with_handler(machine: Region) {
  before pickup(obj, _) { run(machine); }
  foreach o in Object where waiting0(o) {
    findPlace(?slot, machine);
    pickup(o, ?p1);
    place(o, ?slot, ?p2);
  }
}
)";

const char* kWhileNever = R"(outline while_never(machine: Region) {
  while exists ?x: Object. size(?x) > 100 {
    pickup(?x, ?q1);
    place(?x, ?s, ?q2);
  }
  run(machine);
}
)";

const char* kWhileForever = R"(outline while_forever(machine: Region) {
  while exists ?x: Object. size(?x) > 0 {
    run(machine);
  }
}
)";

std::vector<std::string> holeNames(const runtime::Segment& s) {
  std::vector<std::string> out;
  for (const auto& h : s.holes) out.push_back(h.name);
  return out;
}

bool disjoint(const runtime::Segment& a, const runtime::Segment& b) {
  auto x = holeNames(a), y = holeNames(b);
  return std::none_of(x.begin(), x.end(), [&](const std::string& n) { return std::count(y.begin(), y.end(), n) > 0; });
}

}  // namespace

TEST_CASE("cursor: steps, a foreach over three objects, steps: five segments in program order") {
  Prepared p(kStepsLoopSteps, kWorld, 100);
  Parts parts(p);
  auto walk = walkAll(parts.walker, p.initial());
  CHECK(walk.end == Kind::End);
  REQUIRE(walk.segments.size() == 5);
  const auto& s = walk.segments;
  CHECK(callsOf(s[0].block) == "run");
  for (int i = 1; i <= 3; ++i) CHECK(callsOf(s[i].block) == "findPlace,pickup,place");
  CHECK(callsOf(s[4].block) == "run");
  CHECK(std::get<wp::gcl::Call>(s[0].block.front().node).args.front().name() == "storage");

  // The loop's iterations: numbered, inside the loop, named for messages; the steps around not.
  const auto* loop = std::get_if<runtime::ForeachNode>(&p.program().body[1].node);
  REQUIRE(loop);
  CHECK(s[0].loop == nullptr);
  CHECK(s[4].loop == nullptr);
  CHECK_FALSE(s[0].iteration);
  CHECK_FALSE(s[4].iteration);
  for (int i = 1; i <= 3; ++i) {
    CHECK(s[i].loop == loop);
    REQUIRE(s[i].iteration);
    CHECK(*s[i].iteration == static_cast<std::uint64_t>(i));
    CHECK(s[i].where == "iteration " + std::to_string(i) + " of `foreach o in Object where waiting0(o)` (line 3)");
  }
  for (const auto& seg : s) {
    CHECK_FALSE(seg.structural);  // waiting0 is a world function: the set reads no state
    CHECK_FALSE(seg.final);       // appendFinal is the search's, not the walk's
  }

  // Holes: the element hole first (the prologue's), then the body's, renamed per instance.
  CHECK(namesOf(s[0].holes) == "");
  CHECK(namesOf(s[1].holes) == "o#2,slot#3,p1#3,p2#3");
  CHECK(namesOf(s[2].holes) == "o#4,slot#5,p1#5,p2#5");
  CHECK(disjoint(s[1], s[3]));
  // Only the first iteration fixes the loop's set; each starts with its element's choice.
  CHECK(std::holds_alternative<wp::gcl::ForallUpdate>(s[1].block.front().node));
  CHECK(std::holds_alternative<wp::gcl::HoleIntro>(s[2].block.front().node));
  CHECK(s[1].block.size() == s[2].block.size() + 1);

  // isLast exactly after the last segment, then the end.
  CHECK(walk.lastAfter == std::vector<bool>{false, false, false, false, true});
}

TEST_CASE("cursor: positions are distinct per segment and equal across one loop's iterations without them") {
  Prepared p(kStepsLoopSteps, kWorld, 100);
  Parts parts(p);
  auto walk = walkAll(parts.walker, p.initial());
  REQUIRE(walk.segments.size() == 5);
  const auto& s = walk.segments;
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = i + 1; j < s.size(); ++j) {
      CAPTURE(i);
      CAPTURE(j);
      CHECK_FALSE(s[i].position == s[j].position);
    }
  CHECK(s[1].position.withoutIterations() == s[2].position.withoutIterations());
  CHECK(s[1].position.withoutIterations() == s[3].position.withoutIterations());
  CHECK_FALSE(s[1].position.withoutIterations() == s[1].position);  // it did drop something
  CHECK(s[0].position.withoutIterations() == s[0].position);        // nothing to drop outside loops
  CHECK_FALSE(s[0].position.withoutIterations() == s[1].position.withoutIterations());
  CHECK_FALSE(s[4].position.withoutIterations() == s[1].position.withoutIterations());
  CHECK(runtime::PositionHash{}(s[2].position.withoutIterations()) ==
        runtime::PositionHash{}(s[3].position.withoutIterations()));
  CHECK_FALSE(runtime::Position::end() == runtime::Position::final());
  CHECK_FALSE(s[4].position == runtime::Position::end());
}

TEST_CASE("cursor: two loops of pack_process_store have different positions, even without iterations") {
  Prepared p("tests/unit/runtime/pack_process_store_plain.tp", kWorld, 100, true);
  Parts parts(p);
  auto walk = walkAll(parts.walker, p.initial());
  CHECK(walk.end == Kind::End);
  REQUIRE(walk.segments.size() == 7);  // 3 packing, run, 3 storing
  const auto& s = walk.segments;
  CHECK(callsOf(s[3].block) == "run");
  REQUIRE(s[0].loop);
  REQUIRE(s[4].loop);
  CHECK(s[0].loop != s[4].loop);
  CHECK(s[0].loop->remaining != s[4].loop->remaining);
  for (int i : {0, 1, 2})
    for (int j : {4, 5, 6}) CHECK_FALSE(s[i].position.withoutIterations() == s[j].position.withoutIterations());
  CHECK(s[4].position.withoutIterations() == s[6].position.withoutIterations());
  CHECK(walk.lastAfter == std::vector<bool>{false, false, false, false, false, false, true});
}

TEST_CASE("cursor: a copied cursor yields the same segment, and a saved one the same again after going on") {
  Prepared p(kStepsLoopSteps, kWorld, 100);
  Parts parts(p);
  runtime::Cursor cursor = parts.walker.start();
  REQUIRE(parts.walker.next(cursor, p.initial()).kind == Kind::Segment);  // run(storage)
  runtime::Cursor copy = cursor;
  auto a = parts.walker.next(cursor, p.initial());
  auto b = parts.walker.next(copy, p.initial());
  REQUIRE(a.kind == Kind::Segment);
  REQUIRE(b.kind == Kind::Segment);
  CHECK(a.segment.block == b.segment.block);
  CHECK(namesOf(a.segment.holes) == namesOf(b.segment.holes));
  CHECK(a.segment.position == b.segment.position);
  CHECK(a.segment.where == b.segment.where);

  // Back to a saved cursor after two more segments (as the search restores a parent): the same
  // segment and the same hole names, not fresh ones.
  runtime::Cursor saved = cursor;
  auto second = parts.walker.next(cursor, p.initial());
  REQUIRE(second.kind == Kind::Segment);
  REQUIRE(parts.walker.next(cursor, p.initial()).kind == Kind::Segment);
  auto again = parts.walker.next(saved, p.initial());
  REQUIRE(again.kind == Kind::Segment);
  CHECK(again.segment.block == second.segment.block);
  CHECK(namesOf(again.segment.holes) == namesOf(second.segment.holes));
  CHECK(again.segment.position == second.segment.position);
  CHECK_FALSE(namesOf(second.segment.holes) == namesOf(a.segment.holes));
}

TEST_CASE("cursor: after the last segment the walk ends, and keeps ending") {
  Prepared p(kStepsLoopSteps, kWorld, 100);
  Parts parts(p);
  runtime::Cursor cursor = parts.walker.start();
  CHECK_FALSE(parts.walker.isLast(cursor));
  for (int i = 0; i < 5; ++i) {
    CHECK_FALSE(parts.walker.isLast(cursor));
    REQUIRE(parts.walker.next(cursor, p.initial()).kind == Kind::Segment);
  }
  CHECK(parts.walker.isLast(cursor));
  auto end = parts.walker.next(cursor, p.initial());
  CHECK(end.kind == Kind::End);
  CHECK(end.reason.empty());
  CHECK(parts.walker.next(cursor, p.initial()).kind == Kind::End);
}

TEST_CASE("cursor: a `before pickup` handler cuts each iteration into three segments") {
  Prepared p(kHandler, kWorld, 100);
  Parts parts(p);
  auto walk = walkAll(parts.walker, p.initial());
  CHECK(walk.end == Kind::End);
  REQUIRE(walk.segments.size() == 9);
  const auto& s = walk.segments;
  const auto* loop = std::get_if<runtime::ForeachNode>(&p.program().body[0].node);
  REQUIRE(loop);
  REQUIRE_FALSE(loop->carrier.empty());  // the body is cut: the element is carried
  for (int it = 0; it < 3; ++it) {
    CAPTURE(it);
    const auto& choose = s[3 * it];
    const auto& handler = s[3 * it + 1];
    const auto& rest = s[3 * it + 2];
    CHECK(callsOf(choose.block) == "findPlace");
    CHECK(callsOf(handler.block) == "run");
    CHECK(callsOf(rest.block) == "pickup,place");
    for (const auto* seg : {&choose, &handler, &rest}) {
      REQUIRE(seg->iteration);
      CHECK(*seg->iteration == static_cast<std::uint64_t>(it + 1));
      CHECK(seg->loop == loop);
    }
    // The element is chosen in the first segment; the later ones read its carrier.
    CHECK(runtime::iterationElement(choose.block, loop->remaining));
    CHECK_FALSE(runtime::iterationElement(rest.block, loop->remaining));
    const auto& pickup = std::get<wp::gcl::Call>(rest.block.front().node);
    CHECK(pickup.action == "pickup");
    CHECK(wp::print(pickup.args.front()) == loop->carrier);
    // The handler's `run` introduces no hole; the rest only its own paths.
    CHECK(handler.holes.empty());
    REQUIRE(rest.holes.size() == 2);
    CHECK(rest.holes[0].name.rfind("p1#", 0) == 0);
    CHECK(rest.holes[1].name.rfind("p2#", 0) == 0);
  }
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = i + 1; j < s.size(); ++j) CHECK_FALSE(s[i].position == s[j].position);
  CHECK(s[1].position.withoutIterations() == s[4].position.withoutIterations());
  CHECK_FALSE(s[1].position.withoutIterations() == s[2].position.withoutIterations());
  std::vector<bool> last(9, false);
  last.back() = true;
  CHECK(walk.lastAfter == last);
}

TEST_CASE("cursor: a `while exists` with no solution has no iteration, and what follows is structural") {
  Prepared p(kWhileNever, kWorld, 100);
  Parts parts(p);
  auto walk = walkAll(parts.walker, p.initial());
  CHECK(walk.end == Kind::End);
  REQUIRE(walk.segments.size() == 1);
  CHECK(callsOf(walk.segments[0].block) == "run");
  CHECK(walk.segments[0].structural);
  CHECK(walk.lastAfter == std::vector<bool>{true});
}

TEST_CASE("cursor: a `while exists` past its limit is undecided, with the reason") {
  Prepared p(kWhileForever, kWorld, 100);
  Parts parts(p, 2);  // two iterations at most
  runtime::Cursor cursor = parts.walker.start();
  std::vector<runtime::Segment> s;
  for (int i = 0; i < 2; ++i) {
    CHECK_FALSE(parts.walker.isLast(cursor));
    auto next = parts.walker.next(cursor, p.initial());
    REQUIRE(next.kind == Kind::Segment);
    s.push_back(std::move(next.segment));
  }
  CHECK_FALSE(parts.walker.isLast(cursor));  // a while may always go on
  auto undecided = parts.walker.next(cursor, p.initial());
  CHECK(undecided.kind == Kind::Undecided);
  CHECK(undecided.reason == "`while exists ?x: Object. size(?x) > 0` did not end after 2 iterations");
  // Each iteration: its own instance of the loop's hole, asserted by its condition.
  REQUIRE(s[0].holes.size() == 1);
  REQUIRE(s[1].holes.size() == 1);
  CHECK(s[0].holes[0].name.rfind("x#", 0) == 0);
  CHECK(s[0].holes[0].name != s[1].holes[0].name);
  CHECK(s[0].structural);
  CHECK(s[1].structural);
  CHECK(*s[0].iteration == 1);
  CHECK(*s[1].iteration == 2);
  CHECK_FALSE(s[0].position == s[1].position);
  CHECK(s[0].position.withoutIterations() == s[1].position.withoutIterations());
  bool condition = std::any_of(s[0].block.begin(), s[0].block.end(), [](const wp::gcl::Command& c) {
    const auto* a = std::get_if<wp::gcl::Assert>(&c.node);
    return a && a->kind == wp::gcl::AssertKind::LoopCondition;
  });
  CHECK(condition);

  // A higher limit on the same outline: the third iteration comes.
  Parts more(p, 3);
  auto walk = walkAll(more.walker, p.initial());
  CHECK(walk.end == Kind::Undecided);
  CHECK(walk.segments.size() == 3);
}

TEST_CASE("loopElements: the loop's set on the state, in entity order") {
  Prepared p(kStepsLoopSteps, kWorld, 100);
  Parts parts(p);
  const auto& loop = std::get<runtime::ForeachNode>(p.program().body[1].node);
  auto elements = runtime::loopElements(loop, parts.queries, p.initial());
  const auto& objects = parts.queries.view().entities(wp::BaseSort::Object);
  CHECK(elements == objects);
  CHECK(elements.size() == 3);
}
