#include "smt/solver.h"

#include "smt/ground_solve.h"
#include "smt/z3_backend.h"

namespace tampc::smt {

const char* statusName(Status status) {
  switch (status) {
    case Status::Sat: return "sat";
    case Status::Unsat: return "unsat";
    case Status::Unknown: return "unknown";
  }
  return "unknown";
}

Solver::Solver(SolverOptions options) : options_(options) {}
Solver::~Solver() = default;

SolveResult Solver::solve(GroundQuery& query) {
  ++stats_.queries;
  std::vector<std::size_t> all(query.conjuncts().size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  std::size_t effort = options_.alwaysZ3 ? 0 : options_.effortLimit;
  GroundAnswer answer = decideGround(query, all, effort);
  if (answer.status == GroundAnswer::Status::Sat) {
    SolveResult result;
    result.status = Status::Sat;
    result.model = std::move(answer.model);
    return result;
  }
  if (answer.status == GroundAnswer::Status::Unsat) {
    // Start the minimisation from what propagation refuted, when that alone is refuted.
    std::vector<std::size_t> start = all;
    std::vector<std::size_t> refuted = answer.involved;  // `all` is the identity
    if (!answer.failed.empty()) {
      GroundAnswer failed = decideGround(query, answer.failed, effort);
      if (failed.status == GroundAnswer::Status::Unsat) {
        start = answer.failed;
        refuted.clear();
        for (std::size_t i : failed.involved) refuted.push_back(start[i]);
      }
    }
    SolveResult result;
    result.status = Status::Unsat;
    for (std::size_t i : minimizeCore(query, start, effort, refuted)) result.core.push_back(query.conjuncts()[i].label);
    return result;
  }
  return solveWithZ3(query, answer);
}

Status Solver::check(GroundQuery& query, std::size_t effortLimit, unsigned resourceLimit, unsigned timeLimitMs) {
  ++stats_.checks;
  std::vector<std::size_t> all(query.conjuncts().size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  GroundAnswer answer = decideGround(query, all, effortLimit);
  if (answer.status == GroundAnswer::Status::Sat) return Status::Sat;
  if (answer.status == GroundAnswer::Status::Unsat) return Status::Unsat;
  return solveWithZ3(query, answer, resourceLimit, timeLimitMs).status;
}

SolveResult Solver::solveWithZ3(GroundQuery& query, const GroundAnswer& residual, unsigned resourceLimit,
                                unsigned timeLimitMs) {
  ++stats_.z3Queries;
  if (!z3_) z3_ = z3Backend().makeResidualSolver(options_);
  return z3_->solve(query, residual, resourceLimit, timeLimitMs);
}

}  // namespace tampc::smt
