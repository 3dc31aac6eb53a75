#pragma once
// Terms and a state for the grounder's unit tests: a world builtin applied, the stdlib's `loc`
// and `free`, and a state that answers `loc` from a scene and nothing else.
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "frontend/builtins.h"
#include "smt/ground.h"
#include "world/world.h"

namespace tampc::testing {

inline wp::Term builtin(frontend::Builtin b, std::vector<wp::Term> args, wp::Sort result) {
  return wp::app(wp::SymbolKind::Builtin, std::string(frontend::builtinInfo(b).name), std::move(args), result,
                 static_cast<int>(b));
}

inline wp::Term loc(wp::Term o) {
  return wp::app(wp::SymbolKind::State, "loc", {std::move(o)}, wp::Sort{wp::BaseSort::Slot, true});
}

// The stdlib's `free(s)`: forall o: Object. loc(o) != s.
inline wp::Term free(wp::Term s) {
  const wp::Sort object{wp::BaseSort::Object, false};
  return wp::forall({{"o", object}}, wp::compare(wp::Kind::Ne, loc(wp::var("o", object)), std::move(s)));
}

// loc(o) as the scene has it; nothing else.
struct LocState : smt::StateView {
  const world::World& w;
  explicit LocState(const world::World& world) : w(world) {}
  smt::Value read(std::size_t, std::span<const smt::Value> args) const override {
    const auto& slot = w.scene->object(world::ObjectId{args[0].index()}).slot;
    return slot ? smt::Value::entity(wp::BaseSort::Slot, slot->index) : smt::Value::none();
  }
  std::optional<std::size_t> symbolId(const std::string& name) const override {
    return name == "loc" ? std::optional<std::size_t>(0) : std::nullopt;
  }
};

}  // namespace tampc::testing
