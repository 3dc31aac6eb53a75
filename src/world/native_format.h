#pragma once
// Our own syntax for domains and scenes (DESIGN.md §6, docs/world-format.md), given meaning from
// the AST the frontend builds. Declarations may come in any order inside a domain (a base may
// name a region declared after it); the checks are those of the thesis format (builder.h).
#include <optional>

#include "frontend/ast.h"
#include "frontend/diagnostics.h"
#include "world/world.h"

namespace tampc::world::native {

// `decl` must hold an ast::DomainDecl.
std::optional<Domain> domainFromAst(const frontend::ast::Decl& decl, frontend::Diagnostics& diags);
// `decl` must hold an ast::SceneDecl; its `of` name must be the domain's name.
std::optional<Scene> sceneFromAst(const frontend::ast::Decl& decl, const Domain& domain,
                                  frontend::Diagnostics& diags);

}  // namespace tampc::world::native
