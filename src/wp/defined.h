#pragma once
// Definedness: the one meaning of "undefined" that the simplifier (simplify.cpp), grounding
// (src/smt/ground.cpp), the Z3 encodings and the checker's evaluator (src/runtime/goal.cpp)
// share; docs/language.md, "Undefined values", states it with truth tables.
//
//   - A term of sort Int or of a world sort may be undefined (⊥): a world function or state
//     function applied to `none` or to ⊥, `route(a, b)` where there is no route, and `+`, `-`,
//     `*`, unary `-` when an operand is ⊥ or the 64-bit result overflows (arith.h); an
//     n-ary sum or product is the left-to-right fold of the binary operators.
//   - A formula (a Bool term) is never ⊥: a comparison with a ⊥ side is false, and so is a Bool
//     function (`in`, `blocks`, `crosses`, a Bool state function) applied to `none` or ⊥. The
//     connectives and quantifiers are then the classical ones.
//   - `ite(c, a, b)` is a when c holds, else b (so it is ⊥ exactly when the side taken is).
//
// `provablyDefined(t)` is a sound, syntactic under-approximation: true only when t has a value
// in every world and state. The simplifier applies a rewrite that is wrong on ⊥ (`x == x` to
// true, `!(a < b)` to `a >= b`, `x - x` to 0) only where it holds for every side.
#include "wp/formula.h"

namespace tampc::wp {

// True when `t` can never be ⊥: every Bool term; literals, variables and holes; a world or state
// function whose arguments are provably defined and of plain (never-none) sorts, except `route`;
// an `ite` whose two sides are. Never for arithmetic on non-literals (it may overflow).
bool provablyDefined(const Term& t);

// How a Z3 encoding reads `+`, `-`, `*`: as the 64-bit machine does (⊥ outside the range, as the
// planner executes), or as ℤ, where a proof in Dijkstra's calculus lives (`tampc wp --check`).
enum class Arithmetic { Machine, Mathematical };

// The formula `f` with its definedness made explicit, as Alive2 keeps a value beside its poison
// flag: the result reads every function as total and `Int` as ℤ, and holds exactly where `f`
// holds under the rules above. Each comparison and Bool function gets the definedness of its
// sides as conjuncts (`a` is not ⊥, an argument of optional sort is not `none`, a route exists:
// the predicate `route.exists(a, b)`, unknown to the encoding, so every answer holds in every
// world); a quantifier over a world sort ranges over its entities, not over `none`. With
// Machine arithmetic each step of a sum, difference or product must fit in 64 bits, and Int
// quantifiers range over the 64-bit values. The Z3 validity checker and the SMT-LIB script of
// `tampc wp` both encode this formula, so they decide the same question.
Term explicitDefinedness(const Term& f, Arithmetic arithmetic);

// When the non-Bool term `t` has a value, as a formula of the same explicit reading (true for a
// Bool term): a counterexample shows a term it makes false as "undefined".
Term definedness(const Term& t, Arithmetic arithmetic);

// What the free names of `f` are known to be: one of a plain (not optional) world sort, a
// parameter `o: Object` or the state `robot`, is an entity, not `none`; with Machine arithmetic
// free Int names and Int applications outside quantifiers fit in 64 bits (state holds 64-bit
// values). A validity question is `freeNameFacts(f) ==> explicitDefinedness(f)`, a
// satisfiability question their conjunction.
Term freeNameFacts(const Term& f, Arithmetic arithmetic);

// Where every `div` and `mod` in `t` that is evaluated has a divisor other than 0, read as
// Gries's domain predicate: left to right through `&&`, `||` and `==>` (`y != 0 && x mod y == 0`
// needs nothing), into the side an `ite` takes, and for every value of a quantifier's variables.
// True when `t` has no division. A teaching program asserts it where an expression is evaluated
// (lower.cpp), so `a div b` there brings the obligation `b != 0` (docs/wp.md).
Term divisorsNonZero(const Term& t);

// The name of the route-existence predicate in explicitDefinedness's result.
inline constexpr const char* kRouteExists = "route.exists";

}  // namespace tampc::wp
