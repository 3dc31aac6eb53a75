// WorldView (ground.h): a world's entities, routes, builtins and the indexes grounding reads
// (the slots each slot blocks, the slots of each region), built once per world. Kept apart from
// the grounder (ground.cpp), which only reads it.
#include <algorithm>

#include <fmt/format.h>

#include "frontend/builtins.h"
#include "smt/ground.h"
#include "world/sort_domains.h"

namespace tampc::smt {

using frontend::Builtin;

WorldView::WorldView(const world::World& world, const world::Routes& routes)
    : world_(world), routes_(routes), baseCount_(world.domain.bases().size()) {
  entities_ = world::sortDomains<Value>(
      world, routes, [](BaseSort sort, std::uint32_t i) { return Value::entity(sort, i); },
      [](bool b) { return Value::boolean(b); });
  const auto& d = world.domain;
  blockedBy_.resize(d.slots().size());
  for (const auto& b : d.blockings()) blockedBy_[b.blocker.index].push_back(b.blocked);
  for (auto& list : blockedBy_) {
    std::sort(list.begin(), list.end(), [](auto a, auto b) { return a.index < b.index; });
    list.erase(std::unique(list.begin(), list.end(), [](auto a, auto b) { return a.index == b.index; }), list.end());
  }
  slotsIn_.resize(d.regions().size());
  for (std::size_t r = 0; r < d.regions().size(); ++r)
    for (world::SlotId s : d.slotsIn(world::RegionId{static_cast<std::uint32_t>(r)}))
      slotsIn_[r].push_back(Value::entity(BaseSort::Slot, s.index));
}

const std::vector<Value>& WorldView::entities(BaseSort sort) const {
  return entities_[static_cast<std::size_t>(sort)];
}

bool WorldView::finite(BaseSort sort) const { return sort != BaseSort::Int; }

Value WorldView::route(world::BaseId from, world::BaseId to) const {
  if (!routes_.reachable(from, to)) return Value::undefined();
  return Value::entity(BaseSort::Path, static_cast<std::uint32_t>(from.index * baseCount_ + to.index));
}

std::optional<world::Route> WorldView::routeOf(Value path) const {
  if (path.tag != Value::Tag::Entity || path.sort != BaseSort::Path || baseCount_ == 0) return std::nullopt;
  auto from = world::BaseId{static_cast<std::uint32_t>(path.index() / baseCount_)};
  auto to = world::BaseId{static_cast<std::uint32_t>(path.index() % baseCount_)};
  return routes_.route(from, to);
}

Value WorldView::builtin(int builtin, std::span<const Value> args) const {
  for (const auto& arg : args)
    if (arg.tag != Value::Tag::Entity) return Value::undefined();  // a world function of `none`
  const auto& d = world_.domain;
  auto slot = [&](std::size_t i) { return world::SlotId{args[i].index()}; };
  auto base = [&](std::size_t i) { return world::BaseId{args[i].index()}; };
  switch (static_cast<Builtin>(builtin)) {
    case Builtin::BaseOf: return Value::entity(BaseSort::Base, d.slot(slot(0)).base.index);
    case Builtin::RegionOf: return Value::entity(BaseSort::Region, d.regionOf(base(0)).index);
    case Builtin::In: return Value::boolean(d.regionOf(slot(0)).index == args[1].index());
    case Builtin::Blocks: return Value::boolean(d.blocks(slot(0), slot(1)));
    case Builtin::Size: return Value::integer(world_.scene->object(world::ObjectId{args[0].index()}).size);
    case Builtin::Waiting0: return Value::boolean(world_.scene->object(world::ObjectId{args[0].index()}).waiting);
    case Builtin::Route: return route(base(0), base(1));
    case Builtin::Length: {
      auto from = world::BaseId{static_cast<std::uint32_t>(args[0].index() / baseCount_)};
      auto to = world::BaseId{static_cast<std::uint32_t>(args[0].index() % baseCount_)};
      auto distance = routes_.distance(from, to);
      return distance ? Value::integer(*distance) : Value::undefined();
    }
    case Builtin::Crosses: {
      auto r = routeOf(args[0]);
      return r ? Value::boolean(r->crosses(d, world::AreaId{args[1].index()})) : Value::undefined();
    }
  }
  return Value::undefined();
}

std::string WorldView::name(Value value) const {
  switch (value.tag) {
    case Value::Tag::Undefined: return "undefined";
    case Value::Tag::None: return "none";
    case Value::Tag::Bool: return value.v ? "true" : "false";
    case Value::Tag::Int: return std::to_string(value.v);
    case Value::Tag::Entity: break;
  }
  const auto& d = world_.domain;
  switch (value.sort) {
    case BaseSort::Object: return world_.scene->object(world::ObjectId{value.index()}).name;
    case BaseSort::Slot: return d.slot(world::SlotId{value.index()}).name;
    case BaseSort::Base: return d.base(world::BaseId{value.index()}).name;
    case BaseSort::Region: return d.region(world::RegionId{value.index()}).name;
    case BaseSort::Area: return d.area(world::AreaId{value.index()}).name;
    case BaseSort::Path:
      return d.base(world::BaseId{static_cast<std::uint32_t>(value.index() / baseCount_)}).name + "->" +
             d.base(world::BaseId{static_cast<std::uint32_t>(value.index() % baseCount_)}).name;
    default: return "?";
  }
}

}  // namespace tampc::smt
