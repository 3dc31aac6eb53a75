// The checker's statements (checker_internal.h; the rules are in checker.cpp's header comment).
//
// Expects: the declaration's parameters are declared in `locals_` and its holes, if any, in
// `holeScopes_`, with `holeMode_` set for its body. Guarantees: a statement a block does not
// allow is reported once and its contents are skipped; every LValue that names state has
// `decl`, every Call the action in `decl`; a loop's variable and holes, and a `forall` update's
// binders, are in scope exactly for it, and `locals_` and `holeScopes_` are as before afterwards.
#include <map>
#include <string>
#include <type_traits>
#include <variant>

#include "frontend/checker_internal.h"

namespace tampc::frontend::check_detail {
namespace {

const char* blockDescription(BlockKind kind) {
  switch (kind) {
    case BlockKind::Effects: return "an action's effects, which hold only assignments to state";
    case BlockKind::Outline:
      return "an outline, which holds action calls, `skip`, `abort`, `if`, `foreach` and `while exists` loops";
    case BlockKind::Program:
      return "a program, which holds `skip`, `abort`, assignments, procedure calls, `assert`, `if`, `do` and "
             "intermediate assertions `{P}`";
  }
  return "";
}

const char* stmtDescription(const Stmt& stmt) {
  return std::visit(
      [](const auto& node) -> const char* {
        using T = std::decay_t<decltype(node)>;
        if constexpr (std::is_same_v<T, Skip>) return "`skip`";
        else if constexpr (std::is_same_v<T, Abort>) return "`abort`";
        else if constexpr (std::is_same_v<T, Assign>) return "an assignment";
        else if constexpr (std::is_same_v<T, ForallUpdate>) return "a `forall` update";
        else if constexpr (std::is_same_v<T, Call>) return "an action call";
        else if constexpr (std::is_same_v<T, If>) return "`if`";
        else if constexpr (std::is_same_v<T, Do>) return "`do`";
        else if constexpr (std::is_same_v<T, Foreach>) return "`foreach`";
        else if constexpr (std::is_same_v<T, Assert>) return node.intermediate ? "an intermediate assertion `{P}`" : "`assert`";
        else return "`while exists`";
      },
      stmt.node);
}

bool allowedIn(const Stmt& stmt, BlockKind kind) {
  return std::visit(
      [kind](const auto& node) {
        using T = std::decay_t<decltype(node)>;
        if constexpr (std::is_same_v<T, Assign> || std::is_same_v<T, ForallUpdate>)
          return kind == BlockKind::Effects || kind == BlockKind::Program;
        else if constexpr (std::is_same_v<T, Call> || std::is_same_v<T, Foreach> ||
                           std::is_same_v<T, WhileExists>)
          return kind == BlockKind::Outline;
        else if constexpr (std::is_same_v<T, Do> || std::is_same_v<T, Assert>)
          return kind == BlockKind::Program;  // an outline says what must hold with `require` and `where`
        else
          return kind == BlockKind::Program || kind == BlockKind::Outline;  // skip, abort, if
      },
      stmt.node);
}

}  // namespace

void Checker::checkBlock(Block& block, BlockKind kind) {
  for (auto& stmt : block) {
    if (!allowedIn(*stmt, kind)) {
      diags_.error(DiagKind::StatementNotAllowed, stmt->span, "{} cannot stand in {}",
                   stmtDescription(*stmt), blockDescription(kind));
      continue;  // its contents would only add errors that follow from this one
    }
    // A branch of an outline's `if` is straight-line: the runtime solves the choice and the
    // branch as part of one segment, and a loop is a sequence of segments (docs/language.md).
    bool loop = std::holds_alternative<Foreach>(stmt->node) || std::holds_alternative<WhileExists>(stmt->node);
    if (loop && outlineIfDepth_ > 0) {
      diags_.error(DiagKind::LoopInOutlineIf, stmt->span,
                   "{} cannot stand in a branch of an outline's `if`; a branch holds action calls, `skip`, "
                   "`abort` and nested `if`s (put the `if` inside the loop instead)",
                   stmtDescription(*stmt));
      continue;
    }
    std::visit([&](auto& node) { checkStmt(node, kind); }, stmt->node);
  }
}

void Checker::checkStmt(Assign& assign, BlockKind kind) {
  if (assign.values.size() == 1 && calledProcedure(*assign.values.front())) return checkProcedureCall(assign, kind);
  if (assign.targets.size() != assign.values.size()) {  // the builder let `x, y := f(a)` through for this
    // `u, v := swapp(a)` with `swapp` declared nowhere is one mistake, an unknown name: say only that.
    const auto& callee = std::get<Apply>(assign.values.front()->node).callee;
    bool known = findLocal(callee) || findBuiltin(callee) || globals_.count(callee) != 0;
    if (known)
      diags_.error(DiagKind::WrongArity, assign.targets.front().span, "{} targets but {} value in a concurrent assignment",
                 assign.targets.size(), assign.values.size());
    for (auto& value : assign.values) checkExpr(*value, Expect{kErrorSort, false, ""});
    return;
  }
  std::map<std::string, Span> plainTargets;
  for (std::size_t i = 0; i < assign.targets.size() && i < assign.values.size(); ++i) {
    LValue& target = assign.targets[i];
    if (target.args.empty()) {
      auto [it, inserted] = plainTargets.emplace(target.name, target.span);
      if (!inserted) {
        diags_.error(DiagKind::AssignedTwice, target.span,
                     "`{}` is assigned twice in one concurrent assignment", target.name);
        diags_.note(it->second, "the first assignment to `{}` is here", target.name);
      }
    }
    Sort sort = checkTarget(target, kind);
    checkExpr(*assign.values[i], Expect{sort, false, fmt::format("the value assigned to `{}`", target.name)});
  }
}

void Checker::checkStmt(ForallUpdate& update, BlockKind kind) {
  std::size_t mark = locals_.size();
  declareBinders(update.binders, "a `forall` update");
  if (update.guard) checkExpr(*update.guard, Expect{kBoolSort, false, "the condition of a `forall` update"});
  Sort sort = checkTarget(update.target, kind);
  checkExpr(*update.value, Expect{sort, false, fmt::format("the value assigned to `{}`", update.target.name)});
  locals_.resize(mark);
}

// Resolves the left side of `:=`; returns the sort a value must have.
Sort Checker::checkTarget(LValue& target, BlockKind kind) {
  auto checkArgsLoosely = [&] {
    for (auto& arg : target.args) checkExpr(*arg, Expect{kErrorSort, true, ""});
    return kErrorSort;
  };
  if (const Local* local = findLocal(target.name)) {
    if (local->programVariable) {
      if (!target.args.empty()) {
        diags_.error(DiagKind::WrongArity, target.span,
                     "`{}` is a program variable; it takes no arguments", target.name);
        return checkArgsLoosely();
      }
      return local->sort;
    }
    if (procedure_ != nullptr)
      diags_.error(DiagKind::AssignToNonState, target.span,
                   "`{}` is a parameter of the procedure, the value it is called with; assign a result or a "
                   "local variable instead",
                   target.name);
    else if (kind == BlockKind::Program)
      diags_.error(DiagKind::AssignToNonState, target.span,
                   "`{}` is a parameter of the program, a fixed input; assign a program variable instead",
                   target.name);
    else
      diags_.error(DiagKind::AssignToNonState, target.span,
                   "`{}` is a parameter, not state; only state can be assigned", target.name);
    return checkArgsLoosely();
  }
  if (findBuiltin(target.name)) {
    diags_.error(DiagKind::AssignToNonState, target.span,
                 "`{}` is a world function, fixed by the domain and scene; only state can be assigned",
                 target.name);
    return checkArgsLoosely();
  }
  const Global* global = lookupGlobal(target.name, target.span);
  if (!global) return checkArgsLoosely();
  const auto* state = std::get_if<StateDecl>(&global->decl->node);
  if (!state) {
    diags_.error(DiagKind::AssignToNonState, target.span, "`{}` is {}, not state; only state can be assigned",
                 target.name, declKindName(*global->decl));
    diags_.note(global->decl->nameSpan, "`{}` is declared here", target.name);
    return checkArgsLoosely();
  }
  target.decl = global->decl;
  if (procedure_ != nullptr) {
    diags_.error(DiagKind::ProcedureAssignsState, target.span,
                 "a procedure changes only its results and local variables, and `{}` is state; make it a result",
                 target.name);
    diags_.note(global->decl->nameSpan, "`{}` is declared here", target.name);
  }
  checkArguments(target.name, target.span, target.args, stateParamSorts(*state), "state function");
  return state->result.sort;
}

void Checker::checkStmt(Call& call, BlockKind) {
  const Decl* action = lookupAction(call.action, call.actionSpan, false);
  call.decl = action;
  if (!action) {
    for (auto& arg : call.args) checkExpr(*arg, Expect{kErrorSort, true, ""});
  } else {
    const auto& params = std::get<ActionDecl>(action->node).params;
    if (call.args.size() != params.size())
      diags_.error(DiagKind::WrongArity, call.actionSpan, "action `{}` takes {} argument{}, but {} {} given",
                   call.action, params.size(), params.size() == 1 ? "" : "s", call.args.size(),
                   call.args.size() == 1 ? "is" : "are");
    for (std::size_t i = 0; i < call.args.size(); ++i) {
      Expr& arg = *call.args[i];
      if (i >= params.size()) {
        checkExpr(arg, Expect{kErrorSort, true, ""});
        continue;
      }
      const Param& param = params[i];
      std::string what = fmt::format("argument {} of `{}`", i + 1, call.action);
      if (param.isOut && !std::holds_alternative<HoleRef>(arg.node)) {
        diags_.error(DiagKind::OutArgumentNotHole, arg.span,
                     "{} is the `out` parameter `?{}`; give it a hole like `?{}`", what, param.name,
                     param.name);
        checkExpr(arg, Expect{kErrorSort, true, ""});
        continue;
      }
      checkExpr(arg, Expect{param.sort.sort, !param.isOut, what});
    }
  }
  if (call.where) checkExpr(*call.where, Expect{kBoolSort, false, "a `where` clause"});
  if (auto handler = handledActions_.find(call.action); handler != handledActions_.end() && outlineIfDepth_ > 0) {
    diags_.error(DiagKind::HandledCallInOutlineIf, call.actionSpan,
                 "`{}` has a handler, so it cannot be called in a branch of an outline's `if` (the "
                 "handler would run between the choice and the branch's other steps)",
                 call.action);
    diags_.note(handler->second, "the handler of `{}` is here", call.action);
  }
}

void Checker::checkStmt(If& node, BlockKind kind) {
  if (kind == BlockKind::Outline) ++outlineIfDepth_;
  for (auto& branch : node.branches) checkGuarded(branch, kind);
  if (kind == BlockKind::Outline) --outlineIfDepth_;
}

void Checker::checkStmt(Do& node, BlockKind kind) {
  if (node.invariant) checkExpr(*node.invariant, Expect{kBoolSort, false, "a loop invariant"});
  if (node.bound) checkExpr(*node.bound, Expect{kIntSort, false, "a `decreases` bound"});
  for (auto& branch : node.branches) checkGuarded(branch, kind);
}

void Checker::checkStmt(Assert& assertion, BlockKind) {
  checkExpr(*assertion.condition,
            Expect{kBoolSort, false, assertion.intermediate ? "an intermediate assertion" : "an `assert`"});
}

void Checker::checkGuarded(GuardedCommand& branch, BlockKind kind) {
  checkExpr(*branch.guard, Expect{kBoolSort, false, "a guard"});
  checkBlock(branch.body, kind);
}

void Checker::checkStmt(Foreach& loop, BlockKind kind) {
  Sort sort = resolveSort(loop.var.sort, "the sort of a `foreach` variable");
  if (sort.base == BaseSort::Int || sort.base == BaseSort::Bool) {
    diags_.error(DiagKind::NotQuantifiable, loop.var.sort.span,
                 "`foreach` runs over the elements of a world sort, and `{}` has no finite set of them",
                 sortName(sort));
    sort = kErrorSort;
  }
  std::size_t mark = locals_.size();
  locals_.push_back(Local{loop.var.name, sort, loop.var.span});
  if (loop.where) {
    HoleMode saved = holeMode_;
    holeMode_ = HoleMode::VisibleOnly;
    holeContext_ = "`?{}` does not exist here; a `foreach` condition can only use holes of the enclosing iteration";
    checkExpr(*loop.where, Expect{kBoolSort, false, "a `foreach` condition"});
    holeMode_ = saved;
  }
  holeScopes_.emplace_back();  // every iteration has its own holes
  openHoles();
  checkBlock(loop.body, kind);
  holeScopes_.pop_back();
  locals_.resize(mark);
}

void Checker::checkStmt(WhileExists& loop, BlockKind kind) {
  std::size_t mark = locals_.size();
  holeScopes_.emplace_back();
  std::map<std::string, Span> seen;
  for (auto& binder : loop.holes) {
    Sort sort = resolveSort(binder.sort, "the sort of a hole");
    if (!noteDuplicate(seen, binder.name, binder.span, "hole")) continue;
    if (!binder.isHole) {
      diags_.error(DiagKind::HoleRequired, binder.span,
                   "`while exists` binds holes the solver fills; write `?{}`", binder.name);
      locals_.push_back(Local{binder.name, kErrorSort, binder.span});  // keeps its uses quiet
      continue;
    }
    holeScopes_.back().holes[binder.name] =
        Hole{sort, binder.span, fmt::format("`?{}` is declared `{}` here", binder.name, sortName(sort))};
  }
  holeMode_ = HoleMode::VisibleOnly;
  holeContext_ = "`?{}` does not exist here; a `while exists` condition can only use its own holes and those of the enclosing iteration";
  checkExpr(*loop.condition, Expect{kBoolSort, false, "a `while exists` condition"});
  openHoles();
  checkBlock(loop.body, kind);
  holeScopes_.pop_back();
  locals_.resize(mark);
}

}  // namespace tampc::frontend::check_detail
