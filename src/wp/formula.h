#pragma once
// Terms and formulas of the wp transformer: the contract between src/wp (which builds them from
// guarded commands) and its consumers (printers, src/smt grounding and validity checking).
//
// One immutable node type covers terms and formulas; a formula is a Term of sort Bool. A Term is
// a cheap handle (a shared_ptr to a const node), so subterms are shared freely and a rewrite only
// allocates the path it changes. Every node caches its structural hash, which makes `==` fast in
// the common cases (pointer equality, or differing hashes) and lets terms key hash maps.
//
// Names: a variable (`Var`) is a parameter, a program variable, a foreach variable or a
// quantifier-bound variable; a hole (`Hole`) is an unknown the planner chooses (printed `?name`);
// an application (`App`) is a state function or state variable (arity 0), a user function, or a
// world builtin. Predicates never appear: lowering inlines their bodies. Equality is structural
// on names, not up to renaming of bound variables.
//
// Builders do no simplification (so `--steps` can show formulas exactly as the rules produce
// them); `simplify()` in simplify.h does that. Builders check arities (a programming error
// otherwise) but not sorts beyond what they need to compute a result sort.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "frontend/ast.h"

namespace tampc::wp {

using Sort = frontend::ast::Sort;
using BaseSort = frontend::ast::BaseSort;

inline Sort intSort() { return Sort{BaseSort::Int, false}; }
inline Sort boolSort() { return Sort{BaseSort::Bool, false}; }

enum class Kind : std::uint8_t {
  IntConst, BoolConst, NoneConst,   // literals; NoneConst has the optional sort it stands in
  Var, Hole, App,                   // names; App has args (empty for a state variable)
  Ite,                              // args: condition, then, else
  Not, And, Or, Implies, Iff,       // And/Or are n-ary (zero args: true/false), Implies binary
  Eq, Ne, Lt, Le, Gt, Ge,           // binary comparisons (Eq/Ne at any sort)
  Add, Sub, Mul, Neg,               // Int arithmetic; Add and Mul are n-ary, Sub binary
  Forall, Exists,                   // binders() bound in args[0]
  // Gries's ⟨Σ i: lo ≤ i < hi: E⟩ (wp/range.h): a range quantifier has args lo, hi and a Lambda,
  // whose one Int binder is bound in its body (args[0]) and nowhere else; the sort of a Lambda
  // is its body's, it stands only as a range quantifier's third argument.
  Lambda,
  Sum, Prod, Count, Min, Max,       // Int; Count's body is Bool, the others' Int
  Div, Mod,                         // Euclidean, binary; no value when the divisor is 0 (arith.h)
};

inline bool isRangeQuantifier(Kind k) { return k >= Kind::Sum && k <= Kind::Max; }
// A node whose binders() are bound in its args[0]: Forall, Exists, Lambda.
inline bool isBinding(Kind k) { return k == Kind::Forall || k == Kind::Exists || k == Kind::Lambda; }

enum class SymbolKind : std::uint8_t { State, Function, Builtin };

// A typed variable introduced by a quantifier.
struct Binder {
  std::string name;
  Sort sort;
  bool operator==(const Binder&) const = default;
};

class Term;
struct TermNode;

class Term {
 public:
  Term() = default;  // the null term; only valid as a placeholder before assignment

  Kind kind() const;
  Sort sort() const;
  bool isNull() const { return node_ == nullptr; }
  bool isBool() const { return sort().base == BaseSort::Bool; }
  bool isTrue() const;   // BoolConst true (or And with no args)
  bool isFalse() const;  // BoolConst false (or Or with no args)

  const std::vector<Term>& args() const;
  const Term& arg(std::size_t i) const { return args()[i]; }
  std::size_t arity() const { return args().size(); }

  std::int64_t intValue() const;           // IntConst
  bool boolValue() const;                  // BoolConst
  const std::string& name() const;         // Var, Hole, App
  SymbolKind symbol() const;               // App
  int builtin() const;                     // App with SymbolKind::Builtin: a frontend::Builtin
  const std::vector<Binder>& binders() const;  // Forall, Exists, Lambda
  const Term& body() const { return arg(0); }  // Forall, Exists, Lambda

  std::size_t hash() const;
  // The longest path to a leaf (a leaf is 1) and the node count of the tree with shared nodes
  // counted again (saturating), both kept by every node: the limits of wp/limits.h are checked
  // against them in O(1), where a walk would be as deep as the term.
  std::uint32_t depth() const;
  std::uint64_t treeSize() const;
  bool operator==(const Term& other) const;
  bool operator!=(const Term& other) const { return !(*this == other); }
  bool operator<(const Term& other) const;  // a total structural order, for canonical output

  const TermNode* node() const { return node_.get(); }

