#pragma once
// The time and memory a search may spend inside grounding and deciding its queries.
//
// `--timeout` is checked by the planner between segments, but one segment's query can take
// minutes on its own: a `require always` quantified over objects × objects × slots grounds to
// millions of nodes, and deciding them walks the nodes again and again. So the grounder and the
// finite search report their work here as they go (one tick per node made, per node evaluated,
// per quantifier instance), and every kCheckEvery ticks the clock is read: past the deadline the
// work stops with LimitReached. The memory budget bounds the bytes one query's grounded formula
// takes (its nodes and their argument and hole lists); a query that would grow past it stops
// with LimitReached before it allocates more.
//
// Expects: one Budget per search, outliving every query that points to it. Guarantees: a
// LimitReached is thrown only from GroundQuery's building and evaluation and from decideGround,
// never leaves a query half-built for further use (the caller abandons the query), and costs
// the work nothing but a counter between clock reads.
#include <chrono>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>

namespace tampc::smt {

// What stopped a query: the time ran out, or its formula outgrew the memory budget. `label` is
// the conjunct being grounded when the memory ran out (a label of GroundQuery::addConjunct).
struct LimitReached : std::runtime_error {
  enum class Kind { Time, Memory };
  LimitReached(Kind kind, std::string what, std::optional<std::size_t> label = std::nullopt)
      : std::runtime_error(std::move(what)), kind(kind), label(label) {}
  Kind kind;
  std::optional<std::size_t> label;
};

// 1 GiB per query: far above what the shipped outlines need (the 1000-object generated world
// plans in 238 MB in all), and below what a machine of a few GB survives with the few queries
// the planner keeps alive at once.
inline constexpr std::size_t kDefaultGroundMemoryMB = 1024;

class Budget {
 public:
  using Clock = std::chrono::steady_clock;
  Budget() = default;
  Budget(std::optional<Clock::time_point> deadline, std::size_t memoryBytes)
      : deadline_(deadline), memoryBytes_(memoryBytes) {}
  // A search's budget: `--timeout` seconds counted from `start` (none without one), and
  // `memoryMB` per query.
  static Budget forSearch(Clock::time_point start, std::optional<double> seconds, std::size_t memoryMB) {
    std::optional<Clock::time_point> deadline;
    if (seconds)
      deadline = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(*seconds));
    return Budget(deadline, memoryMB << 20);
  }

  // `work` units done; reads the clock once per kCheckEvery units. Throws LimitReached(Time).
  void tick(std::size_t work = 1) {
    ticks_ += work;
    if (ticks_ >= kCheckEvery) checkClock();
  }
  void checkClock() {
    ticks_ = 0;
    if (deadline_ && Clock::now() > *deadline_)
      throw LimitReached(LimitReached::Kind::Time, "the time limit ran out");
  }
  bool expired() const { return deadline_ && Clock::now() > *deadline_; }
  // Milliseconds left before the deadline (at least 1), or nothing without one: the most one Z3
  // query may take.
  std::optional<unsigned> remainingMs() const {
    if (!deadline_) return std::nullopt;
    auto left = std::chrono::duration_cast<std::chrono::milliseconds>(*deadline_ - Clock::now()).count();
    return left < 1 ? 1u : static_cast<unsigned>(left);
  }
  std::size_t memoryBytes() const { return memoryBytes_; }

  // Cheap enough per node, frequent enough that a check comes every few milliseconds.
  static constexpr std::size_t kCheckEvery = 4096;

 private:
  std::optional<Clock::time_point> deadline_;
  std::size_t memoryBytes_ = kDefaultGroundMemoryMB << 20;
  std::size_t ticks_ = 0;
};

}  // namespace tampc::smt
