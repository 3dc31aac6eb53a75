#include "world/world.h"

#include <algorithm>

namespace tampc::world {

bool Path::crossesArea(AreaId area) const {
  return std::binary_search(crosses.begin(), crosses.end(), area);
}

const char* entityKindName(EntityKind kind) {
  switch (kind) {
    case EntityKind::Region: return "region";
    case EntityKind::Area: return "area";
    case EntityKind::Base: return "base";
    case EntityKind::Slot: return "slot";
    case EntityKind::Object: return "object";
  }
  return "entity";
}

void Domain::addName(const std::string& name, EntityKind kind, std::size_t index) {
  names_.emplace(name, EntityRef{kind, static_cast<std::uint32_t>(index)});
}

RegionId Domain::addRegion(Region region) {
  RegionId id{static_cast<std::uint32_t>(regions_.size())};
  addName(region.name, EntityKind::Region, id.index);
  regions_.push_back(std::move(region));
  basesIn_.emplace_back();
  slotsIn_.emplace_back();
  return id;
}

AreaId Domain::addArea(Area area) {
  AreaId id{static_cast<std::uint32_t>(areas_.size())};
  addName(area.name, EntityKind::Area, id.index);
  areas_.push_back(std::move(area));
  return id;
}

BaseId Domain::addBase(Base base) {
  BaseId id{static_cast<std::uint32_t>(bases_.size())};
  addName(base.name, EntityKind::Base, id.index);
  basesIn_[base.region.index].push_back(id);
  bases_.push_back(std::move(base));
  slotsAt_.emplace_back();
  pathsAt_.emplace_back();
  return id;
}

SlotId Domain::addSlot(Slot slot) {
  SlotId id{static_cast<std::uint32_t>(slots_.size())};
  addName(slot.name, EntityKind::Slot, id.index);
  slotsAt_[slot.base.index].push_back(id);
  slotsIn_[regionOf(slot.base).index].push_back(id);
  slots_.push_back(std::move(slot));
  blockersOf_.emplace_back();
  return id;
}

PathId Domain::addPath(Path path) {
  PathId id{static_cast<std::uint32_t>(paths_.size())};
  std::sort(path.crosses.begin(), path.crosses.end());
  path.crosses.erase(std::unique(path.crosses.begin(), path.crosses.end()), path.crosses.end());
  totalLength_ += path.length;
  pathsAt_[path.a.index].push_back(id);
  pathsAt_[path.b.index].push_back(id);
  paths_.push_back(std::move(path));
  return id;
}

bool Domain::addBlocking(Blocking blocking) {
  if (!blockSet_.insert(pairKey(blocking.blocker.index, blocking.blocked.index)).second) return false;
  blockersOf_[blocking.blocked.index].push_back(blocking.blocker);
  blockings_.push_back(blocking);
  return true;
}

std::optional<EntityRef> Domain::findName(std::string_view name) const {
  auto it = names_.find(std::string(name));
  if (it == names_.end()) return std::nullopt;
  return it->second;
}

template <typename IdT>
std::optional<IdT> Domain::findKind(std::string_view name, EntityKind kind) const {
  auto ref = findName(name);
  if (!ref || ref->kind != kind) return std::nullopt;
  return IdT{ref->index};
}

std::optional<RegionId> Domain::findRegion(std::string_view name) const {
  return findKind<RegionId>(name, EntityKind::Region);
}
std::optional<AreaId> Domain::findArea(std::string_view name) const {
  return findKind<AreaId>(name, EntityKind::Area);
}
std::optional<BaseId> Domain::findBase(std::string_view name) const {
  return findKind<BaseId>(name, EntityKind::Base);
}
std::optional<SlotId> Domain::findSlot(std::string_view name) const {
  return findKind<SlotId>(name, EntityKind::Slot);
}

Span Domain::spanOf(EntityRef ref) const {
  switch (ref.kind) {
    case EntityKind::Region: return regions_[ref.index].span;
    case EntityKind::Area: return areas_[ref.index].span;
    case EntityKind::Base: return bases_[ref.index].span;
    case EntityKind::Slot: return slots_[ref.index].span;
    case EntityKind::Object: break;
  }
  return {};
}

std::optional<std::int64_t> Object::attribute(std::string_view attributeName) const {
  for (const auto& attr : attributes)
    if (attr.name == attributeName) return attr.value;
  return std::nullopt;
}

ObjectId Scene::addObject(Object object) {
  ObjectId id{static_cast<std::uint32_t>(objects_.size())};
  names_.emplace(object.name, id);
  if (object.slot) bySlot_.emplace(object.slot->index, id);
  else held_ = id;
  objects_.push_back(std::move(object));
  return id;
}

std::optional<ObjectId> Scene::findObject(std::string_view name) const {
  auto it = names_.find(std::string(name));
  if (it == names_.end()) return std::nullopt;
  return it->second;
}

std::optional<ObjectId> Scene::objectAt(SlotId slot) const {
  auto it = bySlot_.find(slot.index);
  if (it == bySlot_.end()) return std::nullopt;
  return it->second;
}

}  // namespace tampc::world
