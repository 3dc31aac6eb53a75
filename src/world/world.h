#pragma once
// The world the planner plans over (DESIGN.md §1, §3, §6): a domain (the placement graph:
// regions, areas, bases, slots, paths, blocking) and a scene (robot base, objects).
//
// Every entity has a dense id (its index in declaration order, so thesis entity `b3` has
// BaseId{3}) and a name. Names are unique across all entity kinds of one world, because outlines
// and `--bind` refer to entities by name alone. Every entity keeps the Span of its declaration,
// so that later phases can point at it.
//
// The model records; it does not validate. The loaders (loader.h) check names, references and
// limits before they add anything, so a Domain or Scene that came from a loader satisfies the
// invariants stated below.
#include <compare>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "frontend/source.h"

namespace tampc::world {

using frontend::Span;

// A strong index: a RegionId cannot be passed where a BaseId is expected.
template <typename Tag>
struct Id {
  std::uint32_t index = 0;
  auto operator<=>(const Id&) const = default;
};
using RegionId = Id<struct RegionTag>;
using AreaId = Id<struct AreaTag>;
using BaseId = Id<struct BaseTag>;
using SlotId = Id<struct SlotTag>;
using PathId = Id<struct PathTag>;
using ObjectId = Id<struct ObjectTag>;

// Drawing coordinates; they have no effect on planning.
struct Point {
  std::int64_t x = 0;
  std::int64_t y = 0;
  bool operator==(const Point&) const = default;
};

struct Region {
  std::string name;
  std::optional<Point> at;
  Span span;
};

// A named zone that paths may cross (`food_prep`); path invariants such as
// `!crosses(?p, food_prep)` forbid the paths that cross it.
struct Area {
  std::string name;
  Span span;
};

// A b-point: a robot configuration from which the slots attached to it can be reached.
struct Base {
  std::string name;
  RegionId region;
  std::optional<Point> at;
  Span span;
};

// An s-point: a place where an object can rest. It belongs to its base's region.
struct Slot {
  std::string name;
  BaseId base;
  std::optional<Point> at;
  Span span;
};

// An undirected path between two different bases. Parallel paths (the same two bases twice) are
// all kept: each may cross different areas, so a filter may forbid one and allow another.
// Routing uses the shortest allowed one (routes.h).
struct Path {
  BaseId a;
  BaseId b;
  std::int64_t length = 0;     // > 0
  std::vector<AreaId> crosses;  // sorted, no duplicates
  Span span;

  bool crossesArea(AreaId area) const;
  BaseId otherEnd(BaseId end) const { return end == a ? b : a; }
};

// Thesis definition 4.1.1: an object on `blocker` is in the way of the motion between `blocked`
// and its base, so taking from or putting onto `blocked` needs `blocker` empty.
struct Blocking {
  SlotId blocker;
  SlotId blocked;
  Span span;
};

enum class EntityKind { Region, Area, Base, Slot, Object };
const char* entityKindName(EntityKind kind);  // "region", "area", ...

struct EntityRef {
  EntityKind kind;
  std::uint32_t index;
};

// The largest sum of all path lengths a domain may have. Every route is a simple path, so no
// route length can exceed it, and route arithmetic never overflows (routes.h relies on this).
inline constexpr std::int64_t kMaxTotalLength = INT64_MAX;
// Routes keep an n×n table (24 bytes an entry: 100 MB at this many bases); beyond it the table
// would be larger than the rest of a run. A generated world of 2000 objects has 1068 bases.
inline constexpr std::size_t kMaxBases = 2048;

class Domain {
 public:
  Domain() = default;
  Domain(std::string name, Span span) : name_(std::move(name)), span_(span) {}

  const std::string& name() const { return name_; }
  Span span() const { return span_; }

  // Adding. Preconditions (checked by the loaders): names are unused (`findName` is empty),
  // referenced ids exist, path ends differ, `fitsLength(path.length)`.
  RegionId addRegion(Region region);
  AreaId addArea(Area area);
  BaseId addBase(Base base);
  SlotId addSlot(Slot slot);
  PathId addPath(Path path);
  // Returns false (and records nothing) when the pair is already present.
  bool addBlocking(Blocking blocking);
  // Whether a path of this length keeps the total within kMaxTotalLength.
  bool fitsLength(std::int64_t length) const { return length <= kMaxTotalLength - totalLength_; }

  const std::vector<Region>& regions() const { return regions_; }
  const std::vector<Area>& areas() const { return areas_; }
  const std::vector<Base>& bases() const { return bases_; }
  const std::vector<Slot>& slots() const { return slots_; }
  const std::vector<Path>& paths() const { return paths_; }
  const std::vector<Blocking>& blockings() const { return blockings_; }

