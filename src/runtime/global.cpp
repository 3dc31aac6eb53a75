#include "runtime/global.h"

#include <chrono>

#include "runtime/block_facts.h"
#include "runtime/cursor.h"
#include "runtime/execute.h"
#include "runtime/explain.h"
#include "runtime/global_frames.h"
#include "runtime/labels.h"
#include "runtime/query.h"
#include "runtime/step_recorder.h"
#include "smt/budget.h"
#include "wp/wp.h"

namespace tampc::runtime {

namespace {

namespace gcl = wp::gcl;
using smt::Value;

// What the unrolling cannot fix before the query: loops whose iterations depend on the state
// reached. An `if` inside a loop or handler is planned: its branches are regressed within the
// segment that holds it (the frames join the segments, global_frames.h), so each iteration
// copies only the rest of its own segment into the branches, not the rest of the outline.
std::optional<GlobalUnsupported> firstUnsupported(const ProgramBlock& block) {
  for (const auto& node : block) {
    if (const auto* loop = std::get_if<WhileNode>(&node.node))
      return GlobalUnsupported{"a `while exists` loop", "its iterations depend on the state reached", loop->span};
    if (const auto* loop = std::get_if<ForeachNode>(&node.node)) {
      if (!loop->staticSet) return GlobalUnsupported{"a `foreach` whose set reads the state", "its iterations depend on the state reached",
                                                     loop->span};
      if (auto inner = firstUnsupported(loop->body)) return inner;
    }
  }
  return std::nullopt;
}

// The unrolled outline: every segment in program order, the last carrying `require final`.
std::vector<Segment> unrollAll(ProgramWalker& walker, const State& initial, bool finalIsTrue) {
  std::vector<Segment> segments;
  Cursor cursor = walker.start();
  bool finalDone = finalIsTrue;
  while (true) {
    Advance next = walker.next(cursor, initial);
    // globalUnsupported leaves no `while`, the one walk that can be undecided.
    if (next.kind == Advance::Kind::Undecided) throw std::logic_error("global strategy: " + next.reason);
    if (next.kind == Advance::Kind::End) {
      if (!finalDone) {
        Segment last;
        last.position = Position::final();
        walker.appendFinal(last);
        segments.push_back(std::move(last));
      }
      return segments;
    }
    if (!finalDone && walker.isLast(cursor)) {
      walker.appendFinal(next.segment);
      finalDone = true;
    }
    segments.push_back(std::move(next.segment));
  }
}

class GlobalSearch {
 public:
  GlobalSearch(const OutlineProgram& program, const smt::WorldView& view, const State& initial,
               const std::map<std::string, Value>& bindings, const PlanOptions& options,
               const frontend::SourceManager& sources)
      : program_(program), sources_(sources), initial_(initial), solver_(solverOptions(options)),
        queries_(view, bindings), walker_(program, queries_, solver_, sources, options.whileLimit),
        timeLimited_(options.timeoutSeconds.has_value()), started_(std::chrono::steady_clock::now()) {
    budget_ = smt::Budget::forSearch(started_, options.timeoutSeconds, options.solver.groundMemoryMB);
    queries_.setBudget(&budget_);
    asserts_.setBudget(&budget_);
  }

  PlanOutcome run();
  PlanOutcome gaveUp(const smt::LimitReached& limit) {
    std::vector<std::size_t> core;
    if (limit.label) core.push_back(*limit.label);
    return finish(PlanOutcome::Kind::Unknown, core, limit.what());
  }

 private:
  static smt::SolverOptions solverOptions(const PlanOptions& options) {
    smt::SolverOptions solver = options.solver;
    solver.alwaysZ3 = true;  // one query, and Z3 does the search
    solver.bitVectors = true;  // and Z3's preprocessing: z3_residual_solver.cpp
    return solver;
  }
  std::vector<std::vector<Requirement>> ownRequirements(std::vector<Segment>& segments);
  PlanOutcome execute(const std::vector<Segment>& segments, const std::vector<std::pair<std::string, Value>>& model);
  PlanOutcome finish(PlanOutcome::Kind kind, const std::vector<std::size_t>& core, std::string reason = {});

