// The Z3 half of ValidityChecker (validity.h): the claim's negation with its axioms, and the
// model's values when Z3 finds one.
#include <z3++.h>

#include <limits>
#include <optional>

#include "smt/z3/formula_to_z3.h"
#include "smt/z3/module.h"
#include "smt/z3/watchdog.h"

namespace tampc::smt {

namespace {

std::string valueText(const z3::expr& v) {
  int64_t n = 0;
  if (v.is_numeral_i64(n)) return std::to_string(n);
  if (v.is_true()) return "true";
  if (v.is_false()) return "false";
  return v.to_string();
}

class Z3Validity final : public Z3ValidityChecker {
 public:
  explicit Z3Validity(unsigned timeoutMs) : timeoutMs_(timeoutMs), toZ3_(ctx_) {}

  // A fresh solver per claim (the axioms are asserted again anyway): popping a scope after a
  // large check took Z3 longer than the check (35 s after 1000 passive assignments).
  Z3Answer check(const std::vector<wp::Term>& axioms, const wp::Term& claim,
                 const std::vector<wp::Term>& shown) override {
    Z3Answer answer;
    model_.reset();
    z3::solver solver(ctx_);
    z3::params p(ctx_);
    p.set("timeout", timeoutMs_);
    solver.set(p);
    // In a scope, as before, so that Z3 uses its incremental core: quantified claims (the
    // simplifier's test) were undecided twice as often without it. The scope is never popped.
    solver.push();
    for (const auto& axiom : axioms) solver.add(toZ3_.translate(axiom));
    solver.add(!toZ3_.translate(claim));
    z3::check_result verdict;
    {
      Watchdog watchdog(ctx_, timeoutMs_);
      verdict = solver.check();
    }
    switch (verdict) {
      case z3::unsat: answer.verdict = Verdict::Valid; break;
      case z3::sat: {
        answer.verdict = Verdict::Fails;
        z3::model model = solver.get_model();
        for (const auto& t : shown) answer.values.push_back(valueText(model.eval(toZ3_.translate(t), true)));
        model_.emplace(model);
        break;
      }
      case z3::unknown:
        answer.verdict = Verdict::Unknown;
        answer.reason = solver.reason_unknown();
        // Z3 says `canceled` when its timer stops a query midway and `timeout` when it expires
        // between steps; for the user both are the timeout they set.
        // The watchdog's interrupt says `interrupted`.
        if (answer.reason == "canceled" || answer.reason == "interrupted") answer.reason = "timeout";
        // `(incomplete quantifiers)`: the verdict line puts its own parentheses round it.
        if (answer.reason.size() > 2 && answer.reason.front() == '(' && answer.reason.back() == ')')
          answer.reason = answer.reason.substr(1, answer.reason.size() - 2);
        break;
    }
    return answer;
  }

  std::string evaluate(const wp::Term& t) override {
    if (!model_) return "";
    return valueText(model_->eval(toZ3_.translate(t), true));
  }

 private:
  unsigned timeoutMs_;
  z3::context ctx_;
  FormulaToZ3 toZ3_;
  std::optional<z3::model> model_;  // of the last claim that failed
};

}  // namespace

std::unique_ptr<Z3ValidityChecker> makeZ3ValidityChecker(unsigned timeoutMs) {
  return std::make_unique<Z3Validity>(timeoutMs);
}

}  // namespace tampc::smt
