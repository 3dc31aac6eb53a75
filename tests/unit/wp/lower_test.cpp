// Lowering checked sources to guarded commands, and the obligations and wps that come out.
#include <doctest/doctest.h>

#include <sstream>

#include "frontend/frontend.h"
#include "lowered_unit.h"
#include "wp/lower.h"
#include "wp/print.h"

using namespace tampc;

namespace {

using test::Loaded;
using test::load;

wp::Term wpOf(const wp::gcl::Block& body, const wp::Term& post) {
  wp::WpContext ctx;
  return wp::wp(body, post, ctx);
}

}  // namespace

TEST_CASE("Euclid lowers to the thesis's obligations") {
  Loaded l;
  load(l, "outlines/teaching/gcd.tp");
  REQUIRE(l.unit.programs.size() == 1);
  CHECK(l.unit.axioms.size() == 3);
  auto obligations = wp::programObligations(l.unit.programs.front().spec, false);
  std::vector<std::string> names;
  for (const auto& o : obligations) names.push_back(o.name);
  CHECK(names == std::vector<std::string>{"init", "loop1.exit", "loop1.preserve.guards", "loop1.preserve.1",
                                          "loop1.preserve.2", "loop1.bound", "loop1.decrease"});
  // (2.55): after substituting x = X, y = Y the invariant reduces to what Q gives.
  CHECK(wp::print(obligations.front().formula) == "X > 0 && Y > 0 && X != Y ==> 0 < X && 0 < Y");
  for (const auto& o : obligations) CHECK(o.span.valid());
}

TEST_CASE("inlined predicates rename binders that would capture an argument") {
  Loaded l;
  load(l, "stdlib/tamp.tp");
  const wp::LoweredAction* pickup = nullptr;
  for (const auto& a : l.unit.actions)
    if (a.name == "pickup") pickup = &a;
  REQUIRE(pickup != nullptr);
  CHECK(pickup->signature == "pickup(o: Object, out ?p: Path)");
  wp::Term w = wpOf(pickup->body, wp::trueTerm());
  // clear(loc(o)) is `forall o: Object. !blocks(loc(o), s)` with s := loc(o): the binder must move.
  CHECK(wp::print(w).find("forall o1: Object. !blocks(loc(o1), loc(o))") != std::string::npos);
  auto hs = wp::holes(w);
  REQUIRE(hs.size() == 1);
  CHECK(hs.front().name == "p");
  // The effects come after the requires, so the wp of `true` is just the requires.
  CHECK(wp::freeVars(w).size() == 1);
}

TEST_CASE("a call's effects update the state its later requires read") {
  Loaded l;
  load(l, "outlines/pack_process_store.tp");
  REQUIRE(l.unit.outlines.size() == 1);
  const auto& pieces = l.unit.outlines.front().pieces;
  REQUIRE(pieces.size() >= 4);
  // The put-down `if` first (steps before the loop), then the first loop's body.
  CHECK(pieces.front().title.rfind("steps from line", 0) == 0);
  const auto& loop = pieces[1];
  CHECK(loop.title.rfind("loop 1", 0) == 0);
  CHECK(pieces.back().title == "at the end");
  wp::Term body = wpOf(loop.body, loop.post);
  std::string text = wp::print(body);
  // place's `free(s)` sees loc after pickup's `loc(o) := none`.
  CHECK(text.find("ite(o1 == o, none, loc(o1)) != ?slot") != std::string::npos);
  std::vector<std::string> holeNames;
  for (const auto& h : wp::holes(body)) holeNames.push_back(h.name);
  CHECK(holeNames == std::vector<std::string>{"slot", "p1", "p2"});
}
