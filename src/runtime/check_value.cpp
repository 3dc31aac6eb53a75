#include "runtime/check_value.h"

#include "frontend/builtins.h"
#include "wp/arith.h"
#include "world/sort_domains.h"

namespace tampc::runtime {

using frontend::Builtin;
using frontend::ast::BaseSort;

CheckValue compare(Comparison op, const CheckValue& a, const CheckValue& b) {
  if (!a.defined() || !b.defined()) return CheckValue::boolean(false);
  bool equal = a.tag == b.tag && a.v == b.v && (a.tag != CheckValue::Tag::Entity || a.sort == b.sort);
  if (op == Comparison::Eq) return CheckValue::boolean(equal);
  if (op == Comparison::Ne) return CheckValue::boolean(!equal);
  if (a.tag != CheckValue::Tag::Int || b.tag != CheckValue::Tag::Int) return CheckValue::boolean(false);
  return CheckValue::boolean(op == Comparison::Lt ? a.v < b.v : a.v <= b.v);
}

CheckValue arithmetic(Arithmetic op, const CheckValue& a, const CheckValue& b) {
  if (a.tag != CheckValue::Tag::Int || b.tag != CheckValue::Tag::Int) return CheckValue::undefined();
  if (op == Arithmetic::Div || op == Arithmetic::Mod) {
    auto q = op == Arithmetic::Div ? wp::checkedDiv(a.v, b.v) : wp::checkedMod(a.v, b.v);
    return q ? CheckValue::integer(*q) : CheckValue::undefined();
  }
  std::int64_t r = 0;
  bool overflow = op == Arithmetic::Add   ? __builtin_add_overflow(a.v, b.v, &r)
                  : op == Arithmetic::Sub ? __builtin_sub_overflow(a.v, b.v, &r)
                                          : __builtin_mul_overflow(a.v, b.v, &r);
  return overflow ? CheckValue::undefined() : CheckValue::integer(r);
}

CheckValue negate(const CheckValue& a) {
  if (a.tag != CheckValue::Tag::Int || a.v == INT64_MIN) return CheckValue::undefined();
  return CheckValue::integer(-a.v);
}

WorldFunctions::WorldFunctions(const world::World& world, const world::EdgeFilter& allowedPaths)
    : world_(world),
      routes_(world::Routes::compute(world.domain, allowedPaths)),
      baseCount_(static_cast<std::uint32_t>(world.domain.bases().size())) {
  domains_ = world::sortDomains<CheckValue>(
      world, routes_, [](BaseSort sort, std::uint32_t i) { return CheckValue::entity(sort, i); },
      [](bool b) { return CheckValue::boolean(b); });
}

const std::vector<CheckValue>& WorldFunctions::domain(BaseSort sort) const {
  return domains_[static_cast<std::size_t>(sort)];
}

CheckValue WorldFunctions::pathOf(world::BaseId from, world::BaseId to) const {
  if (!routes_.reachable(from, to)) return CheckValue::undefined();
  return CheckValue::entity(BaseSort::Path, from.index * baseCount_ + to.index);
}

std::optional<CheckValue> WorldFunctions::pathValue(const std::vector<world::BaseId>& route) const {
  if (route.empty()) return std::nullopt;
  for (world::BaseId b : route)
    if (b.index >= baseCount_) return std::nullopt;
  auto canonical = routes_.route(route.front(), route.back());
  if (!canonical || canonical->bases != route) return std::nullopt;
  return pathOf(route.front(), route.back());
}

std::vector<world::BaseId> WorldFunctions::routeOf(const CheckValue& path) const {
  if (path.tag != CheckValue::Tag::Entity || path.sort != BaseSort::Path || baseCount_ == 0) return {};
  auto route = routes_.route(world::BaseId{path.index() / baseCount_}, world::BaseId{path.index() % baseCount_});
  return route ? route->bases : std::vector<world::BaseId>{};
}

CheckValue WorldFunctions::apply(int which, const std::vector<CheckValue>& args) const {
  for (const auto& arg : args)
    if (arg.tag != CheckValue::Tag::Entity) return CheckValue::undefined();  // a world function of `none`
  const auto& d = world_.domain;
  auto index = [&](std::size_t i) { return args[i].index(); };
  // A path's two ends, or nothing for a value that is no route of the outline's graph.
  auto ends = [&](std::size_t i) -> std::optional<std::pair<world::BaseId, world::BaseId>> {
    if (args[i].sort != BaseSort::Path || baseCount_ == 0) return std::nullopt;
    return std::pair{world::BaseId{index(i) / baseCount_}, world::BaseId{index(i) % baseCount_}};
  };
  const world::Scene* scene = world_.scene ? &*world_.scene : nullptr;
  switch (static_cast<Builtin>(which)) {
    case Builtin::BaseOf: return CheckValue::entity(BaseSort::Base, d.slot(world::SlotId{index(0)}).base.index);
    case Builtin::RegionOf: return CheckValue::entity(BaseSort::Region, d.regionOf(world::BaseId{index(0)}).index);
    case Builtin::In: return CheckValue::boolean(d.regionOf(world::SlotId{index(0)}).index == index(1));
    case Builtin::Blocks: return CheckValue::boolean(d.blocks(world::SlotId{index(0)}, world::SlotId{index(1)}));
    case Builtin::Size:
      if (!scene || index(0) >= scene->objects().size()) return CheckValue::undefined();
      return CheckValue::integer(scene->object(world::ObjectId{index(0)}).size);
    case Builtin::Waiting0:
      if (!scene || index(0) >= scene->objects().size()) return CheckValue::undefined();
      return CheckValue::boolean(scene->object(world::ObjectId{index(0)}).waiting);
    case Builtin::Route: return pathOf(world::BaseId{index(0)}, world::BaseId{index(1)});
    case Builtin::Length: {
      auto e = ends(0);
      auto distance = e ? routes_.distance(e->first, e->second) : std::nullopt;
      return distance ? CheckValue::integer(*distance) : CheckValue::undefined();
    }
    case Builtin::Crosses: {
      auto e = ends(0);
      auto route = e ? routes_.route(e->first, e->second) : std::nullopt;
      return route ? CheckValue::boolean(route->crosses(d, world::AreaId{index(1)})) : CheckValue::undefined();
    }
  }
  return CheckValue::undefined();
}

}  // namespace tampc::runtime
