#include "wp/defined.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <vector>

#include "frontend/builtins.h"
#include "wp/range.h"
#include "wp/subst.h"

namespace tampc::wp {

// With an explicit stack: the non-Bool part of a term can be a deep chain of `ite`s (the wp of
// many function updates), and a recursion on it could exhaust the stack.
bool provablyDefined(const Term& t) {
  std::vector<const Term*> todo{&t};
  while (!todo.empty()) {
    const Term& u = *todo.back();
    todo.pop_back();
    if (u.isBool()) continue;
    switch (u.kind()) {
      case Kind::IntConst: case Kind::NoneConst: case Kind::Var: case Kind::Hole: break;
      case Kind::App:
        if (u.symbol() == SymbolKind::Builtin && static_cast<frontend::Builtin>(u.builtin()) == frontend::Builtin::Route)
          return false;  // a missing route
        for (const auto& a : u.args()) {
          if (a.kind() == Kind::NoneConst || a.sort().optional) return false;  // may be `none`
          todo.push_back(&a);
        }
        break;
      case Kind::Ite:
        todo.push_back(&u.arg(1));
        todo.push_back(&u.arg(2));
        break;
      case Kind::Div: case Kind::Mod:
        // `n div 2`, `k mod 10`: a literal divisor other than 0 and -1 neither fails nor overflows.
        if (u.arg(1).kind() != Kind::IntConst || u.arg(1).intValue() == 0 || u.arg(1).intValue() == -1) return false;
        todo.push_back(&u.arg(0));
        break;
      default: return false;  // arithmetic: it may overflow
    }
  }
  return true;
}

namespace {

bool isRoute(const Term& t) {
  return t.kind() == Kind::App && t.symbol() == SymbolKind::Builtin &&
         static_cast<frontend::Builtin>(t.builtin()) == frontend::Builtin::Route;
}

Term conjunction(std::vector<Term> parts) {
  std::vector<Term> kept;
  for (auto& p : parts)
    if (!p.isTrue()) kept.push_back(std::move(p));
  if (kept.empty()) return trueTerm();
  if (kept.size() == 1) return kept.front();
  return mkAnd(std::move(kept));
}

Term inRange(const Term& e) {
  return mkAnd(compare(Kind::Le, intConst(std::numeric_limits<std::int64_t>::min()), e),
               compare(Kind::Le, e, intConst(std::numeric_limits<std::int64_t>::max())));
}

// Memoised by node: wp formulas share subterms (substitution puts one node at every use), and
// a tree walk of them can be exponentially longer than the DAG.
class Explicit {
 public:
  explicit Explicit(Arithmetic arithmetic) : machine_(arithmetic == Arithmetic::Machine) {}

  Term claim(const Term& f) { return formula(f); }
  Term hasValue(const Term& t) { return defined(t); }

  // A free name of a plain world sort is an entity; with Machine arithmetic free Int names and
  // Int applications outside quantifiers fit in 64 bits.
  Term facts(const Term& f) {
    std::vector<Term> assumed;
    auto known = [&](const Term& x) {
      Sort sort = x.sort();
      if (sort.base == BaseSort::Int) {
        if (machine_) assumed.push_back(inRange(value(x)));
      } else if (sort.base != BaseSort::Bool && !sort.optional) {
        assumed.push_back(compare(Kind::Ne, x, noneConst(Sort{sort.base, true})));
      }
    };
    for (const auto& v : freeVars(f)) known(var(v.name, v.sort));
    for (const auto& h : holes(f)) known(hole(h.name, h.sort));
    walk(f, [&](const Term& t) {
      if (isBinding(t.kind())) return false;
      if (t.kind() == Kind::App && (t.arity() == 0 || t.sort().base == BaseSort::Int)) known(t);
      return true;
    });
    std::vector<Term> unique;
    for (auto& a : assumed)
      if (std::find(unique.begin(), unique.end(), a) == unique.end()) unique.push_back(std::move(a));
    return conjunction(std::move(unique));
  }

 private:
  // A Bool term: never ⊥, so its meaning is one two-valued formula.
  Term formula(const Term& f) {
    auto it = formulas_.find(f.node());
    if (it != formulas_.end()) return it->second;
    Term out = formulaOf(f);
    formulas_.emplace(f.node(), out);
    return out;
  }

