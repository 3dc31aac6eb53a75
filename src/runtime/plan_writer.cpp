#include "runtime/plan_writer.h"

#include <fmt/format.h>

#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

namespace tampc::runtime {
namespace {

// Entity names. A plan that reached a writer has normally been checked, but a writer must not
// crash on one that was not: an id the world lacks prints as `#index`.
class Names {
 public:
  explicit Names(const world::World& world) : world_(world) {}

  std::string operator()(world::BaseId id) const {
    return id.index < domain().bases().size() ? domain().base(id).name : missing(id.index);
  }
  std::string operator()(world::SlotId id) const {
    return id.index < domain().slots().size() ? domain().slot(id).name : missing(id.index);
  }
  std::string operator()(world::RegionId id) const {
    return id.index < domain().regions().size() ? domain().region(id).name : missing(id.index);
  }
  std::string operator()(world::ObjectId id) const {
    if (world_.scene && id.index < world_.scene->objects().size()) return world_.scene->object(id).name;
    return missing(id.index);
  }

  std::string operator()(world::AreaId id) const {
    return id.index < domain().areas().size() ? domain().area(id).name : missing(id.index);
  }
  std::string operator()(world::EntityKind kind, std::uint32_t index) const {
    switch (kind) {
      case world::EntityKind::Region: return (*this)(world::RegionId{index});
      case world::EntityKind::Area: return (*this)(world::AreaId{index});
      case world::EntityKind::Base: return (*this)(world::BaseId{index});
      case world::EntityKind::Slot: return (*this)(world::SlotId{index});
      case world::EntityKind::Object: return (*this)(world::ObjectId{index});
    }
    return missing(index);
  }

  std::vector<std::string> route(const std::vector<world::BaseId>& bases) const {
    std::vector<std::string> names;
    for (world::BaseId base : bases) names.push_back((*this)(base));
    return names;
  }
  std::vector<std::string> route(const MoveStep& move) const { return route(move.route); }

