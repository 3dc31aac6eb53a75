#pragma once
// Running this tampc binary as a child process, for `tampc serve` (cmd_serve.cpp): each plan,
// check or wp request runs in its own process, so a request that takes long, uses much memory
// or hits a bug never blocks, slows or brings down the server or another request.
//
// Expects: POSIX (fork/exec, pipes, poll). Guarantees: the child is killed when `seconds` have
// passed (the result then says `timedOut`), its address space is limited to `memoryBytes` where
// that can be enforced (not under AddressSanitizer, which reserves terabytes of shadow memory),
// and both output streams are read while it runs, so a chatty child cannot stall on a full pipe.
// Output beyond `maxOutput` bytes per stream is dropped and the child killed.
#include <cstddef>
#include <string>
#include <vector>

namespace tampc::cli {

struct ChildLimits {
  double seconds = 30;
  std::size_t memoryBytes = std::size_t(4) << 30;
  std::size_t maxOutput = std::size_t(16) << 20;
};

struct ChildResult {
  int exitCode = -1;  // the child's exit code, or -1 when it was killed or could not start
  std::string out, err;
  bool timedOut = false;
  bool tooMuchOutput = false;
  double seconds = 0;
};

// Runs `/proc/self/exe args...` in `workdir`.
ChildResult runSelf(const std::vector<std::string>& args, const std::string& workdir, const ChildLimits& limits);

// Kills every child still running (the server is stopping).
void killChildren();

}  // namespace tampc::cli
