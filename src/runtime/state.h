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
//
// A state may keep an undo journal: while it is on, every write that changes a cell records the
// cell's old value, so the incremental search returns to an earlier state by undoing the writes
// made since (`undoTo` a `mark`) instead of keeping a copy of the whole state per search node
// (a thousand objects: 2000 nodes of 100 KB each), and a state as it was at a mark can be read
// without a copy (`At`).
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
  // Its history for indexes kept between queries (smt::IndexKeeper): the journal's entries since
  // a token, while no undo went past it and every change since was journaled.
  std::optional<smt::StateToken> token() const override;
  bool changesSince(const smt::StateToken& since, std::size_t symbol, std::vector<smt::ChangedCell>& out) const override;
  void write(std::size_t symbol, std::span<const Value> args, Value value);
  void fill(std::size_t symbol, Value value);  // every cell
  void copyCells(std::size_t from, std::size_t to);  // two symbols of one signature
  // Per entity of `sort`: whether some cell holds it (the slots objects stand on).
  std::vector<bool> held(smt::BaseSort sort, std::size_t entityCount) const;

  bool operator==(const State& other) const { return cells_ == other.cells_; }

  // The undo journal (above). Turning it off keeps what it holds.
  void setJournaling(bool on) { journaling_ = on; }
  bool journaling() const { return journaling_; }
  std::size_t mark() const { return journal_.size(); }
  // Undoes every write since `mark` (one of this state's marks, not undone past yet).
  void undoTo(std::size_t mark);
  // Forgets the writes since `mark` without undoing them.
  void dropJournal(std::size_t mark) {
    journal_.resize(mark);
    ++epoch_;  // the changes since are no longer recorded
  }

  // The state as it was at `mark`: reads the cells through the journal. Valid while the state
  // lives and is not undone past the mark.
  class At : public smt::StateView {
   public:
    At(const State& state, std::size_t mark) : state_(state), mark_(mark) {}
    Value read(std::size_t symbol, std::span<const Value> args) const override;
    std::optional<std::size_t> symbolId(const std::string& name) const override { return state_.symbolId(name); }

   private:
    const State& state_;
    std::size_t mark_;
  };

 private:
  struct Change {
    std::size_t cell;
    Value old;
    std::uint64_t sequence;  // of the write, unique in this state's life
  };
  // A state's identity for its tokens; a copy is another state, whose history is its own.
  struct Identity {
    std::uint64_t value = next();
    Identity() = default;
    Identity(const Identity&) : value(next()) {}
    Identity& operator=(const Identity&) {
      value = next();
      return *this;
    }
    static std::uint64_t next();
  };
  std::optional<std::size_t> cellIndex(std::size_t symbol, std::span<const Value> args) const;
  void set(std::size_t cell, Value value);

  std::vector<StateSymbol> symbols_;
  std::vector<std::size_t> offsets_;  // first cell of each symbol
  std::vector<std::vector<std::size_t>> dims_;  // entity count per argument
  std::vector<Value> cells_;
  std::unordered_map<std::string, std::size_t> ids_;
  bool journaling_ = false;
  std::vector<Change> journal_;
  Identity identity_;
  std::uint64_t epoch_ = 0;     // changes not journaled
  std::uint64_t sequence_ = 0;  // of the last journaled write
};

// The scene's initial state for the unit's `state` declarations. Reports every declaration with
// no sensible initial value (E0510, at its name) and then returns nothing.
std::optional<State> initialState(const frontend::ast::Unit& unit, const smt::WorldView& world,
                                  frontend::Diagnostics& diags);

}  // namespace tampc::runtime
