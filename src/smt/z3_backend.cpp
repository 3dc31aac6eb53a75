#include "smt/z3_backend.h"

namespace tampc::smt {

const Z3Backend& z3Backend() { return *tampc_z3_backend(); }

}  // namespace tampc::smt
