#pragma once
// Lowering: the checked AST (frontend::checkUnit ran without errors) to guarded commands.
//
// - Expressions become Terms. Predicates and defined functions are inlined (the checker rules out
//   recursion, so this terminates); quantifier binders are renamed where an inlined argument
//   would be captured. `none` takes the optional sort of where it stands.
// - An action call is inlined: its `out` holes come into scope (HoleIntro), then its `where`
//   clause, its `requires`, the outline's `require path` for each new Path hole, its effects,
//   and the outline's `require always`, all as asserts (see gcl::Assert for why not assumes).
// - Outlines are cut into pieces the runtime treats one at a time: the straight-line steps
//   between loops, each `foreach` and `while exists` body (one iteration), each handler body.
//   A piece never contains a loop. Handlers are not inlined at calls; the runtime runs them.
//   The pieces come with the outline's statement tree, params, handlers and `require final`
//   (outline.h says what that tree guarantees), so the runtime needs nothing of the AST.
// - Programs keep their `do` loops (with invariant and bound) for obligations.h; `assert P` is
//   an Assert Check named `assertK`, `{P}` a Cut named `assertionK`, and a procedure call
//   `x := p(e)` the assert of p's precondition at the arguments (`callK`), then a Havoc of x by
//   p's `ensures`. Procedures are lowered as programs (their body's obligations), in source order
//   with the programs.
// Constructs that cannot be lowered are reported as E04xx and left out.
#include <string>
#include <vector>

#include "frontend/ast.h"
#include "frontend/diagnostics.h"
#include "wp/gcl.h"
#include "wp/obligations.h"
#include "wp/outline.h"

namespace tampc::wp {

struct LoweredAction {
  std::string name;
  std::string signature;  // `pickup(o: Object, out ?p: Path)`
  Span span;
  gcl::Block body;        // out holes, requires, effects
};

struct LoweredProgram {
  std::string name;
  std::string signature;
  ProgramSpec spec;
  bool procedure = false;  // a procedure: its obligations are its body's, checked once
};

struct LoweredUnit {
  std::vector<Term> axioms;  // of every module
  // Declarations of the root module, in source order:
  std::vector<LoweredAction> actions;
  std::vector<LoweredOutline> outlines;
  std::vector<LoweredProgram> programs;
};

LoweredUnit lowerUnit(const frontend::ast::Unit& unit, frontend::Diagnostics& diags);

}  // namespace tampc::wp
