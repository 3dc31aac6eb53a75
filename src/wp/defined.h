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

}  // namespace tampc::wp
