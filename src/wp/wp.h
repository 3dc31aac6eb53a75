#pragma once
// The weakest-precondition transformer over the guarded-command IR (thesis §2.1.2):
//   wp(skip, R) = R                                  (2.17)
//   wp(abort, R) = false                             (2.18)
//   wp(x := E, R) = R[x := E]                        (2.20), simultaneous for `x, y := E, F`
//   wp(f(a) := E, R) = R[f(t) := ite(t = a, E, f(t))]
//   wp(forall x. C ==> f(x) := E, R) = R[f(t) := ite(C[x := t], E[x := t], f(t))]
//   wp(S1; S2, R) = wp(S1, wp(S2, R))                (2.21)
//   wp(if B1 -> S1 [] ... fi, R) = BB ∧ ∧j (Bj ⇒ wp(Sj, R))   (2.26)
//   wp(assert C, R) = C ∧ R      (requires, where, require always; a program's `assert`, which
//                                  in its obligations is C ⇒ R and a claim of its own, below)
//   wp({P}, R) = P               (an intermediate assertion; with the obligation P ⇒ R)
//   wp(x := p(a), R) = ∀x'. post[a, x'] ⇒ R[x := x']   (after the assert of p's precondition)
//   wp(hole introduction, R) = R (holes stay free; the planner chooses them)
//   wp(call, R) = wp(requires; effects, R)
//   wp(do ... od, R) = P, the loop's invariant, and the loop's obligations (obligations.h) are
//   generated for R; with WpContext::frameLoops, P ∧ ∀w. (P ∧ ¬BB ⇒ R) instead (framedLoop).
// Each result is simplified (simplify.h) before it is used, so formulas stay readable; the
// simplifier is sound, so this never changes the meaning. Every rule's result is checked
// against kMaxTermDepth (limits.h): a deeper one throws TermTooDeep naming the statement, so
// no later pass recurses deeper than that.
#include <cstdint>
#include <string>
#include <vector>

#include "wp/gcl.h"
#include "wp/print.h"
#include "wp/simplify_rules.h"

namespace tampc::wp {

using frontend::Span;

// One rule application, for `--steps`.
struct Step {
  std::string rule;      // "assignment"
  std::string equation;  // the thesis's number, "2.20", or empty
  std::string command;   // the statement, printed in the language's syntax
  Term post;             // R
  Term raw;              // the rule's result as the rule writes it
  Term result;           // after simplification
  int depth = 0;         // nesting, for indentation
  // The simplification from raw to result, one row per rewrite (simplify_rules.h).
  std::vector<SimplifyRow> simplification;
};

// A proof obligation: a closed claim that must be valid (true in every state).
struct Obligation {
  std::string name;         // `init`, `loop1.exit`, `loop1.preserve.2`, ...
  std::string equation;     // the thesis's formula it instantiates, "2.57"
  std::string description;  // one line for people
  Term formula;
  Span span;                // the source it is about (a loop, its invariant, its bound, ...)
  std::vector<Step> steps;  // the derivation of its wp parts, when asked for
  int loop = 0;             // the loop (gcl::Do::index) it belongs to; 0 for init/post
  bool passive = false;     // in passive form (passive.h): fresh names, not simplified
  std::uint32_t position = 0;  // where its loop or assertion starts: obligations list in that order
  // What a counterexample is read against (explain.h): the claim is `hypothesis ⇒ wp(body,
  // goal)`, `goal` being `what` ("the invariant"), written at goalSpan; for a `decrease`,
  // `bound` is the bound and `ghost` the name that keeps its value from before the body. A null
  // goal: only the formula is known (its consequent's conjuncts are read instead).
  struct Parts {
    Term hypothesis;
    gcl::Block body;
    Term goal;
    std::string what;
    Span goalSpan;
    Term bound;
    std::string ghost;
  };
  Parts parts{};
};

// A program's `assert P` (gcl::AssertKind::Check) on its way back to the nearest cut: the
// formula that must hold here for P to hold at the assert. obligations.cpp makes it a claim
// `hypothesis ⇒ formula` at the cut: the start of an obligation, a loop (its invariant and
// negated guard), an intermediate assertion.
struct PendingAssert {
  std::string name;         // `assert1`, `call2`
  std::string description;  // the assert's origin
  Term formula;
  Span span;
  int closed = 0;           // claims made of it so far (a loop on one path closes it there)
};

class PassiveNames;

struct WpContext {
  std::vector<Step>* steps = nullptr;              // record the derivation when set
  std::vector<Obligation>* obligations = nullptr;  // where loops put their obligations
  bool simplify = true;                            // simplify each intermediate result
  Format format = Format::Text;                    // how steps print their statements
  // Inside a loop's `decrease` obligation (obligations.h): a nested loop stands for its framed
  // form P ∧ ∀w. (P ∧ ¬BB ⇒ R), w what it assigns, instead of P plus its own obligations, so
  // what it does not assign (the ghost t0, the outer counters) keeps its value across it.
  bool frameLoops = false;
  // Above this many tree nodes a rule's result throws ExpandedTooLarge (0: no budget).
  std::uint64_t sizeBudget = 0;
  // When set, loop-free stretches of a block are computed in passive form (wp/passive.h), with
  // fresh names from here; the result then has free variables that stand for intermediate
  // states and are implicitly universally quantified (sound for validity, which is all a
  // program's obligations are used for).
  PassiveNames* passive = nullptr;
  // Where a program's asserts go (obligations.cpp). When set, an `assert P` reads as P ⇒ R and
  // is carried back as a PendingAssert; when null (outside obligations: `--stmt`'s wp, actions),
  // it is P ∧ R. Inside `decrease` (frameLoops) it is P ⇒ R and carried nowhere: `preserve`
  // carries it.
  std::vector<PendingAssert>* asserts = nullptr;
  // Carrying `carrying` back (liberal): the weakest liberal precondition, which asks only that P
  // holds if the assert is reached: an `if` without an open guard and `abort` reach nothing
  // (the main obligations say they do not happen), another assert is assumed, and a loop or an
  // intermediate assertion on the way is a cut where the claim is made (into `obligations`).
  PendingAssert* carrying = nullptr;
};

// Makes `hypothesis ⇒ formula` a claim of the pending assert `p`, named p.name (obligations.cpp).
void closeAssert(PendingAssert& p, const Term& hypothesis, const Term& formula, WpContext& context);

Term wp(const gcl::Block& block, const Term& post, WpContext& context);
Term wp(const gcl::Command& command, const Term& post, WpContext& context);

// Every variable name the block mentions or assigns (for choosing fresh names such as t0).
std::vector<std::string> namesIn(const gcl::Block& block);

}  // namespace tampc::wp
