#pragma once
// The preflight, run at the first conflict: a segment the outline must reach whose requirements
// fail on every state ends the search at once. A route that does not exist, such as to an
// isolated storage, is found so without search, however the segments before it could be done.
//
// Expects: the initial state. Guarantees: "no plan" only when some segment every plan must run
// is refuted with every finite cell it reads open (requirements on Int state left out, since it
// changes); the walk stops where the segments to come depend on the state (a `while`, a set
// that changes). Each loop body is checked once per element the loop must take, and so is the
// segment with `require final`; a loop body refuted for one element of several names the
// iteration that takes it, and the requirement named is one the initial state needs.
#include <optional>

#include "runtime/context.h"
#include "runtime/plan_writer.h"

namespace tampc::runtime {

std::optional<NoPlan> failsEverywhere(SearchContext& context, const State& initial);

}  // namespace tampc::runtime
