#pragma once
// A failed obligation in a student's terms (docs/wp.md, "Reading a counterexample"): which
// conjunct of its goal is false in the counterexample, and the state before and after the
// statements it is about, with the array values the formula reads there.
//
// Expects: an obligation of obligations.h (its Parts), and the counterexample as an
// Interpretation (Z3's model through smt/validity.h, or a small state of search.h). The
// statements are run in it (evaluate.h: a loop stands for its invariant, a demonic `if` runs
// every branch whose guard holds), and the first run that ends where wp says the claim breaks
// names the place: a conjunct of the goal false in the state after, an `if` with no guard that
// holds, an `abort`, a false assertion. Guarantees: what it says was evaluated in that state;
// what it cannot evaluate it leaves out (the explanation is then shorter, never wrong).
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "wp/evaluate.h"
#include "wp/print.h"
#include "wp/wp.h"

namespace tampc::wp {

// The conjuncts of a formula (`a && (b && c)` is a, b, c); a formula that is no conjunction is
// its own one conjunct.
std::vector<Term> conjuncts(const Term& formula);

struct Explanation {
  std::string failing;  // "conjunct 2 of the invariant (line 12), `i > 0`, is false after the body"
  std::vector<std::pair<std::string, std::string>> before;  // program variables, then array points
  std::vector<std::pair<std::string, std::string>> after;   // empty when the statements do not end
  std::string beforeLabel;  // "before the body", "before the statements"
  std::string afterLabel;   // "after the body", "when loop 1 starts", ...
};

// `place(span)` writes a source position ("line 12", or empty for an invalid span).
Explanation explain(const Obligation& obligation, Interpretation& counterexample, Format format,
                    const std::function<std::string(Span)>& place);

// Why a claim may be undecided, from Z3's reason and the claim's shape (quantified axioms, a
// recursive definition the small-state search did not refute, products of unknowns), and the
// usual cures, one line each (`why: ...`, `try: ...`).
std::vector<std::string> unknownAdvice(const std::string& reason, const Term& claim, const std::vector<Term>& axioms,
                                       bool searched, unsigned timeoutSeconds);

}  // namespace tampc::wp