  Term formulaOf(const Term& f) {
    switch (f.kind()) {
      case Kind::Not: case Kind::And: case Kind::Or: case Kind::Implies: case Kind::Iff: case Kind::Ite:
        return withArgs(f, mapped(f));
      case Kind::Eq: case Kind::Ne: case Kind::Lt: case Kind::Le: case Kind::Gt: case Kind::Ge:
        if (f.arg(0).isBool()) return withArgs(f, mapped(f));
        return conjunction({defined(f.arg(0)), defined(f.arg(1)), withArgs(f, mapped(f))});
      case Kind::App: {
        if (f.args().empty()) return f;
        std::vector<Term> parts;
        for (const auto& a : f.args()) parts.push_back(argumentDefined(a));
        parts.push_back(withArgs(f, mapped(f)));
        return conjunction(std::move(parts));
      }
      case Kind::Forall:
      case Kind::Exists: {
        std::vector<Term> ranges;
        for (const auto& b : f.binders()) {
          Term x = var(b.name, b.sort);
          if (b.sort.base == BaseSort::Int) {
            if (machine_) ranges.push_back(inRange(x));
          } else if (b.sort.base != BaseSort::Bool) {
            ranges.push_back(compare(Kind::Ne, x, noneConst(Sort{b.sort.base, true})));
          }
        }
        Term body = formula(f.body());
        Term range = conjunction(std::move(ranges));
        if (range.isTrue()) return withArgs(f, {body});
        return quantified(f.kind(), f.binders(), f.kind() == Kind::Forall ? implies(range, body) : mkAnd(range, body));
      }
      case Kind::Lambda: return withArgs(f, {formula(f.body())});  // the body of a `count`
      default: return f;
    }
  }

  // The arguments of t, Bool ones as formulas and the others as values.
  std::vector<Term> mapped(const Term& t) {
    std::vector<Term> out;
    out.reserve(t.arity());
    for (const auto& a : t.args()) out.push_back(a.isBool() ? formula(a) : value(a));
    return out;
  }

  // A non-Bool term with its Bool parts (the conditions of `ite`s) made explicit.
  Term value(const Term& t) {
    if (t.args().empty()) return t;
    auto it = values_.find(t.node());
    if (it != values_.end()) return it->second;
    Term out = withArgs(t, mapped(t));
    values_.emplace(t.node(), out);
    return out;
  }

  // Where an argument of a function has a value that is not `none`.
  Term argumentDefined(const Term& a) {
    if (a.isBool()) return trueTerm();
    if (a.kind() == Kind::NoneConst) return falseTerm();
    Term d = defined(a);
    if (!a.sort().optional) return d;
    return conjunction({d, compare(Kind::Ne, value(a), noneConst(a.sort()))});
  }

  // When a non-Bool term is not ⊥.
  Term defined(const Term& t) {
    if (t.args().empty() || t.isBool()) return trueTerm();
    auto it = defined_.find(t.node());
    if (it != defined_.end()) return it->second;
    Term out = definedOf(t);
    defined_.emplace(t.node(), out);
    return out;
  }

  Term definedOf(const Term& t) {
    switch (t.kind()) {
      case Kind::App: {
        std::vector<Term> parts;
        for (const auto& a : t.args()) parts.push_back(argumentDefined(a));
        if (isRoute(t)) parts.push_back(app(SymbolKind::Function, kRouteExists, mapped(t), boolSort()));
        return conjunction(std::move(parts));
      }
      case Kind::Ite: {
        Term a = defined(t.arg(1)), b = defined(t.arg(2));
        return a == b ? a : ite(formula(t.arg(0)), a, b);
      }
      case Kind::Add: case Kind::Mul: case Kind::Sub: case Kind::Neg: {
        std::vector<Term> parts;
        for (const auto& a : t.args()) parts.push_back(defined(a));
        if (machine_) {
          std::vector<Term> args = mapped(t);
          if (t.kind() == Kind::Neg) {
            parts.push_back(compare(Kind::Ne, args[0], intConst(std::numeric_limits<std::int64_t>::min())));
          } else if (t.kind() == Kind::Sub) {
            parts.push_back(inRange(sub(args[0], args[1])));
          } else {
            // Each step of the left-to-right fold, as the grounder's checked arithmetic.
            Term total = args[0];
            for (std::size_t i = 1; i < args.size(); ++i) {
              total = t.kind() == Kind::Add ? add(total, args[i]) : mul(total, args[i]);
              parts.push_back(inRange(total));
            }
          }
        }
        return conjunction(std::move(parts));
      }
      case Kind::Sum: case Kind::Prod: case Kind::Count: case Kind::Min: case Kind::Max: return rangeDefined(t);
      case Kind::Div: case Kind::Mod: {
        // Defined where both sides are and the divisor is not 0; with Machine arithmetic also
        // `INT64_MIN div -1`, the one quotient outside 64 bits, has no value.
        std::vector<Term> args = mapped(t);
        bool literal = args[1].kind() == Kind::IntConst && args[1].intValue() != 0;
        std::vector<Term> parts{defined(t.arg(0)), defined(t.arg(1)),
                                literal ? trueTerm() : compare(Kind::Ne, args[1], intConst(0))};
        if (machine_ && t.kind() == Kind::Div) parts.push_back(inRange(intDiv(args[0], args[1])));
        return conjunction(std::move(parts));
      }
      default: return trueTerm();
    }
  }

