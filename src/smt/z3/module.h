#pragma once
// The factories the module's entry point (module.cpp) hands to tampc_smt (z3_backend.h), each
// defined beside the class it makes.
#include <memory>

#include "smt/z3_backend.h"

namespace tampc::smt {

std::unique_ptr<Z3ResidualSolver> makeZ3ResidualSolver(const SolverOptions& options);
std::unique_ptr<Z3ValidityChecker> makeZ3ValidityChecker(unsigned timeoutMs);

}  // namespace tampc::smt
