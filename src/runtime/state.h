#pragma once
// The concrete state the incremental planner executes on: one table per `state` declaration of
// the unit (any declaration, not only the stdlib's), plus the synthetic symbols the planner adds
// (a foreach loop's set of remaining elements). A state function's table has one cell per tuple
// of its argument sorts' entities.
//
// Initial values follow the rules of initial_values.h (shared with the checker's replay): they
// come from the scene where the stdlib's names say what they mean: `robot: Base`
// (the scene's robot), `holding: Object?` (the held object), `loc: Object -> Slot?` (each
// object's slot), and an `Object -> Int` function named like an object attribute (`weight`)
// takes that attribute. Everything else starts at its sort's zero: 0, false, none; a state of a
// plain entity sort (`state here: Base;` that is not `robot`) has no sensible zero and is
// reported by `initialState` as E0510 at the declaration.
//
// Every declared symbol f also has a constant twin `initial(f)` (wp/initial.h) holding f's
// initial table, which `initial(f)` in an outline or action reads; `held` ignores the twins.
#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "frontend/ast.h"
#include "frontend/diagnostics.h"
#include "smt/ground.h"
#include "world/world.h"

namespace tampc::runtime {

using smt::Value;

struct StateSymbol {
  std::string name;
  std::vector<frontend::ast::Sort> args;
  frontend::ast::Sort result;
};

class State : public smt::StateView {
 public:
  State() = default;

  std::size_t add(StateSymbol symbol, const smt::WorldView& world, Value initial);
  const std::vector<StateSymbol>& symbols() const { return symbols_; }

  Value read(std::size_t symbol, std::span<const Value> args) const override;
  std::optional<std::size_t> symbolId(const std::string& name) const override;
  void write(std::size_t symbol, std::span<const Value> args, Value value);
  void fill(std::size_t symbol, Value value);  // every cell
  void copyCells(std::size_t from, std::size_t to);  // two symbols of one signature
  // Per entity of `sort`: whether some cell holds it (the slots objects stand on).
  std::vector<bool> held(smt::BaseSort sort, std::size_t entityCount) const;

  bool operator==(const State& other) const { return cells_ == other.cells_; }

 private:
  std::optional<std::size_t> cellIndex(std::size_t symbol, std::span<const Value> args) const;

  std::vector<StateSymbol> symbols_;
  std::vector<std::size_t> offsets_;  // first cell of each symbol
  std::vector<std::vector<std::size_t>> dims_;  // entity count per argument
  std::vector<Value> cells_;
  std::unordered_map<std::string, std::size_t> ids_;
};

// The scene's initial state for the unit's `state` declarations. Reports every declaration with
// no sensible initial value (E0510, at its name) and then returns nothing.
std::optional<State> initialState(const frontend::ast::Unit& unit, const smt::WorldView& world,
                                  frontend::Diagnostics& diags);

}  // namespace tampc::runtime
