#include "wp/search.h"

#include <algorithm>
#include <functional>
#include <set>

namespace tampc::wp {

namespace {

std::set<std::string> symbolNames(const Term& t) {
  std::set<std::string> out;
  for (const auto& use : symbols(t)) out.insert(use.name);
  return out;
}

bool isIntOrBool(Sort s) { return !s.optional && (s.base == BaseSort::Int || s.base == BaseSort::Bool); }

// The left and right sides of `a == b`, with the function application on the left.
std::optional<std::pair<Term, Term>> definingEquation(const Term& t) {
  if (t.kind() != Kind::Eq && t.kind() != Kind::Iff) return std::nullopt;
  if (t.arg(0).kind() == Kind::App && t.arg(0).arity() > 0) return std::make_pair(t.arg(0), t.arg(1));
  if (t.arg(1).kind() == Kind::App && t.arg(1).arity() > 0) return std::make_pair(t.arg(1), t.arg(0));
  return std::nullopt;
}

}  // namespace

std::vector<Term> relevantAxioms(const std::vector<Term>& axioms, const Term& claim) {
  std::set<std::string> wanted = symbolNames(claim);
  std::vector<bool> chosen(axioms.size(), false);
  for (bool grew = true; grew;) {
    grew = false;
    for (std::size_t i = 0; i < axioms.size(); ++i) {
      if (chosen[i]) continue;
      std::set<std::string> names = symbolNames(axioms[i]);
      bool shares = std::any_of(names.begin(), names.end(), [&](const std::string& n) { return wanted.count(n) > 0; });
      if (!shares) continue;
      chosen[i] = grew = true;
      wanted.insert(names.begin(), names.end());
    }
  }
  std::vector<Term> out;
  for (std::size_t i = 0; i < axioms.size(); ++i)
    if (chosen[i]) out.push_back(axioms[i]);
  return out;
}

// ---------------------------------------------------------------------------------------------
// Definitions

Definitions::Definitions(const std::vector<Term>& axioms) {
  for (const auto& axiom : axioms) {
    Rule rule;
    Term body = axiom;
    if (body.kind() == Kind::Forall) {
      rule.binders = body.binders();
      body = body.body();
    }
    rule.guard = trueTerm();
    if (body.kind() == Kind::Implies) {
      rule.guard = body.arg(0);
      body = body.arg(1);
    }
    auto equation = definingEquation(body);
    bool ok = equation.has_value() && std::all_of(rule.binders.begin(), rule.binders.end(),
                                                  [](const Binder& b) { return b.sort.base == BaseSort::Int; });
    if (ok) {
      const Term& lhs = equation->first;
      ok = isIntOrBool(lhs.sort());
      for (const auto& a : lhs.args()) {
        bool binder = a.kind() == Kind::Var &&
                      std::any_of(rule.binders.begin(), rule.binders.end(), [&](const Binder& b) { return b.name == a.name(); });
        ok = ok && (a.kind() == Kind::IntConst || binder);
      }
      // Every binder must be fixed by the arguments, or the rule would be a statement about
      // all of its values.
      for (const auto& b : rule.binders)
        ok = ok && std::any_of(lhs.args().begin(), lhs.args().end(),
                               [&](const Term& a) { return a.kind() == Kind::Var && a.name() == b.name; });
      if (ok) {
        rule.pattern = lhs.args();
        rule.rhs = equation->second;
        rules_[lhs.name()].push_back(std::move(rule));
        continue;
      }
    }
    others_.push_back(axiom);
  }
}

bool Definitions::recursive() const {
  for (const auto& [name, rules] : rules_)
    for (const auto& r : rules)
      if (symbolNames(r.rhs).count(name) > 0) return true;
  return false;
}

namespace {

// Inside a rule: its binders' values, and the defined functions.
class RuleScope : public Interpretation {
 public:
  RuleScope(Definitions& d, const std::map<std::string, Value>& bound) : defs_(d), bound_(bound) {}
  Value name(const Term& t) override {
    auto it = bound_.find(t.name());
    return it != bound_.end() && t.kind() == Kind::Var ? it->second : Value::unknown();
  }
  Value apply(const Term& application, const std::vector<Value>& args) override {
    return defs_.defines(application.name()) ? defs_.value(application.name(), args) : Value::unknown();
  }

