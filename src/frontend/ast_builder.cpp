// Parse tree -> AST. Precondition: the tree came from a parse without syntax errors (parser.cpp
// does not build otherwise), so every child the grammar requires is present. The builder still
// reports what the grammar cannot express: integer overflow, malformed `:=` targets, `require`
// kinds, and `require`/handlers outside an outline body.
#include <charconv>
#include <map>

#include "frontend/parse_tree.h"

namespace tampc::frontend {

using namespace ast;
using P = tampc_generated::TampParser;

OffsetMap::OffsetMap(const std::string& text) : size_(static_cast<std::uint32_t>(text.size())) {
  bool ascii = true;
  for (char c : text)
    if (static_cast<unsigned char>(c) >= 0x80) ascii = false;
  if (ascii) return;
  // The text is valid UTF-8 here (readSource checked), so every non-continuation byte starts
  // one code point.
  for (std::uint32_t i = 0; i < text.size(); ++i)
    if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) offsets_.push_back(i);
}

std::uint32_t OffsetMap::byteOffset(std::size_t codePointIndex) const {
  if (offsets_.empty()) return static_cast<std::uint32_t>(std::min<std::size_t>(codePointIndex, size_));
  return codePointIndex < offsets_.size() ? offsets_[codePointIndex] : size_;
}

Span AstBuilder::span(antlr4::Token* token) const {
  if (token == nullptr || token->getType() == antlr4::Token::EOF) {
    std::uint32_t end = token ? offsets_.byteOffset(token->getStartIndex()) : 0;
    return Span{file_, end, end};
  }
  return Span{file_, offsets_.byteOffset(token->getStartIndex()),
              offsets_.byteOffset(token->getStopIndex() + 1)};
}

Span AstBuilder::span(antlr4::ParserRuleContext& ctx) const {
  return Span::cover(span(ctx.getStart()), span(ctx.getStop()));
}

// ---------------------------------------------------------------------------------------------

Module AstBuilder::buildFile(P::FileContext& ctx) {
  Module module;
  module.file = file_;
  for (auto* decl : ctx.decl()) module.decls.push_back(buildDecl(*decl));
  return module;
}

namespace {
std::string unquote(const std::string& literal) {
  std::string result;
  for (std::size_t i = 1; i + 1 < literal.size(); ++i) {
    if (literal[i] == '\\' && i + 2 < literal.size()) ++i;
    result.push_back(literal[i]);
  }
  return result;
}
}  // namespace

DeclPtr AstBuilder::buildDecl(P::DeclContext& ctx) {
  auto decl = std::make_unique<Decl>();
  decl->span = span(ctx);
  auto named = [&](P::NameContext* name) {
    decl->name = name->getText();
    decl->nameSpan = span(*name);
  };
  if (auto* c = dynamic_cast<P::ImportDeclContext*>(&ctx)) {
    decl->node = Import{unquote(c->STRING()->getText()), span(c->STRING())};
  } else if (auto* c = dynamic_cast<P::StateDeclContext*>(&ctx)) {
    named(c->name());
    decl->node = buildStateSort(*c->stateSort());
  } else if (auto* c = dynamic_cast<P::PredicateDeclContext*>(&ctx)) {
    named(c->name());
    decl->node = PredicateDecl{buildParams(c->params()), buildExpr(*c->expr())};
  } else if (auto* c = dynamic_cast<P::FunctionDeclContext*>(&ctx)) {
    named(c->name());
    decl->node = FunctionDecl{buildParams(c->params()), buildSort(*c->sort()),
                              c->expr() ? buildExpr(*c->expr()) : nullptr};
  } else if (auto* c = dynamic_cast<P::AxiomDeclContext*>(&ctx)) {
    if (c->name()) named(c->name());
    decl->node = AxiomDecl{buildExpr(*c->expr())};
  } else if (auto* c = dynamic_cast<P::ActionDeclContext*>(&ctx)) {
    named(c->name());
    decl->node = buildAction(*c);
  } else if (auto* c = dynamic_cast<P::OutlineDeclContext*>(&ctx)) {
    named(c->name());
    decl->node = buildOutline(*c);
  } else if (auto* c = dynamic_cast<P::ProgramDeclContext*>(&ctx)) {
    named(c->name());
    decl->node = buildProgram(*c);
  } else if (auto* c = dynamic_cast<P::ProcedureDeclContext*>(&ctx)) {
    named(c->name());
    decl->node = buildProcedure(*c);
  } else if (auto* c = dynamic_cast<P::DomainDeclContext*>(&ctx)) {
    named(c->name());
    decl->node = buildDomain(*c);
  } else if (auto* c = dynamic_cast<P::SceneDeclContext*>(&ctx)) {
    named(c->name(0));
    decl->node = buildScene(*c);
  }
  return decl;
}