  const OutlineProgram& program_;
  const frontend::SourceManager& sources_;
  const State& initial_;
  smt::Solver solver_;
  QueryBuilder queries_;
  Labels labels_;
  AssertCache asserts_;
  ProgramWalker walker_;
  PlanStats stats_;
  bool timeLimited_;
  std::chrono::steady_clock::time_point started_;
  smt::Budget budget_;
};

// Every segment's requirements, over the state at its start.
std::vector<std::vector<Requirement>> GlobalSearch::ownRequirements(std::vector<Segment>& segments) {
  std::vector<std::vector<Requirement>> own(segments.size());
  for (std::size_t k = 0; k < segments.size(); ++k) {
    labels_.nextSegment(k);
    segments[k].sites = asserts_.of(segments[k].block);
    own[k] = labels_.requirementsOf(segments[k].sites, segments[k].where, segments[k].iteration);
  }
  return own;
}

PlanOutcome GlobalSearch::run() {
  std::vector<Segment> segments = unrollAll(walker_, initial_, program_.final.isTrue());
  std::vector<wp::NameSort> holes;
  for (const auto& s : segments) holes.insert(holes.end(), s.holes.begin(), s.holes.end());
  std::unique_ptr<FramedQuery> framed = framedQuery(segments, ownRequirements(segments), initial_, queries_, labels_);
  smt::GroundQuery& q = framed->query;
  smt::SolveResult result = solver_.solve(q);
  ++stats_.queries;
  if (result.status == smt::Status::Unsat) return finish(PlanOutcome::Kind::NoPlan, result.core);
  if (result.status == smt::Status::Unknown) {
    // Z3's own timeout is cut to the time left, so it may stop a moment before the deadline.
    bool outOfTime = budget_.expired() || result.reason == "timeout" || result.reason == "canceled";
    std::string reason = outOfTime && timeLimited_ ? "the time limit ran out" : result.reason;
    return finish(PlanOutcome::Kind::Unknown, {}, reason);
  }
  std::vector<std::pair<std::string, Value>> model;
  for (const auto& h : holes)
    if (auto id = q.findHole(h.name)) model.emplace_back(h.name, result.model[*id]);
  return execute(segments, model);
}

// The model executed segment by segment on the concrete state, as the incremental search
// commits each segment's choice.
PlanOutcome GlobalSearch::execute(const std::vector<Segment>& segments,
                                  const std::vector<std::pair<std::string, Value>>& model) {
  State state = initial_;
  Plan plan;
  plan.outline = program_.name;
  plan.strategy = "global";
  StepRecorder steps(program_.actions, initial_, queries_.view());
  for (const auto& segment : segments) {
    smt::GroundQuery q = queries_.make(state);
    for (const auto& [name, value] : model) q.fixHole(name, value);
    runtime::execute(segment.block, state, q, plan, steps);
    ++stats_.segments;
  }
  PlanOutcome outcome = finish(PlanOutcome::Kind::Found, {});
  outcome.plan = std::move(plan);
  outcome.finalState = std::move(state);
  return outcome;
}

PlanOutcome GlobalSearch::finish(PlanOutcome::Kind kind, const std::vector<std::size_t>& core, std::string reason) {
  PlanOutcome outcome;
  stats_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  stats_.z3Queries = solver_.stats().z3Queries;
  outcome.kind = kind;
  outcome.stats = stats_;
  if (kind != PlanOutcome::Kind::Found) {
    auto why = kind == PlanOutcome::Kind::NoPlan ? NoPlan::Kind::Unsat : NoPlan::Kind::Unknown;
    outcome.noPlan = explainNoPlan(labels_, core, why, program_.name, sources_, std::move(reason));
  }
  return outcome;
}

}  // namespace

std::optional<GlobalUnsupported> globalUnsupported(const OutlineProgram& program) {
  if (auto found = firstUnsupported(program.body)) return found;
  // A handler runs at every call it handles, in a loop or not.
  for (const auto& handler : program.handlers)
    if (auto found = firstUnsupported(handler.body)) return found;
  return std::nullopt;
}

PlanOutcome planGlobal(const OutlineProgram& program, const smt::WorldView& view, const State& initial,
                       const std::map<std::string, Value>& bindings, const PlanOptions& options,
                       const frontend::SourceManager& sources) {
  GlobalSearch search(program, view, initial, bindings, options, sources);
  try {
    return search.run();
  } catch (const smt::LimitReached& limit) {
    return search.gaveUp(limit);
  }
}

}  // namespace tampc::runtime
