#include "runtime/checker.h"

#include <fmt/format.h>

#include <algorithm>

namespace tampc::runtime {

const char* ruleName(Rule rule) {
  switch (rule) {
    case Rule::Move: return "move";
    case Rule::Length: return "length";
    case Rule::Pickup: return "pickup";
    case Rule::Place: return "place";
    case Rule::Bound: return "bound";
    case Rule::Goal: return "goal";
    case Rule::Entity: return "entity";
    case Rule::Unsupported: return "unsupported";
    case Rule::Call: return "call";
    case Rule::Requires: return "requires";
    case Rule::Always: return "always";
    case Rule::Path: return "path";
  }
  return "?";
}

std::optional<world::ObjectId> ReplayedState::objectAt(world::SlotId slot) const {
  for (std::size_t i = 0; i < loc.size(); ++i)
    if (loc[i] == slot) return world::ObjectId{static_cast<std::uint32_t>(i)};
  return std::nullopt;
}

std::string Violation::describe() const {
  if (step == kFinalState) return "final state: " + message;
  return fmt::format("step {}: {}", step, message);
}

GoalCheck processedAndStored(const world::World& world, world::RegionId machine,
                             world::RegionId storage) {
  const world::Domain* domain = &world.domain;
  std::vector<world::ObjectId> waiting;
  std::vector<std::string> names;
  if (world.scene) {
    const auto& objects = world.scene->objects();
    for (std::size_t i = 0; i < objects.size(); ++i) {
      names.push_back(objects[i].name);
      if (objects[i].waiting) waiting.push_back(world::ObjectId{static_cast<std::uint32_t>(i)});
    }
  }
  return [domain, waiting, names, machine, storage](const ReplayedState& state) {
    std::vector<std::string> failures;
    const std::string& machineName = domain->region(machine).name;
    const std::string& storageName = domain->region(storage).name;
    for (world::ObjectId object : waiting) {
      const std::string& name = names[object.index];
      const auto& regions = state.processedIn[object.index];
      if (std::find(regions.begin(), regions.end(), machine) == regions.end())
        failures.push_back(fmt::format("{} was waiting, but no run of {} processed it", name, machineName));
      const auto& slot = state.loc[object.index];
      if (!slot) {
        failures.push_back(fmt::format("{} is still held, not in {}", name, storageName));
      } else if (domain->regionOf(*slot) != storage) {
        failures.push_back(fmt::format("{} stands on {} in {}, not in {}", name, domain->slot(*slot).name,
                                       domain->region(domain->regionOf(*slot)).name, storageName));
      }
    }
    return failures;
  };
}

namespace {

// The length of the shortest allowed path joining `a` and `b`, if there is one; `forbidden`
// tells whether a path exists that the filter rejects.
std::optional<std::int64_t> hopLength(const world::Domain& domain, world::BaseId a, world::BaseId b,
                                      const world::EdgeFilter& allowed, bool& forbidden) {
  std::optional<std::int64_t> best;
  forbidden = false;
  for (world::PathId id : domain.pathsAt(a)) {
    const world::Path& path = domain.path(id);
    if (path.otherEnd(a) != b) continue;
    if (allowed && !allowed(path)) {
      forbidden = true;
      continue;
    }
    if (!best || path.length < *best) best = path.length;
  }
  return best;
}

}  // namespace

MoveCheck checkMove(const world::Domain& domain, world::BaseId robot, const MoveStep& move,
                    const world::EdgeFilter& allowed) {
  MoveCheck check;
  auto violate = [&](Rule rule, std::string message) { check.violations.emplace_back(rule, std::move(message)); };
  const auto& route = move.route;
  for (world::BaseId base : route) {
    if (base.index >= domain.bases().size()) {
      violate(Rule::Entity, fmt::format("move through base #{}, which the domain does not have", base.index));
      check.unknownBase = true;
      return check;
    }
  }
  auto name = [&](world::BaseId id) -> const std::string& { return domain.base(id).name; };
  std::vector<std::string> names;
  for (world::BaseId base : route) names.push_back(name(base));
  std::string routeText = fmt::format("{}", fmt::join(names, " -> "));
  check.travel = move.length;
  if (route.size() < 2) {
    violate(Rule::Move, fmt::format("move along the route `{}`, but a move needs at least two bases", routeText));
    return check;
  }
  if (route.front() != robot)
    violate(Rule::Move, fmt::format("move starting at {}, but the robot stands at {}", name(route.front()), name(robot)));

  std::int64_t real = 0;
  bool allReal = true;  // every hop has a path, so `real` is the route's length
  for (std::size_t i = 0; i + 1 < route.size(); ++i) {
    bool forbidden = false;
    auto hop = hopLength(domain, route[i], route[i + 1], allowed, forbidden);
    if (!hop) {
      if (forbidden)
        violate(Rule::Move, fmt::format("move from {} to {}, but every path joining them is forbidden by a path requirement",
                                        name(route[i]), name(route[i + 1])));
      else
        violate(Rule::Move, fmt::format("move from {} to {}, but no path joins them", name(route[i]), name(route[i + 1])));
      allReal = false;
    } else if (__builtin_add_overflow(real, *hop, &real)) {
      violate(Rule::Bound, fmt::format("the length of the route `{}` overflows 64 bits", routeText));
      check.overflow = true;
      return check;
    }
  }
  if (allReal && real != move.length)
    violate(Rule::Length,
            fmt::format("move along `{}` states length {}, but its paths add up to {}", routeText, move.length, real));
  // The robot travels the real paths; the stated length counts only when they are unknown.
  if (allReal) check.travel = real;
  return check;
}

namespace {

class Replay {
 public:
  Replay(const world::Domain& domain, const world::Scene& scene, const CheckOptions& options,
         CheckReport& report)
      : domain_(domain), scene_(scene), options_(options), report_(report), state_(report.final) {
    const auto& objects = scene.objects();
    state_.robot = scene.robot();
    state_.holding = scene.held();
    state_.loc.resize(objects.size());
    state_.processedIn.resize(objects.size());
    for (std::size_t i = 0; i < objects.size(); ++i) state_.loc[i] = objects[i].slot;
  }

