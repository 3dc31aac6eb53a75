#include "runtime/replay.h"

#include <fmt/format.h>

#include <algorithm>
#include <optional>
#include <set>

#include "frontend/builtins.h"
#include "runtime/replay_eval.h"
#include "runtime/stdlib_symbols.h"

namespace tampc::runtime {

namespace ast = frontend::ast;
using ast::BaseSort;

namespace {

void collectAvoided(const ast::Expr& e, const OutlineParams& params, std::vector<world::AreaId>& out) {
  if (const auto* b = std::get_if<ast::Binary>(&e.node); b && b->op == ast::BinaryOp::And) {
    collectAvoided(*b->lhs, params, out);
    collectAvoided(*b->rhs, params, out);
    return;
  }
  const auto* u = std::get_if<ast::Unary>(&e.node);
  if (!u || u->op != ast::UnaryOp::Not) return;
  const auto* a = std::get_if<ast::Apply>(&u->operand->node);
  if (!a || a->ref != ast::RefKind::Builtin || a->builtin != static_cast<int>(frontend::Builtin::Crosses) ||
      a->args.size() != 2 || !std::holds_alternative<ast::HoleRef>(a->args[0]->node))
    return;
  const auto* area = std::get_if<ast::NameRef>(&a->args[1]->node);
  if (!area || area->ref != ast::RefKind::Local) return;
  auto it = params.find(area->name);
  if (it == params.end() || it->second.tag != CheckValue::Tag::Entity || it->second.sort != BaseSort::Area) return;
  world::AreaId id{it->second.index()};
  if (std::find(out.begin(), out.end(), id) == out.end()) out.push_back(id);
}

// The name of the one hole of a `require path` condition (E0218 makes it exactly one).
std::string holeOf(const ast::Expr& e) {
  if (const auto* hole = std::get_if<ast::HoleRef>(&e.node)) return hole->name;
  std::string found;
  ast::forEachChild(e, [&](const ast::Expr& child) {
    if (found.empty()) found = holeOf(child);
  });
  return found;
}

BaseSort sortOfKind(world::EntityKind kind) {
  switch (kind) {
    case world::EntityKind::Region: return BaseSort::Region;
    case world::EntityKind::Area: return BaseSort::Area;
    case world::EntityKind::Base: return BaseSort::Base;
    case world::EntityKind::Slot: return BaseSort::Slot;
    case world::EntityKind::Object: return BaseSort::Object;
  }
  return BaseSort::Error;
}

// One call to replay: the action and its arguments' values, in parameter order.
struct Call {
  const ast::Decl* decl = nullptr;
  const ast::ActionDecl* action = nullptr;
  std::vector<CheckValue> args;
  std::optional<std::size_t> drivenArg;  // the Path argument the move before the call drives
};

class OutlineReplay {
 public:
  OutlineReplay(const ast::Unit& unit, const ast::Decl& outline, const world::World& world,
                const OutlineParams& params, const frontend::SourceManager& sources, OutlineReport& report)
      : outline_(std::get<ast::OutlineDecl>(outline.node)),
        world_(world),
        sources_(sources),
        report_(report),
        avoided_(avoidedAreas(outline_, params)),
        allowed_(avoided_.empty() ? world::EdgeFilter{} : world::avoidingAreas(avoided_)),
        functions_(world, allowed_),
        eval_(functions_),
        state_(unit, functions_, *world.scene, noValue_),
        initial_(state_) {
    eval_.setInitial(&initial_);  // what `initial(f)` reads
    for (const auto& [name, value] : params) outlineEnv_.locals.emplace_back(name, value);
    for (const auto& module : unit.modules)
      for (const auto& decl : module.decls)
        if (std::holds_alternative<ast::ActionDecl>(decl->node)) actions_.push_back(decl.get());
    for (const ast::Decl* decl : noValue_)
      violate(kFinalState, Rule::Unsupported,
              fmt::format("state `{}` ({}) has no initial value: the scene gives none and its sort has no zero",
                          decl->name, where(decl->nameSpan)));
    // A requirement the checker cannot evaluate is reported once, and never evaluated.
    for (const auto& r : outline_.requirements) {
      auto problems = unjudgeable(*r.condition);
      for (const auto& p : problems)
        violate(kFinalState, Rule::Unsupported,
                fmt::format("`require {}` ({}) cannot be judged: {}", ast::requireKindSpelling(r.kind), where(r.span), p));
      if (problems.empty()) requirements_.push_back(&r);
    }
  }

