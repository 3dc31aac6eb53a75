#pragma once
// The plan checker's own evaluator of an outline's `require final` (part of the checker, see
// checker.h): the goal is a wp::Term, judged on the checker's replayed state with no help from
// src/smt, src/wp's passes or the planner, so a grounding bug cannot make a wrong plan look
// right. Only wp::Term, the data structure the outline's goal arrives in, is shared.
//
// Meaning (docs/language.md, and exactly what smt::GroundQuery::evaluate computes, which
// tests/unit/runtime/test_goal.cpp compares on random formulas):
//   - a world function or state function of `none` is undefined, as are route(a, b) without a
//     route, length/crosses of an undefined path and arithmetic that overflows 64 bits;
//   - every comparison (==, !=, <, <=, >, >=, <==>) with an undefined side is false, and so is
//     a Bool function (in, blocks, crosses, a Bool state function) at `none` or an undefined
//     argument: a formula is never undefined (wp/defined.h, docs/language.md "Undefined values");
//   - the connectives are the classical ones; `ite` takes its `then` side when the condition is
//     true;
//   - quantifiers range over the world's entities of their sort (Bool: false, true; Path: every
//     route of the outline's path filter), in declaration order with the last binder fastest;
//     the value is that of the first instance that decides it, else true (forall) / false;
//   - the state functions the checker replays are the stdlib's (stdlib/tamp.tp), by name and
//     signature: robot: Base, holding: Object?, loc: Object -> Slot?, processed: Object -> Bool,
//     traveled: Int;
//   - `initial(f)` (wp/initial.h) reads f in the initial state: by default the scene's, as the
//     replay starts it; `setInitial` gives another (a replay that tracks more than the stdlib's
//     state passes its own first state).
//
// Expects: a Bool term whose free variables are outline parameters given in `params`.
// Guarantees: a formula it cannot judge (a hole, a free variable without a value, a user
// function, a quantifier over Int, a state symbol the replay does not track, such as one the
// outline declares itself) is never evaluated: `outlineGoal` lists why, and the checker reports
// each reason as an `unsupported` violation instead of a guess.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "runtime/checker.h"
#include "wp/formula.h"
#include "world/routes.h"
#include "world/world.h"

namespace tampc::runtime {

// A value of the checker's evaluation. Entities are dense world indices; a Path is the route
// from base `a` to base `b`, encoded as `a * baseCount + b` (the same encoding as
// smt::Value, so that parameter values convert one to one).
struct GoalValue {
  enum class Tag : std::uint8_t { Undefined, None, Bool, Int, Entity };
  Tag tag = Tag::Undefined;
  wp::BaseSort sort = wp::BaseSort::Error;  // Entity only
  std::int64_t v = 0;

  static GoalValue undefined() { return {}; }
  static GoalValue none() { return {Tag::None, wp::BaseSort::None, 0}; }
  static GoalValue boolean(bool b) { return {Tag::Bool, wp::BaseSort::Bool, b ? 1 : 0}; }
  static GoalValue integer(std::int64_t i) { return {Tag::Int, wp::BaseSort::Int, i}; }
  static GoalValue entity(wp::BaseSort sort, std::uint32_t index) { return {Tag::Entity, sort, index}; }

  bool defined() const { return tag != Tag::Undefined; }
  bool isTrue() const { return tag == Tag::Bool && v != 0; }
  std::uint32_t index() const { return static_cast<std::uint32_t>(v); }
  bool operator==(const GoalValue&) const = default;
};

using GoalParams = std::map<std::string, GoalValue>;

// Why `formula` cannot be judged by the checker, one sentence part per problem (empty: it can).
std::vector<std::string> unjudgeable(const wp::Term& formula, const GoalParams& params);

// Evaluates closed formulas on replayed states of one world. `world` (with a scene) must outlive
// the evaluator; `allowedPaths` is the outline's path filter (empty: every path), so that Path
// values mean what they mean to the outline.
class GoalEvaluator {
 public:
  GoalEvaluator(const world::World& world, const world::EdgeFilter& allowedPaths);

  // The value of `formula`, which `unjudgeable` must have accepted.
  GoalValue evaluate(const wp::Term& formula, const ReplayedState& state, const GoalParams& params) const;
  // The state `initial(f)` reads (the scene's until this is called).
  void setInitial(ReplayedState initial) { initial_ = std::move(initial); }
  const ReplayedState& initial() const { return initial_; }

 private:
  struct Env;
  GoalValue eval(const wp::Term& t, Env& env) const;
  GoalValue quantifier(const wp::Term& t, Env& env) const;
  GoalValue builtin(int builtin, const std::vector<GoalValue>& args) const;
  GoalValue stateRead(const wp::Term& t, const std::vector<GoalValue>& args, const ReplayedState& state) const;
  const std::vector<GoalValue>& domain(wp::BaseSort sort) const;

  const world::World& world_;
  world::Routes routes_;
  std::uint32_t baseCount_ = 0;
  std::vector<std::vector<GoalValue>> domains_;  // by BaseSort
  ReplayedState initial_;
};

// The checker's goal for an outline's `require final` `formula` with parameter values
// `params`: `check` says "does not satisfy `require final` ..." when it fails, and
// `unsupported` (when not empty) is why the checker cannot judge it at all.
struct OutlineGoal {
  GoalCheck check;
  std::vector<std::string> unsupported;
};
OutlineGoal outlineGoal(const wp::Term& formula, GoalParams params, const world::World& world,
                        const world::EdgeFilter& allowedPaths);

}  // namespace tampc::runtime
