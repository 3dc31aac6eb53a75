#include "wp/subst.h"

#include <algorithm>

namespace tampc::wp {

namespace {

bool contains(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

// One walk for both kinds of name (substitution notes them for every binding it is given).
void collectNames(const Term& t, std::vector<std::string>& bound, std::vector<std::string>& out) {
  switch (t.kind()) {
    case Kind::Var:
      if (std::find(bound.rbegin(), bound.rend(), t.name()) == bound.rend() && !contains(out, t.name()))
        out.push_back(t.name());
      return;
    case Kind::Forall:
    case Kind::Exists:
    case Kind::Lambda: {
      std::size_t mark = bound.size();
      for (const auto& b : t.binders()) bound.push_back(b.name);
      collectNames(t.body(), bound, out);
      bound.resize(mark);
      return;
    }
    case Kind::App:
      if (!contains(out, t.name())) out.push_back(t.name());
      [[fallthrough]];
    default:
      for (const auto& a : t.args()) collectNames(a, bound, out);
  }
}

// The names free in `t` that a binder must not take: its free variables, and the names of the
// symbols it applies (state, functions, builtins). A state variable `j` and a bound variable `j`
// are different terms, but every printer (text, LaTeX, SMT-LIB) writes both as `j`, so a binder
// named like a symbol in its scope would make the printed formula mean something else: SMT-LIB's
// `(forall ((j Int)) (> j j))` captures the constant.
std::vector<std::string> freeNames(const Term& t) {
  std::vector<std::string> bound, out;
  collectNames(t, bound, out);
  return out;
}

// Free variables of an update, without its own binders (those are local to it).
std::vector<std::string> updateFreeNames(const StateUpdate& u) {
  std::vector<std::string> out;
  auto addFrom = [&](const Term& t) {
    if (t.isNull()) return;
    for (auto& n : freeNames(t)) {
      bool local = std::any_of(u.binders.begin(), u.binders.end(), [&](const Binder& b) { return b.name == n; });
      if (!local && !contains(out, n)) out.push_back(n);
    }
  };
  for (const auto& a : u.args) addFrom(a);
  addFrom(u.guard);
  addFrom(u.value);
  return out;
}

// A range quantifier whose bounds came to mention its variable i (`sum j: Int | 0 <= j < n . e`
// after n := j + 1) is still right as a term, since the bounds are outside i's scope, but would
// print as `0 <= j < j + 1`, which reads back otherwise: i is renamed apart from the bounds.
Term separateRange(const Term& r) {
  const Term& lambda = r.arg(2);
  const std::string& i = lambda.binders().front().name;
  std::vector<std::string> bounds = freeNames(r.arg(0));
  for (auto& n : freeNames(r.arg(1))) bounds.push_back(std::move(n));
  if (!contains(bounds, i)) return r;
  std::vector<std::string> taken = bounds;
  for (auto& n : freeNames(lambda.body())) taken.push_back(std::move(n));
  Binder renamed{freshName(i, taken), lambda.binders().front().sort};
  Term body = substituteVar(lambda.body(), i, var(renamed.name, renamed.sort));
  return withArgs(r, {r.arg(0), r.arg(1), quantified(Kind::Lambda, {renamed}, std::move(body))});
}

}  // namespace

std::string freshName(const std::string& base, const std::vector<std::string>& taken) {
  if (!contains(taken, base)) return base;
  for (std::size_t i = 1;; ++i) {
    std::string candidate = base + std::to_string(i);
    if (!contains(taken, candidate)) return candidate;
  }
}

void Substitution::noteInserted(std::vector<std::string> names) {
  for (auto& n : names)
    if (!contains(insertedFree_, n)) insertedFree_.push_back(std::move(n));
}

void Substitution::bindVar(const std::string& name, Term value) {
  noteInserted(freeNames(value));
  vars_[name] = std::move(value);
}

void Substitution::bindHole(const std::string& name, Term value) {
  noteInserted(freeNames(value));
  holes_[name] = std::move(value);
}

void Substitution::update(StateUpdate u) {
  noteInserted(updateFreeNames(u));
  updates_.push_back(std::move(u));
}

Term Substitution::apply(const Term& t) const {
  if (empty()) return t;
  return apply(t, vars_);
}

Term Substitution::applyUpdates(const Term& application, std::vector<Term> newArgs) const {
  Term result = withArgs(application, newArgs);
  // The first update of a concurrent assignment to the same location wins: build from the last.
  for (auto it = updates_.rbegin(); it != updates_.rend(); ++it) {
    const StateUpdate& u = *it;
    if (u.symbol != application.name() || u.args.size() != newArgs.size()) continue;
    Term condition;
    Term value;
    if (u.binders.empty()) {
      std::vector<Term> equalities;
      for (std::size_t i = 0; i < newArgs.size(); ++i) equalities.push_back(eq(newArgs[i], u.args[i]));
      condition = mkAnd(std::move(equalities));
      value = u.value;
    } else {
      Substitution instance;
      for (std::size_t i = 0; i < newArgs.size(); ++i) instance.bindVar(u.args[i].name(), newArgs[i]);
      condition = instance.apply(u.guard.isNull() ? trueTerm() : u.guard);
      value = instance.apply(u.value);
    }
    result = condition.isTrue() ? value : ite(std::move(condition), std::move(value), std::move(result));
  }
  return result;
}

Term Substitution::apply(const Term& t, const std::unordered_map<std::string, Term>& vars) const {
  switch (t.kind()) {
    case Kind::Var: {
      auto it = vars.find(t.name());
      return it == vars.end() ? t : it->second;
    }
    case Kind::Hole: {
      auto it = holes_.find(t.name());
      return it == holes_.end() ? t : it->second;
    }
    case Kind::App: {
      std::vector<Term> args;
      args.reserve(t.arity());
      for (const auto& a : t.args()) args.push_back(apply(a, vars));
      if (t.symbol() == SymbolKind::State && !updates_.empty()) return applyUpdates(t, std::move(args));
      return withArgs(t, std::move(args));
    }
    case Kind::Forall:
    case Kind::Exists:
    case Kind::Lambda: {  // a range quantifier's bounds are ordinary arguments, its Lambda binds
      const Term& body = t.body();
      bool captures = false, shadows = false;
      for (const auto& b : t.binders()) {
        captures = captures || contains(insertedFree_, b.name);
        shadows = shadows || vars.count(b.name) != 0;
      }
      if (!captures) {  // the usual case: substitute in the body, the shadowed names aside
        Term newBody;
        if (shadows) {
          std::unordered_map<std::string, Term> inner = vars;
          for (const auto& b : t.binders()) inner.erase(b.name);
          newBody = apply(body, inner);
        } else {
          newBody = apply(body, vars);
        }
        return newBody == body ? t : quantified(t.kind(), t.binders(), std::move(newBody));
      }
      std::unordered_map<std::string, Term> inner = vars;
      for (const auto& b : t.binders()) inner.erase(b.name);
      // What the body mentions, in one walk: the substitution changes it only through these.
      std::vector<std::string> bodyHoles, bodySymbols;
      walk(body, [&](const Term& s) {
        if (s.kind() == Kind::Hole && holes_.count(s.name()) && !contains(bodyHoles, s.name()))
          bodyHoles.push_back(s.name());
        if (s.kind() == Kind::App && s.symbol() == SymbolKind::State && !updates_.empty() &&
            !contains(bodySymbols, s.name()))
          bodySymbols.push_back(s.name());
        return true;
      });
      std::vector<std::string> bodyFree = freeNames(body);
      bool changes = !bodyHoles.empty();
      for (const auto& [name, value] : inner) changes = changes || contains(bodyFree, name);
      for (const auto& u : updates_) changes = changes || contains(bodySymbols, u.symbol);
      if (!changes) return t;
      // Names free in what this substitution would insert into the body.
      std::vector<std::string> inserted;
      auto addAll = [&](const std::vector<std::string>& names) {
        for (const auto& n : names)
          if (!contains(inserted, n)) inserted.push_back(n);
      };
      for (const auto& [name, value] : inner)
        if (contains(bodyFree, name)) addAll(freeNames(value));
      for (const auto& name : bodyHoles) addAll(freeNames(holes_.at(name)));
      for (const auto& u : updates_)
        if (contains(bodySymbols, u.symbol)) addAll(updateFreeNames(u));

      std::vector<Binder> binders = t.binders();
      std::vector<std::string> taken = bodyFree;
      for (const auto& n : inserted) taken.push_back(n);
      for (const auto& b : binders) taken.push_back(b.name);
      for (auto& b : binders) {
        if (!contains(inserted, b.name)) continue;
        std::string renamed = freshName(b.name, taken);
        taken.push_back(renamed);
        inner[b.name] = var(renamed, b.sort);
        b.name = renamed;
      }
      Term newBody = apply(body, inner);
      if (binders == t.binders() && newBody == body) return t;
      return quantified(t.kind(), std::move(binders), std::move(newBody));
    }
    default: {
      if (t.args().empty()) return t;
      std::vector<Term> args;
      args.reserve(t.arity());
      for (const auto& a : t.args()) args.push_back(apply(a, vars));
      Term out = withArgs(t, std::move(args));
      return isRangeQuantifier(t.kind()) && out != t ? separateRange(out) : out;
    }
  }
}

Term substituteVar(const Term& t, const std::string& name, const Term& value) {
  Substitution s;
  s.bindVar(name, value);
  return s.apply(t);
}

}  // namespace tampc::wp
