#pragma once
// One function per subcommand, each in its own cmd_<name>.cpp. They return the process exit code
// (DESIGN.md §5): 0 ok, 1 no plan / an obligation fails, 2 bad usage or input, 3 solver unknown or
// timeout, 4 internal error (the checker rejected a plan).
#include <string>

#include "cli/args.h"

namespace tampc::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitNo = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitUnknown = 3;
inline constexpr int kExitInternal = 4;

int runParse(const Args& args);
int runWorld(const Args& args);
int runWp(const Args& args);
int runPlan(const Args& args);
int runCheck(const Args& args);
int runServe(const Args& args);

// Writes a command's result to `-o FILE` or stdout; false (after an E0601 message) when the file
// cannot be written.
bool writeResult(const Args& args, const std::string& text);

// The folder holding the bundled `stdlib/` (for `import "stdlib/tamp.tp"`).
std::string bundledRoot();

}  // namespace tampc::cli
