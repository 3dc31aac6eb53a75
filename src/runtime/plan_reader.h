#pragma once
// Reading a stored JSON plan (docs/plan-format.md) back into a Plan, with entity names resolved
// against the world. Every problem is an E0504 diagnostic at the offending JSON text: syntax
// errors, missing or unknown fields, values of the wrong type, names that denote no entity of
// the expected kind, and a `total_length` that differs from the sum of the move lengths.
//
// Only the format is checked here; whether the steps obey the world rules is the checker's
// question (checker.h), so a plan that breaks them reads fine.
#include <optional>
#include <vector>

#include "frontend/diagnostics.h"
#include "runtime/plan.h"
#include "world/world.h"

namespace tampc::runtime {

struct StoredPlan {
  Plan plan;  // `strategy` is empty: the JSON format does not record it
  // Where things are written, so that a checker violation can point at its step.
  frontend::Span root;                   // the whole plan object
  frontend::Span steps;                  // the `steps` array
  std::vector<frontend::Span> stepSpans;  // one per step, the step's object
};

// `file` must be registered in `sources`. Returns nothing after reporting at least one error.
std::optional<StoredPlan> readPlanJson(frontend::FileId file, const frontend::SourceManager& sources,
                                       const world::World& world, frontend::Diagnostics& diags);

}  // namespace tampc::runtime
