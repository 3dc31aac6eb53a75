#include "wp/defined.h"

#include <vector>

#include "frontend/builtins.h"

namespace tampc::wp {

// With an explicit stack: the non-Bool part of a term can be a deep chain of `ite`s (the wp of
// many function updates), and a recursion on it could exhaust the stack.
bool provablyDefined(const Term& t) {
  std::vector<const Term*> todo{&t};
  while (!todo.empty()) {
    const Term& u = *todo.back();
    todo.pop_back();
    if (u.isBool()) continue;
    switch (u.kind()) {
      case Kind::IntConst: case Kind::NoneConst: case Kind::Var: case Kind::Hole: break;
      case Kind::App:
        if (u.symbol() == SymbolKind::Builtin && static_cast<frontend::Builtin>(u.builtin()) == frontend::Builtin::Route)
          return false;  // a missing route
        for (const auto& a : u.args()) {
          if (a.kind() == Kind::NoneConst || a.sort().optional) return false;  // may be `none`
          todo.push_back(&a);
        }
        break;
      case Kind::Ite:
        todo.push_back(&u.arg(1));
        todo.push_back(&u.arg(2));
        break;
      default: return false;  // arithmetic: it may overflow
    }
  }
  return true;
}

}  // namespace tampc::wp
