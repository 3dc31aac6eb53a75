#pragma once
// Refutation with open cells: the decision procedure of conflict analysis, the preflight and the
// travel bound. A *cell* is one state symbol at argument values; *opening* it makes it a hole
// with the values it may take in some run, so "the requirements are unsatisfiable with these
// cells open" means they fail on every state that agrees with this one on the other cells.
//
// Expects: requirements over the state at a segment's start (labels.h); the invariants of the
// outline's state symbols (stdlib_model.h), which narrow what an open cell may hold. Guarantees:
//   - `refutes` answers true only when the requirements are unsatisfiable on every such state:
//     decided by the finite search and, past its effort, by Z3 under a deterministic resource
//     limit; running out answers false, which only makes a caller's nogood weaker, never wrong;
//   - a RecordingState records every cell a decision read, so a refutation is known to depend on
//     those cells only.
#include <cstddef>
#include <map>
#include <optional>
#include <set>
#include <vector>

#include "frontend/builtins.h"
#include "runtime/labels.h"
#include "runtime/query.h"
#include "runtime/state.h"
#include "smt/solver.h"

namespace tampc::runtime {

// Z3 resource units (about 5 per microsecond here, so a few seconds at most) for one decision
// of conflict analysis. Less makes the nogoods of the thesis's unsat cases too weak to end the
// search (at 1M, thesis.tp on 10 objects under 100 runs past 300 s instead of 28 s).
inline constexpr unsigned kAnalysisBudget = 20000000;
// The same for the preflight and the travel bound, which meet mostly satisfiable segments: a
// route that does not exist is found by the finite search alone.
inline constexpr unsigned kPreflightBudget = 200000;

// One cell of the state: a state symbol at argument values.
struct Cell {
  std::size_t symbol = 0;
  std::vector<smt::Value> args;
};

struct CellLess {
  bool operator()(const Cell& a, const Cell& b) const;
};
using CellSet = std::set<Cell, CellLess>;

// A cell opened as a hole: any value of its invariant, or (with a chain of world functions) any
// value the chain maps to the same entity as the cell's own value.
struct OpenCell {
  Cell cell;
  std::vector<frontend::Builtin> chain;
};

// A cell opened with the values it may take listed.
struct CellDomain {
  Cell cell;
  wp::Sort sort;
  std::vector<smt::Value> values;
};

// The state as a decision reads it: every cell the grounder and the decision procedure look at
// is recorded.
class RecordingState : public smt::StateView {
 public:
  explicit RecordingState(const State& state) : state_(state) {}
  smt::Value read(std::size_t symbol, std::span<const smt::Value> args) const override;
  std::optional<std::size_t> symbolId(const std::string& name) const override { return state_.symbolId(name); }
  const CellSet& reads() const { return reads_; }

 private:
  const State& state_;
  mutable CellSet reads_;
};

// The world functions that map one entity sort to another (`base` of a slot, `region` of a
// base), composed: each chain partitions the sort into the classes of values it maps alike.
// Longest (coarsest) chains first.
std::vector<std::vector<frontend::Builtin>> entityChains(wp::BaseSort sort);
// A value's image under a chain; undefined where a function meets a non-entity.
smt::Value applyChain(const smt::WorldView& view, smt::Value value, const std::vector<frontend::Builtin>& chain);

class Refuter {
 public:
  Refuter(QueryBuilder& queries, smt::Solver& solver, std::map<std::size_t, std::vector<smt::Value>> invariants)
      : queries_(queries), solver_(solver), invariants_(std::move(invariants)) {}

  // Every value a cell of `symbol` may take in any run: its invariant, else its sort's values.
  std::vector<smt::Value> cellValues(const State& state, std::size_t symbol) const;
  // The values an open cell ranges over, on `state`.
  std::vector<smt::Value> openDomain(const State& state, const OpenCell& open) const;
  // Whether a cell can be opened at all: an Int has no finite domain.
  static bool openable(const State& state, const Cell& cell);

  // Whether `reqs` are unsatisfiable on `state` with the `open` cells free; `reading` is the
  // view the query reads (a RecordingState of `state` to learn what it read).
  bool refutes(const State& state, const smt::StateView& reading, const std::vector<OpenCell>& open,
               const std::vector<Requirement>& reqs, unsigned z3Resources);
  bool refutes(const State& state, const std::vector<OpenCell>& open, const std::vector<Requirement>& reqs,
               unsigned z3Resources) {
    return refutes(state, state, open, reqs, z3Resources);
  }
  // The same with the open cells' values given.
  bool unsatisfiable(const smt::StateView& state, const std::vector<CellDomain>& open,
                     const std::vector<Requirement>& reqs, unsigned z3Resources);

  // Whether `reqs` are refuted with every finite cell they read open, opened round by round as an
  // opened cell brings in more. An Int cell has no finite domain to open: with `intsFixed` it
  // keeps its value, else a read of one means no. `open` ends with the cells opened.
  bool refutedWithReadsOpen(const State& state, const std::vector<Requirement>& reqs, std::vector<OpenCell>& open,
                            bool intsFixed, unsigned z3Resources);
  // Opens the cells the refutation of `reqs` reads, as many as keep it a refutation; `tried`
  // holds the cells tried so far. False when `reqs` are not refuted with `open` to begin with.
  // On true, `reads` holds the cells the refutation with the final `open` reads (each decision is
  // a deterministic function of the cells it reads, so a caller need not decide it again: on the
  // mutual-blocking thesis case one such decision took a third of the run, and was made three
  // times).
  bool openWhileRefuted(const State& state, const std::vector<Requirement>& reqs, std::vector<OpenCell>& open,
                        CellSet& tried, CellSet& reads);
  // The labels of `conflict` (a refuted subset of `own` and `kept`) that every conflict of `state`
  // needs, nothing open: dropping the requirement, with every one of `own` written at the same
  // place, leaves `own` and `kept` satisfiable. A conflict found with cells open, or one of
  // several minimal ones, may hold a requirement that this state does not need (a slot rule
  // where no slot is free anyway); naming a needed one says what to change for the state to go
  // through. `kept` (learned requirements) is never dropped.
  std::vector<std::size_t> neededLabels(const State& state, const Labels& labels, const std::vector<Requirement>& own,
                                        const std::vector<Requirement>& kept, const std::vector<Requirement>& conflict,
                                        unsigned z3Resources = kAnalysisBudget);
  // The labels of the first clause of `own` (every requirement written at the same place) that
  // is refuted on its own, nothing open; `own` is in the segment's order, so this is the first
  // step that cannot be done. Where no requirement is needed (several minimal conflicts:
  // `findPlace`'s `free(?slot)` and `place`'s `free(s)` under `require final` when the storage
  // has no free slot), the first that fails alone is the direct cause, and the solver's core
  // may not hold it. An effect whose arithmetic overflows comes before the `require final` that
  // reads its result.
  std::vector<std::size_t> aloneLabels(const State& state, const Labels& labels, const std::vector<Requirement>& own,
                                       unsigned z3Resources = kAnalysisBudget);
  // Drops every requirement the refutation does not need, last first.
  void minimise(const State& state, const std::vector<OpenCell>& open, std::vector<Requirement>& reqs,
                unsigned z3Resources = kAnalysisBudget);

 private:
  QueryBuilder& queries_;
  smt::Solver& solver_;
  std::map<std::size_t, std::vector<smt::Value>> invariants_;
};

}  // namespace tampc::runtime
