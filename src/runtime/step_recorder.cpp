#include "runtime/step_recorder.h"

#include <fmt/format.h>

#include <stdexcept>

#include "runtime/stdlib_model.h"
#include "runtime/stdlib_symbols.h"

namespace tampc::runtime {

namespace gcl = wp::gcl;
using smt::Value;

bool assignsAnything(const gcl::Block& block) {
  for (const auto& c : block) {
    if (std::holds_alternative<gcl::Assign>(c.node) || std::holds_alternative<gcl::ForallUpdate>(c.node)) return true;
    if (const auto* i = std::get_if<gcl::If>(&c.node))
      for (const auto& b : i->branches)
        if (assignsAnything(b.body)) return true;
  }
  return false;
}

namespace {

std::optional<world::EntityKind> entityKind(wp::BaseSort sort) {
  switch (sort) {
    case wp::BaseSort::Object: return world::EntityKind::Object;
    case wp::BaseSort::Slot: return world::EntityKind::Slot;
    case wp::BaseSort::Base: return world::EntityKind::Base;
    case wp::BaseSort::Region: return world::EntityKind::Region;
    case wp::BaseSort::Area: return world::EntityKind::Area;
    default: return std::nullopt;
  }
}

bool isEntity(const ArgValue& v, world::EntityKind kind) {
  return v.kind == ArgValue::Kind::Entity && v.entity == kind;
}
std::uint32_t indexOf(const ArgValue& v) { return static_cast<std::uint32_t>(v.number); }

// Appends in place: a `Step{T{...}}` temporary makes GCC 12 warn, falsely, that the variant's
// other alternatives may be read uninitialised (-Wmaybe-uninitialized).
template <typename T>
void append(Plan& plan, T action) {
  plan.steps.emplace_back();
  plan.steps.back().action.emplace<T>(std::move(action));
}

}  // namespace

StepRecorder::StepRecorder(const ActionSignatures& actions, const State& state, const smt::WorldView& view)
    : actions_(actions), view_(view) {
  robot_ = StdlibModel::find(state, Physical::Robot);
  loc_ = StdlibModel::find(state, Physical::Loc);
}

ArgValue StepRecorder::argValue(const Value& value, const ActionSignature& action, const ActionParam& param) const {
  ArgValue out;
  switch (value.tag) {
    case Value::Tag::None: return out;
    case Value::Tag::Bool:
      out.kind = ArgValue::Kind::Bool;
      out.number = value.isTrue() ? 1 : 0;
      return out;
    case Value::Tag::Int:
      out.kind = ArgValue::Kind::Int;
      out.number = value.v;
      return out;
    case Value::Tag::Entity:
      if (value.sort == wp::BaseSort::Path) {
        if (auto route = view_.routeOf(value)) {
          out.kind = ArgValue::Kind::Route;
          out.route = route->bases;
          return out;
        }
      } else if (auto kind = entityKind(value.sort)) {
        out.kind = ArgValue::Kind::Entity;
        out.entity = *kind;
        out.number = value.index();
        return out;
      }
      break;
    case Value::Tag::Undefined: break;
  }
  throw std::logic_error(fmt::format("the argument `{}` of a call of `{}` has no value to record in the plan",
                                     param.key(), action.name));
}

void StepRecorder::record(const gcl::Call& call, const smt::StateView& before, const State& after, smt::GroundQuery& q,
                          Plan& plan) const {
  auto found = actions_.find(call.action);
  if (found == actions_.end())
    throw std::logic_error(fmt::format("a call of `{}`, an action without a signature", call.action));
  const ActionSignature& action = found->second;
  if (!assignsAnything(call.body)) return;
  if (action.params.size() != call.args.size())
    throw std::logic_error(fmt::format("a call of `{}` with {} arguments for {} parameters", call.action,
                                       call.args.size(), action.params.size()));

  CallStep step{action.name, {}};
  std::vector<Value> values;
  for (std::size_t i = 0; i < call.args.size(); ++i) {
    values.push_back(q.evaluate(call.args[i]));
    step.args.push_back({action.params[i].key(), argValue(values.back(), action, action.params[i])});
  }

  // The drive comes first: along the call's own route from the old base to the new one, if it
  // has one (the Path it was told to drive), else along the shortest route.
  if (robot_) {
    Value r0 = before.read(*robot_, {}), r1 = after.read(*robot_, {});
    if (r0 != r1 && r0.tag == Value::Tag::Entity && r1.tag == Value::Tag::Entity) {
      world::BaseId from{r0.index()}, to{r1.index()};
      std::optional<world::Route> route;
      for (const auto& value : values)
        if (auto r = view_.routeOf(value); r && r->bases.size() >= 2 && r->bases.front() == from && r->bases.back() == to) {
          route = std::move(r);
          break;
        }
      if (!route) route = view_.routes().route(from, to);
      if (!route) throw std::logic_error(fmt::format("`{}` moved the robot between unconnected bases", call.action));
      append(plan, MoveStep{route->bases, route->length});
    }
  }

  // The readable forms need their fields to be entities; a redefinition that calls them with
  // `none` (or a pickup of an object that stands nowhere) stays a CallStep, which loses nothing.
  if (auto which = stdlibAction(action)) {
    const auto& args = step.args;
    switch (*which) {
      case StdlibAction::Pickup:
        if (isEntity(args[0].value, world::EntityKind::Object) && loc_) {
          Value object = Value::entity(wp::BaseSort::Object, indexOf(args[0].value));
          Value slot = before.read(*loc_, std::span<const Value>(&object, 1));
          if (slot.tag == Value::Tag::Entity) {
            append(plan, PickupStep{world::ObjectId{indexOf(args[0].value)}, world::SlotId{slot.index()}});
            return;
          }
        }
        break;
      case StdlibAction::Place:
        if (isEntity(args[0].value, world::EntityKind::Object) && isEntity(args[1].value, world::EntityKind::Slot)) {
          append(plan, PlaceStep{world::ObjectId{indexOf(args[0].value)}, world::SlotId{indexOf(args[1].value)}});
          return;
        }
        break;
      case StdlibAction::Run:
        if (isEntity(args[0].value, world::EntityKind::Region)) {
          append(plan, RunStep{world::RegionId{indexOf(args[0].value)}});
          return;
        }
        break;
    }
  }
  append(plan, std::move(step));
}

}  // namespace tampc::runtime
