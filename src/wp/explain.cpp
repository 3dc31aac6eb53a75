#include "wp/explain.h"

#include <algorithm>
#include <optional>

namespace tampc::wp {

namespace {

// The array points a counterexample shows at most (a quantifier can read many).
constexpr std::size_t kMaxPoints = 12;

std::string pointText(const std::string& function, const std::vector<Value>& args) {
  std::string out = function + "(";
  for (std::size_t i = 0; i < args.size(); ++i) out += (i > 0 ? ", " : "") + args[i].text();
  return out + ")";
}

// The program's names the obligation is about, in order of first occurrence: free variables and
// state variables of its hypothesis, statements and goal; not the ghost that keeps a bound.
std::vector<Term> programNames(const Obligation& o) {
  std::vector<Term> out;
  auto from = [&](const Term& t) {
    auto add = [&](const Term& n) {
      bool seen = std::any_of(out.begin(), out.end(), [&](const Term& e) { return e.name() == n.name(); });
      if (!seen && n.name() != o.parts.ghost) out.push_back(n);
    };
    for (const auto& v : freeVars(t)) add(var(v.name, v.sort));
    walk(t, [&](const Term& s) {
      if (s.kind() == Kind::App && s.arity() == 0) add(s);
      return true;
    });
  };
  if (o.parts.goal.isNull()) {
    from(o.formula);
    return out;
  }
  from(o.parts.hypothesis);
  gcl::forEachTerm(o.parts.body, from);
  from(o.parts.goal);
  return out;
}

bool reads(const Term& t, const Term& name) {
  if (t.isNull()) return false;
  if (name.kind() == Kind::Var) return occursFree(name.name(), t);
  bool found = false;
  walk(t, [&](const Term& s) {
    if (s.kind() == Kind::App && s.arity() == 0 && s.name() == name.name()) found = true;
    return !found;
  });
  return found;
}

Format wordsFormat(Format f) { return f == Format::Latex ? Format::Text : f; }

class Explainer {
 public:
  Explainer(const Obligation& o, Interpretation& model, Format format, const std::function<std::string(Span)>& place)
      : o_(o), model_(model), format_(wordsFormat(format)), place_(place), names_(programNames(o)) {}

  Explanation explain() {
    // Before the statements, only what the claim reads: a name they assign first has no
    // meaning there (the model gives it some value).
    Evaluator before(model_);
    for (const auto& n : names_) {
      if (!reads(o_.formula, n) && !reads(o_.parts.hypothesis, n)) continue;
      Value v = before.eval(n);
      if (v.known()) e_.before.emplace_back(print(n, format_), v.text());
    }
    // The arrays as the claim reads them, inside its quantifiers too.
    Evaluator whole(model_);
    whole.eval(o_.formula);
    std::size_t shown = 0;
    for (const auto& l : whole.lookups())
      if (shown++ < kMaxPoints) e_.before.emplace_back(pointText(l.function, l.args), l.value.text());
    e_.beforeLabel = o_.loop != 0 ? "before the body" : "before the statements";
    e_.afterLabel = o_.loop != 0 ? "after the body" : "after the statements";
    if (!o_.parts.goal.isNull() && fromRuns()) return e_;
    e_.after.clear();
    fromConsequent();
    return e_;
  }

 private:
  std::string sentence(const std::vector<Term>& parts, std::size_t k, const std::string& what, Span span,
                       const std::string& when) const {
    std::string head = parts.size() > 1 ? "conjunct " + std::to_string(k + 1) + " of " + what : what;
    std::string where = place_(span);
    if (!where.empty()) head += " (" + where + ")";
    return head + ", `" + print(parts[k], format_) + "`, is false" + when;
  }

  // The first run of the statements that ends where the claim breaks names the place.
  bool fromRuns() {
    // In `decrease` (a ghost keeps the bound) a nested loop stands for its framed form: the
    // run goes on from the states it may exit in, to the bound after the body.
    std::vector<RunEnd> ends = run(o_.parts.body, model_, !o_.parts.ghost.empty());
    bool hasBody = !o_.parts.body.empty();
    for (auto& end : ends) {
      std::string where = place_(end.span);
      std::string at = where.empty() ? "" : " (" + where + ")";
      switch (end.kind) {
        case RunEnd::Kind::Unknown: continue;
        case RunEnd::Kind::Abort: e_.failing = "the statements reach `abort`" + at; return true;
        case RunEnd::Kind::NoGuard:
          e_.failing = "no guard of the `if`" + at + " holds: `" + print(end.condition, format_) + "` is false";
          return true;
        case RunEnd::Kind::AssertFails:
          e_.failing = "the assertion" + at + ", `" + print(end.condition, format_) + "`, is false";
          return true;
        case RunEnd::Kind::Normal:
        case RunEnd::Kind::AtLoop: break;
      }
      bool atLoop = end.kind == RunEnd::Kind::AtLoop;
      const Term& goal = atLoop ? end.loop->invariant : o_.parts.goal;
      std::string what = atLoop ? "the invariant of loop " + std::to_string(end.loop->index) : o_.parts.what;
      Span span = atLoop ? end.loop->invariantSpan : o_.parts.goalSpan;
      std::string label = atLoop ? "when loop " + std::to_string(end.loop->index) + " starts" : e_.afterLabel;
      std::vector<Term> parts = conjuncts(goal);
      Evaluator after(end.state);
      for (std::size_t k = 0; k < parts.size(); ++k) {
        if (!after.eval(parts[k]).isFalse()) continue;
        if (!atLoop && !o_.parts.ghost.empty() && !o_.parts.bound.isNull()) {
          Evaluator was(model_);
          e_.failing = "the bound `" + print(o_.parts.bound, format_) + "` does not decrease: it is " +
                       was.eval(o_.parts.bound).text() + " before the body and " + after.eval(o_.parts.bound).text() +
                       " after it";
        } else if (!atLoop && !o_.parts.bound.isNull()) {
          e_.failing = "the bound `" + print(o_.parts.bound, format_) + "` is " + after.eval(o_.parts.bound).text() +
                       " while the loop runs: it must be at least 0";
        } else {
          e_.failing = sentence(parts, k, what, span, hasBody ? " " + label : "");
        }
        if (hasBody) afterState(end, label);
        return true;
      }
    }
    return false;
  }

