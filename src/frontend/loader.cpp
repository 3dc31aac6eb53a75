// Reading source files and loading a unit (steps 1 and 3 of frontend.h).
//
// readSource guarantees that a file it accepts is a regular file of valid UTF-8 without NUL
// bytes (a leading byte-order mark is dropped), so the lexer never sees bytes it cannot map.
// loadUnit follows imports depth-first with an explicit stack (an import chain is
// user-controlled, so its depth must not become C++ stack depth), loads every file once, and
// returns the modules dependencies-first with the root last.
#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>

#include "frontend/frontend.h"

namespace tampc::frontend {

namespace fs = std::filesystem;

namespace {

// Spans are 32-bit offsets and the parser holds a file as UTF-32, so a bound keeps memory sane; no
// hand-written source comes near it.
constexpr std::uintmax_t kMaxSourceBytes = 64u << 20;

// How a path is shown in diagnostics: relative to the working directory when the file is below
// it (so messages and golden files do not depend on where the checkout lives), else absolute.
std::string displayPath(const fs::path& path) {
  fs::path normal = path.lexically_normal();
  if (normal.is_absolute()) {
    std::error_code ec;
    fs::path cwd = fs::current_path(ec);
    if (!ec) {
      fs::path relative = normal.lexically_relative(cwd);
      if (!relative.empty() && *relative.begin() != "..") return relative.string();
    }
  }
  return normal.string();
}

// The identity of a file, so that two spellings of one path load it once.
std::string fileKey(const std::string& path) {
  std::error_code ec;
  fs::path canonical = fs::weakly_canonical(path, ec);
  return ec ? fs::path(path).lexically_normal().string() : canonical.string();
}

}  // namespace

std::optional<FileId> readSource(const std::string& path, SourceManager& sources, Diagnostics& diags,
                                 Span importedFrom) {
  std::error_code ec;
  fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) {
    diags.error(DiagKind::CannotReadFile, importedFrom, "cannot read `{}`: no such file", path);
    return std::nullopt;
  }
  if (fs::is_directory(status)) {
    diags.error(DiagKind::FileIsDirectory, importedFrom, "`{}` is a directory, not a source file", path);
    return std::nullopt;
  }
  // Devices and pipes could block or never end.
  if (!fs::is_regular_file(status)) {
    diags.error(DiagKind::CannotReadFile, importedFrom, "cannot read `{}`: not a regular file", path);
    return std::nullopt;
  }
  std::uintmax_t size = fs::file_size(path, ec);
  if (!ec && size > kMaxSourceBytes) {
    diags.error(DiagKind::CannotReadFile, importedFrom, "cannot read `{}`: {} bytes is more than the {} MiB a source file may have",
                path, size, kMaxSourceBytes >> 20);
    return std::nullopt;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    diags.error(DiagKind::CannotReadFile, importedFrom, "cannot read `{}`: {}", path, std::strerror(errno));
    return std::nullopt;
  }
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) {
    diags.error(DiagKind::CannotReadFile, importedFrom, "cannot read `{}`: {}", path, std::strerror(errno));
    return std::nullopt;
  }
  if (text.size() > kMaxSourceBytes) {  // it grew between the size check and the read
    diags.error(DiagKind::CannotReadFile, importedFrom, "cannot read `{}`: more than {} MiB", path,
                kMaxSourceBytes >> 20);
    return std::nullopt;
  }
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.erase(0, 3);

  // Register the file even when it is unusable, so that the diagnostic can point into it.
  FileId file = sources.add(path, std::move(text));
  if (!checkText(file, sources, diags)) return std::nullopt;
  return file;
}