SortRef AstBuilder::buildSort(P::SortContext& ctx) {
  SortRef ref;
  ref.written = ctx.getText();
  ref.span = span(ctx);
  // Unknown sort names are the checker's to report; here they just stay Error.
  if (auto base = sortFromName(ctx.name()->getText())) ref.sort = Sort{*base, ctx.QUESTION() != nullptr};
  return ref;
}

StateDecl AstBuilder::buildStateSort(P::StateSortContext& ctx) {
  StateDecl state;
  auto sorts = ctx.sort();
  for (std::size_t i = 0; i + 1 < sorts.size(); ++i) state.argSorts.push_back(buildSort(*sorts[i]));
  state.result = buildSort(*sorts.back());
  return state;
}

std::vector<Param> AstBuilder::buildParams(P::ParamsContext* ctx) {
  std::vector<Param> params;
  if (ctx == nullptr) return params;
  for (auto* p : ctx->param()) {
    Param param;
    param.isOut = p->OUT() != nullptr;
    param.isHole = p->HOLE() != nullptr;
    param.name = param.isHole ? p->HOLE()->getText().substr(1) : p->name()->getText();
    param.sort = buildSort(*p->sort());
    param.span = span(*p);
    params.push_back(std::move(param));
  }
  return params;
}

ActionDecl AstBuilder::buildAction(P::ActionDeclContext& ctx) {
  ActionDecl action;
  action.params = buildParams(ctx.params());
  for (auto* clause : ctx.requiresClause())
    action.preconditions.push_back(Requires{buildExpr(*clause->expr()), span(*clause)});
  action.effects = buildStmtList(*ctx.block()->stmtList(), nullptr);
  return action;
}

OutlineDecl AstBuilder::buildOutline(P::OutlineDeclContext& ctx) {
  OutlineDecl outline;
  outline.params = buildParams(ctx.params());
  outline.body = buildStmtList(*ctx.block()->stmtList(), &outline);
  return outline;
}

DeclPtr AstBuilder::buildVariable(P::ProgramVarContext& ctx) {
  auto decl = std::make_unique<Decl>();
  // A hole keeps its `?`, for the user of the declaration to reject by name.
  decl->name = ctx.HOLE() ? ctx.HOLE()->getText() : ctx.name()->getText();
  decl->nameSpan = ctx.HOLE() ? span(ctx.HOLE()) : span(*ctx.name());
  decl->span = span(ctx);
  StateDecl state;
  auto sorts = ctx.sort();
  if (sorts.size() > 1) state.argSorts.push_back(buildSort(*sorts.front()));
  state.result = buildSort(*sorts.back());
  decl->node = std::move(state);
  return decl;
}

ProgramDecl AstBuilder::buildProgram(P::ProgramDeclContext& ctx) {
  ProgramDecl program;
  program.params = buildParams(ctx.params());
  if (auto* vars = ctx.programVars())
    for (auto* v : vars->programVar()) program.variables.push_back(buildVariable(*v));
  for (auto* clause : ctx.requiresClause()) program.preconditions.push_back(buildExpr(*clause->expr()));
  for (auto* clause : ctx.ensuresClause()) program.postconditions.push_back(buildExpr(*clause->expr()));
  program.body = buildStmtList(*ctx.block()->stmtList(), nullptr);
  return program;
}

