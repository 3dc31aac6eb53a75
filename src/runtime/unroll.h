#pragma once
// Unrolling an outline (DESIGN.md §3-§4): the outline's statement tree, with the lowered
// straight-line pieces (wp/lower.h) at its leaves, and a cursor that walks it on a concrete
// state, yielding one *segment* at a time: the guarded commands the planner solves as one query.
//
// Expects: a wp::LoweredOutline (wp/outline.h), the only input; the runtime reads no AST, and
// every term (loop conditions, `require final`) is the one wp lowered. Guarantees: the program's
// tree has the IR tree's shape and titles, with what only the runtime needs added:
//   - A piece (straight-line calls) is one segment, cut before every call that has a `before`
//     handler and after every call that has an `after` handler; the handler's body runs in
//     between with its patterns bound to the call's arguments (calls inside handlers do not
//     trigger handlers).
//   - `foreach x in S where C` fixes its set when it starts: a synthetic state function
//     `#remaining<N>: S -> Bool` is set to C at the start (in the first iteration's segment), and
//     each iteration begins with a fresh element hole ?x#k, `assert #remaining<N>(?x#k)` and
//     `#remaining<N>(?x#k) := false`. So the element is chosen by the solver and, being state,
//     regresses through wp like everything else.
//   - `while exists ?h. C { B }`: each iteration is a segment that starts with the holes and
//     `assert C`; the loop ends when C has no solution.
//   - A hole chosen in one segment of a cut piece and used in a later one (`?slot` of
//     `findPlace` used by `place` after a `before pickup` handler), and the element of a loop
//     whose body is cut, are *carried*: the choosing segment assigns the hole to a synthetic
//     state variable, which the later segments read. Being state, a carried choice regresses
//     through wp like everything else, so a later segment's conflict is learned by the segment
//     that made the choice.
//   - An outline `if` stays inside its piece, so it is solved in one segment with its choice
//     holes (`?ifK_j`, wp/lower.h), which introducedHoles finds like any other; the frontend
//     keeps loops and handled calls out of its branches (E0230, E0231), so no cut falls inside.
// Every segment instance renames its holes `?h` to `?h#k` (k unique per instance), so holes of
// different iterations never meet when the planner regresses one segment's failure into another.
#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "frontend/source.h"
#include "runtime/action_signature.h"
#include "runtime/state.h"
#include "wp/gcl.h"
#include "wp/outline.h"
#include "wp/subst.h"

namespace tampc::runtime {

struct ProgramNode;
using ProgramBlock = std::vector<ProgramNode>;

struct StepsNode {
  const wp::OutlinePiece* piece = nullptr;
  std::size_t index = 0;   // of the piece, for OutlineProgram::carriers
  bool inHandler = false;  // its calls trigger no handlers
  std::vector<wp::NameSort> holes;  // introducedHoles(piece->body), once for every instance
  // The holes of earlier pieces this one uses (`?s` chosen before a loop, used inside it), with
  // the carrier it reads them from.
  std::map<std::string, std::string> reads;
};
struct ForeachNode {
  std::string var;
  wp::Sort sort;
  wp::Term where;       // true when the loop has none
  bool staticSet = true;  // the set depends on no state, so its size is fixed
  std::string remaining;  // the synthetic state symbol
  std::string carrier;    // the element's synthetic state variable when the body is cut, else ""
  std::string title;      // `foreach o in Object where waiting0(o)` (the IR's)
  frontend::Span span;
  ProgramBlock body;
};
struct WhileNode {
  std::string title;   // `while exists ?x: Object. blocks(loc(?x), loc(o))` (the IR's)
  frontend::Span span;
  wp::Term condition;  // for the exit test, over the loop's own (unrenamed) holes
  std::vector<wp::NameSort> holes;
  ProgramBlock body;   // starts with the piece holding the holes and the condition
};
struct ProgramNode {
  std::variant<StepsNode, ForeachNode, WhileNode> node;
};

struct HandlerProgram {
  wp::HandlerWhen when = wp::HandlerWhen::Before;
  std::string action;
  std::vector<wp::OutlinePattern> patterns;
  ProgramBlock body;
};

struct OutlineProgram {
  std::string name;
  std::vector<wp::OutlineParam> params;
  wp::LoweredOutline lowered;  // owns the pieces the nodes point to
  ProgramBlock body;
  std::vector<HandlerProgram> handlers;
  wp::Term final;                 // conjunction of `require final`
  std::vector<wp::FinalPart> finalParts;
  std::vector<StateSymbol> synthetic;  // the `#remaining` sets and the carriers; start false/none
  // By piece index: the holes the piece chooses that later segments read, with their carriers
  // (every hole of a piece that handlers cut; holes of earlier pieces that later ones use).
  std::map<std::size_t, std::map<std::string, std::string>> carriers;
  // The declared parameters of every action of the unit, which the IR's calls do not carry; the
  // planner names a CallStep's arguments with them (step_recorder.h). buildProgram leaves it
  // empty; prepareOutline (planner_setup.h) fills it from the checked unit.
  ActionSignatures actions;
};

// Builds the program of one lowered outline (wp::lowerUnit ran without errors). It cannot fail:
// the IR names every piece it uses.
OutlineProgram buildProgram(wp::LoweredOutline outline);
// `program` built again after `edit` changed the body of every piece (and so every handler), with
// its action signatures kept: the outline with a clause dropped or a bound added.
OutlineProgram rebuiltWith(const OutlineProgram& program, const std::function<void(wp::gcl::Block&)>& edit);

// Replaces variables and holes in every term of a block (the instance renaming).
struct Renaming {
  std::map<std::string, wp::Term> vars;
  std::map<std::string, wp::Term> holes;
};
wp::gcl::Block rename(const wp::gcl::Block& block, const Renaming& renaming);
wp::Term rename(const wp::Term& term, const Renaming& renaming);
// The renaming as one substitution, for renaming many terms alike.
wp::Substitution substitutionOf(const Renaming& renaming);

// The holes a block mentions, in order of first mention, including those of inlined calls (a
// hole is declared by its first use: an `out` argument, an input argument, a `where`).
std::vector<wp::NameSort> introducedHoles(const wp::gcl::Block& block);

}  // namespace tampc::runtime
