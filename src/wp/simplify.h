#pragma once
// A sound simplifier that keeps formulas readable: the result is equivalent to the input in
// every interpretation of the free names (tests/unit/smt/wp_simplify_test.cpp checks this with
// Z3 on random formulas). It never expands anything, so the result is never larger.
//
// Rules: constant folding (Int arithmetic without overflow, comparisons of literals, `none ==
// none`); true/false absorption in ¬ ∧ ∨ ⇒ ⇔ and ite; flattening and de-duplication of ∧, ∨, +, *;
// `a ∧ ¬a` = false, `a ∨ ¬a` = true; ite with a decided condition or equal branches; `x = x`,
// `x ≤ x`, `x - x`; ¬ pushed into comparisons (¬(a < b) = a ≥ b) and double negation; quantifiers
// over a constant body (only where that is valid for an empty domain too).
#include "wp/formula.h"

namespace tampc::wp {

Term simplify(const Term& t);

}  // namespace tampc::wp
