// The AST builder and the parser's safety limits, tested on text in memory.
#include <doctest/doctest.h>

#include <sstream>

#include "frontend/frontend.h"

using namespace tampc::frontend;

namespace {

struct Parsed {
  SourceManager sources;
  std::ostringstream errors;
  Diagnostics diags{sources, errors};
  ast::Module module;

  explicit Parsed(const std::string& text) {
    FileId file = sources.add("test.tp", text);
    module = parseModule(file, sources, diags);
    diags.flush();
  }
  std::vector<std::string> codes() const {
    std::vector<std::string> result;
    for (const auto& d : diags.reported()) result.emplace_back(diagInfo(d.kind).code);
    return result;
  }
  std::string dump() const { return dumpAst(module, sources); }
};

const ast::Expr& requireExpr(const ast::Module& m, std::size_t index = 0) {
  return *std::get<ast::PredicateDecl>(m.decls.at(index)->node).body;
}

}  // namespace

TEST_CASE("operators bind by the documented precedence") {
  Parsed p("predicate p(a: Int, b: Int) = a + b * 2 < 3 && !q(a) || a == b ==> a > 0 ==> b > 0;");
  REQUIRE(p.codes().empty());
  const auto& top = std::get<ast::Binary>(requireExpr(p.module).node);
  CHECK(top.op == ast::BinaryOp::Implies);
  // `==>` associates to the right.
  CHECK(std::get<ast::Binary>(top.rhs->node).op == ast::BinaryOp::Implies);
  const auto& disjunction = std::get<ast::Binary>(top.lhs->node);
  CHECK(disjunction.op == ast::BinaryOp::Or);
  const auto& conjunction = std::get<ast::Binary>(disjunction.lhs->node);
  CHECK(conjunction.op == ast::BinaryOp::And);
  const auto& less = std::get<ast::Binary>(conjunction.lhs->node);
  CHECK(less.op == ast::BinaryOp::Lt);
  const auto& sum = std::get<ast::Binary>(less.lhs->node);
  CHECK(sum.op == ast::BinaryOp::Add);
  CHECK(std::get<ast::Binary>(sum.rhs->node).op == ast::BinaryOp::Mul);
}

TEST_CASE("quantifiers extend as far right as possible") {
  Parsed p("predicate p() = forall o: Object. loc(o) != none && exists s: Slot. in(s, r);");
  REQUIRE(p.codes().empty());
  const auto& q = std::get<ast::Quantified>(requireExpr(p.module).node);
  CHECK(q.quantifier == ast::Quantifier::Forall);
  CHECK(std::get<ast::Binary>(q.body->node).op == ast::BinaryOp::And);
}

TEST_CASE("spans are byte offsets even after non-ASCII text") {
  Parsed p("// čćžšđ\npredicate p() = x;");
  REQUIRE(p.codes().empty());
  const auto& e = requireExpr(p.module);
  const auto& text = p.sources.file(e.span.file).text();
  CHECK(text.substr(e.span.begin, e.span.end - e.span.begin) == "x");
}

TEST_CASE("outline bodies collect requirements and handlers") {
  Parsed p(R"(outline t(machine: Region) {
    require final forall o: Object. processed(o);
    foreach o in Object where waiting0(o) { findPlace(?slot, machine); pickup(o, ?p1) }
    before pickup(obj, _) { while exists ?x: Object. blocks(loc(?x), loc(obj)) { pickup(?x, ?q) } }
    run(machine);
  })");
  REQUIRE(p.codes().empty());
  const auto& outline = std::get<ast::OutlineDecl>(p.module.decls.at(0)->node);
  CHECK(outline.requirements.size() == 1);
  CHECK(outline.handlers.size() == 1);
  CHECK(outline.handlers[0].patterns[1].wildcard);
  REQUIRE(outline.body.size() == 2);
  const auto& loop = std::get<ast::Foreach>(outline.body[0]->node);
  CHECK(loop.body.size() == 2);
  CHECK(std::get<ast::Call>(outline.body[1]->node).action == "run");
}

TEST_CASE("guarded commands, loops and concurrent assignment") {
  Parsed p(R"(program e(X: Int, Y: Int) requires X > 0 ensures x == y {
    x, y := X, Y;
    do x != y invariant x > 0 decreases x + y ->
      if x > y -> x := x - y [] x < y -> y := y - x fi
    od
  })");
  REQUIRE(p.codes().empty());
  const auto& program = std::get<ast::ProgramDecl>(p.module.decls.at(0)->node);
  REQUIRE(program.body.size() == 2);
  CHECK(std::get<ast::Assign>(program.body[0]->node).targets.size() == 2);
  const auto& loop = std::get<ast::Do>(program.body[1]->node);
  CHECK(loop.invariant != nullptr);
  CHECK(loop.bound != nullptr);
  CHECK(loop.branches.size() == 1);
  CHECK(std::get<ast::If>(loop.branches[0].body.at(0)->node).branches.size() == 2);
}