  void run(const Plan& plan) {
    for (std::size_t i = 0; i < plan.steps.size(); ++i) {
      step_ = i + 1;
      std::visit([this](const auto& s) { apply(s); }, plan.steps[i].action);
    }
    step_ = plan.steps.size() + 1;
    strayMove();
    for (const auto* r : requirements_) {
      if (r->kind != ast::RequireKind::Final) continue;
      if (!eval_.evaluate(*r->condition, state_, outlineEnv_).isTrue())
        violate(kFinalState, Rule::Goal,
                fmt::format("`require final` ({}) does not hold: `{}`", where(r->span), text(r->condition->span)));
    }
  }

 private:
  void violate(std::size_t step, Rule rule, std::string message) {
    report_.violations.push_back({step, rule, std::move(message)});
  }

  std::string where(frontend::Span span) const {
    if (!span.valid()) return "?";
    const auto& file = sources_.file(span.file);
    auto lc = file.lineCol(span.begin);
    return fmt::format("{}:{}:{}", file.path(), lc.line, lc.column);
  }
  // The source text of a span on one line, runs of white space as one blank.
  std::string text(frontend::Span span) const {
    if (!span.valid()) return "";
    std::string_view all = sources_.file(span.file).text();
    std::string out;
    for (char c : all.substr(span.begin, span.end - span.begin)) {
      bool blank = c == ' ' || c == '\n' || c == '\t' || c == '\r';
      if (blank && (out.empty() || out.back() == ' ')) continue;
      out += blank ? ' ' : c;
    }
    while (!out.empty() && out.back() == ' ') out.pop_back();
    return out;
  }

  std::string routeText(const std::vector<world::BaseId>& route) const {
    std::vector<std::string> names;
    for (world::BaseId b : route)
      names.push_back(b.index < world_.domain.bases().size() ? world_.domain.base(b).name : fmt::format("#{}", b.index));
    if (names.size() == 1) return names[0] + " (empty route)";
    return fmt::format("{}", fmt::join(names, " -> "));
  }

  std::string valueText(const CheckValue& v) const {
    const auto& d = world_.domain;
    switch (v.tag) {
      case CheckValue::Tag::Undefined: return "undefined";
      case CheckValue::Tag::None: return "none";
      case CheckValue::Tag::Bool: return v.isTrue() ? "true" : "false";
      case CheckValue::Tag::Int: return std::to_string(v.v);
      case CheckValue::Tag::Entity: break;
    }
    switch (v.sort) {
      case BaseSort::Object: return world_.scene->object(world::ObjectId{v.index()}).name;
      case BaseSort::Slot: return d.slot(world::SlotId{v.index()}).name;
      case BaseSort::Base: return d.base(world::BaseId{v.index()}).name;
      case BaseSort::Region: return d.region(world::RegionId{v.index()}).name;
      case BaseSort::Area: return d.area(world::AreaId{v.index()}).name;
      case BaseSort::Path: return routeText(functions_.routeOf(v));
      default: return "?";
    }
  }

  std::string callText(const Call& call) const {
    std::vector<std::string> args;
    for (const auto& a : call.args) args.push_back(valueText(a));
    return fmt::format("`{}({})`", call.decl->name, fmt::join(args, ", "));
  }

