// The planner's support check (src/runtime/supported.h). The kinds a checked outline can reach
// from the command line have fail_* goldens (E0506, E0507); the two the frontend already rules
// out (E0508 a `do` loop, E0509 state without a table) are produced here, by giving a prepared
// program such commands by hand, as a drift between lowering and state setup would.
#include <doctest/doctest.h>

#include <sstream>

#include "frontend/frontend.h"
#include "runtime/planner_setup.h"
#include "runtime/supported.h"
#include "world/loader.h"

using namespace tampc;

namespace {

struct Prepared {
  frontend::SourceManager sources;
  std::ostringstream err;
  frontend::Diagnostics diags{sources, err};
  std::optional<frontend::ast::Unit> unit;
  std::optional<world::World> world;
  frontend::ast::Decl* decl = nullptr;
  std::optional<runtime::PreparedOutline> prepared;

  Prepared() {
    std::string root = TAMPC_SOURCE_ROOT;
    unit = frontend::loadUnit(root + "/outlines/pack_process_store.tp", sources, diags, {{}, root});
    REQUIRE(unit);
    world = world::loadWorld(world::WorldFiles{root + "/examples/thesis/Domen_SAT_primer_iz_rada.txt",
                                               root + "/examples/thesis/Scena_SAT_primer_iz_rada.txt"},
                             sources, diags);
    REQUIRE(world);
    decl = runtime::findOutline(*unit, diags);
    REQUIRE(decl);
    runtime::PlanRequest request;
    request.maxLength = 300;
    prepared = runtime::prepareOutline(*unit, *decl, *world, request, diags);
    REQUIRE(prepared);
  }
};

}  // namespace

TEST_CASE("a shipped outline passes the support check") {
  Prepared p;
  CHECK(runtime::checkSupported(p.prepared->program, p.prepared->initial, p.diags));
  CHECK(p.err.str().empty());
}

TEST_CASE("a `do` loop and a state without a table are refused with their own codes") {
  Prepared p;
  auto& body = p.prepared->program.lowered.pieces.front().body;
  REQUIRE(!body.empty());
  frontend::Span span = body.front().span;
  wp::gcl::Do loop;
  loop.invariant = wp::trueTerm();
  body.push_back({span, loop});
  wp::Term ghost = wp::stateVar("ghost", wp::intSort());
  body.push_back({span, wp::gcl::Assign{{ghost}, {wp::intConst(1)}}});
  body.push_back({span, wp::gcl::Assert{wp::gcl::AssertKind::Requires, wp::compare(wp::Kind::Lt, ghost, wp::intConst(2)), "test"}});

  CHECK(!runtime::checkSupported(p.prepared->program, p.prepared->initial, p.diags));
  p.diags.flush();
  std::string text = p.err.str();
  CHECK(text.find("a `do` loop cannot run in an outline [E0508]") != std::string::npos);
  CHECK_MESSAGE(text.find("state `ghost` has no value in the planner's state [E0509]") != std::string::npos, text);
  // The assignment and the read share a place: one mistake, one message.
  std::size_t first = text.find("[E0509]");
  CHECK(text.find("[E0509]", first + 1) == std::string::npos);
}
