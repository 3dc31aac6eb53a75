#pragma once
// The names the standard library (stdlib/tamp.tp) gives its physical state, and the thesis's
// names for its two regions: the one table that the planner's model of the physics
// (stdlib_model.h), the initial state (state.h), the plan checker's goal (goal.h) and the setup
// (planner_setup.h) read, so that a name has one meaning everywhere.
//
// A symbol is physical only by name *and* signature: an outline's own `state loc: Object -> Int`
// is not the stdlib's `loc` and is never read as a slot. The same holds for the three actions
// whose plan steps have readable forms (plan.h): an action is the stdlib's `pickup`, `place` or
// `run` when its name and its parameters' sorts and `out` marks are the stdlib's, whatever its
// body (a library may redefine them with extra effects, such as a battery). This header depends
// on nothing but the AST's sorts, so the checker can use it and stay independent of the
// planner's code.
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "frontend/ast.h"
#include "runtime/action_signature.h"

namespace tampc::runtime {

enum class Physical {
  Robot,      // robot: Base               the robot's base
  Holding,    // holding: Object?          what the robot holds
  Loc,        // loc: Object -> Slot?      where each object stands (none while held)
  Processed,  // processed: Object -> Bool set by `run` for the objects in its region
  Traveled,   // traveled: Int             the length of every route driven so far
};

struct PhysicalSymbol {
  Physical which;
  std::string_view name;
  std::vector<frontend::ast::Sort> args;
  frontend::ast::Sort result;
};

const std::vector<PhysicalSymbol>& physicalSymbols();
const PhysicalSymbol& physicalSymbol(Physical which);
// Which physical symbol a declaration is; nothing for any other name or signature.
std::optional<Physical> physicalSymbol(std::string_view name, std::span<const frontend::ast::Sort> args,
                                       frontend::ast::Sort result);

// The stdlib's actions that plans print in their readable forms (plan.h): pickup(o: Object,
// out ?p: Path), place(o: Object, s: Slot, out ?p: Path), run(m: Region). A declaration is one
// of them by name *and* signature (parameter sorts and which are `out`), so that a library's
// own pickup with extra effects (a battery) still is, and a `pickup(o: Object)` is not.
enum class StdlibAction { Pickup, Place, Run };
std::optional<StdlibAction> stdlibAction(std::string_view name, const std::vector<frontend::ast::Param>& params);
// "pickup(o: Object, out ?p: Path)", for messages.
std::string_view stdlibActionSignature(StdlibAction which);
// The same, for a signature of the planner's table (action_signature.h).
std::optional<StdlibAction> stdlibAction(const ActionSignature& signature);

// The region the thesis's files give a parameter named `machine` or `storage`
// (`masina_za_obradu`, `skladiste`; thesis-configs/README.md), or nothing.
std::optional<std::string_view> thesisRegionName(std::string_view param);

}  // namespace tampc::runtime
