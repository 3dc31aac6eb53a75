#pragma once
// The checks both loaders share. The thesis loader resolves indices and the native loader
// resolves names; both then hand entities to these builders, which report what is wrong with the
// entity itself (its name, its length, a second robot position, a taken slot) and add the rest to
// the model. So both formats get the same checks with the same codes.
#include <optional>
#include <string>
#include <vector>

#include "frontend/diagnostics.h"
#include "world/world.h"

namespace tampc::world {

class DomainBuilder {
 public:
  DomainBuilder(std::string name, Span span, frontend::Diagnostics& diags);

  // Each returns nothing when the entity was rejected (after reporting why). `nameSpan` is where
  // the name is written (or the whole record when the name is generated).
  std::optional<RegionId> addRegion(std::string name, std::optional<Point> at, Span span, Span nameSpan);
  std::optional<AreaId> addArea(std::string name, Span span, Span nameSpan);
  std::optional<BaseId> addBase(std::string name, RegionId region, std::optional<Point> at, Span span,
                                Span nameSpan);
  std::optional<SlotId> addSlot(std::string name, BaseId base, std::optional<Point> at, Span span,
                                Span nameSpan);
  void addPath(BaseId a, BaseId b, std::int64_t length, std::vector<AreaId> crosses, Span span,
               Span lengthSpan);
  void addBlocking(SlotId blocker, SlotId blocked, Span span);

  const Domain& domain() const { return domain_; }
  // The finished domain, or nothing if any entity was rejected.
  std::optional<Domain> finish();

 private:
  bool checkName(const std::string& name, const char* kind, Span nameSpan);

  Domain domain_;
  frontend::Diagnostics& diags_;
  bool failed_ = false;
};

class SceneBuilder {
 public:
  SceneBuilder(const Domain& domain, std::string name, Span span, frontend::Diagnostics& diags);

  // `base` is empty for a robot position whose base was rejected (and reported) by the caller:
  // the position was given, so `finish` must not also call it missing.
  void setRobot(std::optional<BaseId> base, Span span);
  // `object.name` must be usable and unused in the domain and the scene; its slot must be free;
  // at most one object may be held.
  void addObject(Object object, Span nameSpan, Span slotSpan);
  // The finished scene, or nothing if anything was rejected or the robot's base is missing
  // (`missingRobotSpan` is where that is reported).
  std::optional<Scene> finish(Span missingRobotSpan, const char* howToGiveRobot);

 private:
  const Domain& domain_;
  Scene scene_;
  frontend::Diagnostics& diags_;
  bool hasRobot_ = false;
  bool failed_ = false;
};

// Reports a name that cannot be used (E0315) or is taken in `domain` or `scene` (E0311, with a
// note at the earlier declaration). Returns whether the name is fine.
bool checkEntityName(const std::string& name, const char* kind, Span nameSpan, const Domain& domain,
                     const Scene* scene, frontend::Diagnostics& diags);

}  // namespace tampc::world
