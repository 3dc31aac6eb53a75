#pragma once
// Reading a stored JSON plan (docs/plan-format.md) back into a Plan, with entity names resolved
// against the world. Both versions are read: version 2 (`"version": 2`, steps of any action,
// a call as `{"action": "wash", "args": {"m": "washer"}}`) and version 1 (no `version` field,
// the four stdlib steps only). Every problem is an E0504 diagnostic at the offending JSON text:
// syntax errors, an unknown version, missing or unknown fields, values of the wrong type, names
// that denote no entity of the expected kind, and a `total_length` that differs from the sum of
// the move lengths.
//
// A call's argument names resolve by the sort of the action's parameter when the caller passes
// the outline's action signatures (`tampc check` with an outline); without them, or for an
// action or parameter the signatures lack, a name is looked up among every kind of entity, and a
// name two kinds share is rejected as ambiguous. Only the format is checked here; whether the
// steps obey the world rules, or the action exists and takes these arguments, is the checker's
// question (checker.h), so a plan that breaks them reads fine.
#include <optional>
#include <vector>

#include "frontend/diagnostics.h"
#include "runtime/action_signature.h"
#include "runtime/plan.h"
#include "world/world.h"

namespace tampc::runtime {

struct StoredPlan {
  Plan plan;  // `strategy` is empty: the JSON format does not record it
  // Where things are written, so that a checker violation can point at its step.
  frontend::Span root;                   // the whole plan object
  frontend::Span steps;                  // the `steps` array
  std::vector<frontend::Span> stepSpans;  // one per step, the step's object
  // One per step: for a CallStep, the span of each argument's value, in CallStep::args order;
  // empty for the other steps.
  std::vector<std::vector<frontend::Span>> argSpans;
  int version = 2;  // the file's format version: 1 when it has no `version` field
};

// `file` must be registered in `sources`. `actions`, when given, are the signatures of the
// outline the plan is for (actionSignatures); a call's arguments then come out in parameter
// order. Returns nothing after reporting at least one error.
std::optional<StoredPlan> readPlanJson(frontend::FileId file, const frontend::SourceManager& sources,
                                       const world::World& world, frontend::Diagnostics& diags,
                                       const ActionSignatures* actions = nullptr);

}  // namespace tampc::runtime