 private:
  Definitions& defs_;
  const std::map<std::string, Value>& bound_;
};

}  // namespace

Value Definitions::applyRule(const Rule& rule, const std::vector<Value>& args, bool& applies) {
  applies = false;
  std::map<std::string, Value> bound;
  for (std::size_t i = 0; i < rule.pattern.size(); ++i) {
    const Term& p = rule.pattern[i];
    if (p.kind() == Kind::IntConst) {
      if (!(args[i] == Value::ofInt(p.intValue()))) return Value::unknown();
      continue;
    }
    auto [it, fresh] = bound.emplace(p.name(), args[i]);
    if (!fresh && !(it->second == args[i])) return Value::unknown();
  }
  RuleScope scope(*this, bound);
  Evaluator ev(scope);
  Value guard = ev.eval(rule.guard);
  if (guard.isFalse()) return Value::unknown();
  applies = true;  // or may apply: an unknown guard leaves the value unknown
  if (!guard.known()) return Value::unknown();
  return ev.eval(rule.rhs);
}

Value Definitions::value(const std::string& function, const std::vector<Value>& args) {
  auto key = std::make_pair(function, args);
  if (auto it = memo_.find(key); it != memo_.end()) return it->second;
  if (active_.count(key) > 0 || depth_ >= kMaxDepth) return Value::unknown();  // a cycle, or too deep
  auto rules = rules_.find(function);
  if (rules == rules_.end()) return Value::unknown();
  active_[key] = true;
  ++depth_;
  std::optional<Value> result;
  bool conflict = false;
  for (const auto& rule : rules->second) {
    bool applies = false;
    Value v = applyRule(rule, args, applies);
    if (!applies) continue;
    if (!v.known() || (result && !(*result == v))) conflict = true;
    result = v;
  }
  --depth_;
  active_.erase(key);
  Value out = result && !conflict ? *result : Value::unknown();
  // Unknown because of depth is not memoised: a shallower start may still compute it.
  if (out.known()) memo_[key] = out;
  return out;
}

// ---------------------------------------------------------------------------------------------
// The search

namespace {

struct Choice {
  bool isPoint = false;
  Term name;               // a free name
  std::string function;    // an array point
  std::vector<Value> args;
  Sort sort;
};

// The state being built: chosen names and array points; the first thing an evaluation missed.
class Partial : public Interpretation {
 public:
  Partial(Definitions& d, const std::set<std::string>& arrays) : defs_(d), arrays_(arrays) {}

  Value name(const Term& t) override {
    auto it = names_.find(t.name());
    if (it != names_.end()) return it->second;
    if (!missing_) missing_ = Choice{false, t, {}, {}, t.sort()};
    return Value::unknown();
  }
  Value apply(const Term& application, const std::vector<Value>& args) override {
    if (defs_.defines(application.name())) return defs_.value(application.name(), args);
    if (arrays_.count(application.name()) == 0) return Value::unknown();
    auto it = points_.find({application.name(), args});
    if (it != points_.end()) return it->second;
    if (!missing_) missing_ = Choice{true, {}, application.name(), args, application.sort()};
    return Value::unknown();
  }

  void set(const Choice& c, Value v) {
    if (c.isPoint) points_[{c.function, c.args}] = std::move(v);
    else names_[c.name.name()] = std::move(v);
  }
  void unset(const Choice& c) {
    if (c.isPoint) points_.erase({c.function, c.args});
    else names_.erase(c.name.name());
  }
  bool has(const Choice& c) const {
    return c.isPoint ? points_.count({c.function, c.args}) > 0 : names_.count(c.name.name()) > 0;
  }
  std::optional<Choice> missing_;
  std::map<std::string, Value> names_;
  std::map<std::pair<std::string, std::vector<Value>>, Value> points_;

