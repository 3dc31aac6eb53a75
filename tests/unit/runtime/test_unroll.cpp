// buildProgram from the lowered outline alone (runtime/unroll.h): the program's tree has the
// IR's shape, titles and spans, plus what only the runtime adds (the `#remaining` sets, the
// carriers of cut pieces and of the elements of cut loops).
#include <doctest/doctest.h>

#include <sstream>

#include "frontend/frontend.h"
#include "runtime/unroll.h"
#include "wp/lower.h"
#include "wp/print.h"

using namespace tampc;

namespace {

const std::string kRoot = TAMPC_SOURCE_ROOT;

// Line 1 is the first line of the text.
const char* kOutline = R"(outline demo(m: Region) {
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

struct Built {
  frontend::SourceManager sources;
  std::ostringstream messages;
  frontend::Diagnostics diags{sources, messages};
  frontend::ast::Unit unit;
  runtime::OutlineProgram program;

  explicit Built(const std::string& text) {
    auto stdlib = frontend::readSource(kRoot + "/stdlib/tamp.tp", sources, diags);
    REQUIRE(stdlib);
    unit.modules.push_back(frontend::parseModule(*stdlib, sources, diags));
    unit.modules.push_back(frontend::parseModule(sources.add("test.tp", text), sources, diags));
    frontend::checkUnit(unit, diags);
    REQUIRE_MESSAGE(!diags.hasErrors(), messages.str());
    wp::LoweredUnit lowered = wp::lowerUnit(unit, diags);
    REQUIRE_MESSAGE(!diags.hasErrors(), messages.str());
    REQUIRE(lowered.outlines.size() == 1);
    program = runtime::buildProgram(std::move(lowered.outlines.front()));
  }
  unsigned line(frontend::Span span) const { return sources.file(span.file).lineCol(span.begin).line; }
};

bool hasSynthetic(const runtime::OutlineProgram& p, const std::string& name) {
  for (const auto& s : p.synthetic)
    if (s.name == name) return true;
  return false;
}

}  // namespace

TEST_CASE("buildProgram: a foreach cut by a handler, steps after it, a handler's while exists") {
  Built b(kOutline);
  const runtime::OutlineProgram& p = b.program;
  CHECK(p.name == "demo");
  REQUIRE(p.params.size() == 1);
  CHECK(p.params.front().name == "m");
  CHECK(wp::print(p.final) == "forall o: Object. waiting0(o) ==> processed(o)");
  REQUIRE(p.finalParts.size() == 1);
  CHECK(b.line(p.finalParts.front().span) == 2);

  REQUIRE(p.body.size() == 2);
  const auto* loop = std::get_if<runtime::ForeachNode>(&p.body[0].node);
  REQUIRE(loop);
  CHECK(loop->title == "foreach o in Object where waiting0(o)");
  CHECK(b.line(loop->span) == 9);
  CHECK(loop->var == "o");
  CHECK(wp::print(loop->where) == "waiting0(o)");
  CHECK(loop->staticSet);  // waiting0 is a world function
  CHECK(loop->remaining == "#remaining1");
  // `pickup` has a handler, so the body is cut: its element and its holes are carried.
  CHECK(loop->carrier == "#element1");
  REQUIRE(loop->body.size() == 1);
  const auto& iteration = std::get<runtime::StepsNode>(loop->body[0].node);
  CHECK(iteration.index == 0);
  CHECK(iteration.piece == &p.lowered.pieces[0]);
  CHECK(!iteration.inHandler);
  REQUIRE(p.carriers.count(0));
  CHECK(p.carriers.at(0).at("slot") == "#carry0.slot");
  CHECK(hasSynthetic(p, "#remaining1"));
  CHECK(hasSynthetic(p, "#element1"));
  CHECK(hasSynthetic(p, "#carry0.slot"));

  const auto& after = std::get<runtime::StepsNode>(p.body[1].node);
  CHECK(after.index == 1);
  CHECK(after.holes.empty());

  REQUIRE(p.handlers.size() == 1);
  const runtime::HandlerProgram& h = p.handlers.front();
  CHECK(h.when == wp::HandlerWhen::Before);
  CHECK(h.action == "pickup");
  REQUIRE(h.patterns.size() == 2);
  CHECK(h.patterns[0].name == "obj");
  CHECK(h.patterns[1].wildcard);
  REQUIRE(h.body.size() == 1);
  const auto* w = std::get_if<runtime::WhileNode>(&h.body[0].node);
  REQUIRE(w);
  CHECK(w->title == "while exists ?x: Object. blocks(loc(?x), loc(obj))");
  CHECK(b.line(w->span) == 4);
  CHECK(wp::print(w->condition) == "blocks(loc(?x), loc(obj))");
  REQUIRE(w->body.size() == 1);
  const auto& whileBody = std::get<runtime::StepsNode>(w->body[0].node);
  CHECK(whileBody.index == 2);
  CHECK(whileBody.inHandler);
  // Calls inside handlers are never cut, so nothing of the handler is carried.
  CHECK(!p.carriers.count(2));
  std::vector<std::string> holes;
  for (const auto& hole : whileBody.holes) holes.push_back(hole.name);
  CHECK(holes == std::vector<std::string>{"x", "q1", "aside", "q2"});
}

TEST_CASE("buildProgram: an uncut loop body is one segment and carries nothing") {
  Built b(R"(outline plain(m: Region) {
  foreach o in Object where !processed(o) {
    findPlace(?slot, m);
    pickup(o, ?p1);
    place(o, ?slot, ?p2);
  }
})");
  const auto& loop = std::get<runtime::ForeachNode>(b.program.body.at(0).node);
  CHECK(loop.title == "foreach o in Object where !processed(o)");
  CHECK(!loop.staticSet);  // processed is state
  CHECK(loop.carrier.empty());
  CHECK(b.program.carriers.empty());
  CHECK(b.program.final.isTrue());
  CHECK(b.program.finalParts.empty());
}
