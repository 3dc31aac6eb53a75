#pragma once
// SMT-LIB 2 output (`tampc wp --format smt2`): a complete script that `z3 -in` reads as it is.
// It declares every sort and free symbol, asserts the axioms, gives each formula a name with
// `(define-fun NAME () Bool ...)`, then either asserts a plain wp and checks it, or checks each
// obligation for validity: `(push) (assert (not NAME)) (check-sat) (pop)` (unsat = valid).
//
// The encoding is the one src/smt/z3/formula_to_z3.h uses: world sorts are uninterpreted
// (`(declare-sort Slot 0)`), `Slot?` is Slot with the constant `|none:Slot|`, holes keep their
// `?` (`?p` is a plain SMT-LIB symbol), names that SMT-LIB reserves are quoted with |...|.
#include <string>
#include <vector>

#include "wp/formula.h"

namespace tampc::wp {

// A plain wp is asked for satisfiability (can the holes and the state make it true?), an
// obligation for validity (is its negation unsatisfiable?).
enum class Smt2Mode { Satisfiable, Valid };

struct NamedFormula {
  std::string name;
  Term formula;
  Smt2Mode mode;
};

std::string smt2Term(const Term& t);
// A lone satisfiability question is asserted at top level, as `(assert wp) (check-sat)`; with
// several formulas each question gets its own (push) ... (pop).
std::string smt2Script(const std::vector<Term>& axioms, const std::vector<NamedFormula>& formulas,
                       const std::string& comment);

}  // namespace tampc::wp
