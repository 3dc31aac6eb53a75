// Interrupts a Z3 context when one check outlives its time.
//
// Expects: the context outlives the watchdog, and the watchdog is built right before the check it
// guards and destroyed right after it. Guarantees: no interrupt reaches the context after the
// destructor returns, so the next check on the same context starts uninterrupted.
//
// Why not Z3's own `timeout` and `rlimit` parameters: neither is looked at in every phase. 1000
// passive assignments `x := x + Y` ran 36 s under a 10 s timeout, in preprocessing; a residual
// query of the depot's conflict analysis ran past 300 s under an 8 s timeout and a 20M rlimit. An
// interrupt is (z3's command line does the same for -T).
#pragma once

#include <z3++.h>

#include <chrono>
#include <condition_variable>
#include <limits>
#include <mutex>
#include <thread>

namespace tampc::smt {

class Watchdog {
 public:
  Watchdog(z3::context& ctx, unsigned timeoutMs) {
    if (timeoutMs == 0 || timeoutMs == std::numeric_limits<unsigned>::max()) return;  // no limit
    thread_ = std::thread([this, &ctx, timeoutMs] {
      std::unique_lock<std::mutex> lock(mutex_);
      // The interrupt is sent under the lock, so it cannot land after the destructor has set done_.
      if (!stopped_.wait_for(lock, std::chrono::milliseconds(timeoutMs), [this] { return done_; })) ctx.interrupt();
    });
  }
  ~Watchdog() {
    if (!thread_.joinable()) return;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      done_ = true;
    }
    stopped_.notify_all();
    thread_.join();
  }
  Watchdog(const Watchdog&) = delete;
  Watchdog& operator=(const Watchdog&) = delete;

 private:
  std::mutex mutex_;
  std::condition_variable stopped_;
  bool done_ = false;
  std::thread thread_;
};

}  // namespace tampc::smt
