#pragma once
// The simplifier's rules by name, for `--steps` (docs/wp.md): simplify.h records each rewrite it
// makes (the node before and after, and the rules applied there), and simplificationRows turns
// them into whole formulas, one row per rewrite, so a student follows the tidying line by line.
//
// Expects: the rewrites of one simplify() call, in the order made (bottom-up). Guarantees: each
// row is the previous one with the rewritten node replaced everywhere it occurs (the simplifier
// treats equal subterms alike); the last row is the simplifier's result (a row that would repeat
// the previous one is left out; should the replacing ever miss, a last row with the result is
// added under the generic name).
#include <string>
#include <vector>

#include "wp/formula.h"
#include "wp/print.h"

namespace tampc::wp {

enum class SimplifyRule {
  NotConstant,        // !true -> false
  DoubleNegation,     // !!P -> P
  NegatedComparison,  // !(a < b) -> a >= b
  AndTrue,            // true && P -> P
  AndFalse,           // false && P -> false
  OrFalse,            // false || P -> P
  OrTrue,             // true || P -> true
  Associativity,      // P && (Q && R) -> P && Q && R
  Idempotence,        // P && P -> P
  Contradiction,      // P && !P -> false
  ExcludedMiddle,     // P || !P -> true
  Context,            // P && Q[P] -> P && Q[true]; P ==> Q[P] -> P ==> Q[true]
  ImpliesTrueLeft,    // true ==> P -> P
  ImpliesFalseLeft,   // false ==> P -> true
  ImpliesTrueRight,   // P ==> true -> true
  ImpliesSelf,        // P ==> P -> true
  ImpliesFalseRight,  // P ==> false -> !P
  IffSelf,            // P <=> P -> true
  IffNegation,        // P <=> !P -> false
  IffTrue,            // true <=> P -> P
  IffFalse,           // false <=> P -> !P
  IteTrue,            // ite(true, a, b) -> a
  IteFalse,           // ite(false, a, b) -> b
  IteSame,            // ite(c, a, a) -> a
  IteBool,            // ite(c, P, false) -> c && P, ...
  CompareLiterals,    // 1 < 2 -> true
  Irreflexive,        // x < x -> false
  Reflexive,          // x == x -> true
  EqTrue,             // P == true -> P
  FoldArithmetic,     // 2 + 3 -> 5
  AddZero,            // x + 0 -> x
  MulOne,             // x*1 -> x
  MulZero,            // x*0 -> 0
  LiteralOrder,       // 1 + x -> x + 1, y*2 -> 2*y
  SubSelf,            // x - x -> 0
  SubZero,            // x - 0 -> x
  DivOne,             // x div 1 -> x
  ForallTrue,         // (forall x. true) -> true
  ExistsFalse,        // (exists x. false) -> false
  EmptyRange,         // (sum i | a <= i < a . e) -> 0
  OnePoint,           // (sum i | a <= i < a + 1 . e) -> e[i := a]
};

// The rule as `--steps` writes it in the hint: "true && P -> P", "true ∧ P → P", LaTeX.
std::string simplifyRuleText(SimplifyRule rule, Format format);

// One rewrite of the simplifier: the node as it was (its arguments already simplified), what
// it became, the rules applied there (empty: none named).
struct SimplifyRewrite {
  std::vector<SimplifyRule> rules;
  Term before;
  Term after;
};

struct SimplifyRow {
  std::vector<SimplifyRule> rules;  // empty: "simplification" as a whole
  Term formula;
};

// The whole formula after each rewrite, from `raw` (what simplify() was given) to `result`.
std::vector<SimplifyRow> simplificationRows(const Term& raw, const Term& result,
                                            const std::vector<SimplifyRewrite>& rewrites);

}  // namespace tampc::wp
