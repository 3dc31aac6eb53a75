#pragma once
// The checker's one class, shared by its three parts (step 4 of frontend.h; checker.cpp states
// the rules it enforces):
//   checker.cpp       the unit and its declarations, parameters, sorts, scopes, name lookup
//   checker_stmt.cpp  statements: which block allows which, assignments, calls, loops
//   checker_expr.cpp  expressions: sorts, holes, names and applications, comparisons
// Internal to src/frontend: nothing outside these files includes it; checkUnit is the entry.
//
// State while checking one declaration: `locals_` (innermost last), `holeScopes_` (innermost
// last) with `holeMode_` saying whether a hole may stand here and be declared by its first use,
// and `reportedNames_`, so that one mistake is reported once per declaration.
#include <cstddef>
#include <map>
#include <set>
#include <string>
#include <unordered_map>
#include <optional>
#include <utility>
#include <vector>

#include "frontend/builtins.h"
#include "frontend/frontend.h"

namespace tampc::frontend::check_detail {

using namespace ast;

inline const Sort kErrorSort{BaseSort::Error, false};
inline const Sort kIntSort{BaseSort::Int, false};
inline const Sort kBoolSort{BaseSort::Bool, false};

// `S` fits `S?`, `none` fits any `S?`, errors fit everything. In argument positions an `S?` also
// fits `S` (see checker.cpp's header comment).
inline bool fits(Sort actual, Sort expected, bool argument) {
  if (actual.base == BaseSort::Error || expected.base == BaseSort::Error) return true;
  if (actual.base == BaseSort::None) return expected.optional;
  if (actual.base != expected.base) return false;
  return !actual.optional || expected.optional || argument;
}

// "an import", "state", "a predicate", ...: what a declaration is, for messages.
const char* declKindName(const Decl& decl);

// Which statements a block allows.
enum class BlockKind { Effects, Outline, Program };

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

  void run();

 private:
  struct Global {
    const Decl* decl;
    std::size_t order;
  };
  // The order of a program's `var` declaration: visible throughout the program that has it.
  static constexpr std::size_t kProgramVariable = static_cast<std::size_t>(-1);
  struct Hole {
    Sort sort;
    Span origin;         // where its sort was fixed
    std::string reason;  // why it has that sort, for the note of a conflict
  };
  struct HoleScope {
    std::map<std::string, Hole> holes;
  };
  enum class HoleMode { Forbidden, VisibleOnly, Open };

  // Declarations (checker.cpp)
  void collectGlobals();
  void checkDecl(Decl& decl);
  void checkDeclNode(Decl&, Import&) {}
  void checkDeclNode(Decl&, DomainDecl&) {}  // the world loader gives domains their meaning
  void checkDeclNode(Decl&, SceneDecl&) {}
  void checkDeclNode(Decl&, StateDecl& state);
  void checkDeclNode(Decl& decl, PredicateDecl& predicate);
  void checkDeclNode(Decl& decl, FunctionDecl& function);
  void checkDeclNode(Decl&, AxiomDecl& axiom);
  void checkDeclNode(Decl& decl, ActionDecl& action);
  void checkDeclNode(Decl&, OutlineDecl& outline);
  void checkDeclNode(Decl&, ProgramDecl& program);
  void checkProcedure(ProgramDecl& procedure);  // checker_procedure.cpp
  std::vector<std::pair<std::string, std::optional<Global>>> declareVarClause(ProgramDecl& program);
  void declareParams(std::vector<Param>& params, const char* owner);
  bool noteDuplicate(std::map<std::string, Span>& seen, const std::string& name, Span span, const char* what);
  Sort resolveSort(SortRef& ref, const char* plainOnly);
  void declareProgramVariables(const Block& block);
  void checkRequirement(Requirement& requirement);
  void checkHandler(Handler& handler, std::map<std::string, Span>& handled);
  void bindPattern(const Pattern& pattern, const Param* param, std::map<std::string, Span>& seen);

