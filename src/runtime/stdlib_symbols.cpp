#include "runtime/stdlib_symbols.h"

#include <algorithm>
#include <utility>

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

namespace {

struct ActionShape {
  StdlibAction which;
  std::string_view name;
  std::vector<std::pair<BaseSort, bool>> params;  // sort, out
  std::string_view signature;
};

const std::vector<ActionShape>& actionShapes() {
  static const std::vector<ActionShape> shapes = {
      {StdlibAction::Pickup, "pickup", {{BaseSort::Object, false}, {BaseSort::Path, true}}, "pickup(o: Object, out ?p: Path)"},
      {StdlibAction::Place, "place", {{BaseSort::Object, false}, {BaseSort::Slot, false}, {BaseSort::Path, true}},
       "place(o: Object, s: Slot, out ?p: Path)"},
      {StdlibAction::Run, "run", {{BaseSort::Region, false}}, "run(m: Region)"},
  };
  return shapes;
}

}  // namespace

std::optional<StdlibAction> stdlibAction(std::string_view name, const std::vector<frontend::ast::Param>& params) {
  for (const auto& shape : actionShapes()) {
    if (shape.name != name || shape.params.size() != params.size()) continue;
    bool same = true;
    for (std::size_t i = 0; i < params.size(); ++i)
      same = same && params[i].sort.sort == Sort{shape.params[i].first, false} && params[i].isOut == shape.params[i].second;
    if (same) return shape.which;
  }
  return std::nullopt;
}

std::string_view stdlibActionSignature(StdlibAction which) {
  return actionShapes()[static_cast<std::size_t>(which)].signature;
}

std::optional<StdlibAction> stdlibAction(const ActionSignature& signature) {
  auto same = [](const ActionParam& p, const std::pair<BaseSort, bool>& shape) {
    return p.sort == Sort{shape.first, false} && p.out == shape.second;
  };
  for (const auto& shape : actionShapes())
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