 private:
  const world::Domain& domain() const { return world_.domain; }
  static std::string missing(std::uint32_t index) { return fmt::format("#{}", index); }
  const world::World& world_;
};

// Invalid UTF-8 (which no loaded name contains, but a planner's reason might) becomes U+FFFD
// instead of an exception.
std::string jsonString(const std::string& text) {
  return nlohmann::json(text).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

// Saturates as Plan::totalLength does, so the last running total equals the plan's total.
std::int64_t saturatingAdd(std::int64_t total, std::int64_t length) {
  std::int64_t sum = 0;
  if (!__builtin_add_overflow(total, length, &sum)) return sum;
  return length > 0 ? INT64_MAX : INT64_MIN;
}

std::size_t digits(std::size_t n) {
  std::size_t count = 1;
  for (; n >= 10; n /= 10) ++count;
  return count;
}

std::string plural(std::size_t n, const char* word) {
  return fmt::format("{} {}{}", n, word, n == 1 ? "" : "s");
}

// A call's argument in the text form: an entity by name, `none`, `true`, a number, a route as
// its bases joined by ` -> ` (one base for the empty route).
std::string argText(const ArgValue& v, const Names& names) {
  switch (v.kind) {
    case ArgValue::Kind::None: return "none";
    case ArgValue::Kind::Bool: return v.number != 0 ? "true" : "false";
    case ArgValue::Kind::Int: return std::to_string(v.number);
    case ArgValue::Kind::Entity: return names(v.entity, static_cast<std::uint32_t>(v.number));
    case ArgValue::Kind::Route: return fmt::format("{}", fmt::join(names.route(v.route), " -> "));
  }
  return "?";
}

std::string argJson(const ArgValue& v, const Names& names) {
  switch (v.kind) {
    case ArgValue::Kind::None: return "null";
    case ArgValue::Kind::Bool: return v.number != 0 ? "true" : "false";
    case ArgValue::Kind::Int: return std::to_string(v.number);
    case ArgValue::Kind::Entity: return jsonString(names(v.entity, static_cast<std::uint32_t>(v.number)));
    case ArgValue::Kind::Route: {
      std::vector<std::string> route;
      for (const auto& name : names.route(v.route)) route.push_back(jsonString(name));
      return fmt::format("[{}]", fmt::join(route, ", "));
    }
  }
  return "null";
}

// `wash    m = washer`: the action's name in the column the stdlib's steps use, then its
// arguments in parameter order.
std::string callText(const CallStep& call, const Names& names) {
  std::vector<std::string> args;
  for (const auto& a : call.args) args.push_back(fmt::format("{} = {}", a.param, argText(a.value, names)));
  if (args.empty()) return call.action;
  return fmt::format("{:<7} {}", call.action, fmt::join(args, ", "));
}

}  // namespace

std::string sourceLocation(frontend::Span span, const frontend::SourceManager& sources) {
  if (!span.valid()) return "";
  const auto& file = sources.file(span.file);
  frontend::LineCol at = file.lineCol(span.begin);
  return fmt::format("{}:{}:{}", file.path(), at.line, at.column);
}

std::string writePlanText(const Plan& plan, const world::World& world) {
  Names names(world);
  std::string out = fmt::format("plan for outline {} on domain {}", plan.outline, world.domain.name());
  if (world.scene) out += fmt::format(", scene {}", world.scene->name());
  if (!plan.strategy.empty()) out += fmt::format(" ({} strategy)", plan.strategy);
  out += "\n";

  std::size_t width = digits(plan.steps.size());
  std::size_t moves = 0, pickups = 0, places = 0, runs = 0, calls = 0;
  std::int64_t total = 0;
  for (std::size_t i = 0; i < plan.steps.size(); ++i) {
    std::string line = fmt::format("{:>{}}. ", i + 1, width);
    if (const auto* move = std::get_if<MoveStep>(&plan.steps[i].action)) {
      ++moves;
      total = saturatingAdd(total, move->length);
      line += fmt::format("move    {}  length {}, total {}", fmt::join(names.route(*move), " -> "),
                          move->length, total);
    } else if (const auto* pickup = std::get_if<PickupStep>(&plan.steps[i].action)) {
      ++pickups;
      line += fmt::format("pickup  {} from {}", names(pickup->object), names(pickup->slot));
    } else if (const auto* place = std::get_if<PlaceStep>(&plan.steps[i].action)) {
      ++places;
      line += fmt::format("place   {} on {}", names(place->object), names(place->slot));
    } else if (const auto* run = std::get_if<RunStep>(&plan.steps[i].action)) {
      ++runs;
      line += fmt::format("run     {}", names(run->region));
    } else if (const auto* call = std::get_if<CallStep>(&plan.steps[i].action)) {
      ++calls;
      line += callText(*call, names);
    }
    out += "  " + line + "\n";
  }
  // The count of calls appears only when there are some, so a plan of the stdlib's steps reads
  // as it always has.
  out += fmt::format("{} ({}, {}, {}, {}{}), total length {}\n", plural(plan.steps.size(), "step"),
                     plural(moves, "move"), plural(pickups, "pickup"), plural(places, "place"),
                     plural(runs, "run"), calls > 0 ? ", " + plural(calls, "call") : "", total);
  if (const auto& o = plan.optimality) {
    if (o->optimal) out += fmt::format("optimal: no plan under the outline travels less than {}\n", o->lowerBound);
    else
      out += fmt::format("not proved optimal: every plan travels at least {} (gap {})\n", o->lowerBound,
                         saturatingAdd(total, -o->lowerBound));
  }
  return out;
}

std::string writePlanJson(const Plan& plan, const world::World& world) {
  Names names(world);
  std::string out = fmt::format("{{\n  \"version\": {},\n  \"status\": \"sat\",\n", kPlanJsonVersion);
  out += fmt::format("  \"outline\": {},\n", jsonString(plan.outline));
  out += fmt::format("  \"total_length\": {},\n", plan.totalLength());
  if (const auto& o = plan.optimality)
    out += fmt::format("  \"optimal\": {},\n  \"lower_bound\": {},\n", o->optimal ? "true" : "false", o->lowerBound);
  if (plan.steps.empty()) return out + "  \"steps\": []\n}\n";
  out += "  \"steps\": [\n";
  for (std::size_t i = 0; i < plan.steps.size(); ++i) {
    std::string step;
    if (const auto* move = std::get_if<MoveStep>(&plan.steps[i].action)) {
      std::vector<std::string> route;
      for (const auto& name : names.route(*move)) route.push_back(jsonString(name));
      step = fmt::format(R"({{"action": "move", "route": [{}], "length": {}}})", fmt::join(route, ", "),
                         move->length);
    } else if (const auto* pickup = std::get_if<PickupStep>(&plan.steps[i].action)) {
      step = fmt::format(R"({{"action": "pickup", "object": {}, "slot": {}}})", jsonString(names(pickup->object)),
                         jsonString(names(pickup->slot)));
    } else if (const auto* place = std::get_if<PlaceStep>(&plan.steps[i].action)) {
      step = fmt::format(R"({{"action": "place", "object": {}, "slot": {}}})", jsonString(names(place->object)),
                         jsonString(names(place->slot)));
    } else if (const auto* run = std::get_if<RunStep>(&plan.steps[i].action)) {
      step = fmt::format(R"({{"action": "run", "region": {}}})", jsonString(names(run->region)));
    } else if (const auto* call = std::get_if<CallStep>(&plan.steps[i].action)) {
      std::vector<std::string> args;
      for (const auto& a : call->args) args.push_back(fmt::format("{}: {}", jsonString(a.param), argJson(a.value, names)));
      step = fmt::format(R"({{"action": {}, "args": {{{}}}}})", jsonString(call->action), fmt::join(args, ", "));
    }
    out += "    " + step + (i + 1 < plan.steps.size() ? ",\n" : "\n");
  }
  return out + "  ]\n}\n";
}

std::string writeNoPlanText(const NoPlan& noPlan, const frontend::SourceManager& sources) {
  std::string out = noPlan.kind == NoPlan::Kind::Unsat
                        ? fmt::format("no plan for outline {}: {}\n", noPlan.outline, noPlan.reason)
                        : fmt::format("unknown: the search for a plan for outline {} gave up: {}\n",
                                      noPlan.outline, noPlan.reason);
  std::vector<std::string> details;
  if (noPlan.iteration) details.push_back(fmt::format("in iteration {}", *noPlan.iteration));
  if (!noPlan.requirement.empty()) details.push_back(fmt::format("requirement `{}`", noPlan.requirement));
  if (std::string at = sourceLocation(noPlan.source, sources); !at.empty())
    details.push_back(fmt::format("at {}", at));
  if (!details.empty()) out += fmt::format("  {}\n", fmt::join(details, ", "));
  return out;
}

std::string writeNoPlanJson(const NoPlan& noPlan, const frontend::SourceManager& sources) {
  std::string at = sourceLocation(noPlan.source, sources);
  std::string out = fmt::format("{{\n  \"version\": {},\n", kPlanJsonVersion);
  out += fmt::format("  \"status\": \"{}\",\n", noPlan.kind == NoPlan::Kind::Unsat ? "unsat" : "unknown");
  out += fmt::format("  \"reason\": {},\n", jsonString(noPlan.reason));
  out += fmt::format("  \"iteration\": {},\n", noPlan.iteration ? std::to_string(*noPlan.iteration) : "null");
  out += fmt::format("  \"requirement\": {},\n", noPlan.requirement.empty() ? "null" : jsonString(noPlan.requirement));
  out += fmt::format("  \"source\": {}\n}}\n", at.empty() ? "null" : jsonString(at));
  return out;
}

}  // namespace tampc::runtime