ProgramDecl AstBuilder::buildProcedure(P::ProcedureDeclContext& ctx) {
  ProgramDecl procedure;
  procedure.procedure = true;
  procedure.params = buildParams(ctx.args);
  procedure.results = buildParams(ctx.results);
  for (auto* clause : ctx.requiresClause()) procedure.preconditions.push_back(buildExpr(*clause->expr()));
  for (auto* clause : ctx.ensuresClause()) procedure.postconditions.push_back(buildExpr(*clause->expr()));
  procedure.body = buildStmtList(*ctx.block()->stmtList(), nullptr);
  return procedure;
}

// ---------------------------------------------------------------------------------------------
// Statements

Block AstBuilder::buildStmtList(P::StmtListContext& ctx) { return buildStmtList(ctx, nullptr); }

Block AstBuilder::buildStmtList(P::StmtListContext& ctx, OutlineDecl* outline) {
  Block block;
  for (auto* child : ctx.children) {  // statements in source order, between the `;`
    StmtPtr stmt;
    if (auto* compound = dynamic_cast<P::CompoundStmtContext*>(child)) stmt = buildCompound(*compound, outline);
    else if (auto* simple = dynamic_cast<P::SimpleStmtContext*>(child)) stmt = buildSimple(*simple, outline);
    if (stmt) block.push_back(std::move(stmt));
  }
  return block;
}

namespace {
template <typename Node>
StmtPtr makeStmt(Span where, Node node) {
  auto stmt = std::make_unique<Stmt>();
  stmt->span = where;
  stmt->node = std::move(node);
  return stmt;
}
}  // namespace

GuardedCommand AstBuilder::buildGuarded(P::GuardedCommandContext& ctx) {
  return GuardedCommand{buildExpr(*ctx.expr()), buildStmtList(*ctx.stmtList(), nullptr), span(ctx)};
}

StmtPtr AstBuilder::buildCompound(P::CompoundStmtContext& ctx, OutlineDecl* outline) {
  Span where = span(ctx);
  if (auto* c = dynamic_cast<P::ForeachStmtContext*>(&ctx)) {
    Binder var{c->name()->getText(), false, buildSort(*c->sort()), span(*c->name())};
    return makeStmt(where, Foreach{std::move(var), c->expr() ? buildExpr(*c->expr()) : nullptr,
                                   buildStmtList(*c->block()->stmtList(), nullptr)});
  }
  if (auto* c = dynamic_cast<P::WhileStmtContext*>(&ctx)) {
    return makeStmt(where, WhileExists{buildBinders(*c->binders()), buildExpr(*c->expr()),
                                       buildStmtList(*c->block()->stmtList(), nullptr)});
  }
  if (auto* c = dynamic_cast<P::HandlerStmtContext*>(&ctx)) {
    Handler handler;
    handler.when = c->when->getText() == "before" ? HandlerWhen::Before : HandlerWhen::After;
    handler.action = c->name()->getText();
    handler.actionSpan = span(*c->name());
    if (c->patterns()) {
      for (auto* p : c->patterns()->pattern()) {
        Pattern pattern;
        pattern.isHole = p->HOLE() != nullptr;
        pattern.name = pattern.isHole ? p->HOLE()->getText().substr(1) : p->name()->getText();
        pattern.wildcard = pattern.name == "_";
        pattern.span = span(*p);
        handler.patterns.push_back(std::move(pattern));
      }
    }
    handler.body = buildStmtList(*c->block()->stmtList(), nullptr);
    handler.span = where;
    if (outline == nullptr) {
      diags_.error(DiagKind::StatementNotAllowed, where,
                   "a handler may only stand directly in an outline body");
      return nullptr;
    }
    outline->handlers.push_back(std::move(handler));
    return nullptr;
  }
  if (auto* c = dynamic_cast<P::IfStmtContext*>(&ctx)) {
    If node;
    for (auto* gc : c->guardedCommand()) node.branches.push_back(buildGuarded(*gc));
    return makeStmt(where, std::move(node));
  }
  if (auto* c = dynamic_cast<P::AssertionStmtContext*>(&ctx))
    return makeStmt(where, Assert{buildExpr(*c->expr()), true});
  if (auto* c = dynamic_cast<P::DoStmtContext*>(&ctx)) {
    Do node;
    Span first = Span::cover(span(*c->expr()), span(*c->stmtList()));
    node.branches.push_back(GuardedCommand{buildExpr(*c->expr()), buildStmtList(*c->stmtList(), nullptr), first});
    for (auto* gc : c->guardedCommand()) node.branches.push_back(buildGuarded(*gc));
    for (auto* annotation : c->loopAnnotation()) {
      bool isInvariant = dynamic_cast<P::InvariantAnnotationContext*>(annotation) != nullptr;
      ExprPtr& slot = isInvariant ? node.invariant : node.bound;
      auto* expr = isInvariant ? static_cast<P::InvariantAnnotationContext*>(annotation)->expr()
                               : static_cast<P::BoundAnnotationContext*>(annotation)->expr();
      if (slot) {
        diags_.error(DiagKind::DuplicateDefinition, span(*annotation), "the loop already has {}",
                     isInvariant ? "an `invariant`" : "a `decreases` bound");
        continue;
      }
      slot = buildExpr(*expr);
    }
    return makeStmt(where, std::move(node));
  }
  return nullptr;
}