  const ast::Decl* findAction(std::string_view name, std::optional<StdlibAction> readable = std::nullopt) const {
    for (const ast::Decl* d : actions_)
      if (d->name == name &&
          (!readable || stdlibAction(d->name, std::get<ast::ActionDecl>(d->node).params) == readable))
        return d;
    return nullptr;
  }

  std::optional<world::BaseId> robot() const {
    const ast::Decl* decl = state_.physical(Physical::Robot);
    if (!decl) return std::nullopt;
    CheckValue v = state_.read(decl, {});
    if (v.tag != CheckValue::Tag::Entity) return std::nullopt;
    return world::BaseId{v.index()};
  }

  // ---- moves -------------------------------------------------------------------------------

  void apply(const MoveStep& move) {
    strayMove();
    pending_ = move;
    pendingStep_ = step_;
  }

  // A move that no call drives along: its physical rules are still judged, but nothing moves.
  void strayMove() {
    if (!pending_) return;
    physical(*pending_, pendingStep_);
    violate(pendingStep_, Rule::Call,
            fmt::format("move along `{}`, but the next step is not a call that drives along it", routeText(pending_->route)));
    pending_.reset();
  }

  void physical(const MoveStep& move, std::size_t step) {
    auto at = robot();
    if (!at) {
      violate(step, Rule::Call,
              state_.physical(Physical::Robot) ? std::string("move, but the robot's base is undefined")
                                               : std::string("move, but the outline declares no `state robot: Base` to move"));
      if (move.route.empty()) return;
      at = move.route.front();
    }
    MoveCheck check = checkMove(world_.domain, *at, move, allowed_);
    for (auto& [rule, message] : check.violations) violate(step, rule, std::move(message));
    if (__builtin_add_overflow(report_.traveled, check.travel, &report_.traveled))
      report_.traveled = INT64_MAX;
  }

  // ---- steps as calls ------------------------------------------------------------------------

  // The Path value of a route that stands for an argument; when it is none, the value of the
  // route between its ends (so that one wrong route gives one message).
  CheckValue routeArg(const std::vector<world::BaseId>& route, const ast::Decl* action, bool reported) {
    if (auto v = functions_.pathValue(route)) return *v;
    bool known = !route.empty() && std::all_of(route.begin(), route.end(), [&](world::BaseId b) {
      return b.index < world_.domain.bases().size();
    });
    if (!known) return CheckValue::undefined();
    CheckValue ends = functions_.pathOf(route.front(), route.back());
    if (!reported) {
      std::string shortest = ends.defined() ? fmt::format("`route({}, {})` is `{}`", world_.domain.base(route.front()).name,
                                                          world_.domain.base(route.back()).name, routeText(functions_.routeOf(ends)))
                                            : std::string("no route of the outline joins its ends");
      violate(step_, Rule::Call,
              fmt::format("the route `{}` of `{}` is not a value of sort `Path`, the outline's shortest routes: {}",
                          routeText(route), action->name, shortest));
    }
    return ends;
  }

  // The route the call's ?p stands for: the pending move's, else the robot's empty route.
  CheckValue drivenRoute(const ast::Decl* action) {
    if (pending_) {
      std::size_t before = report_.violations.size();
      physical(*pending_, pendingStep_);
      return routeArg(pending_->route, action, report_.violations.size() != before);
    }
    auto at = robot();
    return at ? functions_.pathOf(*at, *at) : CheckValue::undefined();
  }

  const ast::Decl* readable(StdlibAction which, const char* name) {
    const ast::Decl* decl = findAction(name, which);
    if (!decl)
      violate(step_, Rule::Call, fmt::format("a {} step, but the outline has no action `{}`", name, stdlibActionSignature(which)));
    return decl;
  }