  // Scopes and name lookup (checker.cpp)
  void forbidHoles(std::string context);
  void openHoles() { holeMode_ = HoleMode::Open; }
  void declareBinders(std::vector<Binder>& binders, const std::string& owner);
  const Local* findLocal(const std::string& name) const { return locals_.find(name); }
  const Global* lookupGlobal(const std::string& name, Span use);
  const Decl* lookupAction(const std::string& name, Span use, bool forHandler);
  Hole* findHole(const std::string& name);
  // An unknown name or a misplaced hole is reported once per declaration: its other uses are the
  // same mistake.
  bool firstReport(const std::string& name) { return reportedNames_.insert(name).second; }

  // Statements (checker_stmt.cpp)
  void checkBlock(Block& block, BlockKind kind);
  void checkStmt(Skip&, BlockKind) {}
  void checkStmt(Abort&, BlockKind) {}
  void checkStmt(Assign& assign, BlockKind kind);
  void checkStmt(ForallUpdate& update, BlockKind kind);
  Sort checkTarget(LValue& target, BlockKind kind);
  void checkStmt(Call& call, BlockKind);
  void checkStmt(If& node, BlockKind kind);
  void checkStmt(Do& node, BlockKind kind);
  void checkGuarded(GuardedCommand& branch, BlockKind kind);
  void checkStmt(Foreach& loop, BlockKind kind);
  void checkStmt(WhileExists& loop, BlockKind kind);
  void checkStmt(Assert& assertion, BlockKind);

  // Procedures and their calls (checker_procedure.cpp)
  const ProgramDecl* calledProcedure(const Expr& value);
  void checkProcedureCall(Assign& assign, BlockKind kind);

  // Expressions (checker_expr.cpp)
  static std::vector<Sort> stateParamSorts(const StateDecl& state);
  static std::vector<Sort> paramSorts(const std::vector<Param>& params);
  void checkArguments(const std::string& callee, Span calleeSpan, std::vector<ExprPtr>& args,
                      const std::vector<Sort>& params, const char* kind);
  Sort checkExpr(Expr& expr, const Expect& expect);
  Sort sortOf(Expr&, IntLiteral&, const Expect&) { return kIntSort; }
  Sort sortOf(Expr&, BoolLiteral&, const Expect&) { return kBoolSort; }
  Sort sortOf(Expr&, NoneLiteral&, const Expect&) { return Sort{BaseSort::None, false}; }
  Sort sortOf(Expr&, ErrorExpr&, const Expect&) { return kErrorSort; }
  bool isFreshHole(const Expr& expr);
  Sort sortOf(Expr& expr, HoleRef& ref, const Expect& expect);
  Sort sortOf(Expr& expr, NameRef& ref, const Expect&);
  Sort arityError(Span span, const std::string& name, const char* kind, std::size_t params);
  Sort notAValue(Span span, const std::string& name, const Decl& decl);
  Sort sortOf(Expr& expr, Apply& apply, const Expect&);
  Sort conditional(Apply& apply, const Expect& expect);
  const Decl* initialTarget(const std::string& name, Span span);
  Sort sortOfInitial(Expr& expr, NameRef& ref);
  Sort sortOfInitial(Apply& apply);
  Sort sortOf(Expr&, Unary& unary, const Expect&);
  Sort sortOf(Expr& expr, Binary& binary, const Expect&);
  void checkComparison(Expr& expr, Binary& binary, const std::string& op);
  Sort inferSort(Expr& expr);
  Sort unknownHoleSort(Expr& expr);
  Sort sortOf(Expr&, Quantified& quantified, const Expect&);
  Sort sortOf(Expr&, RangeQuantified& range, const Expect&);  // checker_range.cpp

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
  // Inside an outline's `if` (depth of nesting), and the actions the outline has handlers for
  // (empty while its handlers are checked: calls inside handlers trigger none).
  int outlineIfDepth_ = 0;
  std::map<std::string, Span> handledActions_;
  const ProgramDecl* procedure_ = nullptr;  // the procedure whose body is being checked
};

}  // namespace tampc::frontend::check_detail
