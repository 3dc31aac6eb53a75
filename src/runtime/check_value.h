#pragma once
// The plan checker's values and the meaning of the language's operators on them
// (docs/language.md): the one implementation of that meaning that both of the checker's
// evaluators call, the one of `require final` over wp::Term (goal.h) and the outline-aware
// replay's over the checked AST (replay_eval.h). Each evaluator only walks its own tree; what a
// comparison, an arithmetic operator, a world function or a quantifier's range means is here.
//
//   - a world function or state function of `none` is undefined, as are route(a, b) without a
//     route, length/crosses of an undefined path and arithmetic that overflows 64 bits;
//   - every comparison (==, !=, <, <=, >, >=, <==>) with an undefined side is false, and so is
//     a Bool function (in, blocks, crosses, a Bool state function) at `none` or an undefined
//     argument: a formula is never undefined (docs/language.md "Undefined values", wp/defined.h),
//     so the connectives are the classical ones;
//   - quantifiers range over the world's entities of their sort (Bool: false, true; Path: every
//     route of the outline's path filter), in declaration order (world/sort_domains.h).
//
// Like the rest of the checker it shares no code with src/smt, src/wp's passes or the planner.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "frontend/ast.h"
#include "world/routes.h"
#include "world/world.h"

namespace tampc::runtime {

// A value of the checker's evaluation. Entities are dense world indices; a Path is the route
// from base `a` to base `b` of the outline's routes, encoded as `a * baseCount + b` (the same
// encoding as smt::Value, so that parameter values convert one to one).
struct CheckValue {
  using BaseSort = frontend::ast::BaseSort;
  enum class Tag : std::uint8_t { Undefined, None, Bool, Int, Entity };
  Tag tag = Tag::Undefined;
  BaseSort sort = BaseSort::Error;  // Entity only
  std::int64_t v = 0;

  static CheckValue undefined() { return {}; }
  static CheckValue none() { return {Tag::None, BaseSort::None, 0}; }
  static CheckValue boolean(bool b) { return {Tag::Bool, BaseSort::Bool, b ? 1 : 0}; }
  static CheckValue integer(std::int64_t i) { return {Tag::Int, BaseSort::Int, i}; }
  static CheckValue entity(BaseSort sort, std::uint32_t index) { return {Tag::Entity, sort, index}; }

  bool defined() const { return tag != Tag::Undefined; }
  bool isTrue() const { return tag == Tag::Bool && v != 0; }
  std::uint32_t index() const { return static_cast<std::uint32_t>(v); }
  bool operator==(const CheckValue&) const = default;
  auto operator<=>(const CheckValue&) const = default;  // a key of the replay's state tables
};

enum class Comparison { Eq, Ne, Lt, Le };
enum class Arithmetic { Add, Sub, Mul, Div, Mod };

// The language's comparison: false with an undefined side; entities are equal when sort and
// index are; `<` and `<=` compare integers only (anything else is false).
CheckValue compare(Comparison op, const CheckValue& a, const CheckValue& b);
// Integer arithmetic in 64 bits (div and mod Euclidean, wp/arith.h); anything else, an overflow
// or a zero divisor is undefined.
CheckValue arithmetic(Arithmetic op, const CheckValue& a, const CheckValue& b);
CheckValue negate(const CheckValue& a);

// A Bool atom's value: false where the function has no value (at `none`, at an undefined
// argument), so that no formula is undefined.
inline CheckValue boolAtom(bool isBool, const CheckValue& v) {
  return isBool && !v.defined() ? CheckValue::boolean(false) : v;
}

// The connectives, classical, over parts evaluated on demand (`part(i)` gives part i's value),
// so that both evaluators short-circuit alike.
inline CheckValue logicalNot(const CheckValue& a) { return CheckValue::boolean(!a.isTrue()); }
template <typename Part>
CheckValue conjunction(std::size_t parts, Part&& part) {
  for (std::size_t i = 0; i < parts; ++i)
    if (!part(i).isTrue()) return CheckValue::boolean(false);
  return CheckValue::boolean(true);
}
template <typename Part>
CheckValue disjunction(std::size_t parts, Part&& part) {
  for (std::size_t i = 0; i < parts; ++i)
    if (part(i).isTrue()) return CheckValue::boolean(true);
  return CheckValue::boolean(false);
}
template <typename Then>
CheckValue implication(const CheckValue& condition, Then&& then) {
  return CheckValue::boolean(!condition.isTrue() || then().isTrue());
}

// The world functions and the quantifiers' ranges over one world with a scene and the routes of
// the outline's path filter. `world` must outlive it.
class WorldFunctions {
 public:
  WorldFunctions(const world::World& world, const world::EdgeFilter& allowedPaths);

  // `builtin` is a frontend::Builtin; an argument that is not an entity makes it undefined.
  CheckValue apply(int builtin, const std::vector<CheckValue>& args) const;
  // Every value of `sort` a quantifier ranges over (empty for Int and the optional sorts).
  const std::vector<CheckValue>& domain(frontend::ast::BaseSort sort) const;

  const world::Routes& routes() const { return routes_; }
  // The Path value of `route` (a list of bases, one base for the empty route): the value whose
  // route it is, or nothing when it is not the outline's route between its ends.
  std::optional<CheckValue> pathValue(const std::vector<world::BaseId>& route) const;
  CheckValue pathOf(world::BaseId from, world::BaseId to) const;  // route(from, to)
  // The bases of a Path value's route.
  std::vector<world::BaseId> routeOf(const CheckValue& path) const;

 private:
  const world::World& world_;
  world::Routes routes_;
  std::uint32_t baseCount_ = 0;
  std::vector<std::vector<CheckValue>> domains_;  // by BaseSort
};

// Runs `body` on every instance of `binders`' sorts (the last binder fastest) until one decides
// the quantifier: its value when it is not `isForall`'s neutral truth, else true (forall) /
// false (exists). `bind(i, value)` gives binder i its value before each call of `body`.
template <typename Bind, typename Body>
CheckValue quantify(bool isForall, const std::vector<frontend::ast::BaseSort>& sorts, const WorldFunctions& world,
                    Bind&& bind, Body&& body) {
  for (auto sort : sorts)
    if (world.domain(sort).empty()) return CheckValue::boolean(isForall);
  std::vector<std::size_t> at(sorts.size(), 0);
  while (true) {
    for (std::size_t i = 0; i < sorts.size(); ++i) bind(i, world.domain(sorts[i])[at[i]]);
    if (body().isTrue() != isForall) return CheckValue::boolean(!isForall);
    std::size_t i = sorts.size();
    while (i > 0 && ++at[i - 1] == world.domain(sorts[i - 1]).size()) at[--i] = 0;
    if (i == 0) return CheckValue::boolean(isForall);
  }
}

}  // namespace tampc::runtime
