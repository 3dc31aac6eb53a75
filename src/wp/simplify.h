#pragma once
// A sound simplifier that keeps formulas readable: the result is equivalent to the input in
// every world and state under the language's meaning of undefined values (wp/defined.h,
// docs/language.md "Undefined values"): tests/unit/smt/wp_simplify_test.cpp checks this with Z3
// on random formulas, tests/unit/runtime/test_goal.cpp by grounding on random partial worlds. It
// never expands anything, so the result is never larger.
//
// Rules: constant folding (Int arithmetic without overflow, comparisons of literals, `none ==
// none`); true/false absorption in ¬ ∧ ∨ ⇒ ⇔ and ite; flattening and de-duplication of ∧, ∨;
// the overflow-preserving rewrites of + and * (simplifyArith); `a ∧ ¬a` = false, `a ∨ ¬a` = true;
// ite with a decided condition or equal branches; double negation; quantifiers over a constant
// body (only where that is valid for an empty domain too). The rules that are wrong on ⊥ apply
// only where wp::provablyDefined says every side has a value: `x = x`, `x ≤ x` and `x - x`, ¬
// pushed into a comparison (¬(a < b) = a ≥ b), and `a < b ∨ a ≥ b` = true.
#include <vector>

#include "wp/formula.h"
#include "wp/simplify_rules.h"

namespace tampc::wp {

Term simplify(const Term& t);
// The same, and each rewrite it makes, in order, appended to `trace` (null: none kept), for
// `--steps` (simplify_rules.h names the rules).
Term simplify(const Term& t, std::vector<SimplifyRewrite>* trace);

}  // namespace tampc::wp
