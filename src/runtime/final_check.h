#pragma once
// The check of a plan the planner found, before anything prints it: tampc never prints a plan
// that was not checked independently of how it was found.
//
//   - A plan of the stdlib's steps alone (move, pickup, place, run) is replayed by the physical
//     checker (checker.h) with the options the outline implies (checkOptionsFor).
//   - A plan with CallSteps (user actions, plan.h) needs the outline's own action definitions to
//     be replayed; the physical checker reports each CallStep as `unsupported`. Such a plan goes
//     to the outline-aware replay through ONE hook, `replayAgainstOutline` in final_check.cpp,
//     where `checkOutlinePlan` (src/runtime/replay*.h, issue 18) is to be called. Until it is,
//     the hook answers "cannot be checked", and the plan is not printed (exit 3).
#include <cstddef>
#include <string>
#include <vector>

#include "frontend/ast.h"
#include "runtime/checker.h"
#include "runtime/plan.h"
#include "runtime/planner_setup.h"

namespace tampc::runtime {

struct FinalCheck {
  enum class Kind {
    Valid,      // checked and accepted
    Rejected,   // checked and rejected: a bug in tampc (exit 4)
    Unjudged,   // the checker met something it cannot judge (a `unsupported` violation; exit 4)
    Unchecked,  // no checker can replay this plan yet (exit 3)
  };
  Kind kind = Kind::Valid;
  std::vector<Violation> violations;  // Rejected, Unjudged
  std::string reason;                 // Unchecked: a sentence, e.g. "step 5 calls `wash`, ..."
};

// `unit` and `outline` are the checked AST `prepared` was made of; `plan` was found for it.
FinalCheck checkFoundPlan(const frontend::ast::Unit& unit, const frontend::ast::Decl& outline,
                          const PreparedOutline& prepared, const Plan& plan);

}  // namespace tampc::runtime
