// The two kinds of `if` (gcl.h, docs/wp.md): Dijkstra's demonic `if` of teaching programs and the
// solver's angelic choice in outlines, their wp rules, how the lowering realises the choice with
// hidden Bool holes, and `initial(f)` as a constant of the run.
#include <doctest/doctest.h>

#include <sstream>

#include "frontend/frontend.h"
#include "lowered_unit.h"
#include "wp/initial.h"
#include "wp/lower.h"
#include "wp/print.h"
#include "wp/wp.h"

using namespace tampc;
using wp::Kind;
using wp::Term;

namespace {

const wp::Sort kInt{wp::BaseSort::Int, false};

wp::gcl::Guarded branch(Term guard, Term target, Term value) {
  return {guard, {wp::gcl::Command{{}, wp::gcl::Assign{{target}, {value}}}}, {}};
}

Term wpOf(const wp::gcl::Block& body, const Term& post) {
  wp::WpContext ctx;
  return wp::wp(body, post, ctx);
}

// `if x > 0 -> y := 1 [] x < 5 -> y := 2 fi` with the post `y == 2`.
wp::gcl::Block overlapping(bool angelic) {
  Term x = wp::var("x", kInt), y = wp::var("y", kInt);
  wp::gcl::If i;
  i.angelic = angelic;
  i.branches = {branch(wp::compare(Kind::Gt, x, wp::intConst(0)), y, wp::intConst(1)),
                branch(wp::compare(Kind::Lt, x, wp::intConst(5)), y, wp::intConst(2))};
  return {wp::gcl::Command{{}, std::move(i)}};
}

using test::Loaded;
using test::load;

}  // namespace

TEST_CASE("Dijkstra's if needs every enabled branch; the outline's choice needs one") {
  Term post = wp::eq(wp::var("y", kInt), wp::intConst(2));
  // Demonic: some guard holds, and where x > 0 the first branch (y := 1) must establish y == 2,
  // which it cannot; so x <= 0 is required (and then x < 5 holds).
  CHECK(wp::print(wpOf(overlapping(false), post)) == "x < 5 && x <= 0");
  // Angelic: the second branch suffices wherever its guard holds.
  CHECK(wp::print(wpOf(overlapping(true), post)) == "x < 5");
}

TEST_CASE("an outline `if` is lowered with choice holes that select exactly one branch") {
  Loaded l;
  load(l, "tests/golden/plan/if_second_branch.tp");
  REQUIRE(l.unit.outlines.size() == 1);
  const auto& pieces = l.unit.outlines.front().pieces;
  REQUIRE(!pieces.empty());
  const wp::gcl::Block& body = pieces.front().body;
  // pickup(o, ?p1); hole ?if1_1: Bool; if ?if1_1 -> ... [] !?if1_1 -> ... fi
  REQUIRE(body.size() == 3);
  const auto* intro = std::get_if<wp::gcl::HoleIntro>(&body[1].node);
  REQUIRE(intro != nullptr);
  REQUIRE(intro->holes.size() == 1);
  CHECK(intro->holes[0].name == "if1_1");
  CHECK(intro->holes[0].sort.base == wp::BaseSort::Bool);
  const auto* choice = std::get_if<wp::gcl::If>(&body[2].node);
  REQUIRE(choice != nullptr);
  CHECK(choice->angelic);
  REQUIRE(choice->branches.size() == 2);
  // Both source guards are `true`: what is left is the selector, one value of the hole each.
  CHECK(wp::print(choice->branches[0].guard) == "?if1_1");
  CHECK(wp::print(choice->branches[1].guard) == "!?if1_1");
  // wp(if, true) is the disjunction over the branches of guard && wp(branch).
  Term w = wpOf({body[2]}, wp::trueTerm());
  CHECK(w.kind() == Kind::Or);
  CHECK(w.arity() == 2);
}

TEST_CASE("three branches: n-1 holes, selectors that exclude each other") {
  Loaded l;
  load(l, "tests/golden/plan/either_region.tp");
  const auto& outline = l.unit.outlines.front();
  const wp::gcl::If* inner = nullptr;
  std::vector<std::string> holes;
  for (const auto& piece : outline.pieces)
    for (const auto& c : piece.body) {
      if (const auto* h = std::get_if<wp::gcl::HoleIntro>(&c.node))
        for (const auto& ns : h->holes) holes.push_back(ns.name);
      if (const auto* i = std::get_if<wp::gcl::If>(&c.node); i && i->branches.size() == 3) inner = i;
    }
  CHECK(holes == std::vector<std::string>{"if1_1", "if2_1", "if2_2"});
  REQUIRE(inner != nullptr);
  CHECK(wp::print(inner->branches[0].guard).rfind("?if2_1 && ", 0) == 0);
  // The other two guards are `true` in the source: only their selectors are left.
  CHECK(wp::print(inner->branches[1].guard) == "!?if2_1 && ?if2_2");
  CHECK(wp::print(inner->branches[2].guard) == "!?if2_1 && !?if2_2");
}

TEST_CASE("initial(f) is a constant of the run: assignments to f do not reach it") {
  wp::Sort object{wp::BaseSort::Object, false}, slot{wp::BaseSort::Slot, true};
  Term o = wp::var("o", object), s = wp::var("s", slot);
  Term loc = wp::app(wp::SymbolKind::State, "loc", {o}, slot);
  Term initialLoc = wp::app(wp::SymbolKind::State, wp::initialSymbol("loc"), {o}, slot);
  wp::gcl::Block body{wp::gcl::Command{{}, wp::gcl::Assign{{loc}, {s}}}};
  CHECK(wp::print(wpOf(body, wp::eq(loc, initialLoc))) == "s == initial(loc)(o)");
  CHECK(wp::initialOf("initial(loc)") == std::optional<std::string>("loc"));
  CHECK_FALSE(wp::initialOf("loc"));
  CHECK_FALSE(wp::initialOf("initial()"));
}
