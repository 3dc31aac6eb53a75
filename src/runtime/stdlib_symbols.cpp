#include "runtime/stdlib_symbols.h"

#include <algorithm>

namespace tampc::runtime {

using frontend::ast::BaseSort;
using frontend::ast::Sort;

const std::vector<PhysicalSymbol>& physicalSymbols() {
  static const std::vector<PhysicalSymbol> symbols = {
      {Physical::Robot, "robot", {}, Sort{BaseSort::Base, false}},
      {Physical::Holding, "holding", {}, Sort{BaseSort::Object, true}},
      {Physical::Loc, "loc", {Sort{BaseSort::Object, false}}, Sort{BaseSort::Slot, true}},
      {Physical::Processed, "processed", {Sort{BaseSort::Object, false}}, Sort{BaseSort::Bool, false}},
      {Physical::Traveled, "traveled", {}, Sort{BaseSort::Int, false}},
  };
  return symbols;
}

const PhysicalSymbol& physicalSymbol(Physical which) { return physicalSymbols()[static_cast<std::size_t>(which)]; }

// Arguments are compared by base sort: an application's argument may be optional (`loc(holding)`)
// where the declaration's is not.
std::optional<Physical> physicalSymbol(std::string_view name, std::span<const Sort> args, Sort result) {
  auto sameBase = [](const Sort& a, const Sort& b) { return a.base == b.base; };
  for (const auto& p : physicalSymbols())
    if (p.name == name && p.result == result && std::equal(p.args.begin(), p.args.end(), args.begin(), args.end(), sameBase))
      return p.which;
  return std::nullopt;
}

std::optional<StdlibAction> stdlibAction(const ActionSignature& signature) {
  struct Shape {
    StdlibAction which;
    std::string_view name;
    std::vector<std::pair<BaseSort, bool>> params;  // sort (never optional) and `out`
  };
  static const std::vector<Shape> shapes = {
      {StdlibAction::Pickup, "pickup", {{BaseSort::Object, false}, {BaseSort::Path, true}}},
      {StdlibAction::Place, "place", {{BaseSort::Object, false}, {BaseSort::Slot, false}, {BaseSort::Path, true}}},
      {StdlibAction::Run, "run", {{BaseSort::Region, false}}},
  };
  auto same = [](const ActionParam& p, const std::pair<BaseSort, bool>& shape) {
    return p.sort == Sort{shape.first, false} && p.out == shape.second;
  };
  for (const auto& shape : shapes)
    if (shape.name == signature.name &&
        std::equal(signature.params.begin(), signature.params.end(), shape.params.begin(), shape.params.end(), same))
      return shape.which;
  return std::nullopt;
}

std::optional<std::string_view> thesisRegionName(std::string_view param) {
  if (param == "machine") return "masina_za_obradu";
  if (param == "storage") return "skladiste";
  return std::nullopt;
}

}  // namespace tampc::runtime
