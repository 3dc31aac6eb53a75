// Lowering of `assert`, intermediate assertions and procedure calls (lower.h), and the names and
// order of the obligations they make (obligations.h); Z3 decides them in
// tests/unit/smt/wp_contracts_test.cpp.
#include <doctest/doctest.h>

#include <sstream>
#include <string>
#include <vector>

#include "frontend/frontend.h"
#include "lowered_unit.h"
#include "wp/lower.h"
#include "wp/obligations.h"
#include "wp/print.h"

using namespace tampc;

namespace {

using test::Loaded;
using test::load;

std::vector<std::string> names(const std::vector<wp::Obligation>& obligations) {
  std::vector<std::string> out;
  for (const auto& o : obligations) out.push_back(o.name);
  return out;
}

}  // namespace

TEST_CASE("assert lowers to a checked assert named in source order; {P} to a cut") {
  Loaded l;
  load(l, "outlines/teaching/assert_square.tp");
  const auto& body = l.unit.programs.front().spec.body;
  std::vector<std::string> asserts;
  for (const auto& c : body)
    if (const auto* a = std::get_if<wp::gcl::Assert>(&c.node)) {
      CHECK(a->kind == wp::gcl::AssertKind::Check);
      asserts.push_back(a->obligation + ": " + wp::print(a->condition));
    }
  CHECK(asserts == std::vector<std::string>{"assert1: a >= 0", "assert2: y >= a"});
  CHECK(names(wp::programObligations(l.unit.programs.front().spec, false)) ==
        std::vector<std::string>{"post", "assert1", "assert2"});

  Loaded annotated;
  load(annotated, "outlines/teaching/annotated.tp");
  std::vector<std::string> cuts;
  for (const auto& c : annotated.unit.programs.front().spec.body)
    if (const auto* cut = std::get_if<wp::gcl::Cut>(&c.node)) cuts.push_back(cut->name);
  CHECK(cuts == std::vector<std::string>{"assertion1", "assertion2"});
  auto obligations = wp::programObligations(annotated.unit.programs.front().spec, false);
  CHECK(names(obligations) == std::vector<std::string>{"init", "assertion1", "assertion2"});
  CHECK(obligations.front().description == "the precondition establishes the first intermediate assertion");
  // assertion2's claim is its P ==> wp(z := a*b, R): the wp before the rest, printed.
  CHECK(wp::print(obligations.back().formula) ==
        "a == x && a > 0 && b == y + 1 && b > 1 ==> a*b == x*y + x && a*b > x");
}

TEST_CASE("a procedure call lowers to the precondition at the arguments, then a havoc by the ensures") {
  Loaded l;
  load(l, "outlines/teaching/divide_proc.tp");
  REQUIRE(l.unit.programs.size() == 2);
  const auto& divide = l.unit.programs[0];
  CHECK(divide.procedure);
  CHECK(divide.name == "divide");
  CHECK(divide.signature == "divide(X: Int, D: Int) returns (q: Int, r: Int)");
  CHECK(names(wp::programObligations(divide.spec, false)) ==
        std::vector<std::string>{"init", "loop1.exit", "loop1.preserve", "loop1.bound", "loop1.decrease"});
  const auto& body = l.unit.programs[1].spec.body;
  REQUIRE(body.size() == 2);
  const auto* pre = std::get_if<wp::gcl::Assert>(&body[0].node);
  REQUIRE(pre != nullptr);
  CHECK(pre->obligation == "call1");
  CHECK(wp::print(pre->condition) == "s >= 0 && 60 > 0");
  const auto* havoc = std::get_if<wp::gcl::Havoc>(&body[1].node);
  REQUIRE(havoc != nullptr);
  CHECK(havoc->procedure == "divide");
  REQUIRE(havoc->targets.size() == 2);
  CHECK(wp::print(havoc->targets[0]) == "m");
  CHECK(wp::print(havoc->targets[1]) == "sec");
  // The results are placeholders named after them, which no name of the caller's takes.
  REQUIRE(havoc->results.size() == 2);
  CHECK(wp::print(havoc->post) ==
        "s == " + havoc->results[0].name + "*60 + " + havoc->results[1].name + " && 0 <= " + havoc->results[1].name +
            " && " + havoc->results[1].name + " < 60");
  CHECK(wp::print(body[1]) == "m, sec := divide(s, 60)");
}

TEST_CASE("a result placeholder avoids the names of the caller and of the procedure") {
  Loaded l;
  load(l, "tests/golden/wp/procedure_recursive.tp");
  const auto& triangle = l.unit.programs[0];
  CHECK(names(wp::programObligations(triangle.spec, false)) == std::vector<std::string>{"post", "call1"});
  // `t := triangle(n - 1)` inside triangle: the result `s` is renamed, since the caller uses `s`.
  const auto& branch = std::get<wp::gcl::If>(triangle.spec.body.front().node).branches[1].body;
  const auto* havoc = std::get_if<wp::gcl::Havoc>(&branch[1].node);
  REQUIRE(havoc != nullptr);
  CHECK(havoc->results.front().name != "s");
  CHECK(havoc->results.front().name != "n");
  CHECK(wp::print(havoc->post) == "2*" + havoc->results.front().name + " == (n - 1)*(n - 1 + 1)");
}
