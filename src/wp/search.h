#pragma once
// A search for small counterexamples, beside Z3 (docs/wp.md, "Small counterexamples"). Z3 seldom
// finds a model of recursive axioms (`forall n: Int. n >= 2 ==> fib(n) == fib(n - 1) + fib(n - 2)`
// has no finite one it can build), so a false obligation over them came out `unknown (timeout)`.
// Here functions defined by equations among the axioms are computed (Definitions), and small
// integer states (|x| <= 16, tried by growing magnitude), arrays (functions no axiom mentions) as
// small finite maps, are tried by evaluating the obligation (evaluate.h).
//
// Expects: a closed claim and the file's axioms. Guarantees: a state it returns makes the claim
// false by an exact evaluation, made again from scratch on the complete state; every function
// value used is forced by a defining axiom that applies there, and no other that applies and
// can be computed gives another (so no two axioms are seen to contradict each other); and the axioms that are not definitions
// (lemmas) hold on every small instance under the definitions (else the axioms contradict each
// other there and no state is returned). So the state is a counterexample in every model of the
// axioms whose functions are the defined ones. The search does not run, and returns nothing, for
// a claim over world sorts or over a function that other axioms constrain in ways it cannot
// compute.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "wp/evaluate.h"

namespace tampc::wp {

// The axioms that share a symbol with the claim, directly or through other chosen axioms (the
// rest constrain only symbols the claim never mentions, so cannot change its validity).
std::vector<Term> relevantAxioms(const std::vector<Term>& axioms, const Term& claim);

// Functions defined by equations among the axioms: `forall x1, ..., xk: Int. G ==> f(p1, ..., pn)
// == E` (G may be absent, and so may the binders), each argument pattern pi a term over the
// binders, and each binder found by inverting a pattern in which it is the only binder
// (`e + 1`, `2*e`, `n - 2`, `-k`: +, -, * by a binder-free factor, negation). A rule applies at
// arguments v1..vn when the inverted binders give back every vi and G holds; a value is computed
// where some rule applies with a value, and no rule that applies gives another (a rule that
// meets the value being computed, `pow(0, 0) == pow(0*0, 0)`, is checked against the others'
// value; one whose own value overflows or recurses too deep is not checked).
// Recursion deeper than kMaxDepth, and rule evaluations beyond kFuel nodes in all, are Unknown.
class Definitions {
 public:
  explicit Definitions(const std::vector<Term>& axioms);

  bool defines(const std::string& function) const { return rules_.count(function) > 0; }
  // Whether some rule of a function applies the function again (a definition Z3 cannot unfold
  // to a model).
  bool recursive() const;
  // The axioms that are not definitions.
  const std::vector<Term>& others() const { return others_; }
  Value value(const std::string& function, const std::vector<Value>& args);

  // Whether two rules gave different values somewhere (the axioms contradict each other).
  bool contradicted() const { return contradicted_; }

  // Deeper recursion than this is Unknown (and so is a cycle no other rule breaks).
  static constexpr int kMaxDepth = 2000;
  // The evaluator nodes all rule applications may visit together.
  static constexpr std::uint64_t kFuel = 4'000'000;

 private:
  struct Rule {
    std::string function;
    std::vector<Binder> binders;
    std::vector<Term> pattern;  // per argument: a term over the binders
    // Per binder, in order: the argument whose pattern gives it by inversion.
    std::vector<std::size_t> solvedBy;
    Term guard;                 // true when absent
    Term rhs;
  };
  static std::optional<Rule> rule(const Term& axiom);
  Value applyRule(const Rule& rule, const std::vector<Value>& args, bool& applies);

  std::map<std::string, std::vector<Rule>> rules_;
  std::vector<Term> others_;
  std::map<std::pair<std::string, std::vector<Value>>, Value> memo_;
  std::map<std::pair<std::string, std::vector<Value>>, bool> active_;
  int depth_ = 0;
  std::uint64_t fuel_ = kFuel;
  bool contradicted_ = false;
};

struct SmallState {
  std::vector<std::pair<Term, Value>> names;  // free names of the claim, in order
  // Values chosen for the arrays (functions no axiom mentions) at the points the claim reads.
  std::vector<Lookup> points;
};

struct SearchLimits {
  std::int64_t magnitude = 16;      // |x| for names; arrays take values up to this too
  std::uint64_t budget = 100'000;  // evaluator nodes over the whole search
};

// Whether the search has anything to add for this claim: its relevant axioms define a function
// recursively (otherwise Z3 finds the models itself).
bool searchHelps(const Term& claim, const std::vector<Term>& axioms);

// A small state where `claim` is false, or nothing (none exists within the limits, the budget
// ran out, or the claim is outside what the search can evaluate).
std::optional<SmallState> searchSmallCounterexample(const Term& claim, const std::vector<Term>& axioms,
                                                    SearchLimits limits = {});

// The interpretation a small state gives: its names and array points, the defined functions.
class SmallStateInterpretation : public Interpretation {
 public:
  SmallStateInterpretation(const SmallState& state, const std::vector<Term>& axioms);
  Value name(const Term& t) override;
  Value apply(const Term& application, const std::vector<Value>& args) override;
  bool contradicted() const { return definitions_.contradicted(); }

 private:
  std::map<std::string, Value> names_;
  std::map<std::pair<std::string, std::vector<Value>>, Value> points_;
  Definitions definitions_;
};

}  // namespace tampc::wp