TEST_CASE("forall updates split their guard from the target") {
  Parsed p("action run(m: Region) { forall o: Object. in(loc(o), m) ==> processed(o) := true; }");
  REQUIRE(p.codes().empty());
  const auto& action = std::get<ast::ActionDecl>(p.module.decls.at(0)->node);
  const auto& update = std::get<ast::ForallUpdate>(action.effects.at(0)->node);
  CHECK(update.guard != nullptr);
  CHECK(update.target.name == "processed");
  CHECK(update.target.args.size() == 1);
}

TEST_CASE("domain words stay usable as names") {
  Parsed p("state robot: Base;\npredicate p(s: Slot) = in(s, region(base(s)));");
  CHECK(p.codes().empty());
}

TEST_CASE("syntax errors are worded in the language's terms") {
  Parsed p("state robot Base;");
  REQUIRE(p.codes() == std::vector<std::string>{"E0104"});
  CHECK(p.errors.str().find("expected `:` before `Base`") != std::string::npos);
  CHECK(p.errors.str().find("mismatched") == std::string::npos);
}

TEST_CASE("lexical mistakes have their own codes") {
  CHECK(Parsed("state a: Int; @").codes() == std::vector<std::string>{"E0101"});
  CHECK(Parsed("/* never closed").codes() == std::vector<std::string>{"E0102"});
  CHECK(Parsed("import \"x.tp;\n").codes() == std::vector<std::string>{"E0103"});
  CHECK(Parsed("predicate p() = 99999999999999999999 > 0;").codes() == std::vector<std::string>{"E0106"});
  CHECK(Parsed("predicate p() = -9223372036854775808 < 0;").codes().empty());
  CHECK(Parsed("action a() { 1 + 2 := 3; }").codes() == std::vector<std::string>{"E0107"});
}

TEST_CASE("nesting is limited before parsing") {
  SUBCASE("parentheses") {
    Parsed p("predicate p() = " + std::string(100000, '(') + "x" + std::string(100000, ')') + ";");
    CHECK(p.codes() == std::vector<std::string>{"E0105"});
  }
  SUBCASE("prefix operators") {
    CHECK(Parsed("predicate p() = " + std::string(100000, '!') + "x;").codes() == std::vector<std::string>{"E0105"});
  }
  SUBCASE("a long chain of right-associative implications") {
    std::string chain;
    for (int i = 0; i < 50000; ++i) chain += "a ==> ";
    CHECK(Parsed("predicate p() = " + chain + "a;").codes() == std::vector<std::string>{"E0105"});
  }
  SUBCASE("moderate nesting is fine") {
    CHECK(Parsed("predicate p() = " + std::string(100, '(') + "x" + std::string(100, ')') + ";").codes().empty());
  }
}

TEST_CASE("text that is not UTF-8 or has NUL bytes is rejected before lexing") {
  CHECK(Parsed(std::string("state a: Int;\xff", 14)).codes() == std::vector<std::string>{"E0003"});
  CHECK(Parsed(std::string("state a\0: Int;", 14)).codes() == std::vector<std::string>{"E0004"});
  CHECK(Parsed("").codes().empty());
}

TEST_CASE("a missing `;` between statements is reported where the next one starts") {
  Parsed p("action a() { x := 1 y := 2; }");
  REQUIRE(p.codes() == std::vector<std::string>{"E0104"});
  CHECK(p.errors.str().find("1:21: error: expected `;` before `y`") != std::string::npos);
  // The last statement of a block needs none, and compound statements never do.
  CHECK(Parsed("program q() { x := 1; if x > 0 -> x := 2 [] x <= 0 -> skip fi x := 3 }").codes().empty());
  // Stray `;` are fine anywhere in a list.
  CHECK(Parsed("program q() { ; x := 1;; if true -> skip; fi; ; }").codes().empty());
  // The same message inside guarded commands and loops, in source order with other errors.
  Parsed guarded("program q() { if true -> x := 1 y := 2 [] false -> skip fi; do x > 0 -> x := x - 1 y := 0 od }");
  CHECK(guarded.codes() == std::vector<std::string>{"E0104", "E0104"});
  CHECK(guarded.errors.str().find("1:33: error: expected `;` before `y`") != std::string::npos);
  CHECK(guarded.errors.str().find("1:84: error: expected `;` before `y`") != std::string::npos);
  CHECK(guarded.errors.str().find("1:33") < guarded.errors.str().find("1:84"));
}

TEST_CASE("a name followed by `(` is always a call, and `-` after an operand always subtracts") {
  // With simple statements side by side these would also read as two statements each.
  Parsed p("program q() { x := f (y); z := x -1 }");
  REQUIRE(p.codes().empty());
  std::string ast = p.dump();
  CHECK(ast.find("apply f [1:20-1:25]\n          name y") != std::string::npos);
  CHECK(ast.find("binary - [1:32-1:36]") != std::string::npos);
}

TEST_CASE("nesting right below the limit still parses") {
  CHECK(Parsed("predicate p() = " + std::string(250, '(') + "x" + std::string(250, ')') + ";").codes().empty());
}
