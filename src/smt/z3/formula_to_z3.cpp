#include "smt/z3/formula_to_z3.h"

#include <z3++.h>

#include <stdexcept>
#include <unordered_map>

#include "wp/range.h"

namespace tampc::smt {

using wp::BaseSort;
using wp::Kind;
using wp::Term;

struct FormulaToZ3::Impl {
  explicit Impl(z3::context& c) : ctx(c) {}

  z3::context& ctx;
  std::map<BaseSort, z3::sort> worldSorts;
  std::map<std::string, z3::func_decl> functions;  // by name (and arity, which names imply)
  // Bound variables in scope, innermost last.
  std::vector<std::pair<std::string, z3::expr>> bound;
  // Range quantifiers are calls of recursive functions (wp/range.h, as the smt2 script).
  wp::RangeFunctions ranges;
  std::size_t rangesDefined = 0;

  z3::expr translateTop(const Term& t) {
    Term plain = ranges.abstract(t);
    defineRanges();
    return translate(plain);
  }

  // Each new definition as a Z3 recursive function; its body may call it and earlier ones.
  void defineRanges() {
    const auto& defs = ranges.definitions();
    for (; rangesDefined < defs.size(); ++rangesDefined) {
      const wp::RangeDefinition& d = defs[rangesDefined];
      std::vector<z3::sort> domain;
      for (const auto& p : d.params) domain.push_back(sortOf(p.sort));
      z3::func_decl f = ctx.recfun(d.name.c_str(), static_cast<unsigned>(domain.size()), domain.data(), sortOf(d.result));
      functions.emplace(d.name + "/" + std::to_string(d.params.size()), f);
      z3::expr_vector formals(ctx);
      std::size_t mark = bound.size();
      for (const auto& p : d.params) {
        z3::expr v = ctx.constant(fresh(p.name).c_str(), sortOf(p.sort));
        formals.push_back(v);
        bound.emplace_back(p.name, v);
      }
      z3::expr body = translate(d.body);
      while (bound.size() > mark) bound.pop_back();
      ctx.recdef(f, formals, body);
    }
  }

  z3::sort sortOf(wp::Sort s) {
    switch (s.base) {
      case BaseSort::Int: return ctx.int_sort();
      case BaseSort::Bool: return ctx.bool_sort();
      default: {
        auto it = worldSorts.find(s.base);
        if (it == worldSorts.end()) {
          std::string name = frontend::ast::sortName(wp::Sort{s.base, false});
          it = worldSorts.emplace(s.base, ctx.uninterpreted_sort(name.c_str())).first;
        }
        return it->second;
      }
    }
  }

  z3::expr constant(const std::string& name, wp::Sort s) { return ctx.constant(name.c_str(), sortOf(s)); }

  z3::func_decl function(const Term& t) {
    std::string key = t.name() + "/" + std::to_string(t.arity());
    auto it = functions.find(key);
    if (it == functions.end()) {
      z3::sort_vector domain(ctx);
      for (const auto& a : t.args()) domain.push_back(sortOf(a.sort()));
      it = functions.emplace(key, ctx.function(t.name().c_str(), domain, sortOf(t.sort()))).first;
    }
    return it->second;
  }

  z3::expr_vector translateAll(const std::vector<Term>& ts) {
    z3::expr_vector out(ctx);
    for (const auto& a : ts) out.push_back(translate(a));
    return out;
  }

