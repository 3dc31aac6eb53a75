// `tampc parse FILE... [--dump-ast]`: the frontend alone (syntax, imports, names, sorts).
#include <iostream>

#include "cli/commands.h"
#include "frontend/frontend.h"

namespace tampc::cli {

int runParse(const Args& args) {
  if (args.positional.empty()) {
    std::cerr << "tampc: error: `parse` needs at least one file [E0601]\n";
    return kExitBadInput;
  }
  if (args.has("dump-ast") && args.positional.size() != 1) {
    std::cerr << "tampc: error: `--dump-ast` takes exactly one file [E0601]\n";
    return kExitBadInput;
  }
  frontend::SourceManager sources;
  frontend::Diagnostics diags(sources, std::cerr);
  frontend::LoadOptions options{args.values("include"), bundledRoot()};
  for (const auto& path : args.positional) {
    auto unit = frontend::loadUnit(path, sources, diags, options);
    diags.flush();
    if (unit && args.has("dump-ast") && !diags.hasErrors()) std::cout << frontend::dumpAst(unit->root(), sources);
  }
  return diags.hasErrors() ? kExitBadInput : kExitOk;
}

}  // namespace tampc::cli
