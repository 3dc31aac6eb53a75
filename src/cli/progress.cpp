#include "cli/progress.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>

#include "runtime/explain.h"

namespace tampc::cli {

namespace {

constexpr auto kRedraw = std::chrono::milliseconds(250);

// `\r` and "erase to the end of the line" (ANSI), which every terminal emulator in use knows.
constexpr const char* kClearLine = "\r\033[K";

}  // namespace

ProgressLine::ProgressLine(const Args& args, const frontend::SourceManager& sources) : sources_(sources) {
  enabled_ = !args.has("quiet") && isatty(STDERR_FILENO) == 1;
  // For tests only (tests/cli/progress_line.py): a display that starts sooner than a second, so
  // that a test need not run a slow case.
  if (const char* after = std::getenv("TAMPC_PROGRESS_AFTER_MS"); after != nullptr && *after != '\0')
    after_ = std::chrono::milliseconds(std::strtol(after, nullptr, 10));
}

std::string ProgressLine::describe(const runtime::Progress& progress, double seconds,
                                   const frontend::SourceManager& sources) {
  std::string where = progress.loop != nullptr
                          ? fmt::format("iteration {} of {} of the loop at {}", progress.iteration, progress.iterations,
                                        runtime::lineOf(progress.loop->span, sources))
                          : fmt::format("segment {}", progress.depth + 1);
  std::string backtracks = progress.backtracks == 1 ? "1 backtrack" : fmt::format("{} backtracks", progress.backtracks);
  return fmt::format("tampc: planning, {}, {}, {:.1f} s", where, backtracks, seconds);
}

void ProgressLine::update(const runtime::Progress& progress) {
  if (!enabled_) return;
  Clock::time_point now = Clock::now();
  if (now - start_ < after_ || (drawn_ && now - lastDraw_ < kRedraw)) return;
  double seconds = std::chrono::duration<double>(now - start_).count();
  std::string line = kClearLine + describe(progress, seconds, sources_);
  std::fwrite(line.data(), 1, line.size(), stderr);
  std::fflush(stderr);
  lastDraw_ = now;
  drawn_ = true;
}

void ProgressLine::erase() {
  if (!drawn_) return;
  std::fputs(kClearLine, stderr);
  std::fflush(stderr);
  drawn_ = false;
}

}  // namespace tampc::cli
