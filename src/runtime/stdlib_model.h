#pragma once
// The planner's model of the standard library's physics (stdlib/tamp.tp; the symbols are named in
// stdlib_symbols.h): the one place where the search gives meaning to particular state symbols,
// instead of treating every `state` declaration alike.
//
//   blocking   the slot preference of the thesis (a value order, never a requirement)
//   routes     a Base variable that only moves along routes stays in its part of the graph
// (Which calls become which plan steps is step_recorder.h's business.)
//
// Expects: the state of a prepared outline (state.h), its symbols already declared. Guarantees:
// each symbol is resolved once, by name *and* signature; a symbol of that name with another
// sort is not the stdlib's and is never read as such (so a user's `state loc: Object -> Int`
// cannot be misread as a slot). An outline without them plans all the same, with no physical
// difference. Everything here is a consequence of the physics or a preference; none of it
// decides whether a plan exists.
#include <cstddef>
#include <map>
#include <optional>
#include <vector>

#include "runtime/state.h"
#include "runtime/stdlib_symbols.h"
#include "runtime/unroll.h"
#include "smt/ground.h"
#include "wp/gcl.h"

namespace tampc::runtime {

class StdlibModel {
 public:
  explicit StdlibModel(const smt::WorldView& view);

  // A value order for the Slot holes among `holes` (a heuristic only; the search stays complete):
  // first the slots that block the fewest slots nobody stands on. This is the thesis's slot rule
  // (section 5.2.1) as a preference. Without it an outline with no slot rule (pack_process_store)
  // fills the machine's blocking slots first, and then needs the slots they block: each such
  // conflict is one set of occupied slots, too many to learn one by one.
  void preferLeastBlockingSlots(smt::GroundQuery& q, const std::vector<wp::NameSort>& holes, const State& state) const;

  // Per state symbol, the values it can take in any run, where that is smaller than its sort: a
  // Base variable that only moves along routes stays among the bases reachable from its start.
  std::map<std::size_t, std::vector<smt::Value>> invariants(const OutlineProgram& program, const State& initial) const;

  // The id of the stdlib's symbol `which` in `state`, when the state has it under the stdlib's
  // name and signature.
  static std::optional<std::size_t> find(const State& state, Physical which);

 private:
  const smt::WorldView& view_;
};

}  // namespace tampc::runtime
