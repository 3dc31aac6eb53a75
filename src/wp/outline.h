#pragma once
// A lowered outline (lower.h makes it): its straight-line pieces as guarded commands, and the
// statement tree the pieces hang in. `tampc wp` prints the pieces; the runtime (runtime/unroll.h)
// unrolls the tree. Both read the same lowering, so the runtime never goes back to the AST and
// nothing is lowered twice.
//
// Guarantees:
//   - `pieces` are in source order: the outline body's (a loop's body pieces where the loop
//     stands), then each handler's. `tampc wp` numbers them `wp.OUTLINE.K` in this order.
//   - Every piece but `at the end` is named by exactly one OutlineSteps of the tree, through its
//     index in `pieces`. `at the end` (an empty body whose post is `require final`, made when the
//     outline ends with a loop) exists for the wp report alone: the tree carries `final`.
//   - A block never holds two OutlineSteps in a row; a `while exists` body starts with the piece
//     that introduces its holes and asserts its condition (even when the body has no statement).
//   - Loop conditions and `require final` are lowered once, in the scope they stand in: a loop
//     variable or handler pattern is a Var of its own name, the loop's holes are Holes.
//   - One title per loop, spelled as its header in the source (`foreach o in Object where
//     waiting0(o)`, `while exists ?x: Object. blocks(loc(?x), loc(o))`), for the planner's
//     messages and (after `loop K (line L): `) for the wp report's piece titles.
#include <cstddef>
#include <string>
#include <variant>
#include <utility>
#include <vector>

#include "frontend/source.h"
#include "wp/formula.h"
#include "wp/gcl.h"

namespace tampc::wp {

using frontend::Span;

// The frontend's plain enum, as wp::Sort is the frontend's Sort: a value, not an AST structure.
using HandlerWhen = frontend::ast::HandlerWhen;

// One piece of an outline: wp(body, post) is what must hold before it runs.
struct OutlinePiece {
  std::string title;  // `loop 1 (line 10): foreach o in Object where waiting0(o)`, `steps from line 15`, ...
  Span span;
  gcl::Block body;
  Term post;          // `require final` for the last steps, else true (always is asserted per step)
};

struct OutlineParam {
  std::string name;  // without the `?` for holes
  bool isOut = false;
  bool isHole = false;
  Sort sort;
  Span span;
};

// A handler's pattern for one argument of the call: `_`, a name (a Var in the body) or `?h`.
struct OutlinePattern {
  std::string name;
  bool wildcard = false;
  bool isHole = false;
  Span span;
};

struct OutlineStmt;
using OutlineBlock = std::vector<OutlineStmt>;

struct OutlineSteps {
  std::size_t piece = 0;  // index into LoweredOutline::pieces
};
struct OutlineForeach {
  std::string var;
  Sort sort;
  Term where;  // true when the loop has none
  std::string title;
  Span span;   // the whole statement
  OutlineBlock body;
};
struct OutlineWhile {
  std::vector<NameSort> holes;
  Term condition;  // over the loop's own holes
  std::string title;
  Span span;       // the whole statement
  OutlineBlock body;
};
struct OutlineStmt {
  std::variant<OutlineSteps, OutlineForeach, OutlineWhile> node;
};

struct OutlineHandler {
  HandlerWhen when = HandlerWhen::Before;
  std::string action;
  std::vector<OutlinePattern> patterns;
  OutlineBlock body;
};

// One `require final`: each is asserted on its own, so that a no-plan names the one it needs.
struct FinalPart {
  Term condition;
  Span span;           // the statement, as the other requirements' spans
  Span conditionSpan;  // the condition alone, for diagnostics about its terms
};

struct LoweredOutline {
  std::string name;
  std::string signature;  // `thesis(r: Region, s: Region)`
  Span span;
  std::vector<OutlineParam> params;
  std::vector<OutlinePiece> pieces;
  OutlineBlock body;
  std::vector<OutlineHandler> handlers;
  Term final;      // conjunction of `require final` (true when there is none)
  std::vector<FinalPart> finalParts;
};

}  // namespace tampc::wp
