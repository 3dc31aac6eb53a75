#pragma once
// The guarded-command IR (Dijkstra's language plus what plan outlines need), produced by
// lower.h from the checked AST and consumed by wp.h and by the runtime. All expressions are
// already wp Terms: predicates are inlined, action calls are expanded into their `requires` and
// effects with parameters and `out` holes replaced by the call's arguments.
//
// A Block is a sequence (`S1; S2`); the IR has no separate Seq node.
#include <functional>
#include <string>
#include <variant>
#include <vector>

#include "frontend/source.h"
#include "wp/formula.h"

namespace tampc::wp::gcl {

using frontend::Span;

struct Command;
using Block = std::vector<Command>;

struct Skip {
  bool operator==(const Skip&) const = default;
};
struct Abort {
  bool operator==(const Abort&) const = default;
};

// Dijkstra's concurrent assignment `t1, ..., tn := e1, ..., en`. A target is a Var (program
// variable), a state variable (App of arity 0) or a state function at arguments (`loc(o)`).
// All right sides and target arguments are evaluated in the state before the assignment.
struct Assign {
  std::vector<Term> targets;
  std::vector<Term> values;
  bool operator==(const Assign&) const = default;
};

// `forall binders. guard ==> f(binders) := value`: the parallel update of f wherever guard holds.
struct ForallUpdate {
  std::vector<Binder> binders;
  Term guard;
  Term target;  // f(x1, ..., xn) with the binders' variables as arguments, in any order
  Term value;
  bool operator==(const ForallUpdate&) const = default;
};

// A condition that must hold at this point: an action's `requires`, a `where` clause restricting
// the holes of a call, a `require always` after a step, a `require path` on a new Path hole, the
// condition of a `while exists` iteration. Holes are chosen by the planner (they are
// existential), so all of these constrain the choice: wp(assert C, R) = C ∧ R. (An `assume`
// C ⇒ R would let the planner satisfy R by picking holes that violate C.)
// Element: the membership of a foreach iteration's element (the runtime's prologue); Final:
// `require final`, asserted once after the outline's last step.
// Check: a teaching program's `assert P`, or the precondition of a procedure at a call. Its
// `obligation` names the proof obligation of its own that says P holds there (obligations.h);
// where that obligation is made, wp reads it as an assumption, P ⇒ R, and elsewhere as P ∧ R.
enum class AssertKind { Requires, Where, Always, Path, LoopCondition, Element, Final, Check };
struct Assert {
  AssertKind kind;
  Term condition;
  std::string origin;  // e.g. "requires of `pickup`", for messages and --steps
  std::string obligation = {};  // Check: `assert2`, `call1`; its description is `origin`
  bool operator==(const Assert&) const = default;
};

// Gries's intermediate assertion `{P}` in a teaching program: a cut. wp(cut, R) = P, and the
// obligation `name`, P ⇒ R, says that what follows holds from P alone (obligations.h).
struct Cut {
  Term condition;
  std::string name;  // `assertion1`
  bool operator==(const Cut&) const = default;
};

// The call `x, y := p(e1, e2)` of a procedure after its precondition (an Assert Check): the
// targets get values of which only the contract's `ensures` is known,
//   wp = ∀ x', y'. post ⇒ R[x, y := x', y'],
// with `post` the `ensures` with the parameters replaced by the arguments (read before the
// call) and the results by the variables of `results`, names nothing else in `post` uses.
struct Havoc {
  std::string procedure;
  std::vector<Term> args;     // as called, for printing
  std::vector<Term> targets;  // program variables, distinct
  std::vector<Binder> results;
  Term post;
  bool operator==(const Havoc&) const = default;
};

// New unknowns come into scope (an action's `out` holes at a call); wp leaves them free.
struct HoleIntro {
  std::vector<NameSort> holes;
  bool operator==(const HoleIntro&) const = default;
};

// An inlined action call: `requires` asserts, then the effects.
struct Call {
  std::string action;
  std::vector<Term> args;
  Block body;
  bool operator==(const Call&) const = default;
};

struct Guarded {
  Term guard;
  Block body;
  Span span;
  bool operator==(const Guarded&) const = default;
};

// Two meanings of `if G1 -> S1 [] ... fi` (docs/wp.md, "Two kinds of `if`"):
//   - Dijkstra's (teaching programs, `angelic` false): demonic; some guard must hold and every
//     branch whose guard holds must establish the postcondition:
//     wp = (G1 ∨ … ∨ Gn) ∧ (G1 ⇒ wp(S1, R)) ∧ … ∧ (Gn ⇒ wp(Sn, R)).
//   - An outline's (`angelic` true): the solver picks one branch whose guard holds, as Golog's
//     `|`; no pick is an `abort` along that choice: wp = (G1 ∧ wp(S1, R)) ∨ … ∨ (Gn ∧ wp(Sn, R)).
//     The lowering has already conjoined each guard with its branch's *selector* over hidden Bool
//     choice holes (lower.h), so that for any value of those holes at most one guard holds:
//     the model of a solved segment says which branch the solver meant, and execution takes the
//     one branch whose (selector-strengthened) guard holds.
struct If {
  std::vector<Guarded> branches;
  bool angelic = false;
  bool operator==(const If&) const = default;
};

// `do B1 -> S1 [] ... od` with its invariant and optional bound (`decreases`). The program
// lowering requires the invariant; wp(DO, R) is the invariant and the loop's obligations go to
// the caller (obligations.h).
struct Do {
  std::vector<Guarded> branches;
  Term invariant;
  Term bound;  // may be null: partial correctness only
  Span invariantSpan;
  Span boundSpan;
  int index = 0;  // 1-based, in source order within its program: names the obligations
  bool operator==(const Do&) const = default;
};

struct Command {
  Span span;
  std::variant<Skip, Abort, Assign, ForallUpdate, Assert, HoleIntro, Call, If, Do, Cut, Havoc> node;
  // Structural, spans included: equal blocks have equal wp, asserts and messages.
  bool operator==(const Command&) const = default;
};

// The disjunction of the guards (Dijkstra's BB).
Term guardsDisjunction(const std::vector<Guarded>& branches);

// Calls `visit` on every term of `block`: assignment targets and values, `forall` updates'
// guards, targets and values, assert conditions, call arguments, branch guards, loop invariants
// and bounds, recursing into call bodies and branches. A branch of an `if` is entered only when
// `enter(if, branch)` says so (every branch when `enter` is empty).
void forEachTerm(const Block& block, const std::function<void(const Term&)>& visit,
                 const std::function<bool(const If&, const Guarded&)>& enter = {});

// A hash consistent with `==` (from the terms' cached hashes, so it does not walk them).
struct BlockHash {
  std::size_t operator()(const Block& block) const;
};

}  // namespace tampc::wp::gcl
