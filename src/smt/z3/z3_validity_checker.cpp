// The Z3 half of ValidityChecker (validity.h): the claim's negation with its axioms, and the
// model's values when Z3 finds one.
#include <z3++.h>

#include "smt/z3/formula_to_z3.h"
#include "smt/z3/module.h"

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
  explicit Z3Validity(unsigned timeoutMs) : solver_(ctx_), toZ3_(ctx_) {
    z3::params p(ctx_);
    p.set("timeout", timeoutMs);
    solver_.set(p);
  }

  Z3Answer check(const std::vector<wp::Term>& axioms, const wp::Term& claim,
                 const std::vector<wp::Term>& shown) override {
    Z3Answer answer;
    solver_.push();
    for (const auto& axiom : axioms) solver_.add(toZ3_.translate(axiom));
    solver_.add(!toZ3_.translate(claim));
    switch (solver_.check()) {
      case z3::unsat: answer.verdict = Verdict::Valid; break;
      case z3::sat: {
        answer.verdict = Verdict::Fails;
        z3::model model = solver_.get_model();
        for (const auto& t : shown) answer.values.push_back(valueText(model.eval(toZ3_.translate(t), true)));
        break;
      }
      case z3::unknown:
        answer.verdict = Verdict::Unknown;
        answer.reason = solver_.reason_unknown();
        // Z3 says `canceled` when its timer stops a query midway and `timeout` when it expires
        // between steps; for the user both are the timeout they set.
        if (answer.reason == "canceled") answer.reason = "timeout";
        break;
    }
    solver_.pop();
    return answer;
  }

 private:
  z3::context ctx_;
  z3::solver solver_;
  FormulaToZ3 toZ3_;
};

}  // namespace

std::unique_ptr<Z3ValidityChecker> makeZ3ValidityChecker(unsigned timeoutMs) {
  return std::make_unique<Z3Validity>(timeoutMs);
}

}  // namespace tampc::smt
