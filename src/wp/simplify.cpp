#include "wp/simplify.h"

#include <algorithm>
#include <optional>

#include "wp/arith.h"

namespace tampc::wp {

namespace {

Kind negatedComparison(Kind k);

bool isComparison(const Term& t) { return t.kind() >= Kind::Eq && t.kind() <= Kind::Ge; }

// One spelling per comparison, so that `0 < x` and `x > 0`, `a == b` and `b == a` are seen as
// the same atom: > and >= become < and <= with the sides swapped, = and ≠ get ordered sides.
Term canonical(const Term& t) {
  if (!isComparison(t)) return t;
  const Term& a = t.arg(0);
  const Term& b = t.arg(1);
  switch (t.kind()) {
    case Kind::Gt: return compare(Kind::Lt, b, a);
    case Kind::Ge: return compare(Kind::Le, b, a);
    case Kind::Eq:
    case Kind::Ne: return b < a ? compare(t.kind(), b, a) : t;
    default: return t;
  }
}

bool sameAtom(const Term& a, const Term& b) {
  return a == b || (isComparison(a) && isComparison(b) && canonical(a) == canonical(b));
}

bool isNegationOf(const Term& a, const Term& b) {
  if ((a.kind() == Kind::Not && sameAtom(a.arg(0), b)) || (b.kind() == Kind::Not && sameAtom(b.arg(0), a))) return true;
  return isComparison(a) && isComparison(b) && sameAtom(compare(negatedComparison(a.kind()), a.arg(0), a.arg(1)), b);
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
  if (a.kind() == Kind::BoolConst) return boolConst(!a.boolValue());
  if (a.kind() == Kind::Not) return a.arg(0);
  if (a.kind() >= Kind::Eq && a.kind() <= Kind::Ge) return compare(negatedComparison(a.kind()), a.arg(0), a.arg(1));
  return mkNot(a);
}

// ∧ (isAnd) or ∨ over simplified arguments.
Term simplifyJunction(bool isAnd, const std::vector<Term>& input) {
  Kind kind = isAnd ? Kind::And : Kind::Or;
  std::vector<Term> args;
  auto push = [&](const Term& a) -> bool {  // false when the whole junction is decided
    if (a.kind() == Kind::BoolConst) return a.boolValue() == isAnd;  // the neutral element is dropped
    if (std::any_of(args.begin(), args.end(), [&](const Term& b) { return sameAtom(a, b); })) return true;
    for (const auto& b : args)
      if (isNegationOf(a, b)) return false;
    args.push_back(a);
    return true;
  };
  for (const auto& a : input) {
    bool ok = true;
    if (a.kind() == kind) {
      for (const auto& inner : a.args())
        if (!(ok = push(inner))) break;
    } else {
      ok = push(a);
    }
    if (!ok) return boolConst(!isAnd);
  }
  return isAnd ? mkAnd(std::move(args)) : mkOr(std::move(args));
}

// n-ary + or * over simplified arguments: flatten, fold the literals into one, drop the unit.
Term simplifyArith(Kind kind, const std::vector<Term>& input) {
  std::int64_t unit = kind == Kind::Add ? 0 : 1;
  std::vector<Term> flat;
  for (const auto& a : input) {
    if (a.kind() == kind) flat.insert(flat.end(), a.args().begin(), a.args().end());
    else flat.push_back(a);
  }
  std::int64_t constant = unit;
  std::vector<Term> rest;
  for (const auto& a : flat) {
    if (a.kind() == Kind::IntConst) {
      if (auto r = checkedArith(kind, constant, a.intValue())) {
        constant = *r;
        continue;
      }
    }
    rest.push_back(a);
  }
  if (kind == Kind::Mul && constant == 0) return intConst(0);
  if (rest.empty()) return intConst(constant);
  // The literal goes first in a product (`2*y`) and last in a sum (`x + 1`), as people write.
  if (constant != unit) {
    if (kind == Kind::Mul) rest.insert(rest.begin(), intConst(constant));
    else rest.push_back(intConst(constant));
  }
  return kind == Kind::Add ? add(std::move(rest)) : mul(std::move(rest));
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

constexpr std::size_t kContextLimit = 48;

// `known` holds in the context of `t` (it is a conjunct of an antecedent or of an earlier
// conjunct): its occurrences in t become true, occurrences of its negation false. Not under a
// binder that rebinds one of its variables, where the same text means something else.
Term assume(const Term& t, const Term& known, const std::vector<NameSort>& knownVars) {
  if (sameAtom(t, known)) return trueTerm();
  if (isNegationOf(t, known)) return falseTerm();
  if (t.args().empty() || (!t.isBool() && t.kind() != Kind::Ite)) return t;
  if (t.kind() == Kind::Forall || t.kind() == Kind::Exists)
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
      if (flat.kind() != Kind::And || flat.arity() > kContextLimit) return flat;
      std::vector<Term> out = flat.args();
      bool changed = false;
      for (std::size_t i = 0; i < out.size(); ++i) {
        Term c = out[i];
        for (std::size_t j = 0; j < out.size(); ++j)
          if (j != i && out[j].kind() != Kind::BoolConst) c = assume(c, out[j], freeVars(out[j]));
        changed = changed || c != out[i];
        out[i] = c;
      }
      return changed ? simplifyJunction(true, out) : flat;
    }
    case Kind::Or: return simplifyJunction(false, args);
    case Kind::Implies: {
      const Term& a = args[0];
      const Term& b = args[1];
      if (a.isTrue()) return b;
      if (a.isFalse() || b.isTrue() || a == b) return trueTerm();
      if (b.isFalse()) return simplifyNot(a);
      // a ⇒ b = a ⇒ b[a := true], for each conjunct of a.
      Term b2 = assumeAll(b, conjuncts(a));
      if (b2 != b) return simplifyNode(t, {a, b2});
      return implies(a, b);
    }
    case Kind::Iff: {
      const Term& a = args[0];
      const Term& b = args[1];
      if (a == b) return trueTerm();
      if (isNegationOf(a, b)) return falseTerm();
      if (a.isTrue()) return b;
      if (b.isTrue()) return a;
      if (a.isFalse()) return simplifyNot(b);
      if (b.isFalse()) return simplifyNot(a);
      return iff(a, b);
    }
    case Kind::Ite: {
      const Term& c = args[0];
      if (c.isTrue() || args[1] == args[2]) return args[1];
      if (c.isFalse()) return args[2];
      if (args[1].isBool()) {
        if (args[1].isTrue() && args[2].isFalse()) return c;
        if (args[1].isFalse() && args[2].isTrue()) return simplifyNot(c);
        if (args[2].isFalse()) return simplifyJunction(true, {c, args[1]});
        if (args[1].isTrue()) return simplifyJunction(false, {c, args[2]});
      }
      return withArgs(t, std::move(args));
    }
    case Kind::Eq:
    case Kind::Ne:
    case Kind::Lt:
    case Kind::Le:
    case Kind::Gt:
    case Kind::Ge: {
      if (auto decided = compareLiterals(t.kind(), args[0], args[1])) return boolConst(*decided);
      if (args[0] == args[1]) return boolConst(t.kind() == Kind::Eq || t.kind() == Kind::Le || t.kind() == Kind::Ge);
      if (t.kind() == Kind::Eq && args[0].isBool()) {
        if (args[1].isTrue()) return args[0];
        if (args[0].isTrue()) return args[1];
      }
      return withArgs(t, std::move(args));
    }
    case Kind::Add:
    case Kind::Mul: return simplifyArith(t.kind(), args);
    case Kind::Sub: {
      if (args[0].kind() == Kind::IntConst && args[1].kind() == Kind::IntConst)
        if (auto r = checkedArith(Kind::Sub, args[0].intValue(), args[1].intValue())) return intConst(*r);
      if (args[0] == args[1]) return intConst(0);
      if (args[1].kind() == Kind::IntConst && args[1].intValue() == 0) return args[0];
      return withArgs(t, std::move(args));
    }
    case Kind::Neg: {
      const Term& a = args[0];
      if (a.kind() == Kind::IntConst)
        if (auto r = checkedNeg(a.intValue())) return intConst(*r);
      if (a.kind() == Kind::Neg) return a.arg(0);
      return neg(a);
    }
    case Kind::Forall:
    case Kind::Exists: {
      const Term& body = args[0];
      // ∀x. true and ∃x. false hold over any domain, even an empty world sort.
      if (t.kind() == Kind::Forall && body.isTrue()) return trueTerm();
      if (t.kind() == Kind::Exists && body.isFalse()) return falseTerm();
      return withArgs(t, std::move(args));
    }
    default: return withArgs(t, std::move(args));
  }
}

}  // namespace

Term simplify(const Term& t) {
  if (t.args().empty()) return t;
  std::vector<Term> args;
  args.reserve(t.arity());
  for (const auto& a : t.args()) args.push_back(simplify(a));
  return simplifyNode(t, std::move(args));
}

}  // namespace tampc::wp
