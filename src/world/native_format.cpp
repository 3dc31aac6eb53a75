#include "world/native_format.h"

#include <variant>

#include "world/builder.h"

namespace tampc::world::native {

namespace ast = frontend::ast;
using frontend::DiagKind;
using frontend::Diagnostics;

namespace {

std::optional<Point> toPoint(const std::optional<ast::Point>& at) {
  if (!at) return std::nullopt;
  return Point{at->x, at->y};
}

// Resolves a name that must denote an entity of `kind`, reporting E0310 otherwise.
template <typename IdT>
std::optional<IdT> resolve(const Domain& domain, const std::string& name, Span span, EntityKind kind,
                           Diagnostics& diags) {
  auto ref = domain.findName(name);
  if (ref && ref->kind == kind) return IdT{ref->index};
  if (ref) {
    diags.error(DiagKind::WorldUnknownEntity, span, "`{}` is a {}, not a {}", name, entityKindName(ref->kind),
                entityKindName(kind));
    diags.note(domain.spanOf(*ref), "`{}` is declared here", name);
  } else {
    diags.error(DiagKind::WorldUnknownEntity, span, "there is no {} named `{}`", entityKindName(kind), name);
  }
  return std::nullopt;
}

}  // namespace

std::optional<Domain> domainFromAst(const ast::Decl& decl, Diagnostics& diags) {
  const auto& items = std::get<ast::DomainDecl>(decl.node).items;
  const std::size_t errorsBefore = diags.errorCount();
  DomainBuilder builder(decl.name, decl.nameSpan, diags);
  const Domain& domain = builder.domain();

  // Entities are added kind by kind, so that references may point forward.
  for (const auto& item : items) {
    if (const auto* region = std::get_if<ast::RegionItem>(&item.node))
      builder.addRegion(region->name, toPoint(region->at), item.span, item.span);
    else if (const auto* area = std::get_if<ast::AreaItem>(&item.node))
      builder.addArea(area->name, item.span, item.span);
  }
  for (const auto& item : items) {
    const auto* base = std::get_if<ast::BaseItem>(&item.node);
    if (base == nullptr) continue;
    if (auto region = resolve<RegionId>(domain, base->region, base->regionSpan, EntityKind::Region, diags))
      builder.addBase(base->name, *region, toPoint(base->at), item.span, item.span);
  }
  for (const auto& item : items) {
    const auto* slot = std::get_if<ast::SlotItem>(&item.node);
    if (slot == nullptr) continue;
    if (auto base = resolve<BaseId>(domain, slot->base, slot->baseSpan, EntityKind::Base, diags))
      builder.addSlot(slot->name, *base, toPoint(slot->at), item.span, item.span);
  }
  for (const auto& item : items) {
    if (const auto* path = std::get_if<ast::PathItem>(&item.node)) {
      auto a = resolve<BaseId>(domain, path->from, path->fromSpan, EntityKind::Base, diags);
      auto b = resolve<BaseId>(domain, path->to, path->toSpan, EntityKind::Base, diags);
      std::vector<AreaId> crosses;
      bool areasOk = true;
      for (std::size_t i = 0; i < path->crosses.size(); ++i) {
        Span span = i < path->crossesSpans.size() ? path->crossesSpans[i] : item.span;
        if (auto area = resolve<AreaId>(domain, path->crosses[i], span, EntityKind::Area, diags))
          crosses.push_back(*area);
        else
          areasOk = false;
      }
      if (a && b && areasOk) builder.addPath(*a, *b, path->length, std::move(crosses), item.span, path->lengthSpan);
    } else if (const auto* blocks = std::get_if<ast::BlocksItem>(&item.node)) {
      auto blocker = resolve<SlotId>(domain, blocks->blocker, blocks->blockerSpan, EntityKind::Slot, diags);
      auto blocked = resolve<SlotId>(domain, blocks->blocked, blocks->blockedSpan, EntityKind::Slot, diags);
      if (blocker && blocked) builder.addBlocking(*blocker, *blocked, item.span);
    }
  }
  auto result = builder.finish();
  if (diags.errorCount() != errorsBefore) return std::nullopt;
  return result;
}

std::optional<Scene> sceneFromAst(const ast::Decl& decl, const Domain& domain, Diagnostics& diags) {
  const auto& scene = std::get<ast::SceneDecl>(decl.node);
  if (scene.domain != domain.name()) {
    diags.error(DiagKind::WorldDomainMismatch, scene.domainSpan, "scene `{}` is written for domain `{}`, but the domain is `{}`",
                decl.name, scene.domain, domain.name());
    if (domain.span().valid()) diags.note(domain.span(), "domain `{}` is declared here", domain.name());
    return std::nullopt;
  }
  const std::size_t errorsBefore = diags.errorCount();
  SceneBuilder builder(domain, decl.name, decl.nameSpan, diags);
  for (const auto& item : scene.items) {
    if (const auto* robot = std::get_if<ast::RobotItem>(&item.node)) {
      builder.setRobot(resolve<BaseId>(domain, robot->base, robot->baseSpan, EntityKind::Base, diags), item.span);
      continue;
    }
    const auto& objectItem = std::get<ast::ObjectItem>(item.node);
    Object object;
    object.name = objectItem.name;
    object.span = item.span;
    object.size = kDefaultObjectSize;
    bool ok = true;
    if (objectItem.slot) {
      auto slot = resolve<SlotId>(domain, *objectItem.slot, objectItem.slotSpan, EntityKind::Slot, diags);
      ok = slot.has_value();
      object.slot = slot;
    }
    std::vector<const ast::ObjectAttribute*> seen;
    for (const auto& attr : objectItem.attributes) {
      const ast::ObjectAttribute* earlier = nullptr;
      for (const auto* other : seen)
        if (other->name == attr.name) earlier = other;
      if (earlier != nullptr) {
        diags.error(DiagKind::WorldDuplicateEntity, attr.span, "attribute `{}` is given twice", attr.name);
        diags.note(earlier->span, "first given here");
        ok = false;
        continue;
      }
      seen.push_back(&attr);
      if (attr.name == "size") {
        object.size = attr.value;
      } else if (attr.name == "waiting") {
        if (attr.value != 0 && attr.value != 1) {
          diags.error(DiagKind::WorldBadBool, attr.span,
                      "`waiting` takes no value, or 0 or 1; `{}` is not a truth value", attr.value);
          ok = false;
        }
        object.waiting = attr.value == 1;
      } else if (attr.name == "held") {
        diags.error(DiagKind::WorldBadName, attr.span,
                    "`held` is not an attribute; write `object {} held` for an object the robot holds", objectItem.name);
        ok = false;
      } else {
        object.attributes.push_back(Attribute{attr.name, attr.value, attr.span});
      }
    }
    if (ok) builder.addObject(std::move(object), item.span, objectItem.slot ? objectItem.slotSpan : item.span);
  }
  auto result = builder.finish(decl.nameSpan, "add `robot at BASE;` to the scene");
  if (diags.errorCount() != errorsBefore) return std::nullopt;
  return result;
}

}  // namespace tampc::world::native
