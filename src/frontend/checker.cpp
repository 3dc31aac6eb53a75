// Name resolution and sort checking over a whole unit (step 4 of frontend.h): the unit and its
// declarations (checker_internal.h says where the statements and expressions are checked).
//
// Expects: a unit whose modules parsed without errors, dependencies first.
// Guarantees when no error was reported: every Expr has a sort other than Error; every NameRef and
// Apply says what it refers to (ref, builtin, decl); every LValue that names state has `decl`;
// every Call and Handler has the action in `decl`; every SortRef names a built-in sort.
//
// The rules, in the language's terms (docs/language.md has them with examples):
// - One namespace for the declarations of a unit. A name must be declared before it is used
//   (imports come first), which also rules out recursive predicates and functions: they are
//   macros that later phases expand.
// - Locals (parameters, bound names, foreach variables, handler patterns) shadow declarations;
//   declarations shadow nothing: redeclaring a name or a world function is an error.
// - Program variables: a name assigned in a `program` that names nothing else is an `Int`
//   variable of that program, visible in its `requires`, `ensures` and body (Euclid's `x` and `y`
//   are not declared in the thesis either). Its LValue keeps decl == nullptr and its uses are
//   Local NameRefs; program parameters are fixed inputs and cannot be assigned.
// - Holes. In an action only its `out ?h` parameters exist. In an outline a hole is declared by
//   its first use (its sort comes from where it stands) or by a `while exists` binder; it belongs
//   to the innermost loop iteration (or handler, or the outline body), so every iteration gets its
//   own. A `foreach` or `while exists` condition may only use holes that already exist there.
//   `require path` mentions exactly one hole, standing for every Path hole. Nowhere else.
// - Sorts. `S` fits `S?`; `none` fits every `S?`; an argument of sort `S?` may stand where `S` is
//   expected (a world function of `none` is undefined, and an atom over an undefined term is
//   false), but nowhere else: `loc(o) == 3` and `robot := loc(o)` are mismatches.
// After an error an expression gets the Error sort, which fits everywhere, so that one mistake
// gives one diagnostic.
//
// This part: the entry (every declaration is first entered in the one namespace, then checked
// in unit order), the declarations themselves (parameters, written sorts, requirements,
// handlers), the scopes of bound names, and the lookup of declared names and actions, which
// enforces declare-before-use. checker_stmt.cpp and checker_expr.cpp check the bodies.
#include <map>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include "frontend/checker_internal.h"

