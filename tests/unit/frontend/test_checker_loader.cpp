// Reading sources and loading units with imports (loader.cpp), on files in a temporary folder.
#include <doctest/doctest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "frontend/frontend.h"

using namespace tampc::frontend;
namespace fs = std::filesystem;

namespace {

// A fresh folder per test, removed afterwards.
struct TempDir {
  fs::path root;
  TempDir() {
    static int counter = 0;
    root = fs::temp_directory_path() / ("tampc_loader_" + std::to_string(getpid()) + "_" + std::to_string(counter++));
    fs::remove_all(root);
    fs::create_directories(root);
  }
  ~TempDir() { fs::remove_all(root); }
  std::string write(const std::string& relative, const std::string& text) const {
    fs::path path = root / relative;
    fs::create_directories(path.parent_path());
    std::ofstream(path, std::ios::binary) << text;
    return path.string();
  }
};

struct Loaded {
  SourceManager sources;
  std::ostringstream errors;
  Diagnostics diags{sources, errors};
  std::optional<ast::Unit> unit;

  explicit Loaded(const std::string& path, LoadOptions options = {}) {
    unit = loadUnit(path, sources, diags, options);
    diags.flush();
  }
  std::vector<std::string> codes() const {
    std::vector<std::string> result;
    for (const auto& d : diags.reported()) result.emplace_back(diagInfo(d.kind).code);
    return result;
  }
  // The file names of the unit's modules, in order.
  std::vector<std::string> order() const {
    std::vector<std::string> names;
    for (const auto& module : unit->modules)
      names.push_back(fs::path(sources.file(module.file).path()).filename().string());
    return names;
  }
  std::string folderOf(std::size_t module) const {
    return fs::path(sources.file(unit->modules.at(module).file).path()).parent_path().filename().string();
  }
};

struct Read {
  SourceManager sources;
  std::ostringstream errors;
  Diagnostics diags{sources, errors};
  std::optional<FileId> file;

  explicit Read(const std::string& path) {
    file = readSource(path, sources, diags);
    diags.flush();
  }
  std::string code() const { return diags.reported().empty() ? "" : std::string(diagInfo(diags.reported()[0].kind).code); }
};

}  // namespace

TEST_CASE("readSource accepts UTF-8 text and drops a byte-order mark") {
  TempDir dir;
  Read r(dir.write("a.tp", "\xEF\xBB\xBFstate x: Int; // caf\xC3\xA9 \xF0\x9F\xA4\x96\n"));
  REQUIRE(r.file);
  CHECK(r.sources.file(*r.file).text().rfind("state", 0) == 0);
  CHECK(r.errors.str().empty());
}

TEST_CASE("readSource reports unusable files") {
  TempDir dir;
  CHECK(Read((dir.root / "missing.tp").string()).code() == "E0001");
  CHECK(Read(dir.root.string()).code() == "E0002");
  CHECK(Read("/dev/null").code() == "E0001");  // not a regular file: a device could block

  Read nul(dir.write("nul.tp", std::string("state x: Int;\nstate\0y: Int;\n", 28)));
  CHECK(!nul.file);
  CHECK(nul.code() == "E0004");
  CHECK(nul.errors.str().find("nul.tp:2:6: error:") != std::string::npos);

  for (const char* bad : {"\x80", "\xC0\x80", "\xED\xA0\x80", "\xF4\x90\x80\x80", "\xE2\x82", "\xFF"}) {
    Read utf(dir.write("bad.tp", std::string("state x: Int; // ") + bad + "\n"));
    CHECK(!utf.file);
    CHECK(utf.code() == "E0003");
    CHECK(utf.errors.str().find("bad.tp:1:18: error:") != std::string::npos);
  }
}