  void afterState(RunEnd& end, const std::string& label) {
    e_.afterLabel = label;
    Evaluator after(end.state);
    for (const auto& n : names_) {
      Value v = after.eval(n);
      if (v.known()) e_.after.emplace_back(print(n, format_), v.text());
    }
    for (const auto& [key, value] : end.state.points()) e_.after.emplace_back(pointText(key.first, key.second), value.text());
  }

  // Without the obligation's parts, or where no run says more: the conjuncts of the claim's
  // consequent, in the state itself.
  void fromConsequent() {
    Term goal = o_.formula;
    while (goal.kind() == Kind::Implies) goal = goal.arg(1);
    std::vector<Term> parts = conjuncts(goal);
    Evaluator ev(model_);
    for (std::size_t k = 0; k < parts.size(); ++k) {
      if (!ev.eval(parts[k]).isFalse()) continue;
      e_.failing = sentence(parts, k, "the goal", Span{}, "");
      return;
    }
  }

  const Obligation& o_;
  Interpretation& model_;
  Format format_;
  const std::function<std::string(Span)>& place_;
  std::vector<Term> names_;
  Explanation e_;
};

}  // namespace

std::vector<Term> conjuncts(const Term& formula) {
  std::vector<Term> out;
  std::vector<Term> stack{formula};
  while (!stack.empty()) {
    Term t = stack.back();
    stack.pop_back();
    if (t.kind() == Kind::And && t.arity() > 0) {
      for (auto it = t.args().rbegin(); it != t.args().rend(); ++it) stack.push_back(*it);
      continue;
    }
    out.push_back(t);
  }
  return out;
}

Explanation explain(const Obligation& obligation, Interpretation& counterexample, Format format,
                    const std::function<std::string(Span)>& place) {
  return Explainer(obligation, counterexample, format, place).explain();
}

namespace {

bool hasQuantifier(const Term& t) {
  bool found = false;
  walk(t, [&](const Term& s) {
    if (s.kind() == Kind::Forall || s.kind() == Kind::Exists) found = true;
    return !found;
  });
  return found;
}

// A product of two terms that are not literals: nonlinear arithmetic, which Z3 decides only
// by incomplete means.
std::optional<Term> product(const Term& t) {
  std::optional<Term> found;
  walk(t, [&](const Term& s) {
    if (found) return false;
    if (s.kind() == Kind::Mul) {
      auto n = std::count_if(s.args().begin(), s.args().end(), [](const Term& a) { return a.kind() != Kind::IntConst; });
      if (n >= 2) found = s;
    }
    return true;
  });
  return found;
}

std::string functionsOf(const std::vector<Term>& axioms) {
  std::vector<std::string> names;
  for (const auto& a : axioms)
    for (const auto& u : symbols(a))
      if (!u.argSorts.empty() && std::find(names.begin(), names.end(), u.name) == names.end()) names.push_back(u.name);
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i)
    out += (i == 0 ? "" : i + 1 == names.size() ? " and " : ", ") + ("`" + names[i] + "`");
  return out;
}

}  // namespace

std::vector<std::string> unknownAdvice(const std::string& reason, const Term& claim, const std::vector<Term>& axioms,
                                       bool searched, unsigned timeoutSeconds) {
  std::vector<std::string> why;
  if (reason == "timeout") why.push_back("Z3 did not decide it within " + std::to_string(timeoutSeconds) + " s");
  else if (reason.find("quantifiers") != std::string::npos) why.push_back("Z3 gave up on the quantifiers");
  else if (!reason.empty()) why.push_back("Z3 says `" + reason + "`");
  std::vector<Term> quantified;
  for (const auto& a : axioms)
    if (hasQuantifier(a)) quantified.push_back(a);
  if (!quantified.empty()) why.push_back("the axioms about " + functionsOf(quantified) + " are quantified, and Z3 does no induction");
  else if (hasQuantifier(claim)) why.push_back("the obligation has quantifiers");
  std::optional<Term> nonlinear = product(claim);
  for (const auto& a : axioms)
    if (!nonlinear) nonlinear = product(a);
  if (nonlinear) why.push_back("it multiplies unknowns (`" + print(*nonlinear) + "`), which no procedure decides in general");
  if (searched) why.push_back("no small state (|x| <= 16) falsifies it");
  std::vector<std::string> out;
  if (!why.empty()) {
    std::string line = "why: " + why.front();
    for (std::size_t i = 1; i < why.size(); ++i) line += "; " + why[i];
    out.push_back(line);
  }
  std::vector<std::string> cures;
  if (!quantified.empty() || hasQuantifier(claim))
    cures.push_back("the fact the proof needs as a lemma (`axiom forall n: Int. ...`)");
  if (nonlinear) cures.push_back("a lemma about the product, or an invariant that names it");
  cures.push_back("a stronger invariant or a smaller bound");
  if (reason == "timeout") cures.push_back("a longer `--timeout`");
  std::string line = "try: " + cures.front();
  for (std::size_t i = 1; i < cures.size(); ++i) line += "; " + cures[i];
  out.push_back(line);
  return out;
}

}  // namespace tampc::wp
