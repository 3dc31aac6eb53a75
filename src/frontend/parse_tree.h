#pragma once
// Private to src/frontend: the generated parser's headers and the AST builder that consumes its
// parse trees. Nothing outside this folder includes this file.
#pragma GCC system_header  // the generated code and the ANTLR runtime are not ours to warn about

#include <antlr4-runtime.h>

#include "TampLexer.h"
#include "TampParser.h"
#include "frontend/ast.h"
#include "frontend/diagnostics.h"

namespace tampc::frontend {

// Maps ANTLR's code-point indices to byte offsets in the source (they differ once the file has a
// non-ASCII character, e.g. in a comment).
class OffsetMap {
 public:
  explicit OffsetMap(const std::string& text);
  std::uint32_t byteOffset(std::size_t codePointIndex) const;

 private:
  std::vector<std::uint32_t> offsets_;  // empty when the text is pure ASCII
  std::uint32_t size_;
};

// Builds AST nodes from a parse tree that had no syntax errors. One method per grammar rule.
class AstBuilder {
 public:
  AstBuilder(FileId file, const OffsetMap& offsets, Diagnostics& diags)
      : file_(file), offsets_(offsets), diags_(diags) {}

  ast::Module buildFile(tampc_generated::TampParser::FileContext& ctx);
  ast::Block buildStmtList(tampc_generated::TampParser::StmtListContext& ctx);
  ast::ExprPtr buildExpr(tampc_generated::TampParser::ExprContext& ctx);
  std::vector<ast::Binder> buildBinders(tampc_generated::TampParser::BindersContext& ctx);
  // `b: Bool` or `a: Int -> Int` as a `state` declaration (a program's `var`, `--decl`).
  ast::DeclPtr buildVariable(tampc_generated::TampParser::ProgramVarContext& ctx);

 private:
  using P = tampc_generated::TampParser;

  Span span(antlr4::ParserRuleContext& ctx) const;
  Span span(antlr4::Token* token) const;
  Span span(antlr4::tree::TerminalNode* node) const { return span(node->getSymbol()); }

  ast::DeclPtr buildDecl(P::DeclContext& ctx);
  ast::SortRef buildSort(P::SortContext& ctx);
  ast::StateDecl buildStateSort(P::StateSortContext& ctx);
  std::vector<ast::Param> buildParams(P::ParamsContext* ctx);
  ast::ActionDecl buildAction(P::ActionDeclContext& ctx);
  ast::OutlineDecl buildOutline(P::OutlineDeclContext& ctx);
  ast::ProgramDecl buildProgram(P::ProgramDeclContext& ctx);
  ast::ProgramDecl buildProcedure(P::ProcedureDeclContext& ctx);
  ast::DomainDecl buildDomain(P::DomainDeclContext& ctx);
  ast::SceneDecl buildScene(P::SceneDeclContext& ctx);

  // Statements. `outline` is set for the top level of an outline body, the only place where
  // `require` clauses and handlers may stand; they are moved into the OutlineDecl.
  ast::Block buildStmtList(P::StmtListContext& ctx, ast::OutlineDecl* outline);
  ast::StmtPtr buildCompound(P::CompoundStmtContext& ctx, ast::OutlineDecl* outline);
  ast::StmtPtr buildSimple(P::SimpleStmtContext& ctx, ast::OutlineDecl* outline);
  ast::StmtPtr buildAssignment(Span where, const std::vector<P::ExprContext*>& targets,
                               const std::vector<P::ExprContext*>& values);
  ast::GuardedCommand buildGuarded(P::GuardedCommandContext& ctx);
  std::optional<ast::LValue> buildLValue(ast::ExprPtr expr);
  ast::Binder buildBinder(P::BinderContext& ctx);
  ast::ExprPtr buildRange(P::RangeQuantExprContext& ctx);

  std::int64_t buildInt(antlr4::Token* digits, bool negative, Span where);
  std::int64_t buildSignedInt(P::SignedIntContext& ctx);
  ast::Point buildPoint(P::PointContext& ctx);

  template <typename Node>
  ast::ExprPtr makeExpr(Span where, Node node) {
    auto expr = std::make_unique<ast::Expr>();
    expr->span = where;
    expr->node = std::move(node);
    return expr;
  }

  FileId file_;
  const OffsetMap& offsets_;
  Diagnostics& diags_;
};

}  // namespace tampc::frontend