  // A range quantifier has a value where its bounds do, its body does at every i of the range,
  // and (min, max) the range is not empty; with Machine arithmetic also where every partial
  // sum, product or count, from lo up to each x <= hi, fits in 64 bits (the fold of wp/range.h).
  Term rangeDefined(const Term& t) {
    Term r = value(t);
    std::vector<Term> parts{defined(t.arg(0)), defined(t.arg(1))};
    if (t.kind() == Kind::Min || t.kind() == Kind::Max) parts.push_back(compare(Kind::Lt, r.arg(0), r.arg(1)));
    Term body = defined(rangeBody(t));
    if (!body.isTrue()) parts.push_back(forallInRange(r, body));
    if (machine_ && t.kind() != Kind::Min && t.kind() != Kind::Max) {
      std::vector<std::string> taken;
      for (const auto& v : freeVars(r)) taken.push_back(v.name);
      taken.push_back(rangeBinder(r).name);  // so that the printed range still reads right
      Term x = var(freshName("x", taken), intSort());
      Term upTo = withArgs(r, {r.arg(0), x, r.arg(2)});
      parts.push_back(forall({Binder{x.name(), intSort()}},
                             implies(mkAnd(compare(Kind::Lt, r.arg(0), x), compare(Kind::Le, x, r.arg(1))), inRange(upTo))));
    }
    return conjunction(std::move(parts));
  }

  bool machine_;
  std::unordered_map<const TermNode*, Term> formulas_, values_, defined_;
};

}  // namespace

Term divisorsNonZero(const Term& t) {
  auto all = [](const std::vector<Term>& args) {
    std::vector<Term> parts;
    for (const auto& a : args) parts.push_back(divisorsNonZero(a));
    return conjunction(std::move(parts));
  };
  // Part i is evaluated only where the earlier parts did not decide: `stop` of them is false.
  auto leftToRight = [](const std::vector<Term>& args, bool stopOnFalse) {
    std::vector<Term> parts, earlier;
    for (const auto& a : args) {
      Term need = divisorsNonZero(a);
      if (!need.isTrue()) parts.push_back(earlier.empty() ? need : implies(mkAnd(earlier), need));
      earlier.push_back(stopOnFalse ? a : mkNot(a));
    }
    return conjunction(std::move(parts));
  };
  switch (t.kind()) {
    case Kind::Div: case Kind::Mod: {
      bool literal = t.arg(1).kind() == Kind::IntConst && t.arg(1).intValue() != 0;
      return conjunction({divisorsNonZero(t.arg(0)), divisorsNonZero(t.arg(1)),
                          literal ? trueTerm() : compare(Kind::Ne, t.arg(1), intConst(0))});
    }
    case Kind::And: return leftToRight(t.args(), true);
    case Kind::Or: return leftToRight(t.args(), false);
    case Kind::Implies: return leftToRight(t.args(), true);
    case Kind::Ite: {
      Term c = divisorsNonZero(t.arg(0)), a = divisorsNonZero(t.arg(1)), b = divisorsNonZero(t.arg(2));
      if (a.isTrue() && b.isTrue()) return c;
      return conjunction({c, ite(t.arg(0), a, b)});
    }
    case Kind::Forall: case Kind::Exists: {
      Term body = divisorsNonZero(t.body());
      return body.isTrue() ? body : forall(t.binders(), body);
    }
    default: return all(t.args());
  }
}

Term explicitDefinedness(const Term& f, Arithmetic arithmetic) { return Explicit(arithmetic).claim(f); }

Term definedness(const Term& t, Arithmetic arithmetic) { return Explicit(arithmetic).hasValue(t); }

Term freeNameFacts(const Term& f, Arithmetic arithmetic) { return Explicit(arithmetic).facts(f); }

}  // namespace tampc::wp