namespace tampc::frontend::check_detail {
namespace {

// Collects the distinct hole names of an expression (for `require path`). The parser bounds the
// nesting depth, so recursion here is bounded too.
void collectHoles(const Expr& expr, std::set<std::string>& names) {
  std::visit(
      [&](const auto& node) {
        using T = std::decay_t<decltype(node)>;
        if constexpr (std::is_same_v<T, HoleRef>) names.insert(node.name);
        else if constexpr (std::is_same_v<T, Apply>) {
          for (const auto& arg : node.args) collectHoles(*arg, names);
        } else if constexpr (std::is_same_v<T, Unary>) collectHoles(*node.operand, names);
        else if constexpr (std::is_same_v<T, Binary>) {
          collectHoles(*node.lhs, names);
          collectHoles(*node.rhs, names);
        } else if constexpr (std::is_same_v<T, Quantified>) collectHoles(*node.body, names);
        else if constexpr (std::is_same_v<T, RangeQuantified>) {
          collectHoles(*node.lo, names);
          collectHoles(*node.hi, names);
          collectHoles(*node.body, names);
        }
      },
      expr.node);
}

}  // namespace

const char* declKindName(const Decl& decl) {
  return std::visit(
      [](const auto& node) -> const char* {
        using T = std::decay_t<decltype(node)>;
        if constexpr (std::is_same_v<T, Import>) return "an import";
        else if constexpr (std::is_same_v<T, StateDecl>) return "state";
        else if constexpr (std::is_same_v<T, PredicateDecl>) return "a predicate";
        else if constexpr (std::is_same_v<T, FunctionDecl>) return "a function";
        else if constexpr (std::is_same_v<T, AxiomDecl>) return "an axiom";
        else if constexpr (std::is_same_v<T, ActionDecl>) return "an action";
        else if constexpr (std::is_same_v<T, OutlineDecl>) return "an outline";
        else if constexpr (std::is_same_v<T, ProgramDecl>) return node.procedure ? "a procedure" : "a program";
        else if constexpr (std::is_same_v<T, DomainDecl>) return "a domain";
        else return "a scene";
      },
      decl.node);
}

void Checker::run() {
  collectGlobals();
  std::size_t order = 0;
  for (auto& module : unit_.modules)
    for (auto& decl : module.decls) {
      current_ = order++;
      checkDecl(*decl);
    }
}

// ---------------------------------------------------------------------------------------------
// Declarations

void Checker::collectGlobals() {
  std::size_t order = 0;
  for (auto& module : unit_.modules)
    for (auto& decl : module.decls) {
      std::size_t index = order++;
      if (decl->name.empty()) continue;
      if (findBuiltin(decl->name)) {
        diags_.error(DiagKind::DuplicateDefinition, decl->nameSpan,
                     "`{}` is a built-in world function and cannot be redefined", decl->name);
        continue;
      }
      auto [it, inserted] = globals_.emplace(decl->name, Global{decl.get(), index});
      if (!inserted) {
        diags_.error(DiagKind::DuplicateDefinition, decl->nameSpan, "`{}` is already defined",
                     decl->name);
        diags_.note(it->second.decl->nameSpan, "the previous definition of `{}` is here", decl->name);
      }
    }
}

void Checker::checkDecl(Decl& decl) {
  currentDecl_ = &decl;
  locals_.clear();
  holeScopes_.clear();
  reportedNames_.clear();
  std::visit([&](auto& node) { checkDeclNode(decl, node); }, decl.node);
}

void Checker::checkDeclNode(Decl&, StateDecl& state) {
  for (auto& sort : state.argSorts) resolveSort(sort, "the argument sort of a state function");
  resolveSort(state.result, nullptr);
}

void Checker::checkDeclNode(Decl& decl, PredicateDecl& predicate) {
  declareParams(predicate.params, "a predicate");
  forbidHoles("a predicate body");
  checkExpr(*predicate.body, Expect{kBoolSort, false, fmt::format("the body of predicate `{}`", decl.name)});
}

void Checker::checkDeclNode(Decl& decl, FunctionDecl& function) {
  declareParams(function.params, "a function");
  Sort result = resolveSort(function.result, nullptr);
  if (function.body) {
    forbidHoles("a function body");
    checkExpr(*function.body, Expect{result, false, fmt::format("the body of function `{}`", decl.name)});
  }
}

void Checker::checkDeclNode(Decl&, AxiomDecl& axiom) {
  forbidHoles("an axiom");
  checkExpr(*axiom.body, Expect{kBoolSort, false, "an axiom"});
}

void Checker::checkDeclNode(Decl& decl, ActionDecl& action) {
  // An action's holes are exactly its `out ?h` parameters.
  holeScopes_.emplace_back();
  std::map<std::string, Span> seen;
  for (auto& param : action.params) {
    Sort sort = resolveSort(param.sort, param.isHole ? "the sort of a hole" : nullptr);
    if (param.isOut && !param.isHole) {
      diags_.error(DiagKind::HoleRequired, param.span,
                   "an `out` parameter is a hole the solver fills; write it as `out ?{}`", param.name);
    } else if (param.isHole && !param.isOut) {
      diags_.error(DiagKind::HoleNotAllowed, param.span,
                   "a hole parameter must be `out`; write `out ?{}`", param.name);
    }
    std::string key = (param.isHole ? "?" : "") + param.name;
    if (!noteDuplicate(seen, key, param.span, "parameter")) continue;
    if (param.isHole)
      holeScopes_.back().holes[param.name] =
          Hole{sort, param.span, fmt::format("`?{}` is declared `{}` here", param.name, sortName(sort))};
    else
      locals_.push_back(Local{param.name, sort, param.span});
  }
  holeMode_ = HoleMode::VisibleOnly;
  holeContext_ = fmt::format("`?{{}}` is not an `out` parameter of action `{}`", decl.name);
  for (auto& clause : action.preconditions)
    checkExpr(*clause.condition, Expect{kBoolSort, false, "a `requires` clause"});
  checkBlock(action.effects, BlockKind::Effects);
}

void Checker::checkDeclNode(Decl&, OutlineDecl& outline) {
  declareParams(outline.params, "an outline");
  for (auto& requirement : outline.requirements) checkRequirement(requirement);
  std::map<std::string, Span> handled;
  for (auto& handler : outline.handlers) checkHandler(handler, handled);
  holeScopes_.emplace_back();
  openHoles();
  for (const auto& handler : outline.handlers) handledActions_.emplace(handler.action, handler.actionSpan);
  checkBlock(outline.body, BlockKind::Outline);
  handledActions_.clear();
}

void Checker::checkDeclNode(Decl&, ProgramDecl& program) {
  if (program.procedure) return checkProcedure(program);
  declareParams(program.params, "a program");
  std::vector<std::pair<std::string, std::optional<Global>>> variables = declareVarClause(program);
  declareProgramVariables(program.body);
  forbidHoles("a program");
  for (auto& condition : program.preconditions)
    checkExpr(*condition, Expect{kBoolSort, false, "a `requires` clause"});
  for (auto& condition : program.postconditions)
    checkExpr(*condition, Expect{kBoolSort, false, "an `ensures` clause"});
  checkBlock(program.body, BlockKind::Program);
  for (const auto& [name, hidden] : variables) {
    if (hidden) globals_.insert_or_assign(name, *hidden);
    else globals_.erase(name);
  }
}

// A program's `var x: S, a: Int -> S` are state declarations of this program alone: visible
// (as globals, so that reading, assigning and `a(i) := e` are those of state) while it is
// checked. A name may not be a declaration the program sees; one declared after it (later in
// the file, or in a file that imports it) is hidden meanwhile. Returns each name it entered
// with what it hid, for the caller to put back.
std::vector<std::pair<std::string, std::optional<Checker::Global>>> Checker::declareVarClause(ProgramDecl& program) {
  std::vector<std::pair<std::string, std::optional<Global>>> added;
  std::map<std::string, Span> seen;
  for (const auto& param : program.params) seen.emplace(param.name, param.span);
  for (auto& decl : program.variables) {
    auto& state = std::get<StateDecl>(decl->node);
    for (auto& sort : state.argSorts) resolveSort(sort, "the index sort of an array");
    resolveSort(state.result, "a program variable");
    if (decl->name.front() == '?') {
      diags_.error(DiagKind::HoleNotAllowed, decl->nameSpan, "a program variable is a plain name, not a hole; write `{}`",
                   decl->name.substr(1));
      continue;
    }
    if (!noteDuplicate(seen, decl->name, decl->nameSpan, "variable")) continue;
    auto it = globals_.find(decl->name);
    bool visible = it != globals_.end() && it->second.order < current_;
    if (findBuiltin(decl->name) || visible) {
      diags_.error(DiagKind::DuplicateDefinition, decl->nameSpan, "`{}` is already defined", decl->name);
      if (visible) diags_.note(it->second.decl->nameSpan, "the previous definition of `{}` is here", decl->name);
      continue;
    }
    added.emplace_back(decl->name, it != globals_.end() ? std::optional<Global>(it->second) : std::nullopt);
    globals_.insert_or_assign(decl->name, Global{decl.get(), kProgramVariable});
  }
  return added;
}

// Parameters of everything but actions: plain names, never `out`, never holes.
void Checker::declareParams(std::vector<Param>& params, const char* owner) {
  std::map<std::string, Span> seen;
  for (auto& param : params) {
    Sort sort = resolveSort(param.sort, nullptr);
    if (param.isOut) {
      diags_.error(DiagKind::OutNotAllowed, param.span,
                   "only actions have `out` parameters; this is a parameter of {}", owner);
    } else if (param.isHole) {
      diags_.error(DiagKind::HoleNotAllowed, param.span,
                   "a parameter of {} is a plain name; holes are `out` parameters of actions", owner);
    }
    if (noteDuplicate(seen, param.name, param.span, "parameter"))
      locals_.push_back(Local{param.name, sort, param.span});
  }
}

// Reports E0202 when `name` was already seen in this list; returns whether it is new.
bool Checker::noteDuplicate(std::map<std::string, Span>& seen, const std::string& name, Span span,
                            const char* what) {
  if (name == "_") return true;
  auto [it, inserted] = seen.emplace(name, span);
  if (inserted) return true;
  diags_.error(DiagKind::DuplicateDefinition, span, "{} `{}` is declared twice", what, name);
  diags_.note(it->second, "the first `{}` is here", name);
  return false;
}

// Resolves a written sort. `plainOnly`, when given, names a place where `S?` may not stand.
// After reporting a misplaced `?` the sort is kept without it, so later uses agree.
Sort Checker::resolveSort(SortRef& ref, const char* plainOnly) {
  if (ref.sort.base == BaseSort::Error) {
    std::string name = ref.written;
    if (!name.empty() && name.back() == '?') name.pop_back();
    diags_.error(DiagKind::UnknownSort, ref.span,
                 "unknown sort `{}`; the sorts are Object, Slot, Base, Region, Area, Path, Int and Bool",
                 name);
    return kErrorSort;
  }
  if (ref.sort.optional) {
    if (ref.sort.base == BaseSort::Int || ref.sort.base == BaseSort::Bool) {
      diags_.error(DiagKind::OptionalNotAllowed, ref.span,
                   "`{}` cannot be optional; only world sorts have the value `none`",
                   sortName(Sort{ref.sort.base, false}));
      ref.sort.optional = false;
    } else if (plainOnly) {
      diags_.error(DiagKind::OptionalNotAllowed, ref.span, "{} cannot be optional: write `{}`",
                   plainOnly, sortName(Sort{ref.sort.base, false}));
      ref.sort.optional = false;
    }
  }
  return ref.sort;
}

// Program variables are the names a program assigns that name nothing else (header comment).
void Checker::declareProgramVariables(const Block& block) {
  for (const auto& stmt : block) {
    if (const auto* assign = std::get_if<Assign>(&stmt->node)) {
      for (const auto& target : assign->targets) {
        if (!target.args.empty() || findLocal(target.name) || globals_.count(target.name) ||
            findBuiltin(target.name))
          continue;
        locals_.push_back(Local{target.name, kIntSort, target.span, true});
      }
    } else if (const auto* ifStmt = std::get_if<If>(&stmt->node)) {
      for (const auto& branch : ifStmt->branches) declareProgramVariables(branch.body);
    } else if (const auto* doStmt = std::get_if<Do>(&stmt->node)) {
      for (const auto& branch : doStmt->branches) declareProgramVariables(branch.body);
    }
  }
}

void Checker::checkRequirement(Requirement& requirement) {
  Expect expect{kBoolSort, false, fmt::format("a `require {}`", requireKindSpelling(requirement.kind))};
  if (requirement.kind != RequireKind::Path) {
    forbidHoles(requirement.kind == RequireKind::Final ? "a `require final` (it speaks of the final state)"
                                                       : "a `require always` (it speaks of every state)");
    checkExpr(*requirement.condition, expect);
    return;
  }
  // The one hole of a path requirement stands for every Path hole of the outline.
  std::set<std::string> names;
  collectHoles(*requirement.condition, names);
  Sort holeSort{BaseSort::Path, false};
  if (names.size() != 1) {
    diags_.error(DiagKind::PathRequireHoles, requirement.condition->span,
                 "a `require path` must mention exactly one hole, the path it constrains (like "
                 "`length(?p) <= 10`); this one mentions {}",
                 names.size());
    holeSort = kErrorSort;
  }
  holeScopes_.emplace_back();
  for (const auto& name : names)
    holeScopes_.back().holes[name] =
        Hole{holeSort, requirement.span,
             fmt::format("`?{}` stands for every `Path` hole in a `require path`", name)};
  holeMode_ = HoleMode::VisibleOnly;
  holeContext_ = "`?{}` is not the hole of this `require path`";
  checkExpr(*requirement.condition, expect);
  holeScopes_.pop_back();
}

void Checker::checkHandler(Handler& handler, std::map<std::string, Span>& handled) {
  const Decl* action = lookupAction(handler.action, handler.actionSpan, true);
  handler.decl = action;
  noteDuplicate(handled,
                fmt::format("{} {}", handler.when == HandlerWhen::Before ? "before" : "after", handler.action),
                handler.actionSpan, "handler");
  std::size_t localMark = locals_.size();
  holeScopes_.emplace_back();
  const std::vector<Param>* params = action ? &std::get<ActionDecl>(action->node).params : nullptr;
  if (params && handler.patterns.size() != params->size())
    diags_.error(DiagKind::WrongArity, handler.actionSpan, "action `{}` has {} parameter{}, but the handler names {}",
                 handler.action, params->size(), params->size() == 1 ? "" : "s", handler.patterns.size());
  std::map<std::string, Span> seen;
  for (std::size_t i = 0; i < handler.patterns.size(); ++i)
    bindPattern(handler.patterns[i], params && i < params->size() ? &(*params)[i] : nullptr, seen);
  openHoles();
  checkBlock(handler.body, BlockKind::Outline);
  holeScopes_.pop_back();
  locals_.resize(localMark);
}

// Binds one handler pattern to the action's parameter; without one (after an error already
// reported) the pattern is bound with the Error sort so that the body stays quiet.
void Checker::bindPattern(const Pattern& pattern, const Param* param, std::map<std::string, Span>& seen) {
  if (pattern.wildcard) return;
  if (param && pattern.isHole && !param->isOut) {
    diags_.error(DiagKind::HoleNotAllowed, pattern.span,
                 "parameter `{}` is not `out`; bind it with a name or `_`", param->name);
    param = nullptr;
  } else if (param && !pattern.isHole && param->isOut) {
    diags_.error(DiagKind::OutArgumentNotHole, pattern.span,
                 "parameter `?{}` is `out`; bind it with a hole like `?{}` or with `_`", param->name,
                 pattern.name);
    param = nullptr;
  }
  if (!noteDuplicate(seen, (pattern.isHole ? "?" : "") + pattern.name, pattern.span, "pattern")) return;
  Sort sort = param ? param->sort.sort : kErrorSort;
  if (pattern.isHole)
    holeScopes_.back().holes[pattern.name] =
        Hole{sort, pattern.span, fmt::format("`?{}` is the action's `{}` parameter", pattern.name, sortName(sort))};
  else
    locals_.push_back(Local{pattern.name, sort, pattern.span});
}

// ---------------------------------------------------------------------------------------------
// Scopes and name lookup

void Checker::forbidHoles(std::string context) {
  holeMode_ = HoleMode::Forbidden;
  holeContext_ = "`?{}` cannot stand in " + context + "; holes belong to actions' `out` parameters and outlines";
}

void Checker::declareBinders(std::vector<Binder>& binders, const std::string& owner) {
  std::map<std::string, Span> seen;
  for (auto& binder : binders) {
    Sort sort = resolveSort(binder.sort, "the sort a quantifier ranges over");
    if (binder.isHole) {
      diags_.error(DiagKind::HoleNotAllowed, binder.span,
                   "{} binds names, not holes; write `{}`", owner, binder.name);
    }
    if (noteDuplicate(seen, binder.name, binder.span, "bound name"))
      locals_.push_back(Local{binder.name, sort, binder.span});
  }
}

// A declaration visible here, or nothing after reporting why not.
const Checker::Global* Checker::lookupGlobal(const std::string& name, Span use) {
  auto it = globals_.find(name);
  if (it == globals_.end()) {
    if (firstReport(name)) diags_.error(DiagKind::UnknownName, use, "unknown name `{}`", name);
    return nullptr;
  }
  if (it->second.order >= current_ && it->second.order != kProgramVariable) {
    if (!firstReport(name)) return nullptr;
    if (it->second.decl == currentDecl_)
      diags_.error(DiagKind::UseBeforeDeclaration, use,
                   "`{}` is used in its own definition; predicates and functions cannot be recursive", name);
    else
      diags_.error(DiagKind::UseBeforeDeclaration, use, "`{}` is used before its declaration", name);
    diags_.note(it->second.decl->nameSpan, "`{}` is declared here", name);
    return nullptr;
  }
  return &it->second;
}

const Decl* Checker::lookupAction(const std::string& name, Span use, bool forHandler) {
  auto it = globals_.find(name);
  if (forHandler && (it == globals_.end() || findBuiltin(name))) {
    diags_.error(DiagKind::UnknownAction, use, "a handler for `{}`, but there is no action `{}`", name, name);
    return nullptr;
  }
  if (const Local* local = findLocal(name)) {
    diags_.error(DiagKind::NotCallable, use, "`{}` is a value of sort `{}`, not an action", name,
                 sortName(local->sort));
    return nullptr;
  }
  if (findBuiltin(name)) {
    diags_.error(DiagKind::NotCallable, use, "`{}` is a world function; only actions can be called as statements",
                 name);
    return nullptr;
  }
  const Global* global = lookupGlobal(name, use);
  if (!global) return nullptr;
  if (!std::holds_alternative<ActionDecl>(global->decl->node)) {
    if (forHandler)
      diags_.error(DiagKind::UnknownAction, use, "a handler for `{}`, which is {}, not an action", name,
                   declKindName(*global->decl));
    else
      diags_.error(DiagKind::NotCallable, use, "`{}` is {}; only actions can be called as statements", name,
                   declKindName(*global->decl));
    diags_.note(global->decl->nameSpan, "`{}` is declared here", name);
    return nullptr;
  }
  return global->decl;
}

Checker::Hole* Checker::findHole(const std::string& name) {
  for (auto it = holeScopes_.rbegin(); it != holeScopes_.rend(); ++it) {
    auto found = it->holes.find(name);
    if (found != it->holes.end()) return &found->second;
  }
  return nullptr;
}

}  // namespace tampc::frontend::check_detail

namespace tampc::frontend {

void checkUnit(ast::Unit& unit, Diagnostics& diags) { check_detail::Checker(unit, diags).run(); }

}  // namespace tampc::frontend
