#pragma once
// Shared by the unit tests of the planner's parts (test_cursor.cpp, test_block_facts.cpp,
// test_travel.cpp): an outline written in the test (the stdlib is loaded before it, so it needs
// no import) or a shipped one, a world in our syntax, the prepared outline, and the parts of one
// search built as planner.cpp's Search builds them.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "frontend/frontend.h"
#include "runtime/context.h"
#include "runtime/cursor.h"
#include "runtime/planner_setup.h"
#include "runtime/stdlib_model.h"
#include "world/loader.h"

namespace tampc::testing {

struct Prepared {
  frontend::SourceManager sources;
  std::ostringstream err;
  frontend::Diagnostics diags{sources, err};
  frontend::ast::Unit unit;
  std::optional<world::World> world;
  std::optional<runtime::PreparedOutline> prepared;

  // `outline` is the outline's text, or with `fromFile` a path under the source root.
  Prepared(const std::string& outline, const std::string& worldText, std::int64_t maxLength, bool fromFile = false) {
    const std::string root = TAMPC_SOURCE_ROOT;
    if (fromFile) {
      auto loaded = frontend::loadUnit(root + "/" + outline, sources, diags, {{}, root});
      REQUIRE(loaded);
      unit = std::move(*loaded);
    } else {
      auto stdlib = frontend::readSource(root + "/stdlib/tamp.tp", sources, diags);
      REQUIRE(stdlib);
      unit.modules.push_back(frontend::parseModule(*stdlib, sources, diags));
      unit.modules.push_back(frontend::parseModule(sources.add("test.tp", outline), sources, diags));
      frontend::checkUnit(unit, diags);
    }
    frontend::FileId file = sources.add("world.tp", worldText);
    world = world::loadWorld(file, file, sources, diags);
    auto* decl = runtime::findOutline(unit, diags);
    if (decl && world && !diags.hasErrors()) {
      runtime::PlanRequest request;
      // `--max-length` binds the outline's `max_length`, which not every test outline has.
      const auto& params = std::get<frontend::ast::OutlineDecl>(decl->node).params;
      if (std::any_of(params.begin(), params.end(), [](const auto& p) { return p.name == "max_length"; }))
        request.maxLength = maxLength;
      prepared = runtime::prepareOutline(unit, *decl, *world, request, diags);
    }
    diags.flush();
    REQUIRE_MESSAGE(prepared, err.str());
  }
  const runtime::OutlineProgram& program() const { return prepared->program; }
  const runtime::State& initial() const { return prepared->initial; }
  runtime::PlanOutcome plan(const runtime::PlanOptions& options = {}) const {
    return runtime::planIncremental(program(), *prepared->view, initial(), prepared->bindings, options, sources);
  }
};

// The parts of one search, in the order and with the arguments of planner.cpp's Search.
struct Parts {
  smt::Solver solver;
  runtime::QueryBuilder queries;
  runtime::Labels labels;
  runtime::AssertCache asserts;
  runtime::ProgramWalker walker;
  runtime::StdlibModel model;
  runtime::Refuter refuter;
  runtime::SearchContext context;

  explicit Parts(const Prepared& p, std::size_t whileLimit = 10000)
      : solver(smt::SolverOptions{}),
        queries(*p.prepared->view, p.prepared->bindings),
        walker(p.program(), queries, solver, p.sources, whileLimit),
        model(*p.prepared->view),
        refuter(queries, solver, model.invariants(p.program(), p.initial())),
        context{p.program(), p.sources, queries, walker, asserts, labels, refuter} {}
};

// Every segment of the walk from the start on one state (`next` chooses nothing), and how the
// walk ended.
struct Walk {
  std::vector<runtime::Segment> segments;
  std::vector<bool> lastAfter;  // isLast right after each segment
  runtime::Advance::Kind end = runtime::Advance::Kind::End;
  std::string reason;
};

inline Walk walkAll(runtime::ProgramWalker& walker, const runtime::State& state, std::size_t most = 100) {
  Walk out;
  runtime::Cursor cursor = walker.start();
  while (out.segments.size() < most) {
    runtime::Advance next = walker.next(cursor, state);
    if (next.kind != runtime::Advance::Kind::Segment) {
      out.end = next.kind;
      out.reason = next.reason;
      return out;
    }
    out.segments.push_back(std::move(next.segment));
    out.lastAfter.push_back(walker.isLast(cursor));
  }
  FAIL("the walk did not end after ", most, " segments");
  return out;
}

// The actions a block calls, in order ("pickup,place").
inline std::string callsOf(const wp::gcl::Block& block) {
  std::string out;
  for (const auto& c : block)
    if (const auto* call = std::get_if<wp::gcl::Call>(&c.node)) out += (out.empty() ? "" : ",") + call->action;
  return out;
}

// The names of holes, in order ("o#2,slot#3").
inline std::string namesOf(const std::vector<wp::NameSort>& holes) {
  std::string out;
  for (const auto& h : holes) out += (out.empty() ? "" : ",") + h.name;
  return out;
}

}  // namespace tampc::testing
