// Fuzz target `wp_fragment`: `tampc wp --stmt S --post R [--decl D]` through the command's own
// code (src/cli/cmd_wp.cpp is compiled into the target): the three fragment parsers, checking,
// lowering, the wp transformer, the simplifier and a printer. `--check` is left out (it asks
// Z3, which the `plan` target exercises).
//
// Input: S, a `%%` line, R, and optionally a `%%` line and D (fuzz_input.h). The output format,
// and whether `--steps` is on, follow from the input's length, so each input always runs the
// same way and the corpus covers all four printers. Expected: an exit code of 0 or 2; a crash,
// a sanitizer report, an escaping exception or a hang is a finding.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include "cli/commands.h"
#include "fuzz_input.h"

namespace tampc::cli {

// main.cpp's, which the target does not link: the source tree holds the stdlib.
std::string bundledRoot() { return TAMPC_SOURCE_ROOT; }

}  // namespace tampc::cli

namespace {

// Sends std::cout, and std::cerr unless TAMPC_FUZZ_VERBOSE is set, nowhere while it lives.
class Silence {
 public:
  Silence() : out_(std::cout.rdbuf(&null_)), err_(tampc::fuzz::verbose() ? nullptr : std::cerr.rdbuf(&null_)) {}
  ~Silence() {
    std::cout.rdbuf(out_);
    if (err_ != nullptr) std::cerr.rdbuf(err_);
  }
  Silence(const Silence&) = delete;
  Silence& operator=(const Silence&) = delete;

 private:
  tampc::fuzz::NullBuffer null_;
  std::streambuf* out_;
  std::streambuf* err_;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tampc;
  auto parts = fuzz::splitInput(data, size);
  if (parts.size() < 2) return 0;
  cli::Args args;
  args.command = "wp";
  args.options["stmt"] = {parts[0]};
  args.options["post"] = {parts[1]};
  if (parts.size() > 2) args.options["decl"] = {parts[2]};
  static const char* const kFormats[] = {"text", "unicode", "latex", "smt2"};
  const char* format = kFormats[size % 4];
  args.options["format"] = {format};
  if ((size / 4) % 2 == 1 && std::string(format) != "smt2") args.options["steps"] = {""};

  int code = 0;
  {
    Silence silence;
    code = cli::runWp(args);
  }
  if (code != cli::kExitOk && code != cli::kExitBadInput) {
    std::fprintf(stderr, "tampc wp --stmt exited with %d\n", code);
    std::abort();
  }
  return 0;
}