std::optional<LValue> AstBuilder::buildLValue(ExprPtr expr) {
  LValue target;
  target.span = expr->span;
  bool initial = std::visit(
      [](const auto& node) {
        if constexpr (requires { node.initial; }) return node.initial;
        else return false;
      },
      expr->node);
  if (initial) {
    diags_.error(DiagKind::InvalidAssignTarget, expr->span,
                 "the initial state cannot be assigned; `initial(...)` only reads it");
    return std::nullopt;
  }
  if (auto* name = std::get_if<NameRef>(&expr->node)) {
    target.name = name->name;
    return target;
  }
  if (auto* apply = std::get_if<Apply>(&expr->node)) {
    target.name = apply->callee;
    target.args = std::move(apply->args);
    return target;
  }
  diags_.error(DiagKind::InvalidAssignTarget, expr->span,
               "the left side of `:=` must be a state name or a state function application like `f(x)`");
  return std::nullopt;
}

StmtPtr AstBuilder::buildSimple(P::SimpleStmtContext& ctx, OutlineDecl* outline) {
  Span where = span(ctx);
  if (dynamic_cast<P::SkipStmtContext*>(&ctx)) return makeStmt(where, Skip{});
  if (dynamic_cast<P::AbortStmtContext*>(&ctx)) return makeStmt(where, Abort{});
  if (auto* c = dynamic_cast<P::RequireStmtContext*>(&ctx)) {
    std::string kind = c->name()->getText();
    std::optional<RequireKind> parsed = kind == "final" ? std::optional(RequireKind::Final)
                                        : kind == "always" ? std::optional(RequireKind::Always)
                                        : kind == "path" ? std::optional(RequireKind::Path)
                                                         : std::nullopt;
    if (!parsed) {
      diags_.error(DiagKind::SyntaxError, span(*c->name()),
                   "unknown requirement `{}`; expected `final`, `always` or `path`", kind);
      return nullptr;
    }
    if (outline == nullptr) {
      diags_.error(DiagKind::StatementNotAllowed, where,
                   "`require` may only stand directly in an outline body");
      return nullptr;
    }
    outline->requirements.push_back(Requirement{*parsed, buildExpr(*c->expr()), where});
    return nullptr;
  }
  if (auto* c = dynamic_cast<P::AssertStmtContext*>(&ctx)) return makeStmt(where, Assert{buildExpr(*c->expr()), false});
  auto* c = dynamic_cast<P::ExprStmtContext*>(&ctx);
  if (c == nullptr) return nullptr;
  // The children are `e, e, ... := e, e, ...` or `e where c` or `e`.
  std::vector<P::ExprContext*> before, after;
  bool afterSeparator = false;
  for (auto* child : c->children) {
    if (auto* e = dynamic_cast<P::ExprContext*>(child)) (afterSeparator ? after : before).push_back(e);
    else afterSeparator = afterSeparator || child->getText() == ":=" || child->getText() == "where";
  }
  if (c->assign != nullptr) return buildAssignment(where, before, after);
  if (before.size() > 1) {
    diags_.error(DiagKind::SyntaxError, span(*before[1]), "expected `:=` after the targets of an assignment");
    return nullptr;
  }
  ExprPtr callee = buildExpr(*before[0]);
  Call call;
  auto* initialApply = std::get_if<Apply>(&callee->node);
  auto* initialName = std::get_if<NameRef>(&callee->node);
  if ((initialApply && initialApply->initial) || (initialName && initialName->initial)) {
    diags_.error(DiagKind::SyntaxError, callee->span,
                 "expected a statement; `initial(...)` reads the initial state and is no action call");
    return nullptr;
  }
  if (auto* apply = std::get_if<Apply>(&callee->node)) {
    call.action = apply->callee;
    call.actionSpan = apply->calleeSpan;
    call.args = std::move(apply->args);
  } else if (auto* name = std::get_if<NameRef>(&callee->node)) {
    call.action = name->name;  // `run` without parentheses is still a call; the checker decides
    call.actionSpan = callee->span;
  } else {
    diags_.error(DiagKind::SyntaxError, callee->span,
                 "expected a statement; an expression alone is not one (an action call looks like `pickup(o, ?p)`)");
    return nullptr;
  }
  if (!after.empty()) call.where = buildExpr(*after[0]);
  return makeStmt(where, std::move(call));
}