 private:
  Definitions& defs_;
  const std::set<std::string>& arrays_;
};

// The antecedents on the right spine of `H1 ==> (H2 ==> G)`, as conjuncts: every counterexample
// makes each of them true.
void hypotheses(const Term& claim, std::vector<Term>& out) {
  if (claim.kind() != Kind::Implies) return;
  std::vector<Term> stack{claim.arg(0)};
  while (!stack.empty()) {
    Term t = stack.back();
    stack.pop_back();
    if (t.kind() == Kind::And) for (const auto& a : t.args()) stack.push_back(a);
    else out.push_back(t);
  }
  hypotheses(claim.arg(1), out);
}

class Search {
 public:
  Search(const Term& claim, Definitions& defs, const std::set<std::string>& arrays, SearchLimits limits)
      : claim_(claim), partial_(defs, arrays), limits_(limits), budget_(limits.budget) {
    hypotheses(claim, hypotheses_);
  }

  bool from(std::int64_t magnitude) {
    magnitude_ = magnitude;
    return step();
  }
  const Partial& state() const { return partial_; }
  bool exhausted() const { return budget_ == 0; }

 private:
  Value evaluate(const Term& t) {
    Evaluator ev(partial_, budget_);
    Value v = ev.eval(t);
    budget_ = ev.remaining();
    return v;
  }

  // A hypothesis `x == E` (or an array point `a(k) == E`) whose other side is known fixes x.
  std::optional<std::pair<Choice, Value>> forced() {
    for (const auto& h : hypotheses_) {
      if (h.kind() != Kind::Eq) continue;
      for (int side = 0; side < 2; ++side) {
        partial_.missing_.reset();
        Value lhs = evaluate(h.arg(side));
        if (lhs.known() || !partial_.missing_) continue;
        Choice c = *partial_.missing_;
        // Only when the side is the missing name or point itself.
        const Term& s = h.arg(side);
        bool itself = c.isPoint ? s.kind() == Kind::App && s.name() == c.function : s.name() == c.name.name() && s.arity() == 0;
        if (!itself) continue;
        partial_.missing_.reset();
        Value rhs = evaluate(h.arg(1 - side));
        if (rhs.known()) return std::make_pair(c, rhs);
      }
    }
    return std::nullopt;
  }

  std::vector<Value> candidates(const Choice& c) const {
    if (c.sort.base == BaseSort::Bool) return {Value::ofBool(false), Value::ofBool(true)};
    std::vector<Value> out{Value::ofInt(0)};
    for (std::int64_t k = 1; k <= magnitude_; ++k) {
      out.push_back(Value::ofInt(k));
      out.push_back(Value::ofInt(-k));
    }
    return out;
  }

  bool step() {
    if (budget_ == 0) return false;
    partial_.missing_.reset();
    Value v = evaluate(claim_);
    if (v.isFalse()) return true;
    if (v.known()) return false;
    std::optional<Choice> next = partial_.missing_;
    if (!next) return false;  // unknown for a reason no choice can change
    if (auto f = forced()) {
      partial_.set(f->first, f->second);
      if (step()) return true;
      partial_.unset(f->first);
      return false;
    }
    if (next->sort.base != BaseSort::Int && next->sort.base != BaseSort::Bool) return false;
    for (const auto& value : candidates(*next)) {
      partial_.set(*next, value);
      if (step()) return true;
      partial_.unset(*next);
      if (budget_ == 0) return false;
    }
    return false;
  }