TEST_CASE("imports look next to the importing file, then in the bundled root, then in -I folders") {
  TempDir dir;
  std::string main = dir.write("src/main.tp", "import \"lib.tp\";\npredicate p() = from_lib;\n");
  for (const char* folder : {"src", "bundled", "include"})
    dir.write(std::string(folder) + "/lib.tp", "state from_lib: Bool;\n");
  LoadOptions options{{(dir.root / "include").string()}, (dir.root / "bundled").string()};

  for (const char* expected : {"src", "bundled", "include"}) {
    Loaded l(main, options);
    REQUIRE(l.unit);
    CHECK(l.errors.str().empty());
    CHECK(l.order() == std::vector<std::string>{"lib.tp", "main.tp"});
    CHECK(l.folderOf(0) == expected);
    fs::remove(dir.root / expected / "lib.tp");
  }

  Loaded missing(main, options);
  REQUIRE(missing.unit);
  // Only the import is reported: checking does not run, so `from_lib` is not a second error.
  REQUIRE(missing.codes() == std::vector<std::string>{"E0208"});
  CHECK(missing.diags.reported()[0].notes.size() == 3);  // each place searched
  CHECK(missing.errors.str().find("main.tp:1:8: error: cannot find `lib.tp` to import") != std::string::npos);
}

TEST_CASE("every file is loaded once and dependencies come first") {
  TempDir dir;
  dir.write("d.tp", "state d: Int;\n");
  dir.write("b.tp", "import \"d.tp\";\nstate b: Int;\n");
  dir.write("sub/c.tp", "import \"../d.tp\";\nstate c: Int;\n");
  std::string root = dir.write("root.tp", "import \"b.tp\";\nimport \"sub/c.tp\";\nimport \"./d.tp\";\n"
                                          "predicate p() = b + c + d > 0;\n");
  Loaded l(root);
  REQUIRE(l.unit);
  CHECK(l.errors.str().empty());
  CHECK(l.order() == std::vector<std::string>{"d.tp", "b.tp", "c.tp", "root.tp"});
}

TEST_CASE("import cycles are reported with the chain") {
  TempDir dir;
  dir.write("a.tp", "import \"b.tp\";\nstate a: Int;\n");
  dir.write("b.tp", "import \"c.tp\";\nstate b: Int;\n");
  dir.write("c.tp", "import \"a.tp\";\nstate c: Int;\n");
  Loaded cycle((dir.root / "a.tp").string());
  REQUIRE(cycle.codes() == std::vector<std::string>{"E0209"});
  const auto& error = cycle.diags.reported()[0];
  CHECK(error.notes.size() == 2);  // a imports b, b imports c; the error is at c's import of a
  CHECK(cycle.errors.str().find("c.tp:1:8: error: importing") != std::string::npos);
  CHECK(cycle.order() == std::vector<std::string>{"c.tp", "b.tp", "a.tp"});

  Loaded self(dir.write("self.tp", "import \"self.tp\";\n"));
  CHECK(self.codes() == std::vector<std::string>{"E0209"});
}

TEST_CASE("file errors in imports point at the import") {
  TempDir dir;
  fs::create_directories(dir.root / "folder.tp");
  dir.write("bad.tp", "state x: Int; \xFF\n");
  std::string root = dir.write("root.tp", "import \"folder.tp\";\nimport \"bad.tp\";\nimport \"bad.tp\";\n");
  Loaded l(root);
  REQUIRE(l.unit);
  CHECK(l.codes() == std::vector<std::string>{"E0002", "E0003"});  // bad.tp once, though imported twice
  CHECK(l.errors.str().find("root.tp:1:8: error: `") != std::string::npos);
}

TEST_CASE("a syntax error stops checking, so no name errors follow it") {
  TempDir dir;
  dir.write("lib.tp", "state x Int;\n");
  Loaded l(dir.write("root.tp", "import \"lib.tp\";\npredicate p() = x > 0 && y;\n"));
  REQUIRE(l.unit);
  CHECK(l.codes() == std::vector<std::string>{"E0104"});
}

TEST_CASE("duplicate definitions across files point at both") {
  TempDir dir;
  dir.write("lib.tp", "state x: Int;\n");
  Loaded l(dir.write("root.tp", "import \"lib.tp\";\nstate x: Bool;\n"));
  REQUIRE(l.codes() == std::vector<std::string>{"E0202"});
  CHECK(l.errors.str().find("root.tp:2:7: error: `x` is already defined") != std::string::npos);
  CHECK(l.errors.str().find("lib.tp:1:7: note:") != std::string::npos);
}

TEST_CASE("the root file that cannot be read gives no unit") {
  TempDir dir;
  Loaded l((dir.root / "none.tp").string());
  CHECK(!l.unit);
  CHECK(l.codes() == std::vector<std::string>{"E0001"});
}
