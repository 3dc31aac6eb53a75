#pragma once
// The declared signatures of a unit's actions: each parameter's name, sort and whether it is an
// `out` hole. The guarded-command IR keeps only a call's argument terms (wp/gcl.h), so whoever
// needs to name a call's arguments, the planner when it records a CallStep (plan.h) and the JSON
// reader when it resolves a call's argument names by their sorts (plan_reader.h), reads them
// here. Built from the checked AST once; nothing else of the AST is kept.
#include <map>
#include <string>
#include <vector>

#include "frontend/ast.h"

namespace tampc::runtime {

struct ActionParam {
  std::string name;  // as declared, without the `?` of an out-hole
  frontend::ast::Sort sort;
  bool out = false;  // `out ?p: Path`

  // The argument's key in a plan (CallArg::param, the JSON `args` object): an out-hole with its `?`.
  std::string key() const { return out ? "?" + name : name; }
};

struct ActionSignature {
  std::string name;
  std::vector<ActionParam> params;
};

using ActionSignatures = std::map<std::string, ActionSignature, std::less<>>;

// Every action of the unit, imported ones included (a checked unit has one action per name).
ActionSignatures actionSignatures(const frontend::ast::Unit& unit);

}  // namespace tampc::runtime
