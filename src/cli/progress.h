#pragma once
// The planner's progress on a terminal: one line on stderr, redrawn in place, for a run that
// takes longer than about a second (`tampc: planning, iteration 7 of 20 of the loop at line 20,
// 3 backtracks, 2.4 s`).
//
// Expects: the planner's progress callback (runtime::PlanOptions::progress) calls update.
// Guarantees: nothing is written unless stderr is a terminal and `--quiet` was not given;
// nothing before the first second (TAMPC_PROGRESS_AFTER_MS lowers that, for tests only); at most
// four redraws a second; erase (and the destructor) leave the line empty, so whatever is written
// next starts at the line's beginning and no trace of the display is left.
#include <chrono>
#include <string>

#include "cli/args.h"
#include "frontend/source.h"
#include "runtime/planner.h"

namespace tampc::cli {

class ProgressLine {
 public:
  ProgressLine(const Args& args, const frontend::SourceManager& sources);
  ~ProgressLine() { erase(); }
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  bool enabled() const { return enabled_; }
  void update(const runtime::Progress& progress);
  void erase();

  // The line's text (without the terminal's control characters), for a given elapsed time.
  static std::string describe(const runtime::Progress& progress, double seconds, const frontend::SourceManager& sources);

 private:
  using Clock = std::chrono::steady_clock;
  const frontend::SourceManager& sources_;
  bool enabled_ = false;
  Clock::time_point start_ = Clock::now();
  Clock::duration after_ = std::chrono::seconds(1);
  Clock::time_point lastDraw_{};
  bool drawn_ = false;
};

}  // namespace tampc::cli
