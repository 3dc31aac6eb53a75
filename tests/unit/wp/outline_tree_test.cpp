// The statement tree lowering hands over with an outline's pieces (wp/outline.h): its shape, the
// one title per loop, spans, handlers and `require final`, and the pieces the tree names.
#include <doctest/doctest.h>

#include <sstream>

#include "frontend/frontend.h"
#include "wp/lower.h"
#include "wp/print.h"

using namespace tampc;

namespace {

const std::string kRoot = TAMPC_SOURCE_ROOT;

// The stdlib and one checked module of source text, lowered.
struct Lowered {
  frontend::SourceManager sources;
  std::ostringstream messages;
  frontend::Diagnostics diags{sources, messages};
  frontend::ast::Unit unit;
  wp::LoweredUnit lowered;

  explicit Lowered(const std::string& text) {
    auto stdlib = frontend::readSource(kRoot + "/stdlib/tamp.tp", sources, diags);
    REQUIRE(stdlib);
    unit.modules.push_back(frontend::parseModule(*stdlib, sources, diags));
    unit.modules.push_back(frontend::parseModule(sources.add("test.tp", text), sources, diags));
    frontend::checkUnit(unit, diags);
    REQUIRE_MESSAGE(!diags.hasErrors(), messages.str());
    lowered = wp::lowerUnit(unit, diags);
    REQUIRE_MESSAGE(!diags.hasErrors(), messages.str());
    REQUIRE(lowered.outlines.size() == 1);
  }
  const wp::LoweredOutline& outline() const { return lowered.outlines.front(); }
  unsigned line(frontend::Span span) const { return sources.file(span.file).lineCol(span.begin).line; }
};

// Line 1 is the first line of the text.
const char* kOutline = R"(outline demo(m: Region, s: Region) {
  require final forall o: Object. waiting0(o) ==> processed(o);
  before pickup(obj, _) {
    while exists ?x: Object. blocks(loc(?x), loc(obj)) {
      pickup(?x, ?q1);
      place(?x, ?aside, ?q2) where !in(?aside, m);
    }
  }
  foreach o in Object where waiting0(o) {
    findPlace(?slot, m);
    pickup(o, ?p1);
    place(o, ?slot, ?p2);
  }
  run(m);
}
)";

}  // namespace

TEST_CASE("an outline's tree: a foreach, steps after it, a handler with a while exists") {
  Lowered l(kOutline);
  const wp::LoweredOutline& o = l.outline();

  REQUIRE(o.params.size() == 2);
  CHECK(o.params[0].name == "m");
  CHECK(wp::printSort(o.params[0].sort) == "Region");
  CHECK((o.params[1].name == "s" && !o.params[1].isOut && !o.params[1].isHole));

  CHECK(wp::print(o.final) == "forall o: Object. waiting0(o) ==> processed(o)");
  REQUIRE(o.finalParts.size() == 1);
  CHECK(l.line(o.finalParts.front().span) == 2);

  // The body: the loop, then the steps after it, which carry `require final`.
  REQUIRE(o.body.size() == 2);
  const auto* loop = std::get_if<wp::OutlineForeach>(&o.body[0].node);
  REQUIRE(loop);
  CHECK(loop->var == "o");
  CHECK(wp::printSort(loop->sort) == "Object");
  CHECK(wp::print(loop->where) == "waiting0(o)");
  CHECK(loop->title == "foreach o in Object where waiting0(o)");
  CHECK(l.line(loop->span) == 9);
  REQUIRE(loop->body.size() == 1);
  const auto* iteration = std::get_if<wp::OutlineSteps>(&loop->body[0].node);
  REQUIRE(iteration);
  const auto* after = std::get_if<wp::OutlineSteps>(&o.body[1].node);
  REQUIRE(after);

  REQUIRE(o.handlers.size() == 1);
  const wp::OutlineHandler& h = o.handlers.front();
  CHECK(h.when == wp::HandlerWhen::Before);
  CHECK(h.action == "pickup");
  REQUIRE(h.patterns.size() == 2);
  CHECK((h.patterns[0].name == "obj" && !h.patterns[0].wildcard && !h.patterns[0].isHole));
  CHECK(h.patterns[1].wildcard);
  REQUIRE(h.body.size() == 1);
  const auto* w = std::get_if<wp::OutlineWhile>(&h.body[0].node);
  REQUIRE(w);
  CHECK(w->title == "while exists ?x: Object. blocks(loc(?x), loc(obj))");
  CHECK(wp::print(w->condition) == "blocks(loc(?x), loc(obj))");
  REQUIRE(w->holes.size() == 1);
  CHECK(w->holes.front().name == "x");
  CHECK(l.line(w->span) == 4);
  REQUIRE(w->body.size() == 1);
  const auto* whileBody = std::get_if<wp::OutlineSteps>(&w->body[0].node);
  REQUIRE(whileBody);

  // The tree names every piece once, in the order `tampc wp` numbers them; the report's titles
  // are the loops' titles after their number and line.
  REQUIRE(o.pieces.size() == 3);
  CHECK(iteration->piece == 0);
  CHECK(after->piece == 1);
  CHECK(whileBody->piece == 2);
  CHECK(o.pieces[0].title == "loop 1 (line 9): " + loop->title);
  CHECK(o.pieces[1].title == "steps from line 14");
  CHECK(wp::print(o.pieces[1].post) == wp::print(o.final));
  CHECK(o.pieces[2].title == "before pickup(obj, _), loop 1 (line 4): " + w->title);
  // A `while exists` iteration starts with its holes and its condition.
  const auto& start = o.pieces[2].body;
  REQUIRE(start.size() >= 2);
  CHECK(std::holds_alternative<wp::gcl::HoleIntro>(start[0].node));
  const auto* condition = std::get_if<wp::gcl::Assert>(&start[1].node);
  REQUIRE(condition);
  CHECK(condition->kind == wp::gcl::AssertKind::LoopCondition);
}

TEST_CASE("an outline ending with a loop: `at the end` is a piece for the report, not in the tree") {
  Lowered l(R"(outline tail(m: Region) {
  require final forall o: Object. processed(o);
  foreach o in Object {
    while exists ?x: Object. blocks(loc(?x), loc(o)) { }
  }
})");
  const wp::LoweredOutline& o = l.outline();
  REQUIRE(o.pieces.size() == 2);
  CHECK(o.pieces[0].title ==
        "loop 1 (line 3): foreach o in Object, loop 2 (line 4): while exists ?x: Object. blocks(loc(?x), loc(o))");
  CHECK(o.pieces[1].title == "at the end");
  REQUIRE(o.body.size() == 1);
  const auto& loop = std::get<wp::OutlineForeach>(o.body[0].node);
  CHECK(loop.title == "foreach o in Object");
  CHECK(loop.where.isTrue());
  REQUIRE(loop.body.size() == 1);
  const auto& inner = std::get<wp::OutlineWhile>(loop.body[0].node);
  // An empty `while exists` body still has its first piece: the holes and the condition.
  REQUIRE(inner.body.size() == 1);
  CHECK(std::get<wp::OutlineSteps>(inner.body[0].node).piece == 0);
}
