#pragma once
// The world functions every file can use without declaring them. Their values come from the
// domain and scene; the checker knows their sorts, wp keeps them as uninterpreted symbols and the
// grounder (src/smt) replaces them by table lookups.
#include <optional>
#include <string_view>
#include <vector>

#include "frontend/ast.h"

namespace tampc::frontend {

enum class Builtin {
  BaseOf,    // base(s: Slot): Base         the b-point a slot is reached from
  RegionOf,  // region(b: Base): Region
  In,        // in(s: Slot, r: Region): Bool
  Blocks,    // blocks(a: Slot, b: Slot): Bool   an object on a is in the way of b
  Size,      // size(o: Object): Int
  Waiting0,  // waiting0(o: Object): Bool        waiting in the initial scene
  Route,     // route(a: Base, b: Base): Path    shortest route (undefined if none)
  Length,    // length(p: Path): Int
  Crosses,   // crosses(p: Path, z: Area): Bool
};

struct BuiltinInfo {
  Builtin id;
  std::string_view name;
  std::vector<ast::BaseSort> params;
  ast::BaseSort result;
  std::string_view doc;
};

const std::vector<BuiltinInfo>& allBuiltins();
std::optional<Builtin> findBuiltin(std::string_view name);
const BuiltinInfo& builtinInfo(Builtin id);

}  // namespace tampc::frontend
