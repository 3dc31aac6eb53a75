#pragma once
// The last step of a no-plan's explanation. Conflict analysis may find that an earlier
// iteration's requirement (a `where` such as the thesis's size rule) left only choices that all
// lead into the conflict named (labels.h, `Label::restriction`); whether it is the one to drop is
// not known there, since the choices it excluded were never tried. Here the outline is planned
// once more without it.
//
// Expects: a no-plan answer of `program` with a restriction, and the search's inputs. Guarantees:
// the answer names the restriction (with the iteration no run gets past kept) only when the
// search without it, no larger than the first (its backtracks and 50 more; a count, so the answer
// does not depend on the machine's speed) and never longer than the time `--timeout` leaves,
// found a plan or failed at another place; otherwise the answer is unchanged. The restriction is cleared in any
// case, so it never reaches a caller.
#include <map>
#include <string>

#include "runtime/planner.h"

namespace tampc::runtime {

// `program` with every assert written at `span` (one clause, in every piece and handler) made
// `skip`: the outline as if that clause were not written.
OutlineProgram withoutAssertsAt(const OutlineProgram& program, frontend::Span span);

void tryRestriction(PlanOutcome& outcome, const OutlineProgram& program, const smt::WorldView& view,
                    const State& initial, const std::map<std::string, smt::Value>& bindings, const PlanOptions& options,
                    const frontend::SourceManager& sources);

}  // namespace tampc::runtime