StmtPtr AstBuilder::buildAssignment(Span where, const std::vector<P::ExprContext*>& targets,
                                    const std::vector<P::ExprContext*>& values) {
  Assign node;
  bool valid = true;
  for (auto* e : targets) {
    ExprPtr lhs = buildExpr(*e);
    // `forall x: S. c ==> f(x) := e`: the quantifier's body reaches up to the `:=`; its guard is
    // split off the target.
    auto* quantified = std::get_if<Quantified>(&lhs->node);
    if (quantified && quantified->quantifier == Quantifier::Forall && targets.size() == 1 && values.size() == 1) {
      ExprPtr body = std::move(quantified->body);
      ExprPtr guard;
      if (auto* implies = std::get_if<Binary>(&body->node); implies && implies->op == BinaryOp::Implies) {
        guard = std::move(implies->lhs);
        body = std::move(implies->rhs);
      }
      auto target = buildLValue(std::move(body));
      if (!target) return nullptr;
      return makeStmt(where, ForallUpdate{std::move(quantified->binders), std::move(guard), std::move(*target),
                                          buildExpr(*values[0])});
    }
    if (auto target = buildLValue(std::move(lhs))) node.targets.push_back(std::move(*target));
    else valid = false;
  }
  for (auto* e : values) node.values.push_back(buildExpr(*e));
  if (!valid) return nullptr;
  // `q, r := divide(a, b)` may call a procedure with two results: the checker, which knows what
  // `divide` is, reports the mismatch when it does not.
  bool maybeProcedure = node.values.size() == 1 && std::holds_alternative<Apply>(node.values[0]->node);
  if (node.targets.size() != node.values.size() && !maybeProcedure) {
    diags_.error(DiagKind::WrongArity, where, "{} target{} but {} value{} in a concurrent assignment",
                 node.targets.size(), node.targets.size() == 1 ? "" : "s", node.values.size(),
                 node.values.size() == 1 ? "" : "s");
    return nullptr;
  }
  return makeStmt(where, std::move(node));
}

