// The checker's expressions (checker_internal.h; the rules are in checker.cpp's header comment).
//
// Expects: the locals and holes in scope and `holeMode_` set by the declaration or statement
// around the expression. Guarantees: every checked Expr has its sort (Error after an error, so
// that one mistake gives one diagnostic); every NameRef and Apply says what it refers to (ref,
// builtin, decl); a fresh hole in an open scope is declared with the sort its place expects.
#include <algorithm>
#include <string>
#include <variant>
#include <vector>

#include "frontend/checker_internal.h"

#include <algorithm>

namespace tampc::frontend::check_detail {
namespace {

// `Int`, `Slot?`: a sort as messages quote it. (Not "`" + name + "`", for which GCC 12 at -O3
// warns falsely, -Wrestrict, in this file.)
std::string quoted(Sort sort) { return fmt::format("`{}`", sortName(sort)); }

}  // namespace

std::vector<Sort> Checker::stateParamSorts(const StateDecl& state) {
  std::vector<Sort> sorts;
  for (const auto& ref : state.argSorts) sorts.push_back(ref.sort);
  return sorts;
}

std::vector<Sort> Checker::paramSorts(const std::vector<Param>& params) {
  std::vector<Sort> sorts;
  for (const auto& param : params) sorts.push_back(param.sort.sort);
  return sorts;
}

void Checker::checkArguments(const std::string& callee, Span calleeSpan, std::vector<ExprPtr>& args,
                             const std::vector<Sort>& params, const char* kind) {
  if (args.size() != params.size())
    diags_.error(DiagKind::WrongArity, calleeSpan, "{} `{}` takes {} argument{}, but {} {} given", kind, callee,
                 params.size(), params.size() == 1 ? "" : "s", args.size(), args.size() == 1 ? "is" : "are");
  for (std::size_t i = 0; i < args.size(); ++i)
    checkExpr(*args[i], Expect{i < params.size() ? params[i] : kErrorSort, true,
                               fmt::format("argument {} of `{}`", i + 1, callee)});
}

// Checks an expression, sets its sort, and reports a mismatch with `expect`.
Sort Checker::checkExpr(Expr& expr, const Expect& expect) {
  expr.sort = std::visit([&](auto& node) { return sortOf(expr, node, expect); }, expr.node);
  bool isHole = std::holds_alternative<HoleRef>(expr.node);
  if (!isHole && !fits(expr.sort, expect.sort, expect.argument)) {
    diags_.error(DiagKind::SortMismatch, expr.span, "expected {} for {}, found {}", quoted(expect.sort),
                 expect.what, quoted(expr.sort));
    return kErrorSort;
  }
  return expr.sort;
}

bool Checker::isFreshHole(const Expr& expr) {
  const auto* hole = std::get_if<HoleRef>(&expr.node);
  return hole && holeMode_ == HoleMode::Open && !findHole(hole->name);
}

namespace {

// `if` digits `_` digits: the lowering names the choice holes of an outline's `if`s so (wp's
// lower.cpp), and a user hole of that name would share their unknown.
bool reservedHoleName(const std::string& name) {
  auto digits = [&](std::size_t from, std::size_t to) {
    return from < to && std::all_of(name.begin() + static_cast<std::ptrdiff_t>(from),
                                    name.begin() + static_cast<std::ptrdiff_t>(to),
                                    [](char c) { return c >= '0' && c <= '9'; });
  };
  std::size_t bar = name.find('_');
  return name.rfind("if", 0) == 0 && bar != std::string::npos && digits(2, bar) && digits(bar + 1, name.size());
}

}  // namespace

// Holes check their own fit, since a conflict is about the hole, not the expression.
Sort Checker::sortOf(Expr& expr, HoleRef& ref, const Expect& expect) {
  if (holeMode_ == HoleMode::Forbidden) {
    if (firstReport("?" + ref.name))
      diags_.error(DiagKind::HoleNotAllowed, expr.span, fmt::runtime(holeContext_), ref.name);
    return kErrorSort;
  }
  Hole* hole = findHole(ref.name);
  if (!hole) {
    if (holeMode_ == HoleMode::VisibleOnly) {
      if (firstReport("?" + ref.name))
        diags_.error(DiagKind::HoleNotAllowed, expr.span, fmt::runtime(holeContext_), ref.name);
      return kErrorSort;
    }
    if (reservedHoleName(ref.name)) {
      diags_.error(DiagKind::ReservedHoleName, expr.span,
                   "`?{}` is the name of a choice hole of an outline `if` (`?ifK_j`, docs/language.md); name it otherwise",
                   ref.name);
      return kErrorSort;
    }
    // An unknown is a world element or a number, never `none`. An Error expectation (after an
    // earlier error) gives the hole the Error sort, so it stays quiet from here on.
    Sort sort{expect.sort.base, false};
    holeScopes_.back().holes[ref.name] =
        Hole{sort, expr.span, fmt::format("`?{}` became `{}` here, as {}", ref.name, sortName(sort), expect.what)};
    return sort;
  }
  if (!fits(hole->sort, expect.sort, expect.argument)) {
    diags_.error(DiagKind::HoleSortConflict, expr.span, "`?{}` is `{}`, but {} must be {}", ref.name,
                 sortName(hole->sort), expect.what, quoted(expect.sort));
    diags_.note(hole->origin, "{}", hole->reason);
    return kErrorSort;
  }
  return hole->sort;
}

Sort Checker::sortOf(Expr& expr, NameRef& ref, const Expect&) {
  if (ref.initial) return sortOfInitial(expr, ref);
  if (const Local* local = findLocal(ref.name)) {
    ref.ref = RefKind::Local;
    return local->sort;
  }
  if (auto builtin = findBuiltin(ref.name)) {
    const BuiltinInfo& info = builtinInfo(*builtin);
    if (!info.params.empty()) return arityError(expr.span, ref.name, "world function", info.params.size());
    ref.ref = RefKind::Builtin;
    ref.builtin = static_cast<int>(*builtin);
    return Sort{info.result, false};
  }
  const Global* global = lookupGlobal(ref.name, expr.span);
  if (!global) return kErrorSort;
  const Decl& decl = *global->decl;
  if (const auto* state = std::get_if<StateDecl>(&decl.node)) {
    if (!state->argSorts.empty()) return arityError(expr.span, ref.name, "state function", state->argSorts.size());
    ref.ref = RefKind::State;
    ref.decl = &decl;
    return state->result.sort;
  }
  if (const auto* predicate = std::get_if<PredicateDecl>(&decl.node)) {
    if (!predicate->params.empty()) return arityError(expr.span, ref.name, "predicate", predicate->params.size());
    ref.ref = RefKind::Predicate;
    ref.decl = &decl;
    return kBoolSort;
  }
  if (const auto* function = std::get_if<FunctionDecl>(&decl.node)) {
    if (!function->params.empty()) return arityError(expr.span, ref.name, "function", function->params.size());
    ref.ref = RefKind::Function;
    ref.decl = &decl;
    return function->result.sort;
  }
  return notAValue(expr.span, ref.name, decl);
}

Sort Checker::arityError(Span span, const std::string& name, const char* kind, std::size_t params) {
  diags_.error(DiagKind::WrongArity, span, "{} `{}` takes {} argument{}; apply it like `{}(...)`", kind, name,
               params, params == 1 ? "" : "s", name);
  return kErrorSort;
}

Sort Checker::notAValue(Span span, const std::string& name, const Decl& decl) {
  diags_.error(DiagKind::NotCallable, span, "`{}` is {}, which has no value in an expression", name,
               declKindName(decl));
  diags_.note(decl.nameSpan, "`{}` is declared here", name);
  return kErrorSort;
}

Sort Checker::sortOf(Expr& expr, Apply& apply, const Expect& expect) {
  if (apply.initial) return sortOfInitial(apply);
  auto checkArgsLoosely = [&] {
    for (auto& arg : apply.args) checkExpr(*arg, Expect{kErrorSort, true, ""});
    return kErrorSort;
  };
  if (const Local* local = findLocal(apply.callee)) {
    diags_.error(DiagKind::NotCallable, apply.calleeSpan, "`{}` is a value of sort `{}`, not a function",
                 apply.callee, sortName(local->sort));
    return checkArgsLoosely();
  }
  if (apply.callee == "ite" && globals_.find("ite") == globals_.end()) return conditional(apply, expect);
  if (auto builtin = findBuiltin(apply.callee)) {
    const BuiltinInfo& info = builtinInfo(*builtin);
    apply.ref = RefKind::Builtin;
    apply.builtin = static_cast<int>(*builtin);
    std::vector<Sort> params;
    for (BaseSort base : info.params) params.push_back(Sort{base, false});
    checkArguments(apply.callee, apply.calleeSpan, apply.args, params, "world function");
    return Sort{info.result, false};
  }
  const Global* global = lookupGlobal(apply.callee, apply.calleeSpan);
  if (!global) return checkArgsLoosely();
  const Decl& decl = *global->decl;
  if (const auto* state = std::get_if<StateDecl>(&decl.node)) {
    apply.ref = RefKind::State;
    apply.decl = &decl;
    checkArguments(apply.callee, apply.calleeSpan, apply.args, stateParamSorts(*state), "state function");
    return state->result.sort;
  }
  if (const auto* predicate = std::get_if<PredicateDecl>(&decl.node)) {
    apply.ref = RefKind::Predicate;
    apply.decl = &decl;
    checkArguments(apply.callee, apply.calleeSpan, apply.args, paramSorts(predicate->params), "predicate");
    return kBoolSort;
  }
  if (const auto* function = std::get_if<FunctionDecl>(&decl.node)) {
    apply.ref = RefKind::Function;
    apply.decl = &decl;
    checkArguments(apply.callee, apply.calleeSpan, apply.args, paramSorts(function->params), "function");
    return function->result.sort;
  }
  if (std::holds_alternative<ActionDecl>(decl.node)) {
    diags_.error(DiagKind::NotCallable, apply.calleeSpan,
                 "`{}` is an action; actions are called as statements of an outline, not inside expressions",
                 apply.callee);
    diags_.note(decl.nameSpan, "`{}` is declared here", apply.callee);
    return checkArgsLoosely();
  }
  if (const auto* procedure = std::get_if<ProgramDecl>(&decl.node); procedure && procedure->procedure) {
    diags_.error(DiagKind::NotCallable, apply.calleeSpan,
                 "`{}` is a procedure; it is called as the whole right side of an assignment of its results, "
                 "`x := {}(...)`, not inside an expression",
                 apply.callee, apply.callee);
    diags_.note(decl.nameSpan, "`{}` is declared here", apply.callee);
    return checkArgsLoosely();
  }
  notAValue(expr.span, apply.callee, decl);
  return checkArgsLoosely();
}

// `ite(c, a, b)`, the conditional expression (the form `tampc wp` prints function updates in): c
// is Bool, a and b have one sort up to `?` (or `none`); the result is optional when either is.
// It is resolved as a Builtin reference with no world function (builtin -1, callee `ite`): what
// wp::lower reads as the conditional.
Sort Checker::conditional(Apply& apply, const Expect& expect) {
  apply.ref = RefKind::Builtin;
  apply.builtin = -1;
  if (apply.args.size() != 3) {
    diags_.error(DiagKind::WrongArity, apply.calleeSpan,
                 "`ite` takes 3 arguments (a condition, a value when it holds, a value otherwise), but {} {} given",
                 apply.args.size(), apply.args.size() == 1 ? "is" : "are");
    for (auto& arg : apply.args) checkExpr(*arg, Expect{kErrorSort, true, ""});
    return kErrorSort;
  }
  checkExpr(*apply.args[0], Expect{kBoolSort, false, "the condition of `ite`"});
  // A side may be `none` or optional where a world sort is expected: the result's own check
  // against `expect` (in checkExpr) then decides, as for any `S?` term.
  Sort sideExpect = expect.sort;
  if (sideExpect.base != BaseSort::Int && sideExpect.base != BaseSort::Bool && sideExpect.base != BaseSort::Error &&
      sideExpect.base != BaseSort::None)
    sideExpect.optional = true;
  Sort a = checkExpr(*apply.args[1], Expect{sideExpect, expect.argument, "the second argument of `ite`"});
  bool open = a.base == BaseSort::None || a.base == BaseSort::Error;
  bool world = a.base != BaseSort::Int && a.base != BaseSort::Bool;
  Sort other = open ? sideExpect : Sort{a.base, world};
  Sort b = checkExpr(*apply.args[2], Expect{other, false, "the third argument of `ite` (the second's sort)"});
  if (open) return b.base == BaseSort::Error || b.base == BaseSort::None ? a : Sort{b.base, true};
  return Sort{a.base, a.optional || b.optional || b.base == BaseSort::None};
}

// `initial(f)`: f must be state, read where a scene gives it an initial value (outlines,
// actions, and the predicates and functions they inline); a program or axiom has no scene.
const Decl* Checker::initialTarget(const std::string& name, Span span) {
  if (currentDecl_ && (std::holds_alternative<ProgramDecl>(currentDecl_->node) ||
                       std::holds_alternative<AxiomDecl>(currentDecl_->node))) {
    diags_.error(DiagKind::InitialNotAllowed, span,
                 "`initial({})` reads the scene's initial state, and {} runs on no scene", name,
                 declKindName(*currentDecl_));
    return nullptr;
  }
  if (const Local* local = findLocal(name)) {
    diags_.error(DiagKind::InitialNotState, span, "`initial` takes a state name, and `{}` is a value of sort `{}`",
                 name, sortName(local->sort));
    return nullptr;
  }
  if (findBuiltin(name)) {
    diags_.error(DiagKind::InitialNotState, span,
                 "`{}` is a world function, which never changes; write `{}` without `initial`", name, name);
    return nullptr;
  }
  const Global* global = lookupGlobal(name, span);
  if (!global) return nullptr;
  const auto* state = std::get_if<StateDecl>(&global->decl->node);
  if (!state) {
    diags_.error(DiagKind::InitialNotState, span, "`initial` takes a state name, and `{}` is {}", name,
                 declKindName(*global->decl));
    diags_.note(global->decl->nameSpan, "`{}` is declared here", name);
    return nullptr;
  }
  return global->decl;
}

Sort Checker::sortOfInitial(Expr& expr, NameRef& ref) {
  const Decl* decl = initialTarget(ref.name, expr.span);
  if (!decl) return kErrorSort;
  const auto* state = &std::get<StateDecl>(decl->node);
  if (!state->argSorts.empty()) {
    diags_.error(DiagKind::WrongArity, expr.span, "state function `{}` takes {} argument{}; apply it like `initial({})(...)`",
                 ref.name, state->argSorts.size(), state->argSorts.size() == 1 ? "" : "s", ref.name);
    return kErrorSort;
  }
  ref.ref = RefKind::State;
  ref.decl = decl;
  return state->result.sort;
}

Sort Checker::sortOfInitial(Apply& apply) {
  const Decl* decl = initialTarget(apply.callee, apply.calleeSpan);
  if (!decl) {
    for (auto& arg : apply.args) checkExpr(*arg, Expect{kErrorSort, true, ""});
    return kErrorSort;
  }
  const auto& state = std::get<StateDecl>(decl->node);
  apply.ref = RefKind::State;
  apply.decl = decl;
  checkArguments(apply.callee, apply.calleeSpan, apply.args, stateParamSorts(state), "state function");
  return state.result.sort;
}

Sort Checker::sortOf(Expr&, Unary& unary, const Expect&) {
  if (unary.op == UnaryOp::Not) {
    checkExpr(*unary.operand, Expect{kBoolSort, false, "the operand of `!`"});
    return kBoolSort;
  }
  checkExpr(*unary.operand, Expect{kIntSort, false, "the operand of `-`"});
  return kIntSort;
}

Sort Checker::sortOf(Expr& expr, Binary& binary, const Expect&) {
  std::string op = opSpelling(binary.op);
  auto operands = [&](Sort sort) {
    checkExpr(*binary.lhs, Expect{sort, false, fmt::format("the left operand of `{}`", op)});
    checkExpr(*binary.rhs, Expect{sort, false, fmt::format("the right operand of `{}`", op)});
  };
  switch (binary.op) {
    case BinaryOp::Mul: case BinaryOp::Add: case BinaryOp::Sub: case BinaryOp::Div: case BinaryOp::Mod:
      operands(kIntSort);
      return kIntSort;
    case BinaryOp::Lt: case BinaryOp::Le: case BinaryOp::Gt: case BinaryOp::Ge:
      operands(kIntSort);
      return kBoolSort;
    case BinaryOp::And: case BinaryOp::Or: case BinaryOp::Implies: case BinaryOp::Iff:
      operands(kBoolSort);
      return kBoolSort;
    case BinaryOp::Eq: case BinaryOp::Ne:
      checkComparison(expr, binary, op);
      return kBoolSort;
  }
  return kErrorSort;
}

// `a == b`: both sides of one sort up to `?`, or `none` against an optional sort. A fresh hole
// takes its sort from the other side.
void Checker::checkComparison(Expr& expr, Binary& binary, const std::string& op) {
  auto side = [&](Expr& e, Sort other, const char* which) {
    if (other.base == BaseSort::None) return unknownHoleSort(e);  // `?x == none` says nothing
    return checkExpr(e, Expect{other, false, fmt::format("the {} operand of `{}`", which, op)});
  };
  Sort lhs, rhs;
  if (isFreshHole(*binary.lhs) && !isFreshHole(*binary.rhs)) {
    rhs = inferSort(*binary.rhs);
    lhs = side(*binary.lhs, rhs, "left");
  } else {
    lhs = inferSort(*binary.lhs);
    rhs = isFreshHole(*binary.rhs) ? side(*binary.rhs, lhs, "right") : inferSort(*binary.rhs);
  }
  if (lhs.base == BaseSort::Error || rhs.base == BaseSort::Error) return;
  bool lhsNone = lhs.base == BaseSort::None, rhsNone = rhs.base == BaseSort::None;
  if (lhsNone || rhsNone) {
    Sort other = lhsNone ? rhs : lhs;
    if (other.optional || other.base == BaseSort::None) return;
    diags_.error(DiagKind::SortMismatch, expr.span,
                 "a value of sort {} is never `none`; only optional sorts like `{}?` have `none`",
                 quoted(other), sortName(other));
    return;
  }
  if (lhs.base != rhs.base)
    diags_.error(DiagKind::SortMismatch, expr.span, "cannot compare {} with {}", quoted(lhs), quoted(rhs));
}

// The sort an expression has on its own; the Error expectation accepts every sort.
Sort Checker::inferSort(Expr& expr) {
  if (isFreshHole(expr)) return unknownHoleSort(expr);
  return checkExpr(expr, Expect{kErrorSort, false, ""});
}

Sort Checker::unknownHoleSort(Expr& expr) {
  const std::string& name = std::get<HoleRef>(expr.node).name;
  diags_.error(DiagKind::HoleSortUnknown, expr.span,
               "nothing here tells the sort of `?{}`; use it first where its sort is known, like an "
               "action argument",
               name);
  holeScopes_.back().holes[name] = Hole{kErrorSort, expr.span, ""};
  expr.sort = kErrorSort;
  return kErrorSort;
}

Sort Checker::sortOf(Expr&, Quantified& quantified, const Expect&) {
  std::size_t mark = locals_.size();
  declareBinders(quantified.binders, fmt::format("`{}`", quantifierSpelling(quantified.quantifier)));
  checkExpr(*quantified.body, Expect{kBoolSort, false,
                                     fmt::format("the body of `{}`", quantifierSpelling(quantified.quantifier))});
  locals_.resize(mark);
  return kBoolSort;
}

}  // namespace tampc::frontend::check_detail
