// Name resolution and sort checking over a whole unit (step 4 of frontend.h).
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
#include <map>
#include <set>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <vector>

#include "frontend/builtins.h"
#include "frontend/frontend.h"

namespace tampc::frontend {
namespace {

using namespace ast;

const Sort kErrorSort{BaseSort::Error, false};
const Sort kIntSort{BaseSort::Int, false};
const Sort kBoolSort{BaseSort::Bool, false};

std::string quoted(Sort sort) { return "`" + sortName(sort) + "`"; }

// `S` fits `S?`, `none` fits any `S?`, errors fit everything. In argument positions an `S?` also
// fits `S` (see the header comment).
bool fits(Sort actual, Sort expected, bool argument) {
  if (actual.base == BaseSort::Error || expected.base == BaseSort::Error) return true;
  if (actual.base == BaseSort::None) return expected.optional;
  if (actual.base != expected.base) return false;
  return !actual.optional || expected.optional || argument;
}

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
        else if constexpr (std::is_same_v<T, ProgramDecl>) return "a program";
        else if constexpr (std::is_same_v<T, DomainDecl>) return "a domain";
        else return "a scene";
      },
      decl.node);
}

// Which statements a block allows.
enum class BlockKind { Effects, Outline, Program };

const char* blockDescription(BlockKind kind) {
  switch (kind) {
    case BlockKind::Effects: return "an action's effects, which hold only assignments to state";
    case BlockKind::Outline:
      return "an outline, which holds action calls, `foreach` and `while exists` loops";
    case BlockKind::Program:
      return "a program, which holds `skip`, `abort`, assignments, `if` and `do`";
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
        else
          return kind == BlockKind::Program;  // skip, abort, if, do
      },
      stmt.node);
}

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
      },
      expr.node);
}

struct Local {
  std::string name;
  Sort sort;
  Span span;
  bool programVariable = false;
};

// The locals in scope, innermost last, with a lookup that stays fast for a declaration with
// very many of them (a generated program may assign a million variables).
class LocalStack {
 public:
  void push_back(Local local) {
    byName_[local.name].push_back(locals_.size());
    locals_.push_back(std::move(local));
  }
  std::size_t size() const { return locals_.size(); }
  void resize(std::size_t mark) {
    while (locals_.size() > mark) {
      auto it = byName_.find(locals_.back().name);
      it->second.pop_back();
      if (it->second.empty()) byName_.erase(it);
      locals_.pop_back();
    }
  }
  void clear() { resize(0); }
  const Local* find(const std::string& name) const {
    auto it = byName_.find(name);
    return it == byName_.end() ? nullptr : &locals_[it->second.back()];
  }

 private:
  std::vector<Local> locals_;
  std::unordered_map<std::string, std::vector<std::size_t>> byName_;
};

// What an expression is checked against: a sort, whether it stands as an argument (where `S?`
// fits `S`), and a description for messages ("argument 1 of `in`").
struct Expect {
  Sort sort;
  bool argument = false;
  std::string what;
};

class Checker {
 public:
  Checker(Unit& unit, Diagnostics& diags) : unit_(unit), diags_(diags) {}

  void run() {
    collectGlobals();
    std::size_t order = 0;
    for (auto& module : unit_.modules)
      for (auto& decl : module.decls) {
        current_ = order++;
        checkDecl(*decl);
      }
  }

 private:
  struct Global {
    const Decl* decl;
    std::size_t order;
  };
  struct Hole {
    Sort sort;
    Span origin;         // where its sort was fixed
    std::string reason;  // why it has that sort, for the note of a conflict
  };
  struct HoleScope {
    std::map<std::string, Hole> holes;
  };
  enum class HoleMode { Forbidden, VisibleOnly, Open };

  // ---------------------------------------------------------------------------------------------
  // Declarations

