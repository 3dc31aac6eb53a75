#pragma once
// Plans and "no plan" answers as text and JSON (docs/plan-format.md). Both are canonical: the
// same plan always gives the same bytes, entities appear by name, and nothing depends on solver
// ids or hash order, so goldens can compare them.
#include <cstdint>
#include <optional>
#include <string>

#include "frontend/source.h"
#include "runtime/plan.h"
#include "world/world.h"

namespace tampc::runtime {

// Why an outline has no plan, as the planner found it (DESIGN.md §4).
struct NoPlan {
  enum class Kind { Unsat, Unknown };  // proven impossible / solver gave up (exit 1 / exit 3)
  Kind kind = Kind::Unsat;
  std::string outline;
  std::string reason;                      // a sentence: "no free slot of skladiste for o19"
  std::optional<std::uint64_t> iteration;  // 1-based loop iteration that failed, if any
  std::string requirement;                 // the requirement's source text, e.g. "free(?slot)"
  frontend::Span source;                   // where the requirement is written (may be invalid)
  // An earlier requirement that left only choices leading to this one (labels.h), not yet
  // shown to matter: the planner tries the outline without it (planner.cpp), then drops this.
  struct Restriction {
    frontend::Span source;
    std::string origin, requirement, where;
    std::string after;  // where the conflict it led into is: "iteration 2 of `foreach ...` (line 20)"
  };
  std::optional<Restriction> restriction;
};

// The version the JSON form records in its first field (docs/plan-format.md): 2 since plans
// hold calls of any action; a file without the field is version 1, the four stdlib steps only.
inline constexpr int kPlanJsonVersion = 2;

// The world names the domain and scene in the header; `plan.strategy` may be empty.
std::string writePlanText(const Plan& plan, const world::World& world);
std::string writePlanJson(const Plan& plan, const world::World& world);

std::string writeNoPlanText(const NoPlan& noPlan, const frontend::SourceManager& sources);
std::string writeNoPlanJson(const NoPlan& noPlan, const frontend::SourceManager& sources);

// "path:line:col" of a span's start, or "" for an invalid span.
std::string sourceLocation(frontend::Span span, const frontend::SourceManager& sources);

}  // namespace tampc::runtime