  // Returns false when the replay had to stop (the total overflowed), so the final state is
  // not the plan's and the goal must not be judged on it.
  bool run(const Plan& plan) {
    for (std::size_t i = 0; i < plan.steps.size(); ++i) {
      step_ = i + 1;
      bool ok = std::visit([this](const auto& action) { return apply(action); }, plan.steps[i].action);
      if (!ok) return false;
    }
    return true;
  }

 private:
  template <typename... Args>
  void violate(Rule rule, fmt::format_string<Args...> format, Args&&... args) {
    report_.violations.push_back({step_, rule, fmt::format(format, std::forward<Args>(args)...)});
  }

  bool known(world::BaseId id) const { return id.index < domain_.bases().size(); }
  bool known(world::SlotId id) const { return id.index < domain_.slots().size(); }
  bool known(world::RegionId id) const { return id.index < domain_.regions().size(); }
  bool known(world::ObjectId id) const { return id.index < scene_.objects().size(); }

  const std::string& name(world::BaseId id) const { return domain_.base(id).name; }
  const std::string& name(world::SlotId id) const { return domain_.slot(id).name; }
  const std::string& name(world::RegionId id) const { return domain_.region(id).name; }
  const std::string& name(world::ObjectId id) const { return scene_.object(id).name; }

  // The blockers of `slot` that hold an object, as "o5 on s6 and o2 on s4"; empty when clear.
  std::string occupiedBlockers(world::SlotId slot) const {
    std::vector<std::string> found;
    for (world::SlotId blocker : domain_.blockersOf(slot))
      if (auto object = state_.objectAt(blocker)) found.push_back(fmt::format("{} on {}", name(*object), name(blocker)));
    return fmt::format("{}", fmt::join(found, " and "));
  }

  bool addTravel(std::int64_t length) {
    if (__builtin_add_overflow(state_.traveled, length, &state_.traveled)) {
      violate(Rule::Bound, "the total travel overflows 64 bits");
      return false;
    }
    if (options_.maxLength && !boundReported_) {
      bool within = options_.strict ? state_.traveled < *options_.maxLength
                                    : state_.traveled <= *options_.maxLength;
      if (!within) {
        boundReported_ = true;
        violate(Rule::Bound, "the total travel reaches {}, which is not {} the bound {}", state_.traveled,
                options_.strict ? "below" : "within", *options_.maxLength);
      }
    }
    return true;
  }

  bool apply(const MoveStep& move) {
    MoveCheck check = checkMove(domain_, state_.robot, move, options_.allowedPaths);
    for (auto& [rule, message] : check.violations) report_.violations.push_back({step_, rule, std::move(message)});
    if (check.overflow) return false;
    if (check.unknownBase) return true;
    if (!move.route.empty()) state_.robot = move.route.back();
    return addTravel(check.travel);
  }