  const Region& region(RegionId id) const { return regions_[id.index]; }
  const Area& area(AreaId id) const { return areas_[id.index]; }
  const Base& base(BaseId id) const { return bases_[id.index]; }
  const Slot& slot(SlotId id) const { return slots_[id.index]; }
  const Path& path(PathId id) const { return paths_[id.index]; }

  RegionId regionOf(BaseId base) const { return bases_[base.index].region; }
  RegionId regionOf(SlotId slot) const { return regionOf(slots_[slot.index].base); }
  const std::vector<BaseId>& basesIn(RegionId region) const { return basesIn_[region.index]; }
  const std::vector<SlotId>& slotsIn(RegionId region) const { return slotsIn_[region.index]; }
  const std::vector<SlotId>& slotsAt(BaseId base) const { return slotsAt_[base.index]; }
  const std::vector<PathId>& pathsAt(BaseId base) const { return pathsAt_[base.index]; }

  bool blocks(SlotId blocker, SlotId blocked) const {
    return blockSet_.count(pairKey(blocker.index, blocked.index)) > 0;
  }
  // The slots that block `blocked`, in declaration order of the pairs.
  const std::vector<SlotId>& blockersOf(SlotId blocked) const { return blockersOf_[blocked.index]; }

  // Name lookup over regions, areas, bases and slots.
  std::optional<EntityRef> findName(std::string_view name) const;
  std::optional<RegionId> findRegion(std::string_view name) const;
  std::optional<AreaId> findArea(std::string_view name) const;
  std::optional<BaseId> findBase(std::string_view name) const;
  std::optional<SlotId> findSlot(std::string_view name) const;
  // The span of the entity a name refers to (for "previously declared here" notes).
  Span spanOf(EntityRef ref) const;

 private:
  static std::uint64_t pairKey(std::uint32_t a, std::uint32_t b) {
    return (static_cast<std::uint64_t>(a) << 32) | b;
  }
  template <typename IdT>
  std::optional<IdT> findKind(std::string_view name, EntityKind kind) const;
  void addName(const std::string& name, EntityKind kind, std::size_t index);

  std::string name_;
  Span span_;
  std::vector<Region> regions_;
  std::vector<Area> areas_;
  std::vector<Base> bases_;
  std::vector<Slot> slots_;
  std::vector<Path> paths_;
  std::vector<Blocking> blockings_;
  std::int64_t totalLength_ = 0;

  std::vector<std::vector<BaseId>> basesIn_;
  std::vector<std::vector<SlotId>> slotsIn_;
  std::vector<std::vector<SlotId>> slotsAt_;
  std::vector<std::vector<PathId>> pathsAt_;
  std::vector<std::vector<SlotId>> blockersOf_;
  std::unordered_set<std::uint64_t> blockSet_;
  std::unordered_map<std::string, EntityRef> names_;
};

// A further integer attribute of an object (`weight 3` in our syntax).
struct Attribute {
  std::string name;
  std::int64_t value = 0;
  Span span;
};

struct Object {
  std::string name;
  std::optional<SlotId> slot;  // empty while the robot holds it
  std::int64_t size = 1;
  bool waiting = false;        // still has to be processed
  std::vector<Attribute> attributes;  // in declaration order, names distinct, not `size`/`waiting`
  Span span;

  bool held() const { return !slot; }
  std::optional<std::int64_t> attribute(std::string_view attributeName) const;
};

inline constexpr std::int64_t kDefaultObjectSize = 1;

class Scene {
 public:
  Scene() = default;
  Scene(std::string name, std::string domainName, Span span)
      : name_(std::move(name)), domainName_(std::move(domainName)), span_(span) {}

  const std::string& name() const { return name_; }
  const std::string& domainName() const { return domainName_; }
  Span span() const { return span_; }

  BaseId robot() const { return robot_; }
  Span robotSpan() const { return robotSpan_; }
  void setRobot(BaseId base, Span span) {
    robot_ = base;
    robotSpan_ = span;
  }

  // Preconditions (checked by the loaders): the name is unused in the scene and its domain, the
  // slot is free, and at most one object is held.
  ObjectId addObject(Object object);

  const std::vector<Object>& objects() const { return objects_; }
  const Object& object(ObjectId id) const { return objects_[id.index]; }
  std::optional<ObjectId> findObject(std::string_view name) const;
  std::optional<ObjectId> objectAt(SlotId slot) const;
  std::optional<ObjectId> held() const { return held_; }

 private:
  std::string name_;
  std::string domainName_;
  Span span_;
  BaseId robot_;
  Span robotSpan_;
  std::vector<Object> objects_;
  std::optional<ObjectId> held_;
  std::unordered_map<std::string, ObjectId> names_;
  std::unordered_map<std::uint32_t, ObjectId> bySlot_;
};

// What `tampc world` and the planner load: a domain and, usually, a scene of it.
struct World {
  Domain domain;
  std::optional<Scene> scene;
};

}  // namespace tampc::world