  void collectGlobals() {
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

  void checkDecl(Decl& decl) {
    currentDecl_ = &decl;
    locals_.clear();
    holeScopes_.clear();
    reportedNames_.clear();
    std::visit([&](auto& node) { checkDeclNode(decl, node); }, decl.node);
  }

  void checkDeclNode(Decl&, Import&) {}
  void checkDeclNode(Decl&, DomainDecl&) {}  // the world loader gives domains their meaning
  void checkDeclNode(Decl&, SceneDecl&) {}

  void checkDeclNode(Decl&, StateDecl& state) {
    for (auto& sort : state.argSorts) resolveSort(sort, "the argument sort of a state function");
    resolveSort(state.result, nullptr);
  }

  void checkDeclNode(Decl& decl, PredicateDecl& predicate) {
    declareParams(predicate.params, "a predicate");
    forbidHoles("a predicate body");
    checkExpr(*predicate.body, Expect{kBoolSort, false, fmt::format("the body of predicate `{}`", decl.name)});
  }

  void checkDeclNode(Decl& decl, FunctionDecl& function) {
    declareParams(function.params, "a function");
    Sort result = resolveSort(function.result, nullptr);
    if (function.body) {
      forbidHoles("a function body");
      checkExpr(*function.body, Expect{result, false, fmt::format("the body of function `{}`", decl.name)});
    }
  }

  void checkDeclNode(Decl&, AxiomDecl& axiom) {
    forbidHoles("an axiom");
    checkExpr(*axiom.body, Expect{kBoolSort, false, "an axiom"});
  }

  void checkDeclNode(Decl& decl, ActionDecl& action) {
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

  void checkDeclNode(Decl&, OutlineDecl& outline) {
    declareParams(outline.params, "an outline");
    for (auto& requirement : outline.requirements) checkRequirement(requirement);
    std::map<std::string, Span> handled;
    for (auto& handler : outline.handlers) checkHandler(handler, handled);
    holeScopes_.emplace_back();
    openHoles();
    checkBlock(outline.body, BlockKind::Outline);
  }

  void checkDeclNode(Decl&, ProgramDecl& program) {
    declareParams(program.params, "a program");
    declareProgramVariables(program.body);
    forbidHoles("a program");
    for (auto& condition : program.preconditions)
      checkExpr(*condition, Expect{kBoolSort, false, "a `requires` clause"});
    for (auto& condition : program.postconditions)
      checkExpr(*condition, Expect{kBoolSort, false, "an `ensures` clause"});
    checkBlock(program.body, BlockKind::Program);
  }

  // Parameters of everything but actions: plain names, never `out`, never holes.
  void declareParams(std::vector<Param>& params, const char* owner) {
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
  bool noteDuplicate(std::map<std::string, Span>& seen, const std::string& name, Span span,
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
  Sort resolveSort(SortRef& ref, const char* plainOnly) {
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
  void declareProgramVariables(const Block& block) {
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

  void checkRequirement(Requirement& requirement) {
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

  void checkHandler(Handler& handler, std::map<std::string, Span>& handled) {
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
  void bindPattern(const Pattern& pattern, const Param* param, std::map<std::string, Span>& seen) {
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
  // Statements

  void checkBlock(Block& block, BlockKind kind) {
    for (auto& stmt : block) {
      if (!allowedIn(*stmt, kind)) {
        diags_.error(DiagKind::StatementNotAllowed, stmt->span, "{} cannot stand in {}",
                     stmtDescription(*stmt), blockDescription(kind));
        continue;  // its contents would only add errors that follow from this one
      }
      std::visit([&](auto& node) { checkStmt(node, kind); }, stmt->node);
    }
  }

  void checkStmt(Skip&, BlockKind) {}
  void checkStmt(Abort&, BlockKind) {}

  void checkStmt(Assign& assign, BlockKind kind) {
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

  void checkStmt(ForallUpdate& update, BlockKind kind) {
    std::size_t mark = locals_.size();
    declareBinders(update.binders, "a `forall` update");
    if (update.guard) checkExpr(*update.guard, Expect{kBoolSort, false, "the condition of a `forall` update"});
    Sort sort = checkTarget(update.target, kind);
    checkExpr(*update.value, Expect{sort, false, fmt::format("the value assigned to `{}`", update.target.name)});
    locals_.resize(mark);
  }

  // Resolves the left side of `:=`; returns the sort a value must have.
  Sort checkTarget(LValue& target, BlockKind kind) {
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
      if (kind == BlockKind::Program)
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
    checkArguments(target.name, target.span, target.args, stateParamSorts(*state), "state function");
    return state->result.sort;
  }

  void checkStmt(Call& call, BlockKind) {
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
  }

  void checkStmt(If& node, BlockKind kind) {
    for (auto& branch : node.branches) checkGuarded(branch, kind);
  }

  void checkStmt(Do& node, BlockKind kind) {
    if (node.invariant) checkExpr(*node.invariant, Expect{kBoolSort, false, "a loop invariant"});
    if (node.bound) checkExpr(*node.bound, Expect{kIntSort, false, "a `decreases` bound"});
    for (auto& branch : node.branches) checkGuarded(branch, kind);
  }

  void checkGuarded(GuardedCommand& branch, BlockKind kind) {
    checkExpr(*branch.guard, Expect{kBoolSort, false, "a guard"});
    checkBlock(branch.body, kind);
  }

  void checkStmt(Foreach& loop, BlockKind kind) {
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

  void checkStmt(WhileExists& loop, BlockKind kind) {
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

  // ---------------------------------------------------------------------------------------------
  // Expressions

  void forbidHoles(std::string context) {
    holeMode_ = HoleMode::Forbidden;
    holeContext_ = "`?{}` cannot stand in " + context + "; holes belong to actions' `out` parameters and outlines";
  }
  void openHoles() { holeMode_ = HoleMode::Open; }

  void declareBinders(std::vector<Binder>& binders, const std::string& owner) {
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

  const Local* findLocal(const std::string& name) const { return locals_.find(name); }

  // A declaration visible here, or nothing after reporting why not.
  const Global* lookupGlobal(const std::string& name, Span use) {
    auto it = globals_.find(name);
    if (it == globals_.end()) {
      if (firstReport(name)) diags_.error(DiagKind::UnknownName, use, "unknown name `{}`", name);
      return nullptr;
    }
    if (it->second.order >= current_) {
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

  const Decl* lookupAction(const std::string& name, Span use, bool forHandler) {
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

  static std::vector<Sort> stateParamSorts(const StateDecl& state) {
    std::vector<Sort> sorts;
    for (const auto& ref : state.argSorts) sorts.push_back(ref.sort);
    return sorts;
  }
  static std::vector<Sort> paramSorts(const std::vector<Param>& params) {
    std::vector<Sort> sorts;
    for (const auto& param : params) sorts.push_back(param.sort.sort);
    return sorts;
  }

  void checkArguments(const std::string& callee, Span calleeSpan, std::vector<ExprPtr>& args,
                      const std::vector<Sort>& params, const char* kind) {
    if (args.size() != params.size())
      diags_.error(DiagKind::WrongArity, calleeSpan, "{} `{}` takes {} argument{}, but {} {} given", kind, callee,
                   params.size(), params.size() == 1 ? "" : "s", args.size(), args.size() == 1 ? "is" : "are");
    for (std::size_t i = 0; i < args.size(); ++i)
      checkExpr(*args[i], Expect{i < params.size() ? params[i] : kErrorSort, true,
                                 fmt::format("argument {} of `{}`", i + 1, callee)});
  }

  // Checks an expression, sets its sort, and reports a mismatch with `expect`.
  Sort checkExpr(Expr& expr, const Expect& expect) {
    expr.sort = std::visit([&](auto& node) { return sortOf(expr, node, expect); }, expr.node);
    bool isHole = std::holds_alternative<HoleRef>(expr.node);
    if (!isHole && !fits(expr.sort, expect.sort, expect.argument)) {
      diags_.error(DiagKind::SortMismatch, expr.span, "expected {} for {}, found {}", quoted(expect.sort),
                   expect.what, quoted(expr.sort));
      return kErrorSort;
    }
    return expr.sort;
  }

  Sort sortOf(Expr&, IntLiteral&, const Expect&) { return kIntSort; }
  Sort sortOf(Expr&, BoolLiteral&, const Expect&) { return kBoolSort; }
  Sort sortOf(Expr&, NoneLiteral&, const Expect&) { return Sort{BaseSort::None, false}; }
  Sort sortOf(Expr&, ErrorExpr&, const Expect&) { return kErrorSort; }

  Hole* findHole(const std::string& name) {
    for (auto it = holeScopes_.rbegin(); it != holeScopes_.rend(); ++it) {
      auto found = it->holes.find(name);
      if (found != it->holes.end()) return &found->second;
    }
    return nullptr;
  }

  // An unknown name or a misplaced hole is reported once per declaration: its other uses are the
  // same mistake.
  bool firstReport(const std::string& name) { return reportedNames_.insert(name).second; }

  bool isFreshHole(const Expr& expr) {
    const auto* hole = std::get_if<HoleRef>(&expr.node);
    return hole && holeMode_ == HoleMode::Open && !findHole(hole->name);
  }

  // Holes check their own fit, since a conflict is about the hole, not the expression.
  Sort sortOf(Expr& expr, HoleRef& ref, const Expect& expect) {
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

  Sort sortOf(Expr& expr, NameRef& ref, const Expect&) {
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

  Sort arityError(Span span, const std::string& name, const char* kind, std::size_t params) {
    diags_.error(DiagKind::WrongArity, span, "{} `{}` takes {} argument{}; apply it like `{}(...)`", kind, name,
                 params, params == 1 ? "" : "s", name);
    return kErrorSort;
  }

  Sort notAValue(Span span, const std::string& name, const Decl& decl) {
    diags_.error(DiagKind::NotCallable, span, "`{}` is {}, which has no value in an expression", name,
                 declKindName(decl));
    diags_.note(decl.nameSpan, "`{}` is declared here", name);
    return kErrorSort;
  }

  Sort sortOf(Expr& expr, Apply& apply, const Expect&) {
    auto checkArgsLoosely = [&] {
      for (auto& arg : apply.args) checkExpr(*arg, Expect{kErrorSort, true, ""});
      return kErrorSort;
    };
    if (const Local* local = findLocal(apply.callee)) {
      diags_.error(DiagKind::NotCallable, apply.calleeSpan, "`{}` is a value of sort `{}`, not a function",
                   apply.callee, sortName(local->sort));
      return checkArgsLoosely();
    }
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
    notAValue(expr.span, apply.callee, decl);
    return checkArgsLoosely();
  }

  Sort sortOf(Expr&, Unary& unary, const Expect&) {
    if (unary.op == UnaryOp::Not) {
      checkExpr(*unary.operand, Expect{kBoolSort, false, "the operand of `!`"});
      return kBoolSort;
    }
    checkExpr(*unary.operand, Expect{kIntSort, false, "the operand of `-`"});
    return kIntSort;
  }

  Sort sortOf(Expr& expr, Binary& binary, const Expect&) {
    std::string op = opSpelling(binary.op);
    auto operands = [&](Sort sort) {
      checkExpr(*binary.lhs, Expect{sort, false, fmt::format("the left operand of `{}`", op)});
      checkExpr(*binary.rhs, Expect{sort, false, fmt::format("the right operand of `{}`", op)});
    };
    switch (binary.op) {
      case BinaryOp::Mul: case BinaryOp::Add: case BinaryOp::Sub:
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
  void checkComparison(Expr& expr, Binary& binary, const std::string& op) {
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
  Sort inferSort(Expr& expr) {
    if (isFreshHole(expr)) return unknownHoleSort(expr);
    return checkExpr(expr, Expect{kErrorSort, false, ""});
  }

  Sort unknownHoleSort(Expr& expr) {
    const std::string& name = std::get<HoleRef>(expr.node).name;
    diags_.error(DiagKind::HoleSortUnknown, expr.span,
                 "nothing here tells the sort of `?{}`; use it first where its sort is known, like an "
                 "action argument",
                 name);
    holeScopes_.back().holes[name] = Hole{kErrorSort, expr.span, ""};
    expr.sort = kErrorSort;
    return kErrorSort;
  }

  Sort sortOf(Expr&, Quantified& quantified, const Expect&) {
    std::size_t mark = locals_.size();
    declareBinders(quantified.binders, fmt::format("`{}`", quantifierSpelling(quantified.quantifier)));
    checkExpr(*quantified.body, Expect{kBoolSort, false,
                                       fmt::format("the body of `{}`", quantifierSpelling(quantified.quantifier))});
    locals_.resize(mark);
    return kBoolSort;
  }

  Unit& unit_;
  Diagnostics& diags_;
  std::unordered_map<std::string, Global> globals_;
  std::size_t current_ = 0;  // the order of the declaration being checked
  const Decl* currentDecl_ = nullptr;
  LocalStack locals_;
  std::vector<HoleScope> holeScopes_;  // innermost last
  HoleMode holeMode_ = HoleMode::Forbidden;
  std::string holeContext_;  // the message for a hole the mode rejects; `{}` is its name
  std::set<std::string> reportedNames_;  // unknown names and misplaced holes of this declaration
};

}  // namespace

void checkUnit(ast::Unit& unit, Diagnostics& diags) { Checker(unit, diags).run(); }

}  // namespace tampc::frontend
