#pragma once
// Facts about guarded-command blocks that the search needs: a block's asserts as wp conjuncts,
// its effects alone, what it reads and writes, and how a requirement depends on an Int state
// variable. All are syntactic walks of the IR (wp/gcl.h); none reads a state or a world.
//
// Expects: blocks as the cursor yields them (calls inlined with their bodies, holes renamed per
// instance). Guarantees: each answer is conservative in the direction its comment says (a block
// "writes" every symbol it may write under some values of its holes; "anti-monotone" only when
// every occurrence provably is), so the search may rely on them for soundness.
#include <set>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "frontend/source.h"
#include "runtime/labels.h"
#include "runtime/unroll.h"
#include "smt/budget.h"
#include "wp/formula.h"
#include "wp/gcl.h"

namespace tampc::runtime {

// One conjunct of a block's wp: for an assert C, wp(prefix, C) with the prefix the commands
// before it without their asserts (wp is conjunctive and an assert only adds its condition, so
// the block's wp is exactly the conjunction of these). An `if` is one command whose inner
// asserts stay inside its wp.
struct AssertSite {
  wp::Term term;
  frontend::Span span;
  wp::gcl::AssertKind kind;
  std::string origin;
};

// The asserts of blocks, each computed once per block up to the names of its holes: the
// iterations of a loop give blocks that differ only there, and wp is most of the cost of
// preparing a segment, so a block's asserts are computed with its holes named by position and
// renamed for each use.
class AssertCache {
 public:
  // A block's wp is computed assert by assert, each over the commands before it, so a segment of
  // thousands of calls takes seconds here before any query: with a budget (smt/budget.h) the
  // clock is read per assert, and LimitReached ends the search (the cache is then not used again).
  void setBudget(smt::Budget* budget) { budget_ = budget; }
  std::vector<AssertSite> of(const wp::gcl::Block& block);

 private:
  std::unordered_map<wp::gcl::Block, std::vector<AssertSite>, wp::gcl::BlockHash> byShape_;
  smt::Budget* budget_ = nullptr;
};

// The block's effects alone: regressing a later requirement through a segment must not repeat
// the segment's own asserts, which are conjuncts of its query already.
wp::gcl::Block effectsOf(const wp::gcl::Block& block);

// Top-level conjunctions as separate terms; `true` parts are dropped.
void splitConjuncts(const wp::Term& t, std::vector<wp::Term>& out);

bool readsSymbol(const wp::Term& t, const std::string& name);
// Whether `t` reads an Int state cell (which has no finite domain to open).
bool readsIntState(const wp::Term& t);
// Whether `t` reads a state cell of an element of `sort` other than `element`.
bool readsOtherElements(const wp::Term& t, wp::BaseSort sort, const wp::Term& element);

// Whether `t` grows (weakly) with the Int state variable `name`: a sum of it and of terms that
// do not read it.
bool growsWith(const wp::Term& t, const std::string& name);
// Whether a larger value of `name` can only make `t` false (at `positive` polarity): every
// occurrence is on the growing side of an upper bound, as in `traveled + length(?p) < max`.
// Then a conflict at value v is a conflict at every value >= v.
bool antiMonotone(const wp::Term& t, const std::string& name, bool positive = true);

// The symbols a block may write, under any values of its holes.
void writtenSymbols(const wp::gcl::Block& block, std::set<std::string>& out);
// The cells a block assigns (`loc(?o#3)`, `robot`, in order of first write) and the symbols it
// updates for every argument at once.
void writeTargets(const wp::gcl::Block& block, std::vector<wp::Term>& assigned, std::set<std::string>& updated);
// Whether every write of `block` to a state function with an argument of the loop's element
// sort is at the element itself, apart from the loop's own `remaining` set; collects the symbols
// written.
bool writesOnlyAtElement(const wp::gcl::Block& block, const wp::Term& element, const std::string& remaining,
                         std::set<std::string>& written);
// The `require always` conditions a block asserts, with where they are written.
void alwaysConditions(const wp::gcl::Block& block, std::vector<std::pair<wp::Term, frontend::Span>>& out);
// The element hole of a foreach iteration's first segment: the `?x` of its
// `#remaining(?x) := false`; none in a later segment of a cut body.
std::optional<wp::Term> iterationElement(const wp::gcl::Block& block, const std::string& remaining);

// Whether `reqs` tell elements of the sort `element` apart by a world function applied to one
// (the thesis's `size(o2) <= size(o)`), other than to the one named `except`.
bool appliesWorldFunctionTo(const std::vector<Requirement>& reqs, wp::BaseSort element, const std::string& except);
// The requirements on the loop element's own cells and on state no element indexes, after
// `renaming` (which may fix the element): an iteration checked on its own, whatever the other
// elements' iterations do.
std::vector<Requirement> ownRequirements(const std::vector<Requirement>& reqs, const Renaming& renaming,
                                         wp::BaseSort sort, const wp::Term& element);

}  // namespace tampc::runtime
