#pragma once
// The fixed limits on the terms wp builds (docs/wp.md, "Limits"), and the errors that report them.
//
// Depth. Every pass over terms (substitution, simplification, printing, grounding, the Z3
// encodings, and the destructor of a term) recurses on the term's depth. The wp transformer is
// the one place where terms grow without bound (each assignment and inlined call puts the
// postcondition under the assigned expression), so it checks every rule's result against
// kMaxTermDepth and throws TermTooDeep naming the statement; lowering builds terms only as deep
// as the source's own nesting (limited by the parser), and the other passes never make a term
// deeper than their input. So every recursion on terms is bounded by kMaxTermDepth levels.
//
// Stack. At -O0 with AddressSanitizer the largest frames per term level are about 3 KB
// (Substitution::apply), and simplification stacks about 4 KB per level (simplify, simplifyNode,
// assume); a normal build needs a fifth of that. kMaxTermDepth levels of 6 KB are 48 MB, so the
// CLI runs its command on a thread with kStackBytes of stack (cli/main.cpp): a factor 5 to spare
// in the sanitizer build. Callers of the library on an ordinary 8 MB stack (unit tests, fuzz
// targets) stay safe up to about 1,300 levels under ASan and 6,000 without.
//
// Size. The expanded wp of `k` sequential `if`s repeats the postcondition 2^k times. Programs'
// obligations are computed in expanded form only while every rule's result stays within
// kMaxExpandedNodes tree nodes; beyond that they switch to the passive form (wp/passive.h), whose
// size is linear in the program (so do programs of more than kMaxExpandedStatements statements).
// Printing a formula above kMaxPrintedNodes is refused
// (E0404), pointing to `--check`.
#include <cstdint>
#include <stdexcept>
#include <string>

#include "frontend/diagnostics.h"
#include "frontend/source.h"

namespace tampc::wp {

inline constexpr std::uint32_t kMaxTermDepth = 8192;
inline constexpr std::size_t kStackBytes = std::size_t{256} << 20;
inline constexpr std::uint64_t kMaxExpandedNodes = 20000;
// A program with more statements than this goes to the passive form without trying the expanded
// one: trying costs up to statements x kMaxExpandedNodes, which is what makes a long sequence
// quadratic.
inline constexpr std::size_t kMaxExpandedStatements = 400;
inline constexpr std::uint64_t kMaxPrintedNodes = 5000;

// A wp rule's result deeper than kMaxTermDepth: `span` is the statement whose rule built it,
// `call` the innermost action call it was reached through (invalid when none).
class TermTooDeep : public std::runtime_error {
 public:
  TermTooDeep(frontend::Span span, std::uint32_t depth)
      : std::runtime_error("a term deeper than the wp depth limit"), span(span), depth(depth) {}
  frontend::Span span;
  frontend::Span call;
  std::uint32_t depth;
};

// The expanded form exceeded its budget (WpContext::sizeBudget); obligations.cpp switches to the
// passive form. Never escapes programObligations.
class ExpandedTooLarge : public std::runtime_error {
 public:
  ExpandedTooLarge() : std::runtime_error("the expanded wp exceeds its size budget") {}
};

// E0403 at the statement, with a note at the call it was reached through.
void reportTooDeep(const TermTooDeep& error, frontend::Diagnostics& diags);

}  // namespace tampc::wp
