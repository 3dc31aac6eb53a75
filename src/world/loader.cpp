#include "world/loader.h"

#include <cctype>
#include <filesystem>
#include <vector>

#include "frontend/frontend.h"
#include "world/native_format.h"
#include "world/routes.h"
#include "world/thesis_format.h"

namespace tampc::world {

namespace ast = frontend::ast;
using frontend::DiagKind;
using frontend::Diagnostics;
using frontend::FileId;
using frontend::SourceManager;

std::optional<Format> detectFormat(std::string_view text) {
  static constexpr std::string_view kDeclKeywords[] = {"domain",   "scene",    "import", "state",  "predicate",
                                                       "function", "axiom",    "action", "outline", "program"};
  std::size_t i = text.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;
  while (i < text.size()) {
    char c = text[i];
    if (c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f') {
      ++i;
    } else if (text.substr(i, 2) == "//" || text.substr(i, 2) == "/*") {
      return Format::Native;  // thesis files have no comments
    } else {
      break;
    }
  }
  std::size_t end = i;
  while (end < text.size() && (std::isalnum(static_cast<unsigned char>(text[end])) || text[end] == '_')) ++end;
  std::string_view word = text.substr(i, end - i);
  for (std::string_view keyword : kDeclKeywords)
    if (word == keyword) return Format::Native;
  if (thesis::looksLikeThesis(text)) return Format::Thesis;
  return std::nullopt;
}

namespace {

Span fileStart(FileId file) { return Span{file, 0, 0}; }

// One input file, parsed at most once even when it serves as domain and scene.
struct Input {
  FileId file;
  Format format;
  std::optional<ast::Unit> modules;  // our syntax only: the file and what it imports
};

std::optional<Input> openInput(FileId file, SourceManager& sources, Diagnostics& diags,
                               const frontend::LoadOptions& imports) {
  const auto& source = sources.file(file);
  auto format = detectFormat(source.text());
  if (!format) {
    diags.error(DiagKind::WorldUnknownFormat, fileStart(file),
                "`{}` is neither a thesis-format file (with headers such as `Povrsine` or `Pocetna pozicija "
                "robota`) nor a `domain` or `scene` in our syntax",
                source.path());
    return std::nullopt;
  }
  Input input{file, *format, std::nullopt};
  if (*format == Format::Native) {
    const std::size_t errorsBefore = diags.errorCount();
    input.modules = frontend::parseWithImports(file, sources, diags, imports);
    if (diags.errorCount() != errorsBefore) return std::nullopt;
  }
  return input;
}

// The file's own declarations first (the root module is the unit's last), then the imports'.
template <typename Node>
std::vector<const ast::Decl*> declsOf(const ast::Unit& unit) {
  std::vector<const ast::Decl*> found;
  for (auto module = unit.modules.rbegin(); module != unit.modules.rend(); ++module)
    for (const auto& decl : module->decls)
      if (std::holds_alternative<Node>(decl->node)) found.push_back(decl.get());
  return found;
}

// The single declaration of a kind in a file, or an error when there are several.
const ast::Decl* single(const std::vector<const ast::Decl*>& decls, const char* keyword, Diagnostics& diags) {
  if (decls.size() > 1) {
    diags.error(DiagKind::WorldManyDecls, decls[1]->nameSpan, "a file given to tampc may declare one `{}`; `{}` is the second",
                keyword, decls[1]->name);
    diags.note(decls[0]->nameSpan, "the first is `{}`", decls[0]->name);
    return nullptr;
  }
  return decls.empty() ? nullptr : decls[0];
}

std::optional<Domain> loadDomain(const Input& input, const SourceManager& sources, Diagnostics& diags) {
  const auto& source = sources.file(input.file);
  if (input.format == Format::Thesis) {
    if (thesis::isSceneFile(source.text())) {
      diags.error(DiagKind::WorldWrongFileKind, fileStart(input.file),
                  "`{}` is a thesis scene file, but a domain is expected here (a thesis domain file starts with "
                  "`Povrsine`)",
                  source.path());
      return std::nullopt;
    }
    return thesis::loadDomain(input.file, sources, diags);
  }
  auto domains = declsOf<ast::DomainDecl>(*input.modules);
  if (domains.empty()) {
    diags.error(DiagKind::WorldWrongFileKind, fileStart(input.file), "`{}` declares no `domain`{}", source.path(),
                declsOf<ast::SceneDecl>(*input.modules).empty() ? "" : "; a file with only a scene goes with `--scene`");
    return std::nullopt;
  }
  const ast::Decl* decl = single(domains, "domain", diags);
  if (decl == nullptr) return std::nullopt;
  return native::domainFromAst(*decl, diags);
}

// `required`: the file was given as the scene, so it must hold one.
std::optional<Scene> loadScene(const Input& input, const Domain& domain, bool required, bool& failed,
                               const SourceManager& sources, Diagnostics& diags) {
  const auto& source = sources.file(input.file);
  failed = true;
  if (input.format == Format::Thesis) {
    if (!thesis::isSceneFile(source.text())) {
      diags.error(DiagKind::WorldWrongFileKind, fileStart(input.file),
                  "`{}` is a thesis domain file, but a scene is expected here (a thesis scene file starts with "
                  "`Pocetna pozicija robota`)",
                  source.path());
      return std::nullopt;
    }
    auto scene = thesis::loadScene(input.file, domain, sources, diags);
    failed = !scene;
    return scene;
  }
  auto scenes = declsOf<ast::SceneDecl>(*input.modules);
  if (scenes.empty()) {
    if (!required) {
      failed = false;
      return std::nullopt;
    }
    diags.error(DiagKind::WorldWrongFileKind, fileStart(input.file), "`{}` declares no `scene`", source.path());
    return std::nullopt;
  }
  const ast::Decl* decl = single(scenes, "scene", diags);
  if (decl == nullptr) return std::nullopt;
  auto scene = native::sceneFromAst(*decl, domain, diags);
  failed = !scene;
  return scene;
}

void warnAboutWorld(const World& world, Diagnostics& diags) {
  const Domain& domain = world.domain;
  for (std::uint32_t r = 0; r < domain.regions().size(); ++r) {
    if (!domain.slotsIn(RegionId{r}).empty()) continue;
    diags.error(DiagKind::WarnRegionNoSlot, domain.regions()[r].span, "region `{}` has no slot; nothing can be placed in it",
                domain.regions()[r].name);
  }
  if (!world.scene) return;
  const BaseId robot = world.scene->robot();
  Routes routes = Routes::compute(domain);
  for (std::uint32_t b = 0; b < domain.bases().size(); ++b) {
    if (routes.reachable(robot, BaseId{b})) continue;
    diags.error(DiagKind::WarnUnreachableBase, domain.bases()[b].span,
                "base `{}` cannot be reached from the robot's base `{}`", domain.bases()[b].name,
                domain.base(robot).name);
  }
}

}  // namespace

std::optional<World> loadWorld(FileId domainFile, std::optional<FileId> sceneFile, SourceManager& sources,
                               Diagnostics& diags, const frontend::LoadOptions& imports) {
  auto domainInput = openInput(domainFile, sources, diags, imports);
  if (!domainInput) return std::nullopt;
  auto domain = loadDomain(*domainInput, sources, diags);
  if (!domain) return std::nullopt;

  World world{std::move(*domain), std::nullopt};
  bool failed = false;
  if (!sceneFile || *sceneFile == domainFile) {
    // A scene in the domain's own file is optional unless the file was named as the scene too.
    if (domainInput->format == Format::Native)
      world.scene = loadScene(*domainInput, world.domain, sceneFile.has_value(), failed, sources, diags);
    else if (sceneFile)
      world.scene = loadScene(*domainInput, world.domain, true, failed, sources, diags);
  } else {
    auto sceneInput = openInput(*sceneFile, sources, diags, imports);
    if (!sceneInput) return std::nullopt;
    world.scene = loadScene(*sceneInput, world.domain, true, failed, sources, diags);
  }
  if (failed) return std::nullopt;
  warnAboutWorld(world, diags);
  return world;
}

std::optional<World> loadWorld(const WorldFiles& files, SourceManager& sources, Diagnostics& diags) {
  auto domainFile = frontend::readSource(files.domain, sources, diags);
  if (!domainFile) return std::nullopt;
  std::optional<FileId> sceneFile;
  if (files.scene) {
    std::error_code ec;
    if (std::filesystem::equivalent(files.domain, *files.scene, ec) && !ec) {
      sceneFile = domainFile;
    } else {
      sceneFile = frontend::readSource(*files.scene, sources, diags);
      if (!sceneFile) return std::nullopt;
    }
  }
  return loadWorld(*domainFile, sceneFile, sources, diags, files.imports);
}

}  // namespace tampc::world
