#pragma once
// Translation of wp Terms into Z3 expressions, for `tampc wp --check` (validity.h). Only the Z3
// module (src/smt/z3/) uses this: its files include z3++.h; this header only forward-declares
// Z3's types.
//
// Encoding: Int and Bool are Z3's; each world sort (Object, Slot, ...) is an uninterpreted sort,
// and its optional version `Slot?` is the same sort with a distinguished constant `none:Slot`
// (so `s != none` for a plain Slot s is not known to Z3: counterexamples may then be spurious,
// never a wrong `valid`). Variables, holes (`?name`), state symbols, user functions and world
// builtins are uninterpreted constants and functions; quantifiers become Z3 quantifiers with
// Z3's own patterns (E-matching) and model-based instantiation. A range quantifier (`sum`,
// `max`, ...) is a call of a Z3 recursive function, one per shape, defined as wp/range.h says.
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "wp/formula.h"

namespace z3 {
class context;
class expr;
class sort;
class func_decl;
}  // namespace z3

namespace tampc::smt {

class FormulaToZ3 {
 public:
  explicit FormulaToZ3(z3::context& context);
  ~FormulaToZ3();
  FormulaToZ3(const FormulaToZ3&) = delete;
  FormulaToZ3& operator=(const FormulaToZ3&) = delete;

  z3::expr translate(const wp::Term& t);
  z3::sort sortOf(wp::Sort sort);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tampc::smt
