#include "world/builder.h"

#include "world/names.h"

namespace tampc::world {

using frontend::DiagKind;

bool checkEntityName(const std::string& name, const char* kind, Span nameSpan, const Domain& domain,
                     const Scene* scene, frontend::Diagnostics& diags) {
  if (!isUsableName(name)) {
    if (isReservedWord(name))
      diags.error(DiagKind::WorldBadName, nameSpan, "`{}` is a reserved word and cannot name a {}", name, kind);
    else
      diags.error(DiagKind::WorldBadName, nameSpan,
                  "`{}` cannot name a {}; names are letters, digits and `_`, not starting with a digit",
                  name, kind);
    return false;
  }
  if (auto ref = domain.findName(name)) {
    diags.error(DiagKind::WorldDuplicateEntity, nameSpan, "`{}` is already the name of a {}", name,
                entityKindName(ref->kind));
    diags.note(domain.spanOf(*ref), "`{}` is declared here", name);
    return false;
  }
  if (scene != nullptr) {
    if (auto other = scene->findObject(name)) {
      diags.error(DiagKind::WorldDuplicateEntity, nameSpan, "`{}` is already the name of an object", name);
      diags.note(scene->object(*other).span, "`{}` is declared here", name);
      return false;
    }
  }
  return true;
}

DomainBuilder::DomainBuilder(std::string name, Span span, frontend::Diagnostics& diags)
    : domain_(std::move(name), span), diags_(diags) {}

bool DomainBuilder::checkName(const std::string& name, const char* kind, Span nameSpan) {
  if (checkEntityName(name, kind, nameSpan, domain_, nullptr, diags_)) return true;
  failed_ = true;
  return false;
}

std::optional<RegionId> DomainBuilder::addRegion(std::string name, std::optional<Point> at, Span span,
                                                 Span nameSpan) {
  if (!checkName(name, "region", nameSpan)) return std::nullopt;
  return domain_.addRegion(Region{std::move(name), at, span});
}

std::optional<AreaId> DomainBuilder::addArea(std::string name, Span span, Span nameSpan) {
  if (!checkName(name, "area", nameSpan)) return std::nullopt;
  return domain_.addArea(Area{std::move(name), span});
}

std::optional<BaseId> DomainBuilder::addBase(std::string name, RegionId region, std::optional<Point> at,
                                             Span span, Span nameSpan) {
  if (domain_.bases().size() >= kMaxBases) {
    if (domain_.bases().size() == kMaxBases)
      diags_.error(DiagKind::WorldTooLarge, span, "a domain may have at most {} bases", kMaxBases);
    failed_ = true;
    return std::nullopt;
  }
  if (!checkName(name, "base", nameSpan)) return std::nullopt;
  return domain_.addBase(Base{std::move(name), region, at, span});
}

std::optional<SlotId> DomainBuilder::addSlot(std::string name, BaseId base, std::optional<Point> at,
                                             Span span, Span nameSpan) {
  if (!checkName(name, "slot", nameSpan)) return std::nullopt;
  return domain_.addSlot(Slot{std::move(name), base, at, span});
}

void DomainBuilder::addPath(BaseId a, BaseId b, std::int64_t length, std::vector<AreaId> crosses,
                            Span span, Span lengthSpan) {
  if (a == b) {
    diags_.error(DiagKind::WorldSelfReference, span, "a path must join two different bases, not `{}` with itself",
                 domain_.base(a).name);
    failed_ = true;
    return;
  }
  if (length <= 0) {
    diags_.error(DiagKind::WorldBadLength, lengthSpan, "a path length must be a positive integer, not {}", length);
    failed_ = true;
    return;
  }
  if (!domain_.fitsLength(length)) {
    diags_.error(DiagKind::WorldTooLarge, lengthSpan,
                 "the path lengths add up to more than {}, the largest route length tampc can represent",
                 kMaxTotalLength);
    failed_ = true;
    return;
  }
  domain_.addPath(Path{a, b, length, std::move(crosses), span});
}

void DomainBuilder::addBlocking(SlotId blocker, SlotId blocked, Span span) {
  if (blocker == blocked) {
    diags_.error(DiagKind::WorldSelfReference, span,
                 "slot `{}` cannot block itself (it could then never be used)", domain_.slot(blocker).name);
    failed_ = true;
    return;
  }
  if (domain_.addBlocking(Blocking{blocker, blocked, span})) return;
  diags_.error(DiagKind::WarnDuplicateBlock, span, "`{}` blocks `{}` is given twice", domain_.slot(blocker).name,
               domain_.slot(blocked).name);
  for (const auto& earlier : domain_.blockings())
    if (earlier.blocker == blocker && earlier.blocked == blocked) diags_.note(earlier.span, "first given here");
}

std::optional<Domain> DomainBuilder::finish() {
  if (failed_) return std::nullopt;
  return std::move(domain_);
}

SceneBuilder::SceneBuilder(const Domain& domain, std::string name, Span span, frontend::Diagnostics& diags)
    : domain_(domain), scene_(std::move(name), domain.name(), span), diags_(diags) {}

void SceneBuilder::setRobot(std::optional<BaseId> base, Span span) {
  if (hasRobot_) {
    diags_.error(DiagKind::WorldDuplicateEntity, span, "the robot's position is given twice");
    diags_.note(scene_.robotSpan(), "first given here");
    failed_ = true;
    return;
  }
  hasRobot_ = true;
  if (base) scene_.setRobot(*base, span);
  else failed_ = true;
}

void SceneBuilder::addObject(Object object, Span nameSpan, Span slotSpan) {
  if (!checkEntityName(object.name, "object", nameSpan, domain_, &scene_, diags_)) {
    failed_ = true;
    return;
  }
  if (object.slot) {
    if (auto other = scene_.objectAt(*object.slot)) {
      diags_.error(DiagKind::WorldSlotTaken, slotSpan, "slot `{}` already holds object `{}`",
                   domain_.slot(*object.slot).name, scene_.object(*other).name);
      diags_.note(scene_.object(*other).span, "`{}` is placed here", scene_.object(*other).name);
      failed_ = true;
      return;
    }
  } else if (auto other = scene_.held()) {
    diags_.error(DiagKind::WorldManyHeld, slotSpan, "object `{}` is held, but the robot already holds `{}`",
                 object.name, scene_.object(*other).name);
    diags_.note(scene_.object(*other).span, "`{}` is held here", scene_.object(*other).name);
    failed_ = true;
    return;
  }
  scene_.addObject(std::move(object));
}

std::optional<Scene> SceneBuilder::finish(Span missingRobotSpan, const char* howToGiveRobot) {
  if (!hasRobot_) {
    diags_.error(DiagKind::WorldMissingSection, missingRobotSpan, "the scene does not say where the robot stands; {}",
                 howToGiveRobot);
    failed_ = true;
  }
  if (failed_) return std::nullopt;
  return std::move(scene_);
}

}  // namespace tampc::world