Binder AstBuilder::buildBinder(P::BinderContext& ctx) {
  Binder binder;
  binder.isHole = ctx.HOLE() != nullptr;
  binder.name = binder.isHole ? ctx.HOLE()->getText().substr(1) : ctx.name()->getText();
  binder.sort = buildSort(*ctx.sort());
  binder.span = span(ctx);
  return binder;
}

std::vector<Binder> AstBuilder::buildBinders(P::BindersContext& ctx) {
  std::vector<Binder> binders;
  for (auto* b : ctx.binder()) binders.push_back(buildBinder(*b));
  return binders;
}

// ---------------------------------------------------------------------------------------------
// Expressions. Depth is bounded before parsing (parser.cpp), so recursion here is too.

namespace {
BinaryOp compareOp(const std::string& text) {
  if (text == "==") return BinaryOp::Eq;
  if (text == "!=") return BinaryOp::Ne;
  if (text == "<") return BinaryOp::Lt;
  if (text == "<=") return BinaryOp::Le;
  if (text == ">") return BinaryOp::Gt;
  return BinaryOp::Ge;
}
}  // namespace

std::int64_t AstBuilder::buildInt(antlr4::Token* digits, bool negative, Span where) {
  const std::string text = (negative ? "-" : "") + digits->getText();
  std::int64_t value = 0;
  auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size()) {
    diags_.error(DiagKind::IntegerTooLarge, where, "integer `{}` does not fit in 64 bits", text);
    return 0;
  }
  return value;
}

