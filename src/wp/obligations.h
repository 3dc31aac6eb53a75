#pragma once
// Proof obligations of teaching programs (thesis §2.1.2.6 and example 2.1.4). For
// `program P requires Q ensures R { S }` the entry obligation is
//   init      Q ⇒ wp(S, R)                         (2.52; a loop counts as its invariant)
// or `post` when S has no loop. Each loop `do B1 -> S1 [] ... od` with invariant P and bound t,
// reached with postcondition R' (the wp of what follows it), adds, named loopK.*:
//   exit           P ∧ ¬BB ⇒ R'                    (2.57)
//   preserve[.j]   P ∧ Bj ⇒ wp(Sj, P)              (2.60); when Sj is one `if C1 -> T1 [] ... fi`
//                  it splits as the thesis does:
//   preserve.guards       P ∧ Bj ⇒ C1 ∨ ... ∨ Cm   (2.61)
//   preserve.k            P ∧ Bj ∧ Ck ⇒ wp(Tk, P)  (2.62, 2.63), recursively for nested ifs
//   bound          P ∧ BB ⇒ t ≥ 0                  (2.64)
//   decrease       P ∧ BB ⇒ wp(t0 := t; IF, t < t0) (2.65); a loop nested in IF stands for its
//                  framed form there (framedLoop), so t0 and the outer counters it leaves alone
//                  keep their values across it, and it adds no `decrease/` obligations of its own
//                  (its preserve, bound and decrease are those met in `preserve`)
// We take t ≥ 0 (2.64), not t > 0 (2.37): over the integers a bound that is non-negative while
// the loop runs and drops on every iteration also forces termination, and ≥ accepts the natural
// bound `n - i` of `do i <= n`, where > would need `n - i + 1`. See docs/wp.md.
#include <vector>

#include "wp/wp.h"

namespace tampc::wp {

// The loop's wp with its frame, P ∧ ∀w. (P ∧ ¬BB ⇒ post), w the variables it assigns (a state
// variable or function it assigns is renamed to a fresh one instead: the formula only ever stands
// where wp puts it, under ∧ and on the right of ⇒, so a free name means the same as a ∀). Sound
// when the loop's own preserve obligations hold; used for loops nested in a `decrease` (wp.h).
Term framedLoop(const gcl::Do& loop, const Term& post);

// Appends the obligations of one loop whose postcondition is `post`.
void addLoopObligations(const gcl::Do& loop, Span loopSpan, const Term& post, WpContext& context);

struct ProgramSpec {
  Term pre;   // Q (conjoined `requires`)
  Term post;  // R (conjoined `ensures`)
  gcl::Block body;
  Span span;      // the program
  Span preSpan;   // its first `requires`, or the program
  Span postSpan;  // its first `ensures`, or the program
};

// Which wp the obligations use (docs/wp.md): the expanded one (readable, can be exponential),
// the passive one (linear size, with fresh names for intermediate states; passive.h), or Auto:
// expanded while every rule's result stays within kMaxExpandedNodes (limits.h), else passive.
// Passive falls back to expanded for what it does not take (function updates, nested loops).
enum class WpForm { Auto, Expanded, Passive };

// All obligations of a program, in the thesis's order: init (or post), then per loop in source
// order exit, preserve..., bound, decrease. The same names in either form; Obligation::passive
// says which one each uses (passive obligations have no steps).
std::vector<Obligation> programObligations(const ProgramSpec& program, bool recordSteps,
                                           Format format = Format::Text, WpForm form = WpForm::Auto);

}  // namespace tampc::wp
