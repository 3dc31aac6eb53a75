// The checker's procedures and procedure calls (checker_internal.h; docs/language.md,
// "Procedures").
//
// A procedure `procedure p(a: Int) returns (r: Int) requires P ensures Q { S }` is checked like
// a program, with these scopes: `requires` sees the parameters, `ensures` the parameters and
// the results, the body those and its own local variables (the names it assigns that name
// nothing else). The parameters hold the values of the call's arguments and are never
// assigned, so `ensures` speaks of the values the procedure was called with; the body changes
// no state (E0236), so the results are all a call changes.
//
// A call is an assignment whose one value applies a procedure, `x, y := p(e1, e2)`: as many
// distinct program variables on the left as the procedure has results (E0203, E0235), the
// arguments of its parameters' sorts. It may stand in a program or a procedure, including the
// procedure's own body (recursion; the proof is then of partial correctness, docs/wp.md).
// Guarantees: the call's Apply has ref Procedure and the procedure in `decl`.
#include <map>
#include <string>

#include "frontend/checker_internal.h"

namespace tampc::frontend::check_detail {

void Checker::checkProcedure(ProgramDecl& procedure) {
  declareParams(procedure.params, "a procedure");
  forbidHoles("a procedure");
  for (auto& condition : procedure.preconditions)
    checkExpr(*condition, Expect{kBoolSort, false, "a `requires` clause"});
  // Results come into scope after `requires`: they have no value when the procedure starts.
  for (auto& result : procedure.results) {
    Sort sort = resolveSort(result.sort, "the sort of a result");
    if (result.isOut || result.isHole) {
      diags_.error(DiagKind::OutNotAllowed, result.span, "a result of a procedure is a plain name, `{}: {}`",
                   result.name, sortName(sort));
      continue;
    }
    if (const Local* other = findLocal(result.name)) {
      diags_.error(DiagKind::DuplicateDefinition, result.span, "`{}` is both a parameter and a result", result.name);
      diags_.note(other->span, "the parameter `{}` is here", result.name);
      continue;
    }
    locals_.push_back(Local{result.name, sort, result.span, true});
  }
  for (auto& condition : procedure.postconditions)
    checkExpr(*condition, Expect{kBoolSort, false, "an `ensures` clause"});
  declareProgramVariables(procedure.body);
  procedure_ = &procedure;
  checkBlock(procedure.body, BlockKind::Program);
  procedure_ = nullptr;
}

// The procedure `value` calls, when it is an application of one (shadowed by no local).
const ProgramDecl* Checker::calledProcedure(const Expr& value) {
  const auto* apply = std::get_if<Apply>(&value.node);
  if (apply == nullptr || apply->initial || findLocal(apply->callee)) return nullptr;
  auto it = globals_.find(apply->callee);
  if (it == globals_.end()) return nullptr;
  const auto* procedure = std::get_if<ProgramDecl>(&it->second.decl->node);
  return procedure && procedure->procedure ? procedure : nullptr;
}

void Checker::checkProcedureCall(Assign& assign, BlockKind kind) {
  Expr& value = *assign.values.front();
  Apply& call = std::get<Apply>(value.node);
  const ProgramDecl& procedure = *calledProcedure(value);
  auto it = globals_.find(call.callee);
  // A procedure may call itself: its contract, not its body, stands for the call.
  bool recursive = it->second.decl == currentDecl_;
  if (!recursive && !lookupGlobal(call.callee, call.calleeSpan)) {
    for (auto& arg : call.args) checkExpr(*arg, Expect{kErrorSort, true, ""});
    return;
  }
  if (kind != BlockKind::Program) {
    diags_.error(DiagKind::StatementNotAllowed, call.calleeSpan,
                 "a call of the procedure `{}` can stand only in a program or a procedure", call.callee);
    return;
  }
  call.ref = RefKind::Procedure;
  call.decl = it->second.decl;
  value.sort = procedure.results.empty() ? kBoolSort : procedure.results.front().sort.sort;
  checkArguments(call.callee, call.calleeSpan, call.args, paramSorts(procedure.params), "procedure");
  const std::size_t results = procedure.results.size();
  if (assign.targets.size() != results) {
    diags_.error(DiagKind::WrongArity, call.calleeSpan, "procedure `{}` has {} result{}, but {} {} assigned", call.callee,
                 results, results == 1 ? "" : "s", assign.targets.size(),
                 assign.targets.size() == 1 ? "variable is" : "variables are");
    diags_.note(it->second.decl->nameSpan, "`{}` is declared here", call.callee);
  }
  std::map<std::string, Span> seen;
  for (std::size_t i = 0; i < assign.targets.size(); ++i) {
    LValue& target = assign.targets[i];
    const Local* local = findLocal(target.name);
    if (local == nullptr || !local->programVariable || !target.args.empty()) {
      diags_.error(DiagKind::ProcedureCallTarget, target.span,
                   "the results of `{}` go to program variables, and `{}` is not one", call.callee, target.name);
      continue;
    }
    if (auto [first, inserted] = seen.emplace(target.name, target.span); !inserted) {
      diags_.error(DiagKind::ProcedureCallTarget, target.span, "`{}` receives two results of `{}`", target.name,
                   call.callee);
      diags_.note(first->second, "the first is assigned here");
      continue;
    }
    if (i < results && !fits(procedure.results[i].sort.sort, local->sort, false))
      diags_.error(DiagKind::SortMismatch, target.span, "result `{}` of `{}` is `{}`, but `{}` is `{}`",
                   procedure.results[i].name, call.callee, sortName(procedure.results[i].sort.sort), target.name,
                   sortName(local->sort));
  }
}

}  // namespace tampc::frontend::check_detail
