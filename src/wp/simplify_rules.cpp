#include "wp/simplify_rules.h"

#include <unordered_map>

namespace tampc::wp {

namespace {

struct Spelled {
  const char* text;
  const char* unicode;
  const char* latex;
};

Spelled spelled(SimplifyRule rule) {
  switch (rule) {
    case SimplifyRule::NotConstant: return {"!true -> false", "¬true → false", "\\lnot \\mathrm{true} \\to \\mathrm{false}"};
    case SimplifyRule::DoubleNegation: return {"!!P -> P", "¬¬P → P", "\\lnot\\lnot P \\to P"};
    case SimplifyRule::NegatedComparison: return {"!(a < b) -> a >= b", "¬(a < b) → a ≥ b", "\\lnot(a < b) \\to a \\ge b"};
    case SimplifyRule::AndTrue: return {"true && P -> P", "true ∧ P → P", "\\mathrm{true} \\land P \\to P"};
    case SimplifyRule::AndFalse: return {"false && P -> false", "false ∧ P → false", "\\mathrm{false} \\land P \\to \\mathrm{false}"};
    case SimplifyRule::OrFalse: return {"false || P -> P", "false ∨ P → P", "\\mathrm{false} \\lor P \\to P"};
    case SimplifyRule::OrTrue: return {"true || P -> true", "true ∨ P → true", "\\mathrm{true} \\lor P \\to \\mathrm{true}"};
    case SimplifyRule::Associativity:
      return {"P && (Q && R) -> P && Q && R", "P ∧ (Q ∧ R) → P ∧ Q ∧ R", "P \\land (Q \\land R) \\to P \\land Q \\land R"};
    case SimplifyRule::Idempotence: return {"P && P -> P", "P ∧ P → P", "P \\land P \\to P"};
    case SimplifyRule::Contradiction: return {"P && !P -> false", "P ∧ ¬P → false", "P \\land \\lnot P \\to \\mathrm{false}"};
    case SimplifyRule::ExcludedMiddle: return {"P || !P -> true", "P ∨ ¬P → true", "P \\lor \\lnot P \\to \\mathrm{true}"};
    case SimplifyRule::Context:
      return {"P && Q(P) -> P && Q(true)", "P ∧ Q(P) → P ∧ Q(true)", "P \\land Q(P) \\to P \\land Q(\\mathrm{true})"};
    case SimplifyRule::ImpliesTrueLeft: return {"true ==> P -> P", "true ⇒ P → P", "\\mathrm{true} \\Rightarrow P \\to P"};
    case SimplifyRule::ImpliesFalseLeft:
      return {"false ==> P -> true", "false ⇒ P → true", "\\mathrm{false} \\Rightarrow P \\to \\mathrm{true}"};
    case SimplifyRule::ImpliesTrueRight:
      return {"P ==> true -> true", "P ⇒ true → true", "P \\Rightarrow \\mathrm{true} \\to \\mathrm{true}"};
    case SimplifyRule::ImpliesSelf: return {"P ==> P -> true", "P ⇒ P → true", "P \\Rightarrow P \\to \\mathrm{true}"};
    case SimplifyRule::ImpliesFalseRight:
      return {"P ==> false -> !P", "P ⇒ false → ¬P", "P \\Rightarrow \\mathrm{false} \\to \\lnot P"};
    case SimplifyRule::IffSelf: return {"P <=> P -> true", "P ⇔ P → true", "P \\Leftrightarrow P \\to \\mathrm{true}"};
    case SimplifyRule::IffNegation: return {"P <=> !P -> false", "P ⇔ ¬P → false", "P \\Leftrightarrow \\lnot P \\to \\mathrm{false}"};
    case SimplifyRule::IffTrue: return {"true <=> P -> P", "true ⇔ P → P", "\\mathrm{true} \\Leftrightarrow P \\to P"};
    case SimplifyRule::IffFalse: return {"false <=> P -> !P", "false ⇔ P → ¬P", "\\mathrm{false} \\Leftrightarrow P \\to \\lnot P"};
    case SimplifyRule::IteTrue: return {"ite(true, a, b) -> a", "ite(true, a, b) → a", "\\mathrm{ite}(\\mathrm{true}, a, b) \\to a"};
    case SimplifyRule::IteFalse: return {"ite(false, a, b) -> b", "ite(false, a, b) → b", "\\mathrm{ite}(\\mathrm{false}, a, b) \\to b"};
    case SimplifyRule::IteSame: return {"ite(c, a, a) -> a", "ite(c, a, a) → a", "\\mathrm{ite}(c, a, a) \\to a"};
    case SimplifyRule::IteBool:
      return {"ite(c, P, false) -> c && P", "ite(c, P, false) → c ∧ P", "\\mathrm{ite}(c, P, \\mathrm{false}) \\to c \\land P"};
    case SimplifyRule::CompareLiterals:
      return {"literals compared: 1 < 2 -> true", "literals compared: 1 < 2 → true", "\\mbox{literals compared: } 1 < 2 \\to \\mathrm{true}"};
    case SimplifyRule::Irreflexive:
      return {"x < x, x != x -> false", "x < x, x ≠ x → false", "x < x, x \\ne x \\to \\mathrm{false}"};
    case SimplifyRule::Reflexive:
      return {"x == x, x <= x -> true", "x = x, x ≤ x → true", "x = x, x \\le x \\to \\mathrm{true}"};
    case SimplifyRule::EqTrue: return {"(P == true) -> P", "(P = true) → P", "(P = \\mathrm{true}) \\to P"};
    case SimplifyRule::FoldArithmetic: return {"2 + 3 -> 5", "2 + 3 → 5", "2 + 3 \\to 5"};
    case SimplifyRule::AddZero: return {"x + 0 -> x", "x + 0 → x", "x + 0 \\to x"};
    case SimplifyRule::MulOne: return {"x*1 -> x", "x·1 → x", "x \\cdot 1 \\to x"};
    case SimplifyRule::MulZero: return {"x*0 -> 0", "x·0 → 0", "x \\cdot 0 \\to 0"};
    case SimplifyRule::LiteralOrder: return {"1 + x -> x + 1", "1 + x → x + 1", "1 + x \\to x + 1"};
    case SimplifyRule::SubSelf: return {"x - x -> 0", "x − x → 0", "x - x \\to 0"};
    case SimplifyRule::SubZero: return {"x - 0 -> x", "x − 0 → x", "x - 0 \\to x"};
    case SimplifyRule::DivOne: return {"x div 1 -> x", "x div 1 → x", "x \\mathbin{\\mathrm{div}} 1 \\to x"};
    case SimplifyRule::ForallTrue: return {"(forall x. true) -> true", "(∀x. true) → true", "(\\forall x.\\ \\mathrm{true}) \\to \\mathrm{true}"};
    case SimplifyRule::ExistsFalse:
      return {"(exists x. false) -> false", "(∃x. false) → false", "(\\exists x.\\ \\mathrm{false}) \\to \\mathrm{false}"};
    case SimplifyRule::EmptyRange: return {"empty range: (sum i | a <= i < a . e) -> 0", "empty range: (Σ i: a ≤ i < a: e) → 0",
                                           "\\mbox{empty range: } (\\Sigma i : a \\le i < a : e) \\to 0"};
    case SimplifyRule::OnePoint: return {"one-point rule: (sum i | a <= i < a + 1 . e) -> e[i := a]",
                                         "one-point rule: (Σ i: a ≤ i < a + 1: e) → e[i := a]",
                                         "\\mbox{one-point rule: } (\\Sigma i : a \\le i < a + 1 : e) \\to e[i \\mathrel{:=} a]"};
  }
  return {"simplification", "simplification", "\\mbox{simplification}"};
}

// t with every occurrence of `from` replaced by `to` (shared nodes visited once).
Term replaced(const Term& t, const Term& from, const Term& to, std::unordered_map<const TermNode*, Term>& done) {
  if (t == from) return to;
  if (t.args().empty()) return t;
  auto it = done.find(t.node());
  if (it != done.end()) return it->second;
  std::vector<Term> args;
  args.reserve(t.arity());
  bool changed = false;
  for (const auto& a : t.args()) {
    args.push_back(replaced(a, from, to, done));
    changed = changed || args.back() != a;
  }
  Term out = changed ? withArgs(t, std::move(args)) : t;
  done.emplace(t.node(), out);
  return out;
}

}  // namespace

std::string simplifyRuleText(SimplifyRule rule, Format format) {
  Spelled s = spelled(rule);
  return format == Format::Latex ? s.latex : format == Format::Unicode ? s.unicode : s.text;
}

std::vector<SimplifyRow> simplificationRows(const Term& raw, const Term& result,
                                            const std::vector<SimplifyRewrite>& rewrites) {
  std::vector<SimplifyRow> rows;
  Term current = raw;
  for (const auto& r : rewrites) {
    std::unordered_map<const TermNode*, Term> done;
    Term next = replaced(current, r.before, r.after, done);
    if (next == current) continue;
    rows.push_back({r.rules, next});
    current = next;
  }
  if (current != result) rows.push_back({{}, result});
  return rows;
}

}  // namespace tampc::wp