  void apply(const PickupStep& pickup) {
    const ast::Decl* decl = readable(StdlibAction::Pickup, "pickup");
    if (pickup.object.index >= world_.scene->objects().size() ||
        pickup.slot.index >= world_.domain.slots().size()) {
      violate(step_, Rule::Entity, fmt::format("pickup of object #{} from slot #{}, which the world does not have",
                                               pickup.object.index, pickup.slot.index));
      decl = nullptr;
    }
    if (!decl) return dropPending();
    Call call{decl, &std::get<ast::ActionDecl>(decl->node), {}, 1};
    call.args.push_back(CheckValue::entity(BaseSort::Object, pickup.object.index));
    call.args.push_back(drivenRoute(decl));
    // The step names the slot the object is taken from; the outline's `loc` must agree.
    if (const ast::Decl* loc = state_.physical(Physical::Loc)) {
      CheckValue at = state_.read(loc, {call.args[0]});
      const auto& object = world_.scene->object(pickup.object).name;
      const auto& slot = world_.domain.slot(pickup.slot).name;
      if (at.tag != CheckValue::Tag::Entity)
        violate(step_, Rule::Pickup, fmt::format("pickup of {} from {}, but {} is not on any slot", object, slot, object));
      else if (at.index() != pickup.slot.index)
        violate(step_, Rule::Pickup, fmt::format("pickup of {} from {}, but {} stands on {}", object, slot, object,
                                                 world_.domain.slot(world::SlotId{at.index()}).name));
    }
    execute(call, true);
  }

  void apply(const PlaceStep& place) {
    const ast::Decl* decl = readable(StdlibAction::Place, "place");
    if (place.object.index >= world_.scene->objects().size() || place.slot.index >= world_.domain.slots().size()) {
      violate(step_, Rule::Entity, fmt::format("place of object #{} on slot #{}, which the world does not have",
                                               place.object.index, place.slot.index));
      decl = nullptr;
    }
    if (!decl) return dropPending();
    Call call{decl, &std::get<ast::ActionDecl>(decl->node), {}, 2};
    call.args.push_back(CheckValue::entity(BaseSort::Object, place.object.index));
    call.args.push_back(CheckValue::entity(BaseSort::Slot, place.slot.index));
    call.args.push_back(drivenRoute(decl));
    execute(call, true);
  }

  void apply(const RunStep& run) {
    const ast::Decl* decl = readable(StdlibAction::Run, "run");
    if (run.region.index >= world_.domain.regions().size()) {
      violate(step_, Rule::Entity, fmt::format("run of region #{}, which the domain does not have", run.region.index));
      decl = nullptr;
    }
    strayMove();  // `run(m)` has no route to drive
    if (!decl) return;
    Call call{decl, &std::get<ast::ActionDecl>(decl->node), {}, std::nullopt};
    call.args.push_back(CheckValue::entity(BaseSort::Region, run.region.index));
    execute(call, false);
  }

  void apply(const CallStep& step);
  std::optional<CheckValue> argument(const ast::Decl* decl, const ast::Param& param, const ArgValue& arg);

  // After a step that cannot be replayed as a call: the move before it is judged on its own.
  void dropPending() {
    if (pending_) physical(*pending_, pendingStep_);
    pending_.reset();
  }

  void execute(const Call& call, bool drives);
  void applyEffects(const Call& call, Bindings& env);

