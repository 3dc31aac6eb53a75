#include "runtime/goal.h"

#include "runtime/stdlib_symbols.h"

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
// for the replayed one. `initial(loc)` is replayed when `loc` is: it reads the initial state
// (wp/initial.h).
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

Comparison comparison(Kind kind) {
  switch (kind) {
    case Kind::Eq: return Comparison::Eq;
    case Kind::Ne: return Comparison::Ne;
    case Kind::Lt: return Comparison::Lt;
    default: return Comparison::Le;
  }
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
    : world_(world, allowedPaths), initial_(sceneState(world)) {}

GoalValue GoalEvaluator::evaluate(const Term& formula, const ReplayedState& state, const GoalParams& params) const {
  Env env{state, params, {}};
  return eval(formula, env);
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
      GoalValue v = t.symbol() == wp::SymbolKind::Builtin ? world_.apply(t.builtin(), args)
                    : t.symbol() == wp::SymbolKind::State ? stateRead(t, args, env.state)
                                                          : GoalValue::undefined();  // a user function: rejected by `unjudgeable`
      // A Bool function at `none` or at an undefined argument is false: formulas are never
      // undefined (docs/language.md, "Undefined values").
      return boolAtom(t.isBool(), v);
    }
    case Kind::Ite: return eval(t.arg(truth(t.arg(0)) ? 1 : 2), env);
    case Kind::Not: return logicalNot(eval(t.arg(0), env));
    case Kind::And: return conjunction(t.arity(), [&](std::size_t i) { return eval(t.arg(i), env); });
    case Kind::Or: return disjunction(t.arity(), [&](std::size_t i) { return eval(t.arg(i), env); });
    case Kind::Implies: return implication(eval(t.arg(0), env), [&] { return eval(t.arg(1), env); });
    case Kind::Iff: {
      GoalValue a = eval(t.arg(0), env), b = eval(t.arg(1), env);
      return compare(Comparison::Eq, a, b);
    }
    case Kind::Eq: case Kind::Ne: case Kind::Lt: case Kind::Le: {
      GoalValue a = eval(t.arg(0), env), b = eval(t.arg(1), env);
      return compare(comparison(t.kind()), a, b);
    }
    case Kind::Gt: case Kind::Ge: {  // `a > b` is `b < a`
      GoalValue a = eval(t.arg(0), env), b = eval(t.arg(1), env);
      return compare(t.kind() == Kind::Gt ? Comparison::Lt : Comparison::Le, b, a);
    }
    case Kind::Add: case Kind::Mul: {
      // Left to right; one part is its own value, no part is the operator's unit.
      Arithmetic op = t.kind() == Kind::Add ? Arithmetic::Add : Arithmetic::Mul;
      GoalValue acc = GoalValue::integer(t.kind() == Kind::Add ? 0 : 1);
      for (std::size_t i = 0; i < t.arity(); ++i) {
        GoalValue v = eval(t.arg(i), env);
        acc = i == 0 ? v : arithmetic(op, acc, v);
      }
      return acc;
    }
    case Kind::Sub: case Kind::Div: case Kind::Mod: {
      GoalValue a = eval(t.arg(0), env), b = eval(t.arg(1), env);
      return arithmetic(t.kind() == Kind::Sub ? Arithmetic::Sub : t.kind() == Kind::Div ? Arithmetic::Div : Arithmetic::Mod,
                        a, b);
    }
    case Kind::Neg: return negate(eval(t.arg(0), env));
    case Kind::Forall:
    case Kind::Exists: return quantifier(t, env);
    case Kind::Lambda: case Kind::Sum: case Kind::Prod: case Kind::Count: case Kind::Min: case Kind::Max:
      break;  // never in an outline the planner ran (runtime/supported.h refuses them, E0507)
  }
  return GoalValue::undefined();
}

GoalValue GoalEvaluator::quantifier(const Term& t, Env& env) const {
  const auto& binders = t.binders();
  std::vector<BaseSort> sorts;
  for (const auto& b : binders) {
    if (b.sort.base == BaseSort::Int) return GoalValue::undefined();  // rejected by `unjudgeable`
    sorts.push_back(b.sort.base);
  }
  std::size_t mark = env.bound.size();
  for (const auto& b : binders) env.bound.emplace_back(&b.name, GoalValue::undefined());
  GoalValue result = quantify(
      t.kind() == Kind::Forall, sorts, world_, [&](std::size_t i, const GoalValue& v) { env.bound[mark + i].second = v; },
      [&] { return eval(t.body(), env); });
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