  bool apply(const PickupStep& pickup) {
    if (!known(pickup.object) || !known(pickup.slot)) {
      violate(Rule::Entity, "pickup of object #{} from slot #{}, which the world does not have",
              pickup.object.index, pickup.slot.index);
      return true;
    }
    const std::string& object = name(pickup.object);
    const std::string& slot = name(pickup.slot);
    world::BaseId base = domain_.slot(pickup.slot).base;
    if (base != state_.robot)
      violate(Rule::Pickup, "pickup of {} from {}, but the robot stands at {} and {} is reached from {}", object,
              slot, name(state_.robot), slot, name(base));
    if (state_.holding == pickup.object) {
      violate(Rule::Pickup, "pickup of {}, but the robot already holds it", object);
      return true;
    }
    if (state_.holding)
      violate(Rule::Pickup, "pickup of {}, but the robot already holds {}", object, name(*state_.holding));
    const auto& at = state_.loc[pickup.object.index];
    if (at != pickup.slot) {
      if (at)
        violate(Rule::Pickup, "pickup of {} from {}, but {} stands on {}", object, slot, object, name(*at));
      else
        violate(Rule::Pickup, "pickup of {} from {}, but {} is not on any slot", object, slot, object);
    }
    if (std::string blockers = occupiedBlockers(pickup.slot); !blockers.empty())
      violate(Rule::Pickup, "pickup of {} from {}, but {} is blocked by {}", object, slot, slot, blockers);
    if (!state_.holding) {
      state_.loc[pickup.object.index].reset();
      state_.holding = pickup.object;
    }
    return true;
  }

  bool apply(const PlaceStep& place) {
    if (!known(place.object) || !known(place.slot)) {
      violate(Rule::Entity, "place of object #{} on slot #{}, which the world does not have", place.object.index,
              place.slot.index);
      return true;
    }
    const std::string& object = name(place.object);
    const std::string& slot = name(place.slot);
    if (state_.holding != place.object) {
      if (state_.holding)
        violate(Rule::Place, "place of {} on {}, but the robot holds {}", object, slot, name(*state_.holding));
      else
        violate(Rule::Place, "place of {} on {}, but the robot holds nothing", object, slot);
    }
    world::BaseId base = domain_.slot(place.slot).base;
    if (base != state_.robot)
      violate(Rule::Place, "place of {} on {}, but the robot stands at {} and {} is reached from {}", object, slot,
              name(state_.robot), slot, name(base));
    if (auto occupant = state_.objectAt(place.slot))
      violate(Rule::Place, "place of {} on {}, but {} already stands there", object, slot, name(*occupant));
    if (std::string blockers = occupiedBlockers(place.slot); !blockers.empty())
      violate(Rule::Place, "place of {} on {}, but {} is blocked by {}", object, slot, slot, blockers);
    if (state_.holding == place.object) {
      state_.holding.reset();
      state_.loc[place.object.index] = place.slot;
    }
    return true;
  }

  // The world rules alone cannot give a user action a meaning: its effects are in the outline.
  bool apply(const CallStep& call) {
    violate(Rule::Unsupported, "a call of `{}`, an action the world rules do not define; check the plan with its outline",
            call.action);
    return true;
  }

  bool apply(const RunStep& run) {
    if (!known(run.region)) {
      violate(Rule::Entity, "run of region #{}, which the domain does not have", run.region.index);
      return true;
    }
    for (std::size_t i = 0; i < state_.loc.size(); ++i) {
      if (!state_.loc[i] || domain_.regionOf(*state_.loc[i]) != run.region) continue;
      auto& regions = state_.processedIn[i];
      if (std::find(regions.begin(), regions.end(), run.region) == regions.end()) regions.push_back(run.region);
    }
    return true;
  }

  const world::Domain& domain_;
  const world::Scene& scene_;
  const CheckOptions& options_;
  CheckReport& report_;
  ReplayedState& state_;
  std::size_t step_ = 0;
  bool boundReported_ = false;
};

}  // namespace

CheckReport checkPlan(const Plan& plan, const world::World& world, const CheckOptions& options) {
  CheckReport report;
  if (!world.scene) {
    report.violations.push_back(
        {kFinalState, Rule::Entity, "the world has no scene, so the plan has no initial state"});
    return report;
  }
  Replay replay(world.domain, *world.scene, options, report);
  if (!replay.run(plan)) return report;
  for (const auto& reason : options.goalUnsupported)
    report.violations.push_back({kFinalState, Rule::Unsupported, "cannot be judged: " + reason});
  if (options.goalUnsupported.empty() && options.goal)
    for (auto& failure : options.goal(report.final))
      report.violations.push_back({kFinalState, Rule::Goal, std::move(failure)});
  return report;
}

}  // namespace tampc::runtime
