#include "wp/simplify.h"

#include <algorithm>
#include <optional>
#include <unordered_map>

#include "wp/arith.h"
#include "wp/defined.h"
#include "wp/range.h"

namespace tampc::wp {

namespace {

// While simplify(t, trace) runs: the rewrites so far, and the rules applied at the node being
// simplified (a nested simplify() inside a rule counts as that node's).
struct Tracer {
  std::vector<SimplifyRewrite>* out = nullptr;
  std::vector<SimplifyRule> rules;
  int nested = 0;
};
thread_local Tracer* tracer = nullptr;

// Notes that `rule` applied at the current node; returns `t`, the rule's result.
Term by(SimplifyRule rule, Term t) {
  if (tracer != nullptr && std::find(tracer->rules.begin(), tracer->rules.end(), rule) == tracer->rules.end())
    tracer->rules.push_back(rule);
  return t;
}
void note(SimplifyRule rule) { by(rule, Term{}); }

Kind negatedComparison(Kind k);

bool isComparison(const Term& t) { return t.kind() >= Kind::Eq && t.kind() <= Kind::Ge; }

// One spelling per comparison, so that `0 < x` and `x > 0`, `a == b` and `b == a` are seen as
// the same atom: > and >= are < and <= with the sides swapped, = and ≠ have unordered sides.
// Compared side by side (equality looks at the hashes first), never by ordering the sides: the
// structural order walks common prefixes, which made deep comparisons quadratic.
struct Spelling {
  Kind kind;
  const Term* left;
  const Term* right;
};

Spelling spelling(const Term& t) {
  switch (t.kind()) {
    case Kind::Gt: return {Kind::Lt, &t.arg(1), &t.arg(0)};
    case Kind::Ge: return {Kind::Le, &t.arg(1), &t.arg(0)};
    default: return {t.kind(), &t.arg(0), &t.arg(1)};
  }
}

bool sameAtom(const Term& a, const Term& b) {
  if (a == b) return true;
  if (!isComparison(a) || !isComparison(b)) return false;
  Spelling x = spelling(a), y = spelling(b);
  if (x.kind != y.kind) return false;
  if (*x.left == *y.left && *x.right == *y.right) return true;
  return (x.kind == Kind::Eq || x.kind == Kind::Ne) && *x.left == *y.right && *x.right == *y.left;
}

bool sidesDefined(const Term& comparison) {
  return provablyDefined(comparison.arg(0)) && provablyDefined(comparison.arg(1));
}

// `a < b` and `a >= b` are complementary comparisons: never both true, and one of them true when
// both sides are defined (docs/language.md, "Undefined values": over ⊥ both are false).
bool complementaryComparisons(const Term& a, const Term& b) {
  return isComparison(a) && isComparison(b) && sameAtom(compare(negatedComparison(a.kind()), a.arg(0), a.arg(1)), b);
}

// a and b cannot both hold (so `a ∧ b` is false, and a known `a` makes `b` false).
bool excludes(const Term& a, const Term& b) {
  if ((a.kind() == Kind::Not && sameAtom(a.arg(0), b)) || (b.kind() == Kind::Not && sameAtom(b.arg(0), a))) return true;
  return complementaryComparisons(a, b);
}

// a is ¬b in every state (so `a ∨ b` is true and `a ⇔ b` false): for complementary comparisons
// only when their sides are defined.
bool isNegationOf(const Term& a, const Term& b) {
  if ((a.kind() == Kind::Not && sameAtom(a.arg(0), b)) || (b.kind() == Kind::Not && sameAtom(b.arg(0), a))) return true;
  return complementaryComparisons(a, b) && sidesDefined(a);
}

bool literal(const Term& t) {
  return t.kind() == Kind::IntConst || t.kind() == Kind::BoolConst || t.kind() == Kind::NoneConst;
}

Kind negatedComparison(Kind k) {
  switch (k) {
    case Kind::Eq: return Kind::Ne;
    case Kind::Ne: return Kind::Eq;
    case Kind::Lt: return Kind::Ge;
    case Kind::Le: return Kind::Gt;
    case Kind::Gt: return Kind::Le;
    default: return Kind::Lt;  // Ge
  }
}

Term simplifyNot(const Term& a) {
  if (a.kind() == Kind::BoolConst) return by(SimplifyRule::NotConstant, boolConst(!a.boolValue()));
  if (a.kind() == Kind::Not) return by(SimplifyRule::DoubleNegation, a.arg(0));
  // ¬(a < b) is a ≥ b only where both sides are defined: over ⊥ the comparison is false and its
  // negation true, while a ≥ b is false too.
  if (isComparison(a) && sidesDefined(a))
    return by(SimplifyRule::NegatedComparison, compare(negatedComparison(a.kind()), a.arg(0), a.arg(1)));
  return mkNot(a);
}

// ∧ (isAnd) or ∨ over simplified arguments.
Term simplifyJunction(bool isAnd, const std::vector<Term>& input) {
  Kind kind = isAnd ? Kind::And : Kind::Or;
  std::vector<Term> args;
  auto push = [&](const Term& a) -> bool {  // false when the whole junction is decided
    if (a.kind() == Kind::BoolConst) {  // the neutral element is dropped
      bool neutral = a.boolValue() == isAnd;
      note(neutral ? (isAnd ? SimplifyRule::AndTrue : SimplifyRule::OrFalse) : (isAnd ? SimplifyRule::AndFalse : SimplifyRule::OrTrue));
      return neutral;
    }
    if (std::any_of(args.begin(), args.end(), [&](const Term& b) { return sameAtom(a, b); }))
      return note(SimplifyRule::Idempotence), true;
    for (const auto& b : args)
      if (isAnd ? excludes(a, b) : isNegationOf(a, b))
        return note(isAnd ? SimplifyRule::Contradiction : SimplifyRule::ExcludedMiddle), false;
    args.push_back(a);
    return true;
  };
  for (const auto& a : input) {
    bool ok = true;
    if (a.kind() == kind) {
      note(SimplifyRule::Associativity);
      for (const auto& inner : a.args())
        if (!(ok = push(inner))) break;
    } else {
      ok = push(a);
    }
    if (!ok) return boolConst(!isAnd);
  }
  return isAnd ? mkAnd(std::move(args)) : mkOr(std::move(args));
}

// n-ary + or * over simplified arguments. An n-ary sum or product means the left-to-right fold
// of the binary operator, each step ⊥ on overflow (defined.h), so only rewrites that keep every
// overflow are made: a left operand of the same kind is flattened (the fold is the same); the
// leading literals fold into one; a later literal joins the literal before it when both have one
// sign (a sum: (e + 2) + 3 overflows exactly when e + 5 does; a product: both at least 1); the
// unit goes; a product with 0 is 0 when nothing before the 0 can be ⊥; and a sum or product of
// two moves its literal to where people write it (`x + 1`, `2*y`), which commutes one operator.
// Re-association (a + (b + c)) and moving a literal across several operands are not made:
// (MAX + 1) + -1 is ⊥, MAX + (1 + -1) is not.
Term simplifyArith(Kind kind, const std::vector<Term>& input) {
  const bool isAdd = kind == Kind::Add;
  const std::int64_t unit = isAdd ? 0 : 1;
  std::vector<Term> flat;
  for (std::size_t i = 0; i < input.size(); ++i) {
    if (i == 0 && input[i].kind() == kind) flat = input[i].args();
    else flat.push_back(input[i]);
  }
  auto literalAt = [&](const std::vector<Term>& v, std::size_t i) { return v[i].kind() == Kind::IntConst; };
  auto joinable = [&](std::int64_t a, std::int64_t b) {
    return isAdd ? (a >= 0) == (b >= 0) : a >= 1 && b >= 1;
  };
  std::vector<Term> out;
  for (std::size_t i = 0; i < flat.size(); ++i) {
    const Term& a = flat[i];
    if (!out.empty() && literalAt(out, out.size() - 1) && a.kind() == Kind::IntConst) {
      std::int64_t prev = out.back().intValue();
      bool leading = out.size() == 1;  // literals only so far: folding them is exact
      if (leading || joinable(prev, a.intValue()))
        if (auto r = checkedArith(kind, prev, a.intValue())) {
          note(SimplifyRule::FoldArithmetic);
          out.back() = intConst(*r);
          continue;
        }
    }
    out.push_back(a);
  }
  // The unit: `0 + e` and `e + 0` are e (adding 0 never overflows), and so for 1 in a product.
  std::vector<Term> rest;
  for (const auto& a : out)
    if (!(a.kind() == Kind::IntConst && a.intValue() == unit)) rest.push_back(a);
    else note(isAdd ? SimplifyRule::AddZero : SimplifyRule::MulOne);
  if (!isAdd) {
    // 0 * e and e * 0 (then 0 * f ...) are 0 when no factor is ⊥ and the product before the 0 is
    // a single factor (which cannot overflow).
    for (std::size_t i = 0; i < rest.size() && i < 2; ++i)
      if (rest[i].kind() == Kind::IntConst && rest[i].intValue() == 0) {
        bool defined = true;
        for (const auto& a : rest) defined = defined && provablyDefined(a);
        if (defined) return by(SimplifyRule::MulZero, intConst(0));
      }
  }
  if (rest.empty()) return intConst(unit);
  if (rest.size() == 1) return rest[0];
  if (rest.size() == 2) {
    bool literalFirst = rest[0].kind() == Kind::IntConst, literalSecond = rest[1].kind() == Kind::IntConst;
    if (isAdd ? literalFirst && !literalSecond : literalSecond && !literalFirst) {
      note(SimplifyRule::LiteralOrder);
      std::swap(rest[0], rest[1]);
    }
  }
  return isAdd ? add(std::move(rest)) : mul(std::move(rest));
}

std::optional<bool> compareLiterals(Kind k, const Term& a, const Term& b) {
  if (a.kind() == Kind::IntConst && b.kind() == Kind::IntConst) {
    std::int64_t x = a.intValue(), y = b.intValue();
    switch (k) {
      case Kind::Eq: return x == y;
      case Kind::Ne: return x != y;
      case Kind::Lt: return x < y;
      case Kind::Le: return x <= y;
      case Kind::Gt: return x > y;
      default: return x >= y;
    }
  }
  if ((k == Kind::Eq || k == Kind::Ne) && literal(a) && literal(b) && a.kind() == b.kind() &&
      a.kind() != Kind::NoneConst) {
    return (a == b) == (k == Kind::Eq);
  }
  return std::nullopt;
}

Term simplifyNode(const Term& t, std::vector<Term> args);

// The context pass below is quadratic in the conjuncts and walks each one: it is skipped for
// wide conjunctions (grounded ones) and for large ones (deeply inlined effects, where it made
// wp of 40 calls take 15 s); both only lose simplifications, never change the meaning.
constexpr std::size_t kContextLimit = 48;
constexpr std::uint64_t kContextNodes = 20000;

// `known` holds in the context of `t` (it is a conjunct of an antecedent or of an earlier
// conjunct): its occurrences in t become true, occurrences of its negation false. Not under a
// binder that rebinds one of its variables, where the same text means something else.
Term assume(const Term& t, const Term& known, const std::vector<NameSort>& knownVars) {
  if (sameAtom(t, known)) return by(SimplifyRule::Context, trueTerm());
  if (excludes(t, known)) return by(SimplifyRule::Context, falseTerm());
  if (t.args().empty() || (!t.isBool() && t.kind() != Kind::Ite)) return t;
  if (isBinding(t.kind()))
    for (const auto& b : t.binders())
      for (const auto& v : knownVars)
        if (v.name == b.name) return t;
  std::vector<Term> args;
  args.reserve(t.arity());
  bool changed = false;
  for (const auto& a : t.args()) {
    args.push_back(assume(a, known, knownVars));
    changed = changed || args.back() != a;
  }
  return changed ? simplifyNode(t, std::move(args)) : t;
}

std::vector<Term> conjuncts(const Term& t) {
  if (t.kind() == Kind::And) return t.args();
  return {t};
}

Term assumeAll(Term t, const std::vector<Term>& facts) {
  for (const auto& f : facts) {
    if (f.kind() == Kind::BoolConst) continue;
    t = assume(t, f, freeVars(f));
  }
  return t;
}

Term simplifyNode(const Term& t, std::vector<Term> args) {
  switch (t.kind()) {
    case Kind::Not: return simplifyNot(args[0]);
    case Kind::And: {
      // Each conjunct may assume the others: c_i becomes c_i under the already rewritten
      // c_1'..c_{i-1}' and the original c_{i+1}..c_n. (Sound in both directions by induction:
      // downwards from c_n' when the result holds, upwards from c_1' when the input holds.)
      // The pass is quadratic, so very wide conjunctions (grounded ones) skip it.
      Term flat = simplifyJunction(true, args);
      if (flat.kind() != Kind::And || flat.arity() > kContextLimit || flat.treeSize() > kContextNodes) return flat;
      std::vector<Term> out = flat.args();
      std::vector<std::vector<NameSort>> vars;
      vars.reserve(out.size());
      for (const auto& c : out) vars.push_back(freeVars(c));
      bool changed = false;
      for (std::size_t i = 0; i < out.size(); ++i) {
        Term c = out[i];
        for (std::size_t j = 0; j < out.size(); ++j)
          if (j != i && out[j].kind() != Kind::BoolConst) c = assume(c, out[j], vars[j]);
        changed = changed || c != out[i];
        out[i] = c;
      }
      return changed ? simplifyJunction(true, out) : flat;
    }
    case Kind::Or: return simplifyJunction(false, args);
    case Kind::Implies: {
      const Term& a = args[0];
      const Term& b = args[1];
      if (a.isTrue()) return by(SimplifyRule::ImpliesTrueLeft, b);
      if (a.isFalse()) return by(SimplifyRule::ImpliesFalseLeft, trueTerm());
      if (b.isTrue()) return by(SimplifyRule::ImpliesTrueRight, trueTerm());
      if (a == b) return by(SimplifyRule::ImpliesSelf, trueTerm());
      if (b.isFalse()) return by(SimplifyRule::ImpliesFalseRight, simplifyNot(a));
      // a ⇒ b = a ⇒ b[a := true], for each conjunct of a.
      Term b2 = assumeAll(b, conjuncts(a));
      if (b2 != b) return simplifyNode(t, {a, b2});
      return implies(a, b);
    }
    case Kind::Iff: {
      const Term& a = args[0];
      const Term& b = args[1];
      if (a == b) return by(SimplifyRule::IffSelf, trueTerm());
      if (isNegationOf(a, b)) return by(SimplifyRule::IffNegation, falseTerm());
      if (a.isTrue()) return by(SimplifyRule::IffTrue, b);
      if (b.isTrue()) return by(SimplifyRule::IffTrue, a);
      if (a.isFalse()) return by(SimplifyRule::IffFalse, simplifyNot(b));
      if (b.isFalse()) return by(SimplifyRule::IffFalse, simplifyNot(a));
      return iff(a, b);
    }
    case Kind::Ite: {
      const Term& c = args[0];
      if (c.isTrue()) return by(SimplifyRule::IteTrue, args[1]);
      if (args[1] == args[2]) return by(SimplifyRule::IteSame, args[1]);
      if (c.isFalse()) return by(SimplifyRule::IteFalse, args[2]);
      if (args[1].isBool()) {
        if (args[1].isTrue() && args[2].isFalse()) return by(SimplifyRule::IteBool, c);
        if (args[1].isFalse() && args[2].isTrue()) return by(SimplifyRule::IteBool, simplifyNot(c));
        if (args[2].isFalse()) return by(SimplifyRule::IteBool, simplifyJunction(true, {c, args[1]}));
        if (args[1].isTrue()) return by(SimplifyRule::IteBool, simplifyJunction(false, {c, args[2]}));
      }
      return withArgs(t, std::move(args));
    }
    case Kind::Eq:
    case Kind::Ne:
    case Kind::Lt:
    case Kind::Le:
    case Kind::Gt:
    case Kind::Ge: {
      if (auto decided = compareLiterals(t.kind(), args[0], args[1]))
        return by(SimplifyRule::CompareLiterals, boolConst(*decided));
      if (args[0] == args[1]) {
        // x < x is false either way; x == x is true only when x is defined (false over ⊥).
        bool reflexive = t.kind() == Kind::Eq || t.kind() == Kind::Le || t.kind() == Kind::Ge;
        if (!reflexive) return by(SimplifyRule::Irreflexive, falseTerm());
        if (provablyDefined(args[0])) return by(SimplifyRule::Reflexive, trueTerm());
      }
      if (t.kind() == Kind::Eq && args[0].isBool()) {
        if (args[1].isTrue()) return by(SimplifyRule::EqTrue, args[0]);
        if (args[0].isTrue()) return by(SimplifyRule::EqTrue, args[1]);
      }
      return withArgs(t, std::move(args));
    }
    case Kind::Add:
    case Kind::Mul: return simplifyArith(t.kind(), args);
    case Kind::Sub: {
      if (args[0].kind() == Kind::IntConst && args[1].kind() == Kind::IntConst)
        if (auto r = checkedArith(Kind::Sub, args[0].intValue(), args[1].intValue()))
          return by(SimplifyRule::FoldArithmetic, intConst(*r));
      if (args[0] == args[1] && provablyDefined(args[0])) return by(SimplifyRule::SubSelf, intConst(0));  // ⊥ - ⊥ is ⊥
      if (args[1].kind() == Kind::IntConst && args[1].intValue() == 0) return by(SimplifyRule::SubZero, args[0]);
      return withArgs(t, std::move(args));
    }
    case Kind::Div:
    case Kind::Mod: {
      // Only what is exact whatever the divisor: literals fold when the quotient has a value
      // (never `x div 0`, nor `x mod x` to 0, which is wrong at x = 0), and `a div 1` is a
      // (⊥ div 1 is ⊥). `a mod 1` to 0 is wrong on an undefined a, so it stays.
      if (args[0].kind() == Kind::IntConst && args[1].kind() == Kind::IntConst)
        if (auto r = checkedArith(t.kind(), args[0].intValue(), args[1].intValue()))
          return by(SimplifyRule::FoldArithmetic, intConst(*r));
      if (t.kind() == Kind::Div && args[1].kind() == Kind::IntConst && args[1].intValue() == 1)
        return by(SimplifyRule::DivOne, args[0]);
      return withArgs(t, std::move(args));
    }
    case Kind::Neg: {
      const Term& a = args[0];
      if (a.kind() == Kind::IntConst)
        if (auto r = checkedNeg(a.intValue())) return by(SimplifyRule::FoldArithmetic, intConst(*r));
      // No -(-a) = a: for a = INT64_MIN the inner negation overflows (⊥), a does not.
      return neg(a);
    }
    case Kind::Forall:
    case Kind::Exists: {
      const Term& body = args[0];
      // ∀x. true and ∃x. false hold over any domain, even an empty world sort.
      if (t.kind() == Kind::Forall && body.isTrue()) return by(SimplifyRule::ForallTrue, trueTerm());
      if (t.kind() == Kind::Exists && body.isFalse()) return by(SimplifyRule::ExistsFalse, falseTerm());
      return withArgs(t, std::move(args));
    }
    case Kind::Sum:
    case Kind::Prod:
    case Kind::Count:
    case Kind::Min:
    case Kind::Max: {
      // Literal bounds: an empty range's sum, product or count (min and max have no value
      // there, so they stay), and a one-point range's element (not for count, whose element
      // is no Int term).
      Term r = withArgs(t, std::move(args));
      if (r.arg(0).kind() != Kind::IntConst || r.arg(1).kind() != Kind::IntConst) return r;
      std::int64_t lo = r.arg(0).intValue(), hi = r.arg(1).intValue();
      bool extreme = t.kind() == Kind::Min || t.kind() == Kind::Max;
      if (hi <= lo && !extreme) return by(SimplifyRule::EmptyRange, intConst(t.kind() == Kind::Prod ? 1 : 0));
      if (lo < hi && hi - 1 == lo && t.kind() != Kind::Count) return by(SimplifyRule::OnePoint, simplify(rangeBodyAt(r, r.arg(0))));
      return r;
    }
    default: return withArgs(t, std::move(args));
  }
}

// Substitution shares subterms (x := e puts the one node e at every x), so a term is a DAG
// whose tree can be exponentially larger: each shared node is simplified once, by address.
Term simplifyShared(const Term& t, std::unordered_map<const TermNode*, Term>& done) {
  if (t.args().empty()) return t;
  auto it = done.find(t.node());
  if (it != done.end()) return it->second;
  std::vector<Term> args;
  args.reserve(t.arity());
  for (const auto& a : t.args()) args.push_back(simplifyShared(a, done));
  // Traced at the top level only: a node's own rewrite, the node with its simplified arguments
  // before and its result after.
  bool traced = tracer != nullptr && tracer->nested == 0;
  if (traced) tracer->rules.clear();
  Term before = traced ? withArgs(t, args) : Term{};
  Term result = simplifyNode(t, std::move(args));
  if (traced && result != before) tracer->out->push_back({tracer->rules, before, result});
  done.emplace(t.node(), result);
  return result;
}

}  // namespace

Term simplify(const Term& t) {
  std::unordered_map<const TermNode*, Term> done;
  if (tracer == nullptr) return simplifyShared(t, done);
  struct Nested {
    Nested() { ++tracer->nested; }
    ~Nested() { --tracer->nested; }
  } nested;
  return simplifyShared(t, done);
}

Term simplify(const Term& t, std::vector<SimplifyRewrite>* trace) {
  if (trace == nullptr) return simplify(t);
  Tracer here{trace, {}, 0};
  struct Restore {
    Tracer* outer;
    ~Restore() { tracer = outer; }
  } restore{tracer};
  tracer = &here;
  std::unordered_map<const TermNode*, Term> done;
  return simplifyShared(t, done);
}

}  // namespace tampc::wp
