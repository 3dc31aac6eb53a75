#pragma once
// The incremental planner (DESIGN.md §4): walks an outline's program (unroll.h) on the concrete
// state, one segment (a loop iteration's body, or the steps between loops) at a time. Each
// segment is one query, ∃ holes · ∧ wp(prefix, C) over every assert C of the segment (the
// action's `requires`, the call's `where`, `require path` per Path hole, `require always` after
// every step, the foreach element's membership, and `require final` in the last segment),
// grounded on the concrete state and decided by smt::Solver. The model fills the holes; the
// planner executes the segment's effects on the state and records the plan steps (step_recorder.h).
//
// Search: depth-first over segments. When a segment has no solution, its unsat core becomes a
// *nogood* over the segment's start state: the state cells the core reads, generalised by
// opening cells as holes (a cell is dropped when the core stays unsatisfiable whatever value
// its invariant allows: any value of its sort, or for a Base that only moves along routes, the
// bases reachable from its start; a cell that must stay may still be needed only up to a world
// function of its value, `base(loc(o)) == b4`), with an Int state variable that the
// requirements only bound from above kept as a lower bound (`traveled >= 90`). In a foreach
// iteration the nogood is first tried over the loop's elements as a set, `forall x.
// #remaining(x) ==> P(x)` with P what the remaining elements share, and kept when the
// position's requirements are unsatisfiable on every state it describes: then one conflict
// covers every order of the elements, not one subset. These checks are decided by the finite
// search and, past its effort, by Z3 under a deterministic resource limit (an undecided check
// only makes the nogood weaker, never wrong). Parents that cannot write any cell of the
// nogood are jumped over (conflict-directed backjumping); when none can, no plan exists. The
// first parent that can learns ¬wp(its effects, nogood) as a requirement of its position, which
// excludes every choice that leads into the same conflict. Where that is not sound (the failed
// segment was reached by a decision that depends on the state: a `while exists` test, a
// `foreach` whose set reads state, or the core holds a blocking clause) the planner blocks the
// previous choice instead (a blocking clause): plain chronological backtracking. Either way the
// search is complete: when the first segment runs out of choices, no plan exists under the
// outline; a --max-backtracks or --timeout limit answers Unknown, never NoPlan.
//
// At the first conflict two checks may end the search at once (docs/planner.md): a segment the
// outline must reach fails on every state, or the least travel every plan must drive, a lower
// bound summed over the loop iterations' cheapest choices, already breaks a `require always`
// bound on it.
//
// Each of these is a part of its own (docs/planner.md, "The parts"): the cursor (cursor.h),
// labels (labels.h), the query setup (query.h), refutation (refute.h), conflict analysis
// (conflict.h), the preflight (preflight.h), the least travel (travel.h), execution
// (execute.h), explanations (explain.h) and the stdlib's physics (stdlib_model.h); planner.cpp
// holds only the search loop that calls them.
#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "frontend/source.h"
#include "runtime/cursor.h"
#include "runtime/labels.h"
#include "runtime/plan.h"
#include "runtime/plan_writer.h"
#include "runtime/state.h"
#include "runtime/unroll.h"
#include "smt/solver.h"

namespace tampc::runtime {

// The kinds of nogood conflict analysis makes (conflict.h), strongest first.
enum class NogoodKind { WholeSegment, StuckElement, Symmetric, CellByCell };
inline constexpr std::size_t kNogoodKinds = 4;

// Where the search is, for a progress display: the planner reports it before each query (it does
// no I/O; the CLI decides whether and how often to draw it).
struct Progress {
  std::size_t depth = 0;               // segments executed on the current path
  const ForeachNode* loop = nullptr;   // the innermost foreach around the segment tried, if any
  std::size_t iteration = 0;           // of `loop`, from 1
  std::size_t iterations = 0;          // elements of `loop`
  std::size_t backtracks = 0;          // so far
};

// Nogoods one search proved, for a later search of the same outline under a bound that is only
// tighter (the optimizer's rounds, optimize.h): each is a requirement of its position there too,
// since a state from which no completion exists under the weaker bound has none under the
// stronger. Kept with its label, so the later search can name it like its own.
struct LearnedNogoods {
  struct Entry {
    Position position;
    wp::Term term;  // over the state at the position's start, holes existential
    Label label;    // its ids into the earlier search's labels cleared
  };
  std::vector<Entry> entries;
  std::map<std::string, smt::Value> constants;  // the entity constants they mention (query.h)
};

struct PlanOptions {
  std::function<void(const Progress&)> progress;  // called before each query; may be empty
  std::optional<std::uint64_t> maxBacktracks;  // none = unlimited
  // Queries and conflict analysis's checks, looked at when the search backtracks: a bound on
  // its work that, unlike a clock, does not move with the machine's load. None = unlimited.
  std::optional<std::uint64_t> maxWork;
  std::optional<double> timeoutSeconds;        // the whole search
  smt::SolverOptions solver;
  bool learn = true;                 // learn nogoods; false = blocking clauses only (for tests)
  bool boundTravel = true;           // a bound the least travel breaks ends the search; false = by search alone (for tests)
  std::array<bool, kNogoodKinds> nogoods{true, true, true, true};  // by NogoodKind; off = not tried (for tests)
  std::size_t whileLimit = 10000;    // iterations of one `while exists` before giving up
  bool triesRestrictions = true;     // a no-plan tries the outline without a restriction it may name (restriction.h)
  // Measure the least travel before the first segment rather than at the first conflict: for a
  // bound known to be tight (the optimizer's rounds), where the first conflict would otherwise
  // come only at the last iteration, after every order has been tried once.
  bool travelFirst = false;
  // When set: the search starts with these nogoods learned, and adds those it learns. Only for a
  // program whose plans are among those of the program that learned them (optimize.h).
  LearnedNogoods* keepLearned = nullptr;
};

struct PlanStats {
  std::size_t segments = 0;    // queries answered sat and executed
  std::size_t backtracks = 0;
  std::size_t learned = 0;     // nogoods learned as requirements of earlier segments
  std::array<std::size_t, kNogoodKinds> nogoods{};  // made, by NogoodKind (not printed; for tests)
  std::size_t queries = 0;     // one per segment tried
  std::size_t checks = 0;      // conflict analysis's satisfiability checks
  std::size_t z3Queries = 0;   // of both, those that reached Z3
  double seconds = 0;          // wall-clock time of the search
};

struct PlanOutcome {
  enum class Kind { Found, NoPlan, Unknown };
  Kind kind = Kind::Unknown;
  Plan plan;
  State finalState;
  NoPlan noPlan;  // when not Found
  PlanStats stats;
  // The least travel (travel.h) when the search measured it: no plan travels less.
  std::optional<std::int64_t> leastTravel;
};

// `bindings` gives every outline parameter its value. `world` must be the one `view` was made
// of; `initial` the state from initialState. Throws smt::GroundError for outlines the grounder
// cannot handle.
PlanOutcome planIncremental(const OutlineProgram& program, const smt::WorldView& view, const State& initial,
                            const std::map<std::string, smt::Value>& bindings, const PlanOptions& options,
                            const frontend::SourceManager& sources);

}  // namespace tampc::runtime
