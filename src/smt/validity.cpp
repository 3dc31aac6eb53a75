#include "smt/validity.h"

#include <algorithm>
#include <set>

#include "smt/z3_backend.h"
#include "wp/print.h"
#include "wp/search.h"

namespace tampc::smt {

namespace {

// The terms a counterexample shows: free names first, then applications outside quantifiers.
std::vector<wp::Term> shownTerms(const wp::Term& claim) {
  std::vector<wp::Term> names;
  std::vector<wp::Term> applications;
  auto addUnique = [](std::vector<wp::Term>& to, const wp::Term& t) {
    for (const auto& existing : to)
      if (existing == t) return;
    to.push_back(t);
  };
  for (const auto& v : wp::freeVars(claim)) addUnique(names, wp::var(v.name, v.sort));
  for (const auto& h : wp::holes(claim)) addUnique(names, wp::hole(h.name, h.sort));
  wp::walk(claim, [&](const wp::Term& t) {
    if (wp::isBinding(t.kind())) return false;  // a range quantifier's Lambda binds its i too
    // A sum's value in the state, beside the applications (wp/range.h).
    if (t.kind() == wp::Kind::App || wp::isRangeQuantifier(t.kind())) addUnique(t.arity() == 0 ? names : applications, t);
    return true;
  });
  names.insert(names.end(), applications.begin(), applications.end());
  return names;
}

}  // namespace

struct ValidityChecker::Impl {
  // clang 14 lacks C++20's Impl(timeoutMs) aggregate init
  Impl(unsigned timeout, wp::Arithmetic a) : timeoutMs(timeout), arithmetic(a) {}
  unsigned timeoutMs;
  wp::Arithmetic arithmetic;
  std::vector<wp::Term> axioms;
  // Made for the first claim, so that a file without obligations never loads Z3.
  std::unique_ptr<Z3ValidityChecker> z3;
  // The last failed claim's model, read through Z3.
  class Model : public wp::Interpretation {
   public:
    explicit Model(Z3ValidityChecker& z3) : z3_(z3) {}
    wp::Value name(const wp::Term& t) override { return read(t); }
    wp::Value apply(const wp::Term& application, const std::vector<wp::Value>& args) override {
      std::vector<wp::Term> at;
      for (const auto& v : args) {
        if (v.kind == wp::Value::Kind::Int) at.push_back(wp::intConst(v.number));
        else if (v.kind == wp::Value::Kind::Bool) at.push_back(wp::boolConst(v.number != 0));
        else return wp::Value::unknown();  // a world value has no term to name it by
      }
      return read(wp::withArgs(application, std::move(at)));
    }

   private:
    wp::Value read(const wp::Term& t) {
      if (t.sort().base != wp::BaseSort::Int && t.sort().base != wp::BaseSort::Bool) return wp::Value::unknown();
      std::string text = z3_.evaluate(t);
      wp::Value v = wp::Value::parse(text);
      return v.kind == wp::Value::Kind::Other ? wp::Value::unknown() : v;
    }
    Z3ValidityChecker& z3_;
  };
  std::unique_ptr<Model> model;
};

ValidityChecker::ValidityChecker(unsigned timeoutMs, wp::Arithmetic arithmetic)
    : impl_(std::make_unique<Impl>(timeoutMs, arithmetic)) {}
ValidityChecker::~ValidityChecker() = default;

void ValidityChecker::addAxiom(const wp::Term& axiom) { impl_->axioms.push_back(axiom); }

ValidityResult ValidityChecker::check(const wp::Term& claim) {
  if (!impl_->z3) impl_->z3 = z3Backend().makeValidityChecker(impl_->timeoutMs);
  std::vector<wp::Term> shown = shownTerms(claim);
  // Z3 reads every function as total and Int as ℤ: the definedness rules become part of the
  // formula (the smt2 script of `tampc wp` does the same), and the counterexample shows the
  // claim's own terms.
  std::vector<wp::Term> axioms;
  for (const auto& a : wp::relevantAxioms(impl_->axioms, claim)) axioms.push_back(wp::explicitDefinedness(a, impl_->arithmetic));
  wp::Term encoded = wp::explicitDefinedness(claim, impl_->arithmetic);
  wp::Term facts = wp::freeNameFacts(claim, impl_->arithmetic);
  if (!facts.isTrue()) encoded = wp::implies(facts, encoded);
  // Of each shown term the model is also asked whether it has a value and whether it is `none`,
  // so that the counterexample says so instead of naming Z3's element of the sort.
  std::vector<wp::Term> asked = shown;
  for (const auto& t : shown) {
    asked.push_back(wp::definedness(t, impl_->arithmetic));
    bool world = t.sort().base != wp::BaseSort::Int && t.sort().base != wp::BaseSort::Bool;
    asked.push_back(world ? wp::eq(t, wp::noneConst(wp::Sort{t.sort().base, true})) : wp::falseTerm());
  }
  Z3Answer answer = impl_->z3->check(axioms, encoded, asked);
  impl_->model.reset();
  if (answer.verdict == Verdict::Fails) impl_->model = std::make_unique<Impl::Model>(*impl_->z3);
  ValidityResult result;
  result.verdict = answer.verdict;
  result.reason = std::move(answer.reason);
  const std::size_t n = shown.size();
  for (std::size_t i = 0; i < n && i < answer.values.size(); ++i) {
    std::string value = std::move(answer.values[i]);
    if (answer.values.size() == 3 * n) {
      if (answer.values[n + 2 * i] == "false") value = "undefined";
      else if (answer.values[n + 2 * i + 1] == "true") value = "none";
    }
    // `(sum j: Int | 0 <= j < k . a(j)) = 3`: the body would run on into ` = 3`.
    std::string term = wp::print(shown[i]);
    if (wp::isRangeQuantifier(shown[i].kind())) term = "(" + term + ")";
    result.counterexample.push_back({std::move(term), std::move(value)});
  }
  return result;
}

wp::Interpretation* ValidityChecker::counterexample() { return impl_->model.get(); }

std::vector<wp::Term> ValidityChecker::axiomsFor(const wp::Term& claim) const {
  return wp::relevantAxioms(impl_->axioms, claim);
}

ValidityResult ValidityChecker::equivalent(const wp::Term& a, const wp::Term& b) {
  return check(a.isBool() ? wp::iff(a, b) : wp::eq(a, b));
}

const char* verdictName(Verdict v) {
  switch (v) {
    case Verdict::Valid: return "valid";
    case Verdict::Fails: return "fails";
    default: return "unknown";
  }
}

}  // namespace tampc::smt