namespace {

// One file on the import stack, with the import it is following now.
struct Frame {
  std::string key;
  ast::Module module;
  std::size_t nextDecl = 0;
  Span following;  // the import of this file that led to the frame above
};

// Where `import "name"` finds its file: next to the importing file, then in the bundled root,
// then in each `-I` folder. Returns the searched candidates when none exists.
std::optional<std::string> resolveImport(const std::string& name, const std::string& importer,
                                         const LoadOptions& options, std::vector<std::string>& searched) {
  fs::path written(name);
  std::vector<fs::path> candidates;
  if (written.is_absolute()) {
    candidates.push_back(written);
  } else {
    candidates.push_back(fs::path(importer).parent_path() / written);
    if (!options.bundledRoot.empty()) candidates.push_back(fs::path(options.bundledRoot) / written);
    for (const auto& dir : options.includeDirs) candidates.push_back(fs::path(dir) / written);
  }
  for (const auto& candidate : candidates) {
    std::string shown = displayPath(candidate);
    std::error_code ec;
    if (fs::exists(candidate, ec)) return shown;
    searched.push_back(std::move(shown));
  }
  return std::nullopt;
}

}  // namespace

std::optional<ast::Unit> loadUnit(const std::string& path, SourceManager& sources, Diagnostics& diags,
                                  const LoadOptions& options) {
  std::size_t errorsBefore = diags.errorCount();
  std::optional<FileId> root = readSource(path, sources, diags);
  if (!root) return std::nullopt;
  ast::Unit unit = parseWithImports(*root, sources, diags, options);
  // Names cannot be checked meaningfully after a file or syntax error: they would only cascade.
  if (diags.errorCount() == errorsBefore) checkUnit(unit, diags);
  return unit;
}

ast::Unit parseWithImports(FileId root, SourceManager& sources, Diagnostics& diags, const LoadOptions& options) {
  ast::Unit unit;
  std::set<std::string> finished;  // loaded, or failed to load: never tried again
  std::vector<Frame> stack;
  stack.push_back(Frame{fileKey(sources.file(root).path()), parseModule(root, sources, diags), 0, {}});
  while (!stack.empty()) {
    Frame& top = stack.back();
    if (top.nextDecl == top.module.decls.size()) {
      finished.insert(top.key);
      unit.modules.push_back(std::move(top.module));
      stack.pop_back();
      continue;
    }
    const ast::Decl& decl = *top.module.decls[top.nextDecl++];
    const auto* import = std::get_if<ast::Import>(&decl.node);
    if (!import) continue;

    const std::string& importer = sources.file(top.module.file).path();
    std::vector<std::string> searched;
    std::optional<std::string> found = resolveImport(import->path, importer, options, searched);
    if (!found) {
      diags.error(DiagKind::UnknownImport, import->pathSpan, "cannot find `{}` to import", import->path);
      for (const auto& place : searched) diags.note({}, "not found at `{}`", place);
      continue;
    }
    std::string key = fileKey(*found);
    if (finished.count(key)) continue;
    auto onStack = std::find_if(stack.begin(), stack.end(), [&](const Frame& f) { return f.key == key; });
    if (onStack != stack.end()) {
      const std::string& target = sources.file(onStack->module.file).path();
      if (onStack + 1 == stack.end()) {
        diags.error(DiagKind::ImportCycle, import->pathSpan, "`{}` imports itself", target);
        continue;
      }
      diags.error(DiagKind::ImportCycle, import->pathSpan, "importing `{}` here closes a cycle of imports",
                  target);
      for (auto it = onStack; it + 1 != stack.end(); ++it)
        diags.note(it->following, "`{}` imports `{}` here", sources.file(it->module.file).path(),
                   sources.file((it + 1)->module.file).path());
      continue;
    }
    top.following = import->pathSpan;
    std::optional<FileId> file = readSource(*found, sources, diags, import->pathSpan);
    if (!file) {
      finished.insert(key);
      continue;
    }
    ast::Module module = parseModule(*file, sources, diags);
    stack.push_back(Frame{std::move(key), std::move(module), 0, {}});  // invalidates `top`
  }
  return unit;
}

}  // namespace tampc::frontend