ExprPtr AstBuilder::buildExpr(P::ExprContext& ctx) {
  Span where = span(ctx);
  auto binary = [&](BinaryOp op, P::ExprContext* lhs, P::ExprContext* rhs) {
    return makeExpr(where, Binary{op, buildExpr(*lhs), buildExpr(*rhs)});
  };
  if (auto* c = dynamic_cast<P::IntExprContext*>(&ctx))
    return makeExpr(where, IntLiteral{buildInt(c->INT()->getSymbol(), false, where)});
  if (dynamic_cast<P::BoolExprContext*>(&ctx)) return makeExpr(where, BoolLiteral{ctx.getText() == "true"});
  if (dynamic_cast<P::NoneExprContext*>(&ctx)) return makeExpr(where, NoneLiteral{});
  if (auto* c = dynamic_cast<P::HoleExprContext*>(&ctx))
    return makeExpr(where, HoleRef{c->HOLE()->getText().substr(1)});
  if (auto* c = dynamic_cast<P::NameExprContext*>(&ctx)) {
    if (c->call == nullptr) return makeExpr(where, NameRef{c->getText()});
    Apply apply;
    apply.callee = c->name()->getText();
    apply.calleeSpan = span(*c->name());
    for (auto* arg : c->expr()) apply.args.push_back(buildExpr(*arg));
    return makeExpr(where, std::move(apply));
  }
  if (auto* c = dynamic_cast<P::InitialExprContext*>(&ctx)) {
    // `initial(f)` is the state function f as the scene starts it; its arguments, if any, are
    // evaluated where the expression stands (only f is read in the initial state).
    if (c->call == nullptr) {
      NameRef ref{c->name()->getText()};
      ref.initial = true;
      return makeExpr(where, std::move(ref));
    }
    Apply apply;
    apply.callee = c->name()->getText();
    apply.calleeSpan = span(*c->name());
    apply.initial = true;
    for (auto* arg : c->expr()) apply.args.push_back(buildExpr(*arg));
    return makeExpr(where, std::move(apply));
  }
  if (auto* c = dynamic_cast<P::ParenExprContext*>(&ctx)) {
    ExprPtr inner = buildExpr(*c->expr());
    inner->span = where;  // the parentheses belong to the expression's extent
    return inner;
  }
  if (auto* c = dynamic_cast<P::UnaryExprContext*>(&ctx)) {
    // `-5` is a literal, so that INT64_MIN can be written.
    if (c->op->getText() == "-")
      if (auto* literal = dynamic_cast<P::IntExprContext*>(c->expr()))
        return makeExpr(where, IntLiteral{buildInt(literal->INT()->getSymbol(), true, where)});
    return makeExpr(where, Unary{c->op->getText() == "!" ? UnaryOp::Not : UnaryOp::Neg, buildExpr(*c->expr())});
  }
  if (auto* c = dynamic_cast<P::MulExprContext*>(&ctx)) {
    std::string op = c->op->getText();
    return binary(op == "*" ? BinaryOp::Mul : op == "div" ? BinaryOp::Div : BinaryOp::Mod, c->expr(0), c->expr(1));
  }
  if (auto* c = dynamic_cast<P::AddExprContext*>(&ctx))
    return binary(c->op->getText() == "+" ? BinaryOp::Add : BinaryOp::Sub, c->expr(0), c->expr(1));
  if (auto* c = dynamic_cast<P::CompareExprContext*>(&ctx))
    return binary(compareOp(c->op->getText()), c->expr(0), c->expr(1));
  if (auto* c = dynamic_cast<P::AndExprContext*>(&ctx)) return binary(BinaryOp::And, c->expr(0), c->expr(1));
  if (auto* c = dynamic_cast<P::OrExprContext*>(&ctx)) return binary(BinaryOp::Or, c->expr(0), c->expr(1));
  if (auto* c = dynamic_cast<P::ImpliesExprContext*>(&ctx)) return binary(BinaryOp::Implies, c->expr(0), c->expr(1));
  if (auto* c = dynamic_cast<P::IffExprContext*>(&ctx)) return binary(BinaryOp::Iff, c->expr(0), c->expr(1));
  if (auto* c = dynamic_cast<P::QuantExprContext*>(&ctx)) {
    Quantifier q = c->quant->getText() == "forall" ? Quantifier::Forall : Quantifier::Exists;
    return makeExpr(where, Quantified{q, buildBinders(*c->binders()), buildExpr(*c->expr())});
  }
  if (auto* c = dynamic_cast<P::RangeQuantExprContext*>(&ctx)) return buildRange(*c);
  return makeExpr(where, ErrorExpr{});
}

// `sum i: Int | lo <= i < hi . e`: the range parses as the expression `(lo <= i) < hi` (a sort
// error anywhere else), which is taken apart here; any other range is refused.
ExprPtr AstBuilder::buildRange(P::RangeQuantExprContext& ctx) {
  static const std::map<std::string, RangeOp> kOps = {{"sum", RangeOp::Sum}, {"prod", RangeOp::Prod},
                                                      {"count", RangeOp::Count}, {"min", RangeOp::Min},
                                                      {"max", RangeOp::Max}};
  RangeOp op = kOps.at(ctx.quant->getText());
  Binder var{ctx.name()->getText(), false, buildSort(*ctx.sort()), span(*ctx.name())};
  ExprPtr range = buildExpr(*ctx.expr(0));
  ExprPtr body = buildExpr(*ctx.expr(1));
  auto* outer = std::get_if<Binary>(&range->node);
  auto* inner = outer && outer->op == BinaryOp::Lt ? std::get_if<Binary>(&outer->lhs->node) : nullptr;
  auto* name = inner && inner->op == BinaryOp::Le ? std::get_if<NameRef>(&inner->rhs->node) : nullptr;
  if (name == nullptr || name->initial || name->name != var.name) {
    diags_.error(DiagKind::BadRange, range->span,
                 "the range of `{}` must be `lo <= {} < hi`, with `{}` the variable it binds", rangeOpSpelling(op),
                 var.name, var.name);
    return makeExpr(span(ctx), ErrorExpr{});
  }
  return makeExpr(span(ctx), RangeQuantified{op, std::move(var), std::move(inner->lhs), std::move(outer->rhs),
                                             std::move(body)});
}

