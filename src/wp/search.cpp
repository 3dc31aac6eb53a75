#include "wp/search.h"

#include "wp/arith.h"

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

namespace {

// How often the binders occur in t, and the last one met.
int binderUses(const Term& t, const std::vector<Binder>& binders, std::string& which) {
  int uses = 0;
  walk(t, [&](const Term& s) {
    if (s.kind() == Kind::Var)
      for (const auto& b : binders)
        if (b.name == s.name()) {
          ++uses;
          which = b.name;
        }
    return true;
  });
  return uses;
}

// Whether the one occurrence of x in t can be solved for: a path of +, -, * and negation to it
// (the other operands are free of binders, so they evaluate).
bool invertible(const Term& t, const std::string& x) {
  switch (t.kind()) {
    case Kind::Var: return t.name() == x;
    case Kind::Add: case Kind::Sub: case Kind::Mul: case Kind::Neg:
      return std::any_of(t.args().begin(), t.args().end(), [&](const Term& a) { return occursFree(x, a) && invertible(a, x); });
    default: return false;
  }
}

}  // namespace

std::optional<Definitions::Rule> Definitions::rule(const Term& axiom) {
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
  if (!equation || !isIntOrBool(equation->first.sort())) return std::nullopt;
  for (const auto& b : rule.binders)
    if (b.sort.base != BaseSort::Int) return std::nullopt;
  const Term& lhs = equation->first;
  rule.function = lhs.name();
  rule.pattern = lhs.args();
  // Every binder must be fixed by the arguments (else the rule is a statement about all of its
  // values, a lemma): by one in which it is the only binder, once, on an invertible path.
  for (const auto& b : rule.binders) {
    std::optional<std::size_t> by;
    for (std::size_t i = 0; i < rule.pattern.size() && !by; ++i) {
      std::string which;
      if (binderUses(rule.pattern[i], rule.binders, which) == 1 && which == b.name && invertible(rule.pattern[i], b.name))
        by = i;
    }
    if (!by) return std::nullopt;
    rule.solvedBy.push_back(*by);
  }
  rule.rhs = equation->second;
  return rule;
}

Definitions::Definitions(const std::vector<Term>& axioms) {
  for (const auto& axiom : axioms) {
    if (auto r = rule(axiom)) rules_[r->function].push_back(std::move(*r));
    else others_.push_back(axiom);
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

namespace {

// The value of x that makes t (x's one occurrence on an invertible path) equal v, or nothing
// when none does (`2*e` at 3) or an operand has no value.
std::optional<std::int64_t> invert(const Term& t, const std::string& x, std::int64_t v, Evaluator& ev) {
  if (t.kind() == Kind::Var) return v;
  std::size_t at = 0;
  while (!occursFree(x, t.arg(at))) ++at;
  auto operand = [&](std::size_t i) -> std::optional<std::int64_t> {
    Value o = ev.eval(t.arg(i));
    if (o.kind != Value::Kind::Int) return std::nullopt;
    return o.number;
  };
  std::optional<std::int64_t> target;
  switch (t.kind()) {
    case Kind::Neg: target = checkedNeg(v); break;
    case Kind::Sub: {
      auto o = operand(1 - at);
      if (o) target = at == 0 ? checkedArith(Kind::Add, v, *o) : checkedArith(Kind::Sub, *o, v);
      break;
    }
    default: {  // + and *: the others folded, then v less (or over) them
      std::optional<std::int64_t> others = t.kind() == Kind::Add ? 0 : 1;
      for (std::size_t i = 0; i < t.arity() && others; ++i) {
        if (i == at) continue;
        auto o = operand(i);
        others = o ? checkedArith(t.kind(), *others, *o) : std::nullopt;
      }
      if (!others) return std::nullopt;
      if (t.kind() == Kind::Add) target = checkedArith(Kind::Sub, v, *others);
      else if (*others != 0 && v % *others == 0) target = v / *others;
    }
  }
  if (!target) return std::nullopt;
  return invert(t.arg(at), x, *target, ev);
}

}  // namespace

Value Definitions::applyRule(const Rule& rule, const std::vector<Value>& args, bool& applies) {
  applies = false;
  std::map<std::string, Value> bound;
  RuleScope scope(*this, bound);
  std::uint64_t before = fuel_;
  Evaluator ev(scope, fuel_);
  auto spend = [&] { fuel_ -= std::min(fuel_, before - ev.remaining()); };
  for (std::size_t k = 0; k < rule.binders.size(); ++k) {
    const Value& v = args[rule.solvedBy[k]];
    auto x = v.kind == Value::Kind::Int ? invert(rule.pattern[rule.solvedBy[k]], rule.binders[k].name, v.number, ev) : std::nullopt;
    if (!x) return spend(), Value::unknown();
    bound[rule.binders[k].name] = Value::ofInt(*x);
  }
  // The patterns again, with every binder known: each must give its argument back.
  for (std::size_t i = 0; i < rule.pattern.size(); ++i)
    if (!(ev.eval(rule.pattern[i]) == args[i])) return spend(), Value::unknown();
  Value guard = ev.eval(rule.guard);
  if (guard.isFalse()) return spend(), Value::unknown();
  applies = true;  // or may apply: an unknown guard leaves the value unknown
  Value out = guard.known() ? ev.eval(rule.rhs) : Value::unknown();
  spend();
  return out;
}

Value Definitions::value(const std::string& function, const std::vector<Value>& args) {
  auto key = std::make_pair(function, args);
  if (auto it = memo_.find(key); it != memo_.end()) return it->second;
  // A cycle, too deep, or out of fuel.
  if (active_.count(key) > 0 || depth_ >= kMaxDepth || fuel_ == 0) return Value::unknown();
  auto rules = rules_.find(function);
  if (rules == rules_.end()) return Value::unknown();
  active_[key] = true;
  ++depth_;
  std::optional<Value> result;
  bool ok = true;
  // Applied, but without a value: through a cycle back to this point (checked again below with
  // the value the others give it), or a chain that ends in overflow or too deep (`pow(b, 0) ==
  // pow(b*b, 0)`, again and again), which is left unchecked: the value the others give is forced
  // by them, and no rule is seen to disagree with it.
  std::vector<const Rule*> open;
  for (const auto& rule : rules->second) {
    bool applies = false;
    Value v = applyRule(rule, args, applies);
    if (!applies) continue;
    if (!v.known()) {
      open.push_back(&rule);
      continue;
    }
    if (result && !(*result == v)) contradicted_ = true, ok = false;
    result = v;
  }
  ok = ok && result.has_value();
  // The rules that met this point again are checked with the value the others gave it.
  if (ok && !open.empty()) {
    memo_[key] = *result;
    for (const Rule* rule : open) {
      bool applies = false;
      Value v = applyRule(*rule, args, applies);
      if (!applies) continue;
      if (v.known() && !(v == *result)) contradicted_ = true, ok = false;
    }
  }
  --depth_;
  active_.erase(key);
  // Unknown because of depth is not memoised: a shallower start may still compute it.
  if (ok) memo_[key] = *result;
  else memo_.erase(key);
  return ok ? *result : Value::unknown();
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
  // Axioms that gave two values at a point on the way have no model there: no state is reported.
  SmallStateInterpretation check(found, relevant);
  if (!Evaluator(check).eval(claim).isFalse() || check.contradicted() || defs.contradicted()) return std::nullopt;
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
