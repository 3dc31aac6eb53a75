#include "runtime/action_signature.h"

namespace tampc::runtime {

namespace ast = frontend::ast;

ActionSignatures actionSignatures(const ast::Unit& unit) {
  ActionSignatures out;
  for (const auto& module : unit.modules)
    for (const auto& decl : module.decls) {
      const auto* action = std::get_if<ast::ActionDecl>(&decl->node);
      if (action == nullptr) continue;
      ActionSignature signature{decl->name, {}};
      for (const auto& p : action->params) signature.params.push_back({p.name, p.sort.sort, p.isOut});
      out.insert_or_assign(decl->name, std::move(signature));
    }
  return out;
}

}  // namespace tampc::runtime
