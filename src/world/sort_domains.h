#pragma once
// The values of every finite sort of the language over one world, in the caller's value type:
// the grounder's smt::Value (smt::WorldView) and the plan checker's own (runtime/goal.h) list the
// same domains in the same order, so that a quantifier means the same in both.
//
// Guarantees: Object, Slot, Base, Region and Area hold their entities in declaration order (no
// objects without a scene); Path holds one value per ordered pair of bases (a, b) that `routes`
// connects, numbered a * bases + b, in that order; Bool holds false, then true; every other sort
// (Int among them) is empty. The table is indexed by the BaseSort's value.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "frontend/ast.h"
#include "world/routes.h"
#include "world/world.h"

namespace tampc::world {

// `entity(sort, index)` and `boolean(b)` make the caller's values.
template <typename V, typename Entity, typename Boolean>
std::vector<std::vector<V>> sortDomains(const World& world, const Routes& routes, Entity&& entity, Boolean&& boolean) {
  using frontend::ast::BaseSort;
  std::vector<std::vector<V>> domains(static_cast<std::size_t>(BaseSort::Error) + 1);
  auto fill = [&](BaseSort sort, std::size_t count) {
    auto& list = domains[static_cast<std::size_t>(sort)];
    for (std::size_t i = 0; i < count; ++i) list.push_back(entity(sort, static_cast<std::uint32_t>(i)));
  };
  const auto& d = world.domain;
  fill(BaseSort::Object, world.scene ? world.scene->objects().size() : 0);
  fill(BaseSort::Slot, d.slots().size());
  fill(BaseSort::Base, d.bases().size());
  fill(BaseSort::Region, d.regions().size());
  fill(BaseSort::Area, d.areas().size());
  const auto bases = static_cast<std::uint32_t>(d.bases().size());
  auto& paths = domains[static_cast<std::size_t>(BaseSort::Path)];
  for (std::uint32_t a = 0; a < bases; ++a)
    for (std::uint32_t b = 0; b < bases; ++b)
      if (routes.reachable(BaseId{a}, BaseId{b})) paths.push_back(entity(BaseSort::Path, a * bases + b));
  domains[static_cast<std::size_t>(BaseSort::Bool)] = {boolean(false), boolean(true)};
  return domains;
}

}  // namespace tampc::world
