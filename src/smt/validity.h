#pragma once
// Deciding whether a closed claim holds in every state, given axioms (for `tampc wp --check` and
// the wp tests). Z3 stays behind this interface.
//
// A claim is valid when its negation together with the axioms is unsatisfiable. When Z3 finds a
// model of the negation, the counterexample lists the values of the claim's free variables,
// holes and state variables, then of the applications of functions it mentions outside
// quantifiers (`gcd(X, Y) = 3`), so a student can see why it fails. Only the axioms that share a
// symbol with the claim (transitively) are given to Z3 for it.
#include <memory>
#include <string>
#include <vector>

#include "wp/defined.h"
#include "wp/evaluate.h"
#include "wp/formula.h"

namespace tampc::smt {

enum class Verdict { Valid, Fails, Unknown };

struct ModelValue {
  std::string term;   // printed in the language's syntax: `x`, `?p`, `gcd(X, Y)`
  std::string value;  // `3`, `true`, `Object!val!0`
};

struct ValidityResult {
  Verdict verdict = Verdict::Unknown;
  std::vector<ModelValue> counterexample;  // when Fails
  std::string reason;                      // when Unknown: Z3's reason (`timeout`, `incomplete quantifiers`)
};

class ValidityChecker {
 public:
  // Claims and axioms are read by the definedness rules of wp/defined.h (explicitDefinedness),
  // with `arithmetic` for `+`, `-`, `*`: ℤ for the proofs of `tampc wp --check`, 64 bits where
  // a claim is about what the planner executes (the simplifier's tests).
  explicit ValidityChecker(unsigned timeoutMs = 10000, wp::Arithmetic arithmetic = wp::Arithmetic::Mathematical);
  ~ValidityChecker();
  ValidityChecker(const ValidityChecker&) = delete;
  ValidityChecker& operator=(const ValidityChecker&) = delete;

  void addAxiom(const wp::Term& axiom);
  ValidityResult check(const wp::Term& claim);
  // After a check that failed: its counterexample, to evaluate the claim's parts in
  // (wp/explain.h); valid until the next check. Null after any other answer. Names and
  // functions are read by the claim's own encoding: an Int name, a function of Int arguments
  // at given numbers.
  wp::Interpretation* counterexample();
  // The axioms given to Z3 for a claim (those sharing a symbol with it).
  std::vector<wp::Term> axiomsFor(const wp::Term& claim) const;
  // Whether a ⇔ b (or a = b for terms) is valid: for tests of the rules and the simplifier.
  ValidityResult equivalent(const wp::Term& a, const wp::Term& b);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

const char* verdictName(Verdict v);  // "valid", "fails", "unknown"

}  // namespace tampc::smt
