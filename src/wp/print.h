#pragma once
// Printing formulas and guarded commands for people.
//   Text     the language's own ASCII syntax (`&&`, `==>`, `forall x: Int. ...`), so a printed
//            formula can be pasted back as a `requires` or `--post`; `ite(c, a, b)` is the one
//            form the surface language lacks (it comes from function updates).
//   Unicode  the thesis's notation: ¬ ∧ ∨ ⇒ ⇔ = ≠ ≤ ≥ ∀ ∃.
//   Latex    a math-mode fragment (no `$`), using only standard LaTeX commands.
// Parentheses are printed only where precedence needs them (the grammar's: * binds tighter than
// + -, then comparisons, &&, ||, ==> (right associative), <==>, quantifiers loosest).
// Multiplication is printed without spaces (`2*y`) so that it reads as binding tightest.
#include <string>

#include "wp/gcl.h"

namespace tampc::wp {

enum class Format { Text, Unicode, Latex };

std::string print(const Term& t, Format format = Format::Text);
// The same text, broken before the top-level `&&` and `==>` when it is longer than `width`, with
// continuation lines indented by `indent` spaces (so it still pastes back as one expression).
std::string printLines(const Term& t, Format format, std::size_t indent, std::size_t width = 100);
std::string printSort(Sort sort);
// One line: `x := x - y`, `if x > y -> x := x - y [] x < y -> y := y - x fi`, `pickup(o, ?p)`.
std::string print(const gcl::Command& command, Format format = Format::Text);
std::string print(const gcl::Block& block, Format format = Format::Text);

}  // namespace tampc::wp
