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
// A program's asserts (`assert P`, and a procedure's precondition at a call) are claims of their
// own, each named after the assert (`assert1`, `call1`): hypothesis ⇒ wlp(S, P), with S what
// leads from the nearest cut before it (the start of the program, of a loop body, a loop's exit,
// an intermediate assertion) to the assert and the hypothesis what holds at that cut; the other
// obligations assume them (wp reads `assert P` there as P ⇒ R). Together the claims say the same
// as the wp with `assert P` as P ∧ R: the first assert to fail on a run is one whose claim fails.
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

// The targets the block may assign, each once: program variables, state variables and state
// functions (by name), through calls and nested ifs and loops.
void assignedTargets(const gcl::Block& block, std::vector<Term>& out);

// Appends the obligations of one loop whose postcondition is `post`.
void addLoopObligations(const gcl::Do& loop, Span loopSpan, const Term& post, WpContext& context);

// Appends the obligation of an intermediate assertion `{P}` followed by what needs `post`:
//   assertionK     P ⇒ post                         (what follows holds from P alone)
// The claim that P holds where it stands is the obligation of the part before it, which
// reaches P as a loop's invariant is reached.
void addCutObligation(const gcl::Cut& cut, Span span, const Term& post, WpContext& context);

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
