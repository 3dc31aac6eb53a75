// `tampc world --domain D [--scene S] [--emit text|json|tp|svg|html] [-o FILE]`: load a world and show
// it; svg and html draw it (docs/viewer.md).
#include <iostream>

#include "cli/commands.h"
#include "cli/html.h"
#include "world/loader.h"
#include "world/print.h"
#include "world/routes.h"

namespace tampc::cli {

int runWorld(const Args& args) {
  auto domain = args.value("domain");
  if (!domain) {
    std::cerr << "tampc: error: `world` needs `--domain FILE` [E0601]\n";
    return kExitBadInput;
  }
  if (!args.positional.empty()) {
    std::cerr << "tampc: error: `world` takes no file arguments; give the files with `--domain` and `--scene` [E0601]\n";
    return kExitBadInput;
  }
  std::string emit = args.value("emit").value_or("text");
  if (emit != "text" && emit != "json" && emit != "tp" && emit != "svg" && emit != "html") {
    std::cerr << "tampc: error: `--emit " << emit << "` is not known; `world` emits text, json, tp, svg or html [E0601]\n";
    return kExitBadInput;
  }

  frontend::SourceManager sources;
  frontend::Diagnostics diags(sources, std::cerr);
  auto world = world::loadWorld(world::WorldFiles{*domain, args.value("scene"), frontend::LoadOptions{{}, bundledRoot()}}, sources, diags);
  diags.flush();
  if (!world) return kExitBadInput;

  std::string text;
  if (emit == "tp") {
    text = world::formatTp(*world);
  } else {
    world::Routes routes = world::Routes::compute(world->domain);
    if (emit == "json") text = world::formatJson(*world, routes);
    else if (emit == "svg") text = world::formatSvg(*world, routes, world::layoutDomain(world->domain), {});
    else if (emit == "html") {
      ViewerInput page;
      page.title = "domain " + world->domain.name() + (world->scene ? ", scene " + world->scene->name() : "");
      text = viewerPage(*world, routes, page);
    }
    else text = world::formatSummary(*world, routes);
  }

  return writeResult(args, text) ? kExitOk : kExitBadInput;
}

}  // namespace tampc::cli
