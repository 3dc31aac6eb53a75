// Fuzz target `outline`: an outline or program source file through the frontend, as
// `tampc parse --dump-ast FILE` takes it: read, lex, parse, imports (the bundled stdlib among
// them), name resolution and sort checking, then the AST dump of a file that checked.
//
// The input is written to a file in a private temporary folder because loadUnit reads by path
// (its file checks and import search are part of what is fuzzed). Expected: any input ends in
// diagnostics or a checked unit; a crash, a sanitizer report, an escaping exception or a hang is
// a finding (docs/fuzzing.md).
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>

#include "frontend/frontend.h"
#include "fuzz_input.h"

namespace {

std::string sourcePath;

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* tmp = std::getenv("TMPDIR");
  std::string folder = std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") + "/tampc-fuzz-outline-XXXXXX";
  if (::mkdtemp(folder.data()) == nullptr) std::abort();
  sourcePath = folder + "/fuzz.tp";
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tampc;
  {
    std::ofstream out(sourcePath, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!out) std::abort();
  }
  frontend::SourceManager sources;
  frontend::Diagnostics diags(sources, fuzz::diagnosticStream());
  frontend::LoadOptions options{{}, TAMPC_SOURCE_ROOT};
  auto unit = frontend::loadUnit(sourcePath, sources, diags, options);
  diags.flush();
  if (unit && !diags.hasErrors() && !unit->modules.empty()) {
    std::string dump = frontend::dumpAst(unit->modules.back(), sources);
    if (fuzz::verbose()) fuzz::diagnosticStream() << dump;
  }
  return 0;
}
