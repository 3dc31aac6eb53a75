#pragma once
// Where a `state` declaration's initial value comes from: the one table of rules that the
// planner's state (state.h, initialState) and the outline-aware checker's replay (replay.h)
// both apply, each to its own value type, so that the two start from the same state.
//
//   robot: Base, holding: Object?, loc: Object -> Slot?   (the stdlib's, by name and signature)
//                        the scene's robot, held object and each object's slot;
//   an `Object -> Int` function named like an object attribute (`weight`)
//                        each object's attribute, where the scene gives it (else 0);
//   anything else        its sort's zero: 0, false, none. A plain entity sort (`state here:
//                        Base;` that is not `robot`) has no zero: `zero` is empty, and the
//                        callers report E0510 (the planner) or refuse the check.
//
// V is a value type with the static constructors of smt::Value and runtime::CheckValue
// (none, integer, boolean, entity).
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "frontend/ast.h"
#include "runtime/stdlib_symbols.h"
#include "world/world.h"

namespace tampc::runtime {

// The initial value of a declaration's every cell but the ones `cells` lists.
template <typename V>
std::optional<V> initialZero(frontend::ast::Sort result) {
  using frontend::ast::BaseSort;
  if (result.optional) return V::none();
  if (result.base == BaseSort::Int) return V::integer(0);
  if (result.base == BaseSort::Bool) return V::boolean(false);
  return std::nullopt;
}

// Calls `cell(args, value)` for every cell whose initial value is not `initialZero` (or is given
// although the sort has no zero: `robot`); `args` holds the cell's arguments (empty for a state
// variable). Returns whether every cell has a value, i.e. the declaration is not E0510.
template <typename V, typename Cell>
bool initialCells(std::string_view name, const std::vector<frontend::ast::Sort>& args, frontend::ast::Sort result,
                  const world::Scene& scene, Cell&& cell) {
  using frontend::ast::BaseSort;
  auto physical = physicalSymbol(name, args, result);
  const auto& objects = scene.objects();
  auto object = [](std::uint32_t o) { return std::vector<V>{V::entity(BaseSort::Object, o)}; };
  if (physical == Physical::Robot) {
    cell(std::vector<V>{}, V::entity(BaseSort::Base, scene.robot().index));
  } else if (physical == Physical::Holding) {
    if (auto held = scene.held()) cell(std::vector<V>{}, V::entity(BaseSort::Object, held->index));
  } else if (physical == Physical::Loc) {
    for (std::uint32_t o = 0; o < objects.size(); ++o) {
      const auto& slot = objects[o].slot;
      cell(object(o), slot ? V::entity(BaseSort::Slot, slot->index) : V::none());
    }
  } else if (args.size() == 1 && args[0].base == BaseSort::Object && result == frontend::ast::Sort{BaseSort::Int, false}) {
    for (std::uint32_t o = 0; o < objects.size(); ++o)
      if (auto v = objects[o].attribute(name)) cell(object(o), V::integer(*v));
  } else if (!initialZero<V>(result)) {
    return false;
  }
  return true;
}

}  // namespace tampc::runtime
