#include "smt/z3/module.h"

extern "C" const tampc::smt::Z3Backend* tampc_z3_backend() {
  static const tampc::smt::Z3Backend backend{tampc::smt::makeZ3ResidualSolver, tampc::smt::makeZ3ValidityChecker};
  return &backend;
}
