#pragma once
// The parts of Solver and ValidityChecker that need Z3, behind abstract classes. Their
// implementations, and every file that includes z3++.h, are in a module (src/smt/z3/) that is
// loaded on the first query that reaches Z3, not linked: a linked libz3 is mapped and its static
// initialisers run at every process start, which cost 1.5-2 ms (measured, Release, best of 30:
// `tampc --version` 8.0 ms linked, 6.0 ms with the module; a 20-object thesis plan 34.9 against
// 33.4 ms), and most planner runs never ask Z3 (the finite search of ground_solve.h decides them).
//
// The module's references to our own code (GroundQuery, wp::Term, ...) resolve against the
// executable that loads it, which exports its symbols (src/smt/CMakeLists.txt). No folder but
// src/smt knows about the split.
#include <memory>
#include <string>
#include <vector>

#include "smt/ground.h"
#include "smt/ground_solve.h"
#include "smt/solver.h"
#include "smt/validity.h"
#include "wp/formula.h"

namespace tampc::smt {

// What decideGround leaves of a Solver's queries (TooLarge), encoded as solver.h describes, on
// one Z3 context and one solver kept for the Solver's lifetime.
class Z3ResidualSolver {
 public:
  virtual ~Z3ResidualSolver() = default;
  // `residual` has a root for every conjunct of `query`; `resourceLimit` 0 is none. An error
  // inside Z3 answers Unknown with Z3's message as the reason.
  virtual SolveResult solve(GroundQuery& query, const GroundAnswer& residual, unsigned resourceLimit,
                            unsigned timeLimitMs = 0) = 0;
};

// Z3's answer on a claim (validity.h), before its counterexample is printed.
struct Z3Answer {
  Verdict verdict = Verdict::Unknown;
  std::vector<std::string> values;  // Fails: the model's value of each term asked for, in order
  std::string reason;               // Unknown: why, in the user's terms (`timeout`)
};

// One Z3 context and solver for a ValidityChecker's claims.
class Z3ValidityChecker {
 public:
  virtual ~Z3ValidityChecker() = default;
  // Whether `claim` holds wherever `axioms` do; when it fails, the values of `shown` in the model.
  virtual Z3Answer check(const std::vector<wp::Term>& axioms, const wp::Term& claim,
                         const std::vector<wp::Term>& shown) = 0;
  // The value of `t` in the model of the last check that failed (with model completion), as
  // Z3Answer::values prints it; empty when there is no such model.
  virtual std::string evaluate(const wp::Term& t) = 0;
};

struct Z3Backend {
  std::unique_ptr<Z3ResidualSolver> (*makeResidualSolver)(const SolverOptions& options);
  std::unique_ptr<Z3ValidityChecker> (*makeValidityChecker)(unsigned timeoutMs);
};

// The module's factories, loading it on the first call; throws std::runtime_error (naming the
// module and dlerror()'s reason) when it cannot be loaded.
const Z3Backend& z3Backend();

}  // namespace tampc::smt

// The module's one exported entry point, looked up by this name.
extern "C" const tampc::smt::Z3Backend* tampc_z3_backend();