  // The operands are translated first, left to right (translateAll): in `translate(a) ==
  // translate(b)` each compiler picks its own order, and the order Z3 meets new terms in changes
  // its models, so a counterexample printed by a GCC build differed from a clang build's.
  static z3::expr combine(Kind kind, const z3::expr_vector& a) {
    switch (kind) {
      case Kind::Implies: return z3::implies(a[0], a[1]);
      case Kind::Iff:
      case Kind::Eq: return a[0] == a[1];
      case Kind::Ne: return a[0] != a[1];
      case Kind::Lt: return a[0] < a[1];
      case Kind::Le: return a[0] <= a[1];
      case Kind::Gt: return a[0] > a[1];
      case Kind::Ge: return a[0] >= a[1];
      case Kind::Sub: return a[0] - a[1];
      // Z3's integer `div` and `mod` are SMT-LIB's, Euclidean as ours; at a zero divisor they
      // are unspecified, which explicitDefinedness has already ruled out where it matters.
      case Kind::Div: return a[0] / a[1];
      case Kind::Mod: return z3::mod(a[0], a[1]);
      default: {
        z3::expr product = a[0];
        for (unsigned i = 1; i < a.size(); ++i) product = product * a[i];
        return product;
      }
    }
  }

  z3::expr translate(const Term& t) {
    switch (t.kind()) {
      case Kind::IntConst: return ctx.int_val(static_cast<int64_t>(t.intValue()));
      case Kind::BoolConst: return ctx.bool_val(t.boolValue());
      case Kind::NoneConst: {
        std::string name = "none:" + frontend::ast::sortName(wp::Sort{t.sort().base, false});
        return constant(name, t.sort());
      }
      case Kind::Var:
        for (auto it = bound.rbegin(); it != bound.rend(); ++it)
          if (it->first == t.name()) return it->second;
        return constant(t.name(), t.sort());
      case Kind::Hole: return constant("?" + t.name(), t.sort());
      case Kind::App:
        if (t.arity() == 0) return constant(t.name(), t.sort());
        return function(t)(translateAll(t.args()));
      case Kind::Ite: {
        z3::expr_vector a = translateAll(t.args());
        return z3::ite(a[0], a[1], a[2]);
      }
      case Kind::Not: return !translate(t.arg(0));
      case Kind::And: return z3::mk_and(translateAll(t.args()));
      case Kind::Or: return z3::mk_or(translateAll(t.args()));
      case Kind::Add: return z3::sum(translateAll(t.args()));
      case Kind::Implies:
      case Kind::Iff:
      case Kind::Eq:
      case Kind::Ne:
      case Kind::Lt:
      case Kind::Le:
      case Kind::Gt:
      case Kind::Ge:
      case Kind::Sub:
      case Kind::Div:
      case Kind::Mod:
      case Kind::Mul: return combine(t.kind(), translateAll(t.args()));
      case Kind::Neg: return -translate(t.arg(0));
      case Kind::Forall:
      case Kind::Exists: {
        z3::expr_vector vars(ctx);
        std::size_t mark = bound.size();
        for (const auto& b : t.binders()) {
          // A fresh constant per binder, so a bound `x` never meets a free `x` of another sort.
          z3::expr v = ctx.constant(fresh(b.name).c_str(), sortOf(b.sort));
          vars.push_back(v);
          bound.emplace_back(b.name, v);
        }
        z3::expr body = translate(t.body());
        while (bound.size() > mark) bound.pop_back();
        return t.kind() == Kind::Forall ? z3::forall(vars, body) : z3::exists(vars, body);
      }
      case Kind::Lambda:
      case Kind::Sum:
      case Kind::Prod:
      case Kind::Count:
      case Kind::Min:
      case Kind::Max: break;  // translateTop made them calls
    }
    throw std::logic_error("unknown term kind");
  }

  std::string fresh(const std::string& base) { return base + "!" + std::to_string(counter++); }
  unsigned counter = 0;
};

FormulaToZ3::FormulaToZ3(z3::context& context) : impl_(std::make_unique<Impl>(context)) {}
FormulaToZ3::~FormulaToZ3() = default;
z3::expr FormulaToZ3::translate(const wp::Term& t) { return impl_->translateTop(t); }
z3::sort FormulaToZ3::sortOf(wp::Sort sort) { return impl_->sortOf(sort); }

}  // namespace tampc::smt