// ---------------------------------------------------------------------------------------------
// Domains and scenes

std::int64_t AstBuilder::buildSignedInt(P::SignedIntContext& ctx) {
  return buildInt(ctx.INT()->getSymbol(), ctx.getStart()->getText() == "-", span(ctx));
}

Point AstBuilder::buildPoint(P::PointContext& ctx) {
  return Point{buildSignedInt(*ctx.signedInt(0)), buildSignedInt(*ctx.signedInt(1))};
}

DomainDecl AstBuilder::buildDomain(P::DomainDeclContext& ctx) {
  DomainDecl domain;
  for (auto* item : ctx.domainItem()) {
    DomainItem built;
    built.span = span(*item);
    if (auto* c = dynamic_cast<P::RegionItemContext*>(item)) {
      built.node = RegionItem{c->name()->getText(),
                              c->point() ? std::optional(buildPoint(*c->point())) : std::nullopt};
    } else if (auto* c = dynamic_cast<P::AreaItemContext*>(item)) {
      built.node = AreaItem{c->name()->getText()};
    } else if (auto* c = dynamic_cast<P::BaseItemContext*>(item)) {
      built.node = BaseItem{c->name(0)->getText(), c->name(1)->getText(), span(*c->name(1)),
                            c->point() ? std::optional(buildPoint(*c->point())) : std::nullopt};
    } else if (auto* c = dynamic_cast<P::SlotItemContext*>(item)) {
      built.node = SlotItem{c->name(0)->getText(), c->name(1)->getText(), span(*c->name(1)),
                            c->point() ? std::optional(buildPoint(*c->point())) : std::nullopt};
    } else if (auto* c = dynamic_cast<P::PathItemContext*>(item)) {
      PathItem path;
      path.from = c->name(0)->getText();
      path.fromSpan = span(*c->name(0));
      path.to = c->name(1)->getText();
      path.toSpan = span(*c->name(1));
      path.length = buildSignedInt(*c->signedInt());
      path.lengthSpan = span(*c->signedInt());
      auto names = c->name();
      for (std::size_t i = 2; i < names.size(); ++i) {
        path.crosses.push_back(names[i]->getText());
        path.crossesSpans.push_back(span(*names[i]));
      }
      built.node = std::move(path);
    } else if (auto* c = dynamic_cast<P::BlocksItemContext*>(item)) {
      built.node = BlocksItem{c->name(0)->getText(), c->name(1)->getText(), span(*c->name(0)),
                              span(*c->name(1))};
    }
    domain.items.push_back(std::move(built));
  }
  return domain;
}

SceneDecl AstBuilder::buildScene(P::SceneDeclContext& ctx) {
  SceneDecl scene;
  scene.domain = ctx.name(1)->getText();
  scene.domainSpan = span(*ctx.name(1));
  for (auto* item : ctx.sceneItem()) {
    SceneItem built;
    built.span = span(*item);
    if (auto* c = dynamic_cast<P::RobotItemContext*>(item)) {
      built.node = RobotItem{c->name()->getText(), span(*c->name())};
    } else if (auto* c = dynamic_cast<P::ObjectItemContext*>(item)) {
      ObjectItem object;
      object.name = c->name(0)->getText();
      if (c->held == nullptr) {
        object.slot = c->name(1)->getText();
        object.slotSpan = span(*c->name(1));
      }
      for (auto* attr : c->objectAttr()) {
        ObjectAttribute attribute;
        attribute.span = span(*attr);
        if (attr->name()) {
          attribute.name = attr->name()->getText();
          attribute.value = buildSignedInt(*attr->signedInt());
        } else {
          attribute.name = "waiting";
        }
        object.attributes.push_back(std::move(attribute));
      }
      built.node = std::move(object);
    }
    scene.items.push_back(std::move(built));
  }
  return scene;
}

}  // namespace tampc::frontend