  const ast::OutlineDecl& outline_;
  const world::World& world_;
  const frontend::SourceManager& sources_;
  OutlineReport& report_;
  std::vector<world::AreaId> avoided_;
  world::EdgeFilter allowed_;
  WorldFunctions functions_;
  ExprEvaluator eval_;
  std::vector<const ast::Decl*> noValue_;
  ReplayState state_;
  ReplayState initial_;  // the scene's state, never written
  Bindings outlineEnv_;
  std::vector<const ast::Decl*> actions_;
  std::vector<const ast::Requirement*> requirements_;  // those the checker can judge
  std::set<std::uint32_t> unjudged_;                    // spans of `requires` already reported
  std::optional<MoveStep> pending_;
  std::size_t pendingStep_ = 0;
  std::size_t step_ = 0;
};

}  // namespace

namespace {

void OutlineReplay::apply(const CallStep& step) {
  const ast::Decl* decl = findAction(step.action);
  if (!decl) {
    violate(step_, Rule::Call, fmt::format("a call of `{}`, but the outline declares no action `{}`", step.action, step.action));
    return dropPending();
  }
  const auto& action = std::get<ast::ActionDecl>(decl->node);
  if (step.args.size() != action.params.size()) {
    violate(step_, Rule::Call, fmt::format("a call of `{}` with {} argument{}, but `{}` ({}) has {} parameter{}", step.action,
                                           step.args.size(), step.args.size() == 1 ? "" : "s", step.action,
                                           where(decl->nameSpan), action.params.size(),
                                           action.params.size() == 1 ? "" : "s"));
    return dropPending();
  }
  Call call{decl, &action, {}, std::nullopt};
  bool ok = true;
  for (std::size_t i = 0; i < action.params.size(); ++i) {
    const ast::Param& param = action.params[i];
    std::string expected = (param.isOut ? "?" : "") + param.name;
    if (step.args[i].param != expected) {
      violate(step_, Rule::Call, fmt::format("argument {} of `{}` is named `{}`, but the parameter is `{}`", i + 1,
                                             step.action, step.args[i].param, expected));
      ok = false;
      continue;
    }
    auto value = argument(decl, param, step.args[i].value);
    if (!value) ok = false;
    else call.args.push_back(*value);
  }
  if (!ok) return dropPending();
  if (pending_) {
    physical(*pending_, pendingStep_);
    for (std::size_t i = 0; i < action.params.size() && !call.drivenArg; ++i)
      if (step.args[i].value.kind == ArgValue::Kind::Route && step.args[i].value.route == pending_->route) call.drivenArg = i;
    if (!call.drivenArg)
      violate(step_, Rule::Call, fmt::format("the move of step {} drives `{}`, but no Path argument of `{}` is that route",
                                             pendingStep_, routeText(pending_->route), step.action));
  }
  execute(call, call.drivenArg.has_value());
}

std::optional<CheckValue> OutlineReplay::argument(const ast::Decl* decl, const ast::Param& param, const ArgValue& arg) {
  ast::Sort want = param.sort.sort;
  std::string what;
  switch (arg.kind) {
    case ArgValue::Kind::None:
      if (want.optional) return CheckValue::none();
      what = "none";
      break;
    case ArgValue::Kind::Bool:
      if (want.base == BaseSort::Bool) return CheckValue::boolean(arg.number != 0);
      what = arg.number != 0 ? "`true`" : "`false`";
      break;
    case ArgValue::Kind::Int:
      if (want.base == BaseSort::Int) return CheckValue::integer(arg.number);
      what = fmt::format("the integer {}", arg.number);
      break;
    case ArgValue::Kind::Entity: {
      BaseSort sort = sortOfKind(arg.entity);
      std::size_t count = functions_.domain(sort).size();
      if (arg.number < 0 || static_cast<std::uint64_t>(arg.number) >= count) {
        violate(step_, Rule::Entity, fmt::format("argument `{}` of `{}` names {} #{}, which the world does not have",
                                                 param.name, decl->name, world::entityKindName(arg.entity), arg.number));
        return std::nullopt;
      }
      CheckValue v = CheckValue::entity(sort, static_cast<std::uint32_t>(arg.number));
      if (want.base == sort) return v;
      what = fmt::format("the {} `{}`", world::entityKindName(arg.entity), valueText(v));
      break;
    }
    case ArgValue::Kind::Route: {
      if (want.base == BaseSort::Path) {
        for (world::BaseId b : arg.route)
          if (b.index >= world_.domain.bases().size()) {
            violate(step_, Rule::Entity, fmt::format("argument `{}` of `{}` drives through base #{}, which the domain does not have",
                                                     param.name, decl->name, b.index));
            return std::nullopt;
          }
        if (arg.route.empty()) {
          violate(step_, Rule::Call, fmt::format("argument `{}` of `{}` is a route with no base", param.name, decl->name));
          return std::nullopt;
        }
        return routeArg(arg.route, decl, false);
      }
      what = fmt::format("the route `{}`", routeText(arg.route));
      break;
    }
  }
  violate(step_, Rule::Call, fmt::format("argument `{}` of `{}` is {}, but its sort is `{}`", param.name, decl->name, what,
                                         ast::sortName(want)));
  return std::nullopt;
}

void OutlineReplay::execute(const Call& call, bool drives) {
  const auto& params = call.action->params;
  Bindings env;
  for (std::size_t i = 0; i < params.size(); ++i)
    (params[i].isOut ? env.holes : env.locals).emplace_back(params[i].name, call.args[i]);
  for (const auto& r : call.action->preconditions) {
    auto problems = unjudgeable(*r.condition);
    if (!problems.empty()) {
      if (unjudged_.insert(r.span.begin).second)
        for (const auto& p : problems)
          violate(step_, Rule::Unsupported,
                  fmt::format("requires of `{}` ({}) cannot be judged: {}", call.decl->name, where(r.span), p));
      continue;
    }
    if (!eval_.evaluate(*r.condition, state_, env).isTrue())
      violate(step_, Rule::Requires, fmt::format("requires of `{}` ({}) does not hold in {}: `{}`", call.decl->name,
                                                 where(r.span), callText(call), text(r.condition->span)));
  }
  for (std::size_t i = 0; i < params.size(); ++i) {
    if (!params[i].isOut || params[i].sort.sort.base != BaseSort::Path) continue;
    for (const auto* r : requirements_) {
      if (r->kind != ast::RequireKind::Path) continue;
      Bindings pathEnv = outlineEnv_;
      std::string hole = holeOf(*r->condition);
      pathEnv.holes.emplace_back(hole, call.args[i]);
      if (!eval_.evaluate(*r->condition, state_, pathEnv).isTrue())
        violate(step_, Rule::Path, fmt::format("`require path` ({}) does not hold on the route `{}` of `?{}` in {}: `{}`",
                                               where(r->span), valueText(call.args[i]), params[i].name, callText(call),
                                               text(r->condition->span)));
    }
  }
  auto before = robot();
  applyEffects(call, env);
  auto after = robot();
  if (pending_ && drives) {
    if (after && !pending_->route.empty() && *after != pending_->route.back())
      violate(step_, Rule::Move, fmt::format("the effects of `{}` leave the robot at {}, but the move of step {} ends at {}",
                                             call.decl->name, world_.domain.base(*after).name, pendingStep_,
                                             world_.domain.base(pending_->route.back()).name));
  } else if (before && after && *before != *after) {
    violate(step_, Rule::Move, fmt::format("the effects of `{}` move the robot from {} to {}, but no move before the step drives it",
                                           call.decl->name, world_.domain.base(*before).name, world_.domain.base(*after).name));
  }
  pending_.reset();
  for (const auto* r : requirements_)
    if (r->kind == ast::RequireKind::Always && !eval_.evaluate(*r->condition, state_, outlineEnv_).isTrue())
      violate(step_, Rule::Always, fmt::format("`require always` ({}) does not hold after {}: `{}`", where(r->span),
                                               callText(call), text(r->condition->span)));
}

void OutlineReplay::applyEffects(const Call& call, Bindings& env) {
  auto unsupported = [&](const ast::Stmt& s, const std::string& why) {
    violate(step_, Rule::Unsupported,
            fmt::format("an effect of `{}` ({}) cannot be executed: {}", call.decl->name, where(s.span), why));
  };
  auto judgeable = [&](const ast::Stmt& s, const ast::Expr& e) {
    auto problems = unjudgeable(e);
    for (const auto& p : problems) unsupported(s, p);
    return problems.empty();
  };
  for (const auto& s : call.action->effects) {
    std::visit(
        [&](const auto& n) {
          using T = std::decay_t<decltype(n)>;
          if constexpr (std::is_same_v<T, ast::Assign>) {
            bool ok = true;
            for (const auto& t : n.targets)
              for (const auto& a : t.args) ok = judgeable(*s, *a) && ok;
            for (const auto& v : n.values) ok = judgeable(*s, *v) && ok;
            if (!ok) return;
            // Concurrent: every side is evaluated before anything is written.
            std::vector<std::vector<CheckValue>> cells;
            std::vector<CheckValue> values;
            for (std::size_t i = 0; i < n.targets.size(); ++i) {
              std::vector<CheckValue> args;
              for (const auto& a : n.targets[i].args) args.push_back(eval_.evaluate(*a, state_, env));
              cells.push_back(std::move(args));
              values.push_back(eval_.evaluate(*n.values[i], state_, env));
            }
            for (std::size_t i = 0; i < n.targets.size(); ++i) state_.write(n.targets[i].decl, cells[i], values[i]);
          } else if constexpr (std::is_same_v<T, ast::ForallUpdate>) {
            std::vector<BaseSort> sorts;
            for (const auto& b : n.binders) {
              if (b.sort.sort.base == BaseSort::Int) return unsupported(*s, fmt::format("its `forall` over `{}: Int` has no finite range", b.name));
              sorts.push_back(b.sort.sort.base);
            }
            bool ok = (!n.guard || judgeable(*s, *n.guard)) && judgeable(*s, *n.value);
            for (const auto& a : n.target.args) ok = judgeable(*s, *a) && ok;
            if (!ok) return;
            std::map<std::vector<CheckValue>, CheckValue> writes;
            bool clash = false;
            std::size_t mark = env.locals.size();
            for (const auto& b : n.binders) env.locals.emplace_back(b.name, CheckValue::undefined());
            // A forall that never decides visits every instance.
            quantify(true, sorts, functions_, [&](std::size_t i, const CheckValue& v) { env.locals[mark + i].second = v; },
                     [&] {
                       if (!n.guard || eval_.evaluate(*n.guard, state_, env).isTrue()) {
                         std::vector<CheckValue> args;
                         for (const auto& a : n.target.args) args.push_back(eval_.evaluate(*a, state_, env));
                         CheckValue v = eval_.evaluate(*n.value, state_, env);
                         auto [it, fresh] = writes.emplace(std::move(args), v);
                         clash = clash || (!fresh && it->second != v);
                       }
                       return CheckValue::boolean(true);
                     });
            env.locals.resize(mark);
            if (clash) return unsupported(*s, "its `forall` update writes two values into one cell");
            for (const auto& [args, v] : writes) state_.write(n.target.decl, args, v);
          } else {
            unsupported(*s, "an action's effects hold only assignments");
          }
        },
        s->node);
  }
}

}  // namespace

std::vector<world::AreaId> avoidedAreas(const ast::OutlineDecl& outline, const OutlineParams& params) {
  std::vector<world::AreaId> out;
  for (const auto& r : outline.requirements)
    if (r.kind == ast::RequireKind::Path) collectAvoided(*r.condition, params, out);
  return out;
}

OutlineReport checkOutlinePlan(const Plan& plan, const ast::Unit& unit, const ast::Decl& outline,
                               const world::World& world, const OutlineParams& params,
                               const frontend::SourceManager& sources) {
  OutlineReport report;
  if (!world.scene) {
    report.violations.push_back({kFinalState, Rule::Entity, "the world has no scene, so the plan has no initial state"});
    return report;
  }
  OutlineReplay replay(unit, outline, world, params, sources, report);
  replay.run(plan);
  return report;
}

}  // namespace tampc::runtime
