#pragma once
// The AST: our own node types, built from the parse tree by ast_builder.cpp and annotated in
// place by the checker (sorts of expressions, what each name refers to). No ANTLR type appears
// here. Every node carries the Span of the text it came from.
//
// Closed node sets are std::variants, so every consumer's std::visit must handle each case.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "frontend/source.h"

namespace tampc::frontend::ast {

// ---------------------------------------------------------------------------------------------
// Sorts

enum class BaseSort { Object, Slot, Base, Region, Area, Path, Int, Bool, None, Error };

// `Slot?` is {Slot, optional}. `None` is the sort of the literal `none` (fits any optional sort);
// `Error` marks an expression whose sort could not be determined (it fits everywhere, so one
// mistake gives one diagnostic).
struct Sort {
  BaseSort base = BaseSort::Error;
  bool optional = false;

  bool operator==(const Sort&) const = default;
  bool isEntity() const;  // a finite world sort: Object, Slot, Base, Region, Area, Path
};

std::string sortName(Sort sort);                  // "Slot?", "Int"
std::optional<BaseSort> sortFromName(const std::string& name);

struct SortRef {
  Sort sort;
  std::string written;  // as in the source, for messages about unknown sorts
  Span span;
};

// ---------------------------------------------------------------------------------------------
// Expressions

struct Expr;
using ExprPtr = std::unique_ptr<Expr>;

enum class UnaryOp { Not, Neg };
// Div and Mod are Euclidean (0 <= a mod b < |b|), appended so the older members keep their values.
enum class BinaryOp { Mul, Add, Sub, Eq, Ne, Lt, Le, Gt, Ge, And, Or, Implies, Iff, Div, Mod };
enum class Quantifier { Forall, Exists };
enum class RangeOp { Sum, Prod, Count, Min, Max };

const char* opSpelling(UnaryOp op);
const char* opSpelling(BinaryOp op);
const char* quantifierSpelling(Quantifier q);
const char* rangeOpSpelling(RangeOp op);

struct Decl;

// What a name or application refers to, filled in by the checker.
enum class RefKind {
  Unresolved,
  Local,      // parameter, bound variable, foreach variable, handler pattern
  Hole,       // ?x
  State,      // state variable or state function
  Predicate,  // predicate definition (a macro over its body)
  Function,   // user function, defined or uninterpreted
  Builtin,    // world function: base, in, blocks, size, route, length, ...
  Procedure,  // a teaching procedure, called as the whole right side of `x, y := p(a)`
};

struct Binder {
  std::string name;  // without the `?` for holes
  bool isHole = false;
  SortRef sort;
  Span span;
};

struct IntLiteral { std::int64_t value = 0; };
struct BoolLiteral { bool value = false; };
struct NoneLiteral {};
struct HoleRef { std::string name; };  // without the `?`
struct NameRef {
  std::string name;
  RefKind ref = RefKind::Unresolved;
  int builtin = -1;  // a frontend::Builtin when ref == Builtin (a zero-argument builtin)
  const Decl* decl = nullptr;  // for State, Predicate, Function
  bool initial = false;  // `initial(robot)`: the state's value in the initial scene
};
struct Apply {
  std::string callee;
  Span calleeSpan;
  std::vector<ExprPtr> args;
  RefKind ref = RefKind::Unresolved;
  int builtin = -1;  // a frontend::Builtin when ref == Builtin (builtins.h)
  const Decl* decl = nullptr;  // for State, Predicate, Function
  bool initial = false;  // `initial(loc)(o)`: the function as it was in the initial scene
};
struct Unary { UnaryOp op; ExprPtr operand; };
struct Binary { BinaryOp op; ExprPtr lhs; ExprPtr rhs; };
struct Quantified { Quantifier quantifier; std::vector<Binder> binders; ExprPtr body; };
// `sum i: Int | lo <= i < hi . body`: i is bound in body only (lo and hi may not mention it).
struct RangeQuantified { RangeOp op; Binder var; ExprPtr lo; ExprPtr hi; ExprPtr body; };
struct ErrorExpr {};  // stands in for text that did not parse, so later phases stay quiet

struct Expr {
  Span span;
  Sort sort;  // set by the checker
  std::variant<IntLiteral, BoolLiteral, NoneLiteral, HoleRef, NameRef, Apply, Unary, Binary,
               Quantified, ErrorExpr, RangeQuantified>
      node;
};

// Calls `visit` on each direct sub-expression of `e` (arguments, operands, a quantifier's body),
// in source order; literals, names and holes have none.
void forEachChild(const Expr& e, const std::function<void(const Expr&)>& visit);

// ---------------------------------------------------------------------------------------------
// Statements

struct Stmt;
using StmtPtr = std::unique_ptr<Stmt>;
using Block = std::vector<StmtPtr>;

// `x` or `f(a, b)` on the left of `:=`.
struct LValue {
  std::string name;
  std::vector<ExprPtr> args;  // empty for a plain variable
  Span span;
  const Decl* decl = nullptr;  // the state declaration, set by the checker
};

struct Skip {};
struct Abort {};
// `x := e`, `f(a) := e`, and Dijkstra's concurrent `x, y := y, x` (same length on both sides).
struct Assign { std::vector<LValue> targets; std::vector<ExprPtr> values; };
// `forall x: S. c ==> f(x) := e`: a parallel update of f at every x satisfying c.
struct ForallUpdate { std::vector<Binder> binders; ExprPtr guard; LValue target; ExprPtr value; };
// An action call in an outline or handler, with an optional `where` clause that restricts the
// holes it mentions.
struct Call {
  std::string action;
  Span actionSpan;
  std::vector<ExprPtr> args;
  ExprPtr where;  // may be null
  const Decl* decl = nullptr;  // the action, set by the checker
};
struct GuardedCommand { ExprPtr guard; Block body; Span span; };
struct If { std::vector<GuardedCommand> branches; };
struct Do {
  std::vector<GuardedCommand> branches;
  ExprPtr invariant;  // may be null
  ExprPtr bound;      // `decreases`, may be null
};
struct Foreach { Binder var; ExprPtr where; Block body; };  // where may be null
struct WhileExists { std::vector<Binder> holes; ExprPtr condition; Block body; };
// `assert P` (intermediate false): P must hold here, a proof obligation of its own; and Gries's
// intermediate assertion `{P}` (intermediate true): a cut, what follows is proved from P alone.
struct Assert { ExprPtr condition; bool intermediate = false; };

struct Stmt {
  Span span;
  std::variant<Skip, Abort, Assign, ForallUpdate, Call, If, Do, Foreach, WhileExists, Assert> node;
};

// ---------------------------------------------------------------------------------------------
// Declarations

struct Param {
  std::string name;  // without the `?` for holes
  bool isOut = false;
  bool isHole = false;
  SortRef sort;
  Span span;
};

struct Import { std::string path; Span pathSpan; };
// `state robot: Base;` has no argument sorts; `state loc: Object -> Slot?;` has one.
struct StateDecl { std::vector<SortRef> argSorts; SortRef result; };
struct PredicateDecl { std::vector<Param> params; ExprPtr body; };
struct FunctionDecl { std::vector<Param> params; SortRef result; ExprPtr body; };  // body may be null
struct AxiomDecl { ExprPtr body; };
struct Requires { ExprPtr condition; Span span; };
struct ActionDecl { std::vector<Param> params; std::vector<Requires> preconditions; Block effects; };

enum class RequireKind { Final, Always, Path };
const char* requireKindSpelling(RequireKind kind);
struct Requirement { RequireKind kind; ExprPtr condition; Span span; };

enum class HandlerWhen { Before, After };
struct Pattern { std::string name; bool wildcard = false; bool isHole = false; Span span; };  // `_` is a wildcard
struct Handler {
  HandlerWhen when;
  std::string action;
  Span actionSpan;
  std::vector<Pattern> patterns;
  Block body;
  Span span;
  const Decl* decl = nullptr;  // the action, set by the checker
};
struct OutlineDecl {
  std::vector<Param> params;
  std::vector<Requirement> requirements;  // `require final|always|path` anywhere in the body
  std::vector<Handler> handlers;          // `before|after ACTION(...) { }` anywhere in the body
  Block body;                             // everything else, in order
};
struct ProgramDecl {
  std::vector<Param> params;
  // `var b: Bool, a: Int -> Int`: assignable state of this program only, each a `state`
  // declaration the checker makes visible in the program (shared_ptr: Decl is incomplete here).
  std::vector<std::shared_ptr<Decl>> variables;
  std::vector<ExprPtr> preconditions;   // `requires`, conjoined
  std::vector<ExprPtr> postconditions;  // `ensures`, conjoined
  Block body;
  // `procedure p(params) returns (results) requires ... ensures ... { body }`: a program with
  // results that other programs call (`x, y := p(a, b)`); its parameters are values it may not
  // assign, so its `ensures` speaks of the arguments as they were at the call.
  bool procedure = false;
  std::vector<Param> results;
};

// Domains and scenes (DESIGN.md §6); the world loader gives them meaning.
struct Point { std::int64_t x = 0; std::int64_t y = 0; };
struct RegionItem { std::string name; std::optional<Point> at; };
struct AreaItem { std::string name; };
struct BaseItem { std::string name; std::string region; Span regionSpan; std::optional<Point> at; };
struct SlotItem { std::string name; std::string base; Span baseSpan; std::optional<Point> at; };
struct PathItem {
  std::string from, to;
  Span fromSpan, toSpan;
  std::int64_t length = 0;
  Span lengthSpan;
  std::vector<std::string> crosses;
  std::vector<Span> crossesSpans;
};
struct BlocksItem { std::string blocker, blocked; Span blockerSpan, blockedSpan; };
struct DomainItem {
  Span span;
  std::variant<RegionItem, AreaItem, BaseItem, SlotItem, PathItem, BlocksItem> node;
};
struct DomainDecl { std::vector<DomainItem> items; };

struct RobotItem { std::string base; Span baseSpan; };
struct ObjectAttribute { std::string name; std::int64_t value = 1; Span span; };  // `waiting` has value 1
struct ObjectItem {
  std::string name;
  std::optional<std::string> slot;  // empty when held
  Span slotSpan;
  std::vector<ObjectAttribute> attributes;  // `size 6`, `waiting`, any `name INT`
};
struct SceneItem { Span span; std::variant<RobotItem, ObjectItem> node; };
struct SceneDecl { std::string domain; Span domainSpan; std::vector<SceneItem> items; };

struct Decl {
  std::string name;  // empty for imports and unnamed axioms
  Span nameSpan;
  Span span;
  std::variant<Import, StateDecl, PredicateDecl, FunctionDecl, AxiomDecl, ActionDecl, OutlineDecl,
               ProgramDecl, DomainDecl, SceneDecl>
      node;
};
using DeclPtr = std::unique_ptr<Decl>;

// One source file.
struct Module {
  FileId file = kNoFile;
  std::vector<DeclPtr> decls;
};

// A file with everything it imports, dependencies first (imports are resolved by the loader).
struct Unit {
  std::vector<Module> modules;  // the root file is last
  const Module& root() const { return modules.back(); }
};

}  // namespace tampc::frontend::ast
