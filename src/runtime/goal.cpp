#include "runtime/goal.h"

#include "runtime/stdlib_symbols.h"
#include "world/sort_domains.h"

#include <fmt/format.h>

#include <algorithm>
#include <utility>

#include "frontend/builtins.h"
#include "wp/initial.h"
#include "wp/print.h"  // only to quote the goal in a message

namespace tampc::runtime {

using frontend::Builtin;
using wp::BaseSort;
using wp::Kind;
using wp::Term;

namespace {

// A state application the checker replays: one of the stdlib's physical symbols, by name and
// signature (stdlib_symbols.h), so an outline's own `state loc: Object -> Int` is not mistaken
// for the replayed one.
// `initial(loc)` is replayed when `loc` is: it reads the initial state (wp/initial.h).
bool replayed(const Term& app) {
  std::vector<wp::Sort> args;
  for (const auto& a : app.args()) args.push_back(a.sort());
  return physicalSymbol(wp::initialOf(app.name()).value_or(app.name()), args, app.sort()).has_value();
}

// The scene's state before any step, as the replay starts it.
ReplayedState sceneState(const world::World& world) {
  ReplayedState state;
  if (!world.scene) return state;
  state.robot = world.scene->robot();
  state.holding = world.scene->held();
  for (const auto& o : world.scene->objects()) state.loc.push_back(o.slot);
  state.processedIn.assign(world.scene->objects().size(), {});
  return state;
}

// The language's comparison: an atom over an undefined value is false; entities are equal when
// sort and index are; `<` and `<=` compare integers only.
GoalValue compare(Kind kind, const GoalValue& a, const GoalValue& b) {  // Eq, Ne, Lt, Le
  if (!a.defined() || !b.defined()) return GoalValue::boolean(false);
  bool equal = a.tag == b.tag && a.v == b.v && (a.tag != GoalValue::Tag::Entity || a.sort == b.sort);
  if (kind == Kind::Eq) return GoalValue::boolean(equal);
  if (kind == Kind::Ne) return GoalValue::boolean(!equal);
  if (a.tag != GoalValue::Tag::Int || b.tag != GoalValue::Tag::Int) return GoalValue::boolean(false);
  return GoalValue::boolean(kind == Kind::Lt ? a.v < b.v : a.v <= b.v);
}

// Integer arithmetic in 64 bits; anything else, or an overflow, has no value.
GoalValue arithmetic(Kind kind, const GoalValue& a, const GoalValue& b) {  // Add, Sub, Mul
  if (a.tag != GoalValue::Tag::Int || b.tag != GoalValue::Tag::Int) return GoalValue::undefined();
  std::int64_t r = 0;
  bool overflow = kind == Kind::Add   ? __builtin_add_overflow(a.v, b.v, &r)
                  : kind == Kind::Sub ? __builtin_sub_overflow(a.v, b.v, &r)
                                      : __builtin_mul_overflow(a.v, b.v, &r);
  return overflow ? GoalValue::undefined() : GoalValue::integer(r);
}

}  // namespace

std::vector<std::string> unjudgeable(const Term& formula, const GoalParams& params) {
  std::vector<std::string> problems;
  auto note = [&](std::string problem) {
    if (std::find(problems.begin(), problems.end(), problem) == problems.end()) problems.push_back(std::move(problem));
  };
  // Bound names by scope, so that a free variable is told from a quantified one.
  std::vector<std::string> bound;
  auto visit = [&](auto& self, const Term& t) -> void {
    switch (t.kind()) {
      case Kind::Hole: note(fmt::format("it mentions the hole `?{}`", t.name())); return;
      case Kind::Var:
        if (std::find(bound.rbegin(), bound.rend(), t.name()) == bound.rend() && !params.count(t.name()))
          note(fmt::format("`{}` has no value", t.name()));
        return;
      case Kind::App:
        if (t.symbol() == wp::SymbolKind::Function)
          note(fmt::format("function `{}` has no definition the checker can evaluate", t.name()));
        else if (t.symbol() == wp::SymbolKind::State && !replayed(t))
          note(fmt::format("it reads state `{}`, which the checker does not replay", t.name()));
        break;
      case Kind::Forall:
      case Kind::Exists: {
        for (const auto& b : t.binders())
          if (b.sort.base == BaseSort::Int) note(fmt::format("its quantifier over `{}: Int` has no finite range", b.name));
        std::size_t mark = bound.size();
        for (const auto& b : t.binders()) bound.push_back(b.name);
        self(self, t.body());
        bound.resize(mark);
        return;
      }
      default: break;
    }
    for (const auto& a : t.args()) self(self, a);
  };
  visit(visit, formula);
  return problems;
}

struct GoalEvaluator::Env {
  const ReplayedState& state;
  const GoalParams& params;
  std::vector<std::pair<const std::string*, GoalValue>> bound;  // innermost last
};

GoalEvaluator::GoalEvaluator(const world::World& world, const world::EdgeFilter& allowedPaths)
    : world_(world),
      routes_(world::Routes::compute(world.domain, allowedPaths)),
      baseCount_(static_cast<std::uint32_t>(world.domain.bases().size())),
      initial_(sceneState(world)) {
  domains_ = world::sortDomains<GoalValue>(
      world, routes_, [](BaseSort sort, std::uint32_t i) { return GoalValue::entity(sort, i); },
      [](bool b) { return GoalValue::boolean(b); });
}

const std::vector<GoalValue>& GoalEvaluator::domain(BaseSort sort) const {
  return domains_[static_cast<std::size_t>(sort)];
}

GoalValue GoalEvaluator::evaluate(const Term& formula, const ReplayedState& state, const GoalParams& params) const {
  Env env{state, params, {}};
  return eval(formula, env);
}

GoalValue GoalEvaluator::builtin(int which, const std::vector<GoalValue>& args) const {
  for (const auto& arg : args)
    if (arg.tag != GoalValue::Tag::Entity) return GoalValue::undefined();  // a world function of `none`
  const auto& d = world_.domain;
  auto index = [&](std::size_t i) { return args[i].index(); };
  // A path's two ends, or nothing for a value that is no route of the outline's graph.
  auto ends = [&](std::size_t i) -> std::optional<std::pair<world::BaseId, world::BaseId>> {
    if (args[i].sort != BaseSort::Path || baseCount_ == 0) return std::nullopt;
    return std::pair{world::BaseId{index(i) / baseCount_}, world::BaseId{index(i) % baseCount_}};
  };
  const world::Scene* scene = world_.scene ? &*world_.scene : nullptr;
  switch (static_cast<Builtin>(which)) {
    case Builtin::BaseOf: return GoalValue::entity(BaseSort::Base, d.slot(world::SlotId{index(0)}).base.index);
    case Builtin::RegionOf: return GoalValue::entity(BaseSort::Region, d.regionOf(world::BaseId{index(0)}).index);
    case Builtin::In: return GoalValue::boolean(d.regionOf(world::SlotId{index(0)}).index == index(1));
    case Builtin::Blocks: return GoalValue::boolean(d.blocks(world::SlotId{index(0)}, world::SlotId{index(1)}));
    case Builtin::Size:
      if (!scene || index(0) >= scene->objects().size()) return GoalValue::undefined();
      return GoalValue::integer(scene->object(world::ObjectId{index(0)}).size);
    case Builtin::Waiting0:
      if (!scene || index(0) >= scene->objects().size()) return GoalValue::undefined();
      return GoalValue::boolean(scene->object(world::ObjectId{index(0)}).waiting);
    case Builtin::Route: {
      world::BaseId a{index(0)}, b{index(1)};
      if (!routes_.reachable(a, b)) return GoalValue::undefined();
      return GoalValue::entity(BaseSort::Path, a.index * baseCount_ + b.index);
    }
    case Builtin::Length: {
      if (baseCount_ == 0) return GoalValue::undefined();
      auto distance = routes_.distance(world::BaseId{index(0) / baseCount_}, world::BaseId{index(0) % baseCount_});
      return distance ? GoalValue::integer(*distance) : GoalValue::undefined();
    }
    case Builtin::Crosses: {
      auto e = ends(0);
      auto route = e ? routes_.route(e->first, e->second) : std::nullopt;
      return route ? GoalValue::boolean(route->crosses(d, world::AreaId{index(1)})) : GoalValue::undefined();
    }
  }
  return GoalValue::undefined();
}

GoalValue GoalEvaluator::stateRead(const Term& t, const std::vector<GoalValue>& args, const ReplayedState& current) const {
  // `initial(f)(args)`: f in the initial state, at arguments evaluated in the current one.
  std::optional<std::string> initialName = wp::initialOf(t.name());
  const ReplayedState& state = initialName ? initial_ : current;
  // An argument that is not an entity (`loc(holding)` while the hand is empty) has no cell.
  std::optional<std::uint32_t> object;
  if (!args.empty()) {
    if (args[0].tag != GoalValue::Tag::Entity || args[0].index() >= state.loc.size()) return GoalValue::undefined();
    object = args[0].index();
  }
  std::vector<wp::Sort> sorts;
  for (const auto& a : t.args()) sorts.push_back(a.sort());
  auto physical = physicalSymbol(initialName.value_or(t.name()), sorts, t.sort());
  if (!physical) return GoalValue::undefined();  // unreachable after `unjudgeable`
  switch (*physical) {
    case Physical::Robot: return GoalValue::entity(BaseSort::Base, state.robot.index);
    case Physical::Holding:
      return state.holding ? GoalValue::entity(BaseSort::Object, state.holding->index) : GoalValue::none();
    case Physical::Traveled: return GoalValue::integer(state.traveled);
    case Physical::Loc: {
      const auto& slot = state.loc[*object];
      return slot ? GoalValue::entity(BaseSort::Slot, slot->index) : GoalValue::none();
    }
    case Physical::Processed: return GoalValue::boolean(state.processed(world::ObjectId{*object}));
  }
  return GoalValue::undefined();
}

GoalValue GoalEvaluator::eval(const Term& t, Env& env) const {
  auto truth = [&](const Term& arg) { return eval(arg, env).isTrue(); };
  switch (t.kind()) {
    case Kind::IntConst: return GoalValue::integer(t.intValue());
    case Kind::BoolConst: return GoalValue::boolean(t.boolValue());
    case Kind::NoneConst: return GoalValue::none();
    case Kind::Var: {
      for (auto it = env.bound.rbegin(); it != env.bound.rend(); ++it)
        if (*it->first == t.name()) return it->second;
      auto found = env.params.find(t.name());
      return found == env.params.end() ? GoalValue::undefined() : found->second;
    }
    case Kind::Hole: return GoalValue::undefined();  // rejected by `unjudgeable`
    case Kind::App: {
      std::vector<GoalValue> args;
      args.reserve(t.arity());
      for (const auto& a : t.args()) args.push_back(eval(a, env));
      GoalValue v = t.symbol() == wp::SymbolKind::Builtin ? builtin(t.builtin(), args)
                    : t.symbol() == wp::SymbolKind::State ? stateRead(t, args, env.state)
                                                          : GoalValue::undefined();  // a user function: rejected by `unjudgeable`
      // A Bool function at `none` or at an undefined argument is false: formulas are never undefined.
      if (t.isBool() && !v.defined()) return GoalValue::boolean(false);
      return v;
    }
    case Kind::Ite: return eval(t.arg(truth(t.arg(0)) ? 1 : 2), env);
    case Kind::Not: return GoalValue::boolean(!truth(t.arg(0)));
    case Kind::And:
      for (const auto& a : t.args())
        if (!truth(a)) return GoalValue::boolean(false);
      return GoalValue::boolean(true);
    case Kind::Or:
      for (const auto& a : t.args())
        if (truth(a)) return GoalValue::boolean(true);
      return GoalValue::boolean(false);
    case Kind::Implies: return truth(t.arg(0)) ? eval(t.arg(1), env) : GoalValue::boolean(true);
    case Kind::Iff: {
      GoalValue a = eval(t.arg(0), env), b = eval(t.arg(1), env);
      return compare(Kind::Eq, a, b);
    }
    case Kind::Eq: case Kind::Ne: case Kind::Lt: case Kind::Le: {
      GoalValue a = eval(t.arg(0), env), b = eval(t.arg(1), env);
      return compare(t.kind(), a, b);
    }
    case Kind::Gt: case Kind::Ge: {  // `a > b` is `b < a`
      GoalValue a = eval(t.arg(0), env), b = eval(t.arg(1), env);
      return compare(t.kind() == Kind::Gt ? Kind::Lt : Kind::Le, b, a);
    }
    case Kind::Add: case Kind::Mul: {
      // Left to right; one part is its own value, no part is the operator's unit.
      GoalValue acc = GoalValue::integer(t.kind() == Kind::Add ? 0 : 1);
      for (std::size_t i = 0; i < t.arity(); ++i) {
        GoalValue v = eval(t.arg(i), env);
        acc = i == 0 ? v : arithmetic(t.kind(), acc, v);
      }
      return acc;
    }
    case Kind::Sub: {
      GoalValue a = eval(t.arg(0), env), b = eval(t.arg(1), env);
      return arithmetic(Kind::Sub, a, b);
    }
    case Kind::Neg: {
      GoalValue a = eval(t.arg(0), env);
      if (a.tag != GoalValue::Tag::Int || a.v == INT64_MIN) return GoalValue::undefined();
      return GoalValue::integer(-a.v);
    }
    case Kind::Forall:
    case Kind::Exists: return quantifier(t, env);
  }
  return GoalValue::undefined();
}

GoalValue GoalEvaluator::quantifier(const Term& t, Env& env) const {
  bool isForall = t.kind() == Kind::Forall;
  const auto& binders = t.binders();
  for (const auto& b : binders)
    if (b.sort.base == BaseSort::Int) return GoalValue::undefined();  // rejected by `unjudgeable`
  for (const auto& b : binders)
    if (domain(b.sort.base).empty()) return GoalValue::boolean(isForall);
  // An odometer over the binders' domains, the last binder fastest; the first instance that
  // decides the quantifier is its value.
  std::vector<std::size_t> at(binders.size(), 0);
  std::size_t mark = env.bound.size();
  GoalValue result = GoalValue::boolean(isForall);
  while (true) {
    env.bound.resize(mark);
    for (std::size_t i = 0; i < binders.size(); ++i)
      env.bound.emplace_back(&binders[i].name, domain(binders[i].sort.base)[at[i]]);
    if (GoalValue v = eval(t.body(), env); v.isTrue() != isForall) {
      result = v;
      break;
    }
    std::size_t i = binders.size();
    while (i > 0 && ++at[i - 1] == domain(binders[i - 1].sort.base).size()) at[--i] = 0;
    if (i == 0) break;
  }
  env.bound.resize(mark);
  return result;
}

OutlineGoal outlineGoal(const Term& formula, GoalParams params, const world::World& world,
                        const world::EdgeFilter& allowedPaths) {
  OutlineGoal goal;
  goal.unsupported = unjudgeable(formula, params);
  if (!goal.unsupported.empty()) return goal;
  auto evaluator = std::make_shared<const GoalEvaluator>(world, allowedPaths);
  goal.check = [evaluator, formula, params = std::move(params)](const ReplayedState& state) -> std::vector<std::string> {
    if (evaluator->evaluate(formula, state, params).isTrue()) return {};
    return {fmt::format("does not satisfy `require final` {}", wp::print(formula))};
  };
  return goal;
}

}  // namespace tampc::runtime
