// `div` and `mod` in the parser and checker: keywords at the precedence of `*`, left-associative,
// Int operands only, and a program's `var` clause.
#include <doctest/doctest.h>

#include <sstream>

#include "frontend/frontend.h"

using namespace tampc::frontend;

namespace {

struct Checked {
  SourceManager sources;
  std::ostringstream errors;
  Diagnostics diags{sources, errors};
  ast::Unit unit;

  explicit Checked(const std::string& text, bool check = true) {
    FileId file = sources.add("test.tp", text);
    ast::Module module = parseModule(file, sources, diags);
    unit.modules.push_back(std::move(module));
    if (check && !diags.hasErrors()) checkUnit(unit, diags);
    diags.flush();
  }
  std::vector<std::string> codes() const {
    std::vector<std::string> result;
    for (const auto& d : diags.reported()) result.emplace_back(diagInfo(d.kind).code);
    return result;
  }
  const ast::Expr& body(std::size_t index = 0) const {
    return *std::get<ast::PredicateDecl>(unit.modules.front().decls.at(index)->node).body;
  }
};

ast::BinaryOp opOf(const ast::Expr& e) { return std::get<ast::Binary>(e.node).op; }
const ast::Binary& binary(const ast::Expr& e) { return std::get<ast::Binary>(e.node); }

}  // namespace

TEST_CASE("div and mod bind like `*` and associate to the left") {
  Checked p("predicate p(a: Int, b: Int) = a + b div 2 * 3 mod 4 == 1;", false);
  REQUIRE(p.codes().empty());
  const auto& eq = binary(p.body());
  CHECK(eq.op == ast::BinaryOp::Eq);
  const auto& sum = binary(*eq.lhs);
  CHECK(sum.op == ast::BinaryOp::Add);
  // ((b div 2) * 3) mod 4
  const auto& mod = binary(*sum.rhs);
  CHECK(mod.op == ast::BinaryOp::Mod);
  const auto& product = binary(*mod.lhs);
  CHECK(product.op == ast::BinaryOp::Mul);
  CHECK(opOf(*product.lhs) == ast::BinaryOp::Div);
}

TEST_CASE("div and mod take Int operands") {
  Checked ok("predicate p(a: Int, b: Int) = a div b >= a mod b;");
  CHECK(ok.codes().empty());
  Checked bad("predicate p(a: Int, b: Bool) = a div b == 0;");
  CHECK(bad.codes() == std::vector<std::string>{"E0204"});
  Checked left("predicate p(a: Bool) = a mod 2 == 0;");
  CHECK(left.codes() == std::vector<std::string>{"E0204"});
}

TEST_CASE("div and mod are keywords, not names") {
  Checked p("function div(a: Int): Int;", false);
  CHECK_FALSE(p.codes().empty());
}

TEST_CASE("a program's var clause declares state of that program only") {
  Checked p(
      "program p(n: Int) var b: Bool, a: Int -> Int ensures b ==> a(0) == n { b := true; a(0) := n }\n"
      "program q(n: Int) var b: Int ensures b == n { b := n }");
  CHECK(p.codes().empty());
  Checked twice("program p(n: Int) var n: Bool { skip }");
  CHECK(twice.codes() == std::vector<std::string>{"E0202"});
  Checked clash("state b: Int;\nprogram p() var b: Bool { skip }");
  CHECK(clash.codes() == std::vector<std::string>{"E0202"});
}
