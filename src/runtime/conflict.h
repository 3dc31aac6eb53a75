#pragma once
// Conflict analysis: a failed segment's conflict generalised into a *nogood*, a condition on the
// state at the segment's start under which no completion of the outline exists from its
// position. The kinds, strongest first (docs/planner.md has a table):
//   - the whole segment fails on every state (every finite cell open);
//   - an element still to come can never be done (stuckElementNogood);
//   - the remaining elements as a set (symmetricNogood);
//   - cell by cell: the cells the refutation reads, each dropped where it can be, kept up to a
//     world function of its value where that suffices, an upper-bounded Int as a lower bound.
//
// Expects: the segment failed on `state` with unsat core `core` (label ids) over `base` and the
// requirements learned at its position. Guarantees: every nogood returned is proved, by refuting
// the requirements on every state it describes (the cells it does not name open), so learning it
// never loses a plan; `symbols` names every state symbol it reads, for backjumping. No nogood
// when the core holds a blocking clause (tied to one concrete state) or a proof runs out of
// budget.
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "frontend/source.h"
#include "runtime/cursor.h"
#include "runtime/labels.h"
#include "runtime/planner.h"
#include "runtime/query.h"
#include "runtime/refute.h"

namespace tampc::runtime {

struct Nogood {
  NogoodKind kind = NogoodKind::CellByCell;
  wp::Term term;
  std::set<std::string> symbols;
  std::size_t label = 0;  // the requirement to name when this conflict ends the search
};

struct Conflict {
  const Segment& segment;
  const State& state;                       // at the segment's start
  const std::vector<Requirement>& base;     // the segment's own requirements
  const std::vector<Requirement>& learned;  // those learned at its position
  const std::vector<std::size_t>& core;
};

// One condition of a nogood on a state cell: equal to a value, mapped by a chain of world
// functions to an entity (`region(base(loc(o))) == r2`), or, for an Int that the requirements
// only bound from above, at least a value.
struct Literal {
  enum class Kind { Equals, MapsTo, AtLeast };
  Kind kind = Kind::Equals;
  Cell cell;
  std::vector<frontend::Builtin> chain;  // MapsTo
  smt::Value value;                      // the cell's value, or the chain's image
};

// A sort whose entities a refutation treats alike, so that a nogood need not name them; but
// `fixed`, which it names and must go on naming (a world function applies to it).
struct Alike {
  wp::BaseSort sort;
  std::optional<smt::Value> fixed;
};

class ConflictAnalysis {
 public:
  ConflictAnalysis(Refuter& refuter, QueryBuilder& queries, Labels& labels, const frontend::SourceManager& sources,
                   std::array<bool, kNogoodKinds> enabled = {true, true, true, true})
      : refuter_(refuter), queries_(queries), labels_(labels), sources_(sources), enabled_(enabled) {}

  // The nogood of the strongest enabled kind that applies. It holds on the conflict's state (an
  // internal error otherwise: a nogood that excludes the state it came from would be wrong).
  std::optional<Nogood> analyze(const Conflict& c);

  // The kinds, each on its own (analyze tries them in order).
  std::optional<Nogood> wholeSegmentNogood(const Conflict& c, std::vector<OpenCell> open, std::vector<Requirement> reqs);
  std::optional<Nogood> stuckElementNogood(const Conflict& c);
  std::optional<wp::Term> symmetricNogood(const Conflict& c, const std::vector<Requirement>& reqs,
                                          const std::vector<Literal>& literals, std::size_t label);
  std::optional<Nogood> cellByCellNogood(const Conflict& c, std::vector<OpenCell> open,
                                         const std::vector<Requirement>& reqs, CellSet tried);

 private:
  std::vector<Literal> literalsOf(const Conflict& c, const CellSet& reads, const std::vector<Requirement>& reqs,
                                  std::set<std::size_t>& bounds) const;
  std::size_t labelOf(const Conflict& c, const std::vector<Requirement>& reqs, const std::set<std::size_t>& bounds) const;
  Nogood nogoodFrom(const Conflict& c, const std::vector<OpenCell>& open, const std::vector<Requirement>& reqs,
                    const CellSet& reads, std::optional<Alike> alike = std::nullopt);
  std::optional<wp::Term> anonymousElements(const Conflict& c, const std::vector<Literal>& literals,
                                            const std::vector<wp::Term>& conditions, const Alike& alike);

  Refuter& refuter_;
  QueryBuilder& queries_;
  Labels& labels_;
  const frontend::SourceManager& sources_;
  std::array<bool, kNogoodKinds> enabled_;
  bool enabled(NogoodKind kind) const { return enabled_[static_cast<std::size_t>(kind)]; }
  std::optional<Nogood> kindOf(NogoodKind kind, std::optional<Nogood> nogood) const;
  std::optional<Nogood> strongest(const Conflict& c);
};

}  // namespace tampc::runtime