  Term claim_;
  Partial partial_;
  SearchLimits limits_;
  std::uint64_t budget_;
  std::int64_t magnitude_ = 0;
  std::vector<Term> hypotheses_;
};

// Whether a lemma (an axiom that is not a definition) holds on all small instances under the
// definitions: where it does not, the axioms contradict each other and no state is a model.
bool holdsOnSmallInstances(const Term& lemma, Definitions& defs, std::int64_t magnitude) {
  Term body = lemma;
  std::vector<Binder> binders;
  if (lemma.kind() == Kind::Forall) {
    binders = lemma.binders();
    body = lemma.body();
  }
  if (binders.size() > 2) return false;  // too many instances to try: not known to be consistent
  std::map<std::string, Value> bound;
  std::function<bool(std::size_t)> each = [&](std::size_t k) {
    if (k == binders.size()) {
      RuleScope scope(defs, bound);
      return !Evaluator(scope, 100000).eval(body).isFalse();
    }
    if (binders[k].sort.base != BaseSort::Int) return false;
    for (std::int64_t v = -magnitude; v <= magnitude; ++v) {
      bound[binders[k].name] = Value::ofInt(v);
      if (!each(k + 1)) return false;
    }
    return true;
  };
  return each(0);
}

}  // namespace

bool searchHelps(const Term& claim, const std::vector<Term>& axioms) {
  std::vector<Term> relevant = relevantAxioms(axioms, claim);
  return !relevant.empty() && Definitions(relevant).recursive();
}

std::optional<SmallState> searchSmallCounterexample(const Term& claim, const std::vector<Term>& axioms,
                                                    SearchLimits limits) {
  std::vector<Term> relevant = relevantAxioms(axioms, claim);
  Definitions defs(relevant);
  // What the claim's names and functions are: Int or Bool names; functions that are defined, or
  // that no axiom mentions (arrays, whose values the search picks).
  for (const auto& v : freeVars(claim))
    if (!isIntOrBool(v.sort)) return std::nullopt;
  if (!holes(claim).empty()) return std::nullopt;
  std::set<std::string> mentioned;
  for (const auto& a : relevant)
    for (const auto& n : symbolNames(a)) mentioned.insert(n);
  std::set<std::string> arrays;
  for (const auto& use : symbols(claim)) {
    if (!isIntOrBool(use.result)) return std::nullopt;
    if (use.symbol == SymbolKind::Builtin) return std::nullopt;
    for (const auto& s : use.argSorts)
      if (!isIntOrBool(s)) return std::nullopt;
    if (use.argSorts.empty()) continue;  // a state variable: a name
    if (defs.defines(use.name)) continue;
    if (mentioned.count(use.name) > 0) return std::nullopt;  // constrained, but not computable here
    arrays.insert(use.name);
  }
  for (const auto& lemma : defs.others())
    if (!holdsOnSmallInstances(lemma, defs, limits.magnitude)) return std::nullopt;

  Search search(claim, defs, arrays, limits);
  for (std::int64_t m = 1;; m = std::min(2 * m, limits.magnitude)) {
    if (search.from(m)) break;
    if (m == limits.magnitude || search.exhausted()) return std::nullopt;
  }
  SmallState found;
  for (const auto& v : freeVars(claim)) {
    auto it = search.state().names_.find(v.name);
    if (it != search.state().names_.end()) found.names.push_back({var(v.name, v.sort), it->second});
  }
  for (const auto& use : symbols(claim)) {
    if (!use.argSorts.empty()) continue;
    auto it = search.state().names_.find(use.name);
    if (it != search.state().names_.end()) found.names.push_back({stateVar(use.name, use.result), it->second});
  }
  for (const auto& [key, value] : search.state().points_) found.points.push_back({key.first, key.second, value});

  // Checked again from scratch: a fresh interpretation (its own definitions, nothing chosen on
  // the way) must make the claim false.
  SmallStateInterpretation check(found, relevant);
  if (!Evaluator(check).eval(claim).isFalse()) return std::nullopt;
  return found;
}

SmallStateInterpretation::SmallStateInterpretation(const SmallState& state, const std::vector<Term>& axioms)
    : definitions_(axioms) {
  for (const auto& [name, value] : state.names) names_[name.name()] = value;
  for (const auto& p : state.points) points_[{p.function, p.args}] = p.value;
}

Value SmallStateInterpretation::name(const Term& t) {
  auto it = names_.find(t.name());
  return it != names_.end() ? it->second : Value::unknown();
}

Value SmallStateInterpretation::apply(const Term& application, const std::vector<Value>& args) {
  if (definitions_.defines(application.name())) return definitions_.value(application.name(), args);
  auto it = points_.find({application.name(), args});
  return it != points_.end() ? it->second : Value::unknown();
}

}  // namespace tampc::wp
