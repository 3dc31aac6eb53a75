#include "frontend/builtins.h"

namespace tampc::frontend {

using ast::BaseSort;

const std::vector<BuiltinInfo>& allBuiltins() {
  static const std::vector<BuiltinInfo> builtins = {
      {Builtin::BaseOf, "base", {BaseSort::Slot}, BaseSort::Base, "the base a slot is reached from"},
      {Builtin::RegionOf, "region", {BaseSort::Base}, BaseSort::Region, "the region a base stands at"},
      {Builtin::In, "in", {BaseSort::Slot, BaseSort::Region}, BaseSort::Bool, "the slot belongs to the region"},
      {Builtin::Blocks, "blocks", {BaseSort::Slot, BaseSort::Slot}, BaseSort::Bool,
       "an object on the first slot is in the way of the second"},
      {Builtin::Size, "size", {BaseSort::Object}, BaseSort::Int, "the object's size"},
      {Builtin::Waiting0, "waiting0", {BaseSort::Object}, BaseSort::Bool, "the object waits for processing in the initial scene"},
      {Builtin::Route, "route", {BaseSort::Base, BaseSort::Base}, BaseSort::Path, "the shortest route between two bases"},
      {Builtin::Length, "length", {BaseSort::Path}, BaseSort::Int, "the length of a route"},
      {Builtin::Crosses, "crosses", {BaseSort::Path, BaseSort::Area}, BaseSort::Bool, "the route passes through the area"},
  };
  return builtins;
}

std::optional<Builtin> findBuiltin(std::string_view name) {
  for (const auto& info : allBuiltins())
    if (info.name == name) return info.id;
  return std::nullopt;
}

const BuiltinInfo& builtinInfo(Builtin id) { return allBuiltins()[static_cast<std::size_t>(id)]; }

}  // namespace tampc::frontend
