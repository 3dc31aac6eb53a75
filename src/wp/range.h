#pragma once
// Range quantifiers: Gries's ⟨Σ i: lo ≤ i < hi: E⟩ and its kin, written
// `sum i: Int | lo <= i < hi . E`, `prod`, `count` (E a Bool: how many i satisfy it), `min` and
// `max`. A range quantifier is a Term of kind Sum..Max (formula.h) with args lo, hi and the
// Lambda of i over E; lo and hi never mention i (the checker refuses that, and substitution
// renames i before it could capture).
//
// Meaning, over the integers i with lo ≤ i < hi, a range that is empty when hi ≤ lo: the sum,
// product, count, least or greatest value of E. Over the empty range sum and count are 0 and
// prod is 1; min and max have no value there: they are undefined (⊥, docs/language.md
// "Undefined values"), so a comparison with them is false, and `m == max i: Int | 0 <= i < n . a(i)`
// claims 0 < n too. A range quantifier is ⊥ also where lo, hi or E at some i of the range is.
//
// For the solvers each shape (kind, bound variable and body) is one recursive function of lo,
// hi and the body's free variables, defined by the split at the top of the range:
//   sum.K(lo, hi, v)   = ite(hi <= lo, 0, sum.K(lo, hi - 1, v) + E[i := hi - 1])
//   prod.K(lo, hi, v)  = ite(hi <= lo, 1, prod.K(lo, hi - 1, v) * E[i := hi - 1])
//   count.K(lo, hi, v) = ite(hi <= lo, 0, count.K(lo, hi - 1, v) + ite(E[i := hi - 1], 1, 0))
//   max.K(lo, hi, v)   = ite(hi <= lo + 1, E[i := lo], max.binary(max.K(lo, hi - 1, v), E[i := hi - 1]))
// (min alike), with max.binary(x, y) = ite(x >= y, x, y) a function of its own: Z3's recursive
// functions did not prove the maximum's loop invariant when the comparison of the recursive
// call stood in the definition's own `ite`. The definitions are the empty-range and one-point
// axioms themselves; Z3 unfolds them on the terms of a claim, which proves the invariants of
// loops that grow the range at the top (`k := k + 1`). The Z3 encoding
// (src/smt/z3/formula_to_z3.cpp) and the SMT-LIB script (smt2.cpp) translate these same
// definitions, so they decide the same question.
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "wp/formula.h"

namespace tampc::wp {

const char* rangeSpelling(Kind k);  // "sum", "prod", "count", "min", "max"
const Binder& rangeBinder(const Term& r);
const Term& rangeBody(const Term& r);
// The body at i := at (capture-free).
Term rangeBodyAt(const Term& r, const Term& at);
// `forall x: Int. lo <= x && x < hi ==> p[i := x]`, p a formula that may mention r's bound
// variable i; x is i unless that name is free in lo, hi or p.
Term forallInRange(const Term& r, const Term& p);

// A function of the encoding: `name(params) = body`, body calling earlier definitions and,
// recursively, itself.
struct RangeDefinition {
  std::string name;
  std::vector<Binder> params;
  Sort result;
  Term body;
};

// Replaces range quantifiers by calls of their functions, defining each shape once.
class RangeFunctions {
 public:
  // `t` with every range quantifier a call `sum.K(lo, hi, v...)`; the same term when it has none.
  Term abstract(const Term& t);
  // Every function the calls so far need, each after the ones its body calls.
  const std::vector<RangeDefinition>& definitions() const { return definitions_; }

 private:
  Term call(const Term& r);  // r's lo, hi and body already abstract
  const std::string& binary(Kind k);  // max.binary or min.binary, defined on first use

  std::vector<RangeDefinition> definitions_;
  std::unordered_map<Term, std::string, TermHash> byShape_;  // a range with lo = hi = 0 -> name
  std::unordered_map<Kind, int> counts_;
  std::unordered_map<Kind, std::string> binaries_;
  // Memo by node (terms are DAGs); the original is kept so its address stays its own.
  std::unordered_map<const TermNode*, std::pair<Term, Term>> done_;
};

}  // namespace tampc::wp
