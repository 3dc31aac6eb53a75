#pragma once
// The planner's solver: decides a grounded query (ground.h) and returns hole values or an unsat
// core of tracked conjuncts. Propagation and small finite search (ground_solve.h) decide most
// queries; the rest go to Z3 through this interface, so no other folder sees Z3.
//
// Z3 use (DESIGN.md §4, measured): the Z3 code is a module, loaded with libz3 on the first query
// that needs Z3 (z3_backend.h: linked, libz3 cost every process ~2 ms at start; now a run that
// never needs Z3 never pays); one context per Solver, made by its first such query; one solver
// made from the `smt` tactic, reused with push/pop (~0.5 ms per query, against ~6 ms for a fresh
// default solver). Each conjunct is asserted as a tracked assertion, so Z3's unsat core names
// conjuncts.
//
// The Z3 encoding: a hole is an Int constant that indexes its domain (0 <= h < |domain|); each
// conjunct becomes the disjunction, over the assignments of its own holes that make it true, of
// the conjunction of those equalities (a finite table, computed by evaluation). So Z3 sees
// quantifier-free Boolean combinations of small-range integer equalities: exactly the part of
// the query grounding could not decide. A conjunct whose table would exceed `tableLimit` rows
// (one over many holes, such as a learned requirement over open cells) is encoded node by node
// instead, each Lookup a choice among the argument tuples its holes can produce.
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "smt/ground.h"

namespace tampc::smt {

struct GroundAnswer;
class Z3ResidualSolver;

enum class Status { Sat, Unsat, Unknown };
const char* statusName(Status status);  // "sat", "unsat", "unknown"

struct SolveResult {
  Status status = Status::Unknown;
  std::string reason;               // Unknown: why (`timeout`, `too large to ground`)
  std::vector<Value> model;         // Sat: one value per hole of the query
  std::vector<std::size_t> core;    // Unsat: labels of a minimal set of conjuncts that conflict
  bool usedZ3 = false;
};

struct SolverOptions {
  unsigned timeoutMs = 0;               // per Z3 query; 0 = none
  std::size_t effortLimit = 200000;     // assignments tried without Z3 before asking Z3
  std::size_t tableLimit = 256;         // largest assignment table of one conjunct for Z3
  std::size_t valueLimit = 1u << 16;    // node by node: most argument tuples of one Lookup
  bool alwaysZ3 = false;                // propagate, but leave every search to Z3 (tests compare)
  bool alwaysStructural = false;        // with alwaysZ3: encode every conjunct node by node, no tables
  bool bitVectors = false;              // entities as Z3 bit-vectors, not integers (z3_residual_solver.cpp)
  std::size_t groundMemoryMB = kDefaultGroundMemoryMB;  // the memory budget of one query (budget.h)
};

struct SolverStats {
  std::size_t queries = 0;    // solve()
  std::size_t checks = 0;     // check()
  std::size_t z3Queries = 0;  // of either, those that reached Z3
};

class Solver {
 public:
  explicit Solver(SolverOptions options = {});
  ~Solver();
  Solver(const Solver&) = delete;
  Solver& operator=(const Solver&) = delete;

  // Decides the conjunction of every conjunct of `query`.
  SolveResult solve(GroundQuery& query);
  // Only whether it is satisfiable, without model or core; the finite search tries at most
  // `effortLimit` assignments before it asks Z3, and Z3 spends at most `resourceLimit` of its
  // resource units (deterministic, unlike a timeout) before it answers Unknown. For conflict
  // analysis, which asks many such questions and may take Unknown for "no".
  // `timeLimitMs` (0: none) bounds the Z3 call's wall time too: Z3's resource units are
  // deterministic but not equally long (one query of conflict analysis ran 26 s to 18.8M units).
  Status check(GroundQuery& query, std::size_t effortLimit, unsigned resourceLimit, unsigned timeLimitMs = 0);
  const SolverStats& stats() const { return stats_; }

 private:
  SolveResult solveWithZ3(GroundQuery& query, const GroundAnswer& residual, unsigned resourceLimit = 0,
                          unsigned timeLimitMs = 0);

  SolverOptions options_;
  SolverStats stats_;
  std::unique_ptr<Z3ResidualSolver> z3_;
};

}  // namespace tampc::smt