 private:
  friend Term makeTerm(TermNode node);
  explicit Term(std::shared_ptr<const TermNode> node) : node_(std::move(node)) {}
  std::shared_ptr<const TermNode> node_;
};

// The node behind a Term. Only formula.cpp builds them (makeTerm); the definition is here so
// that the accessors, which every pass over terms calls at every node, are inlined.
struct TermNode {
  Kind kind;
  Sort sort;
  SymbolKind symbol = SymbolKind::State;
  int builtin = -1;
  std::int64_t value = 0;  // IntConst value, BoolConst 0/1
  std::string name;
  std::vector<Binder> binders;
  std::vector<Term> args;
  std::size_t hash = 0;
  std::uint32_t depth = 1;
  std::uint64_t treeSize = 1;

  static const std::vector<Term> kNoArgs;  // what the null term has
  static const std::vector<Binder> kNoBinders;
  static const std::string kNoName;
};

inline Kind Term::kind() const { return node_->kind; }
inline Sort Term::sort() const { return node_->sort; }
inline const std::vector<Term>& Term::args() const { return node_ ? node_->args : TermNode::kNoArgs; }
inline std::int64_t Term::intValue() const { return node_->value; }
inline bool Term::boolValue() const { return node_->value != 0; }
inline const std::string& Term::name() const { return node_ ? node_->name : TermNode::kNoName; }
inline SymbolKind Term::symbol() const { return node_->symbol; }
inline int Term::builtin() const { return node_->builtin; }
inline const std::vector<Binder>& Term::binders() const { return node_ ? node_->binders : TermNode::kNoBinders; }
inline std::size_t Term::hash() const { return node_ ? node_->hash : 0; }
inline std::uint32_t Term::depth() const { return node_ ? node_->depth : 0; }
inline std::uint64_t Term::treeSize() const { return node_ ? node_->treeSize : 0; }

struct TermHash {
  std::size_t operator()(const Term& t) const { return t.hash(); }
};

// ---------------------------------------------------------------------------------------------
// Builders

Term intConst(std::int64_t value);
Term boolConst(bool value);
Term trueTerm();
Term falseTerm();
Term noneConst(Sort optionalSort);
Term var(std::string name, Sort sort);
Term hole(std::string name, Sort sort);
Term app(SymbolKind symbol, std::string name, std::vector<Term> args, Sort result, int builtin = -1);
Term stateVar(std::string name, Sort sort);  // a state variable: an App of arity 0
Term ite(Term condition, Term then, Term otherwise);
Term mkNot(Term a);
Term mkAnd(std::vector<Term> args);
Term mkOr(std::vector<Term> args);
Term mkAnd(Term a, Term b);
Term mkOr(Term a, Term b);
Term implies(Term a, Term b);
Term iff(Term a, Term b);
Term compare(Kind op, Term a, Term b);  // op in Eq..Ge
Term eq(Term a, Term b);
Term add(std::vector<Term> args);
Term add(Term a, Term b);
Term sub(Term a, Term b);
Term mul(std::vector<Term> args);
Term mul(Term a, Term b);
Term neg(Term a);
Term intDiv(Term a, Term b);  // a div b
Term intMod(Term a, Term b);  // a mod b
Term quantified(Kind q, std::vector<Binder> binders, Term body);  // q is Forall, Exists or Lambda
Term forall(std::vector<Binder> binders, Term body);
Term exists(std::vector<Binder> binders, Term body);
// `sum i: Int | lo <= i < hi . body` for q = Sum (and Prod, Count, Min, Max): args lo, hi and
// the Lambda of `i` over body.
Term rangeQuantifier(Kind q, Term lo, Term hi, Binder i, Term body);
// Same kind, sort and payload as `t`, new arguments (the generic rewriting step).
Term withArgs(const Term& t, std::vector<Term> args);

// ---------------------------------------------------------------------------------------------
// Queries

struct NameSort {
  std::string name;
  Sort sort;
  bool operator==(const NameSort&) const = default;
};

// Free variables and holes, each once, in order of first occurrence.
std::vector<NameSort> freeVars(const Term& t);
std::vector<NameSort> holes(const Term& t);
bool occursFree(const std::string& varName, const Term& t);

// Every distinct application of a State or Function symbol, for declaring them (name, argument
// sorts, result sort), in order of first occurrence.
struct SymbolUse {
  SymbolKind symbol;
  std::string name;
  std::vector<Sort> argSorts;
  Sort result;
  int builtin = -1;
};
std::vector<SymbolUse> symbols(const Term& t);

// Calls `visit` on every subterm in pre-order; a false return skips that subterm's children.
void walk(const Term& t, const std::function<bool(const Term&)>& visit);

std::size_t termSize(const Term& t);  // number of nodes in the tree (shared nodes counted again)

}  // namespace tampc::wp
