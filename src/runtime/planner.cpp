#include "runtime/planner.h"

#include <fmt/format.h>

#include <unordered_set>

#include "runtime/conflict.h"
#include "runtime/context.h"
#include "runtime/execute.h"
#include "runtime/explain.h"
#include "runtime/preflight.h"
#include "runtime/restriction.h"
#include "runtime/step_recorder.h"
#include "runtime/stdlib_model.h"
#include "runtime/travel.h"
#include "wp/wp.h"

namespace tampc::runtime {

using smt::GroundQuery;
using smt::Value;
using wp::Term;

namespace {

// Learned requirements make every later query of their position larger; past this many the
// planner blocks choices instead.
constexpr std::size_t kMaxLearnedPerPosition = 64;

// One segment on the search stack: where the walk was before and after it, the state it started
// on (as a mark of the state's undo journal: the search's state is the node's start state while
// the node is prepared, solved and analysed, and backtracking to it undoes the writes since),
// and what it chose. A node below the top keeps only what backtracking to it needs: its
// requirements are rebuilt then (a 1000-object run would otherwise keep every segment's wp, a
// third of its memory), and the walk after it is the `before` of the node above it.
struct Node {
  Cursor before;
  Cursor after;  // while it is the top (until the next segment is prepared)
  std::size_t journal = 0;  // state_'s mark at its start
  std::size_t steps = 0;  // of the plan, before it
  Segment segment;
  std::vector<Requirement> base;  // the segment's own requirements, while it may be queried
  std::size_t firstLabel = 0;     // of `base` (Labels::requirementsAgain)
  std::vector<std::vector<std::pair<std::string, Value>>> blocked;  // earlier choices, excluded
  std::vector<std::optional<std::size_t>> blockedBecause;           // each one's blame (Labels::best of its conflict)
  std::vector<std::pair<std::string, Value>> model;  // own holes
  std::vector<std::pair<std::string, Value>> read;   // those of them the execution read (holesRead)
  bool finalBefore = false;  // whether `require final` was asserted by an earlier segment
};

class Search {
 public:
  Search(const OutlineProgram& program, const smt::WorldView& view, const State& initial,
         const std::map<std::string, Value>& bindings, const PlanOptions& options,
         const frontend::SourceManager& sources)
      : program_(program), options_(options), sources_(sources), initial_(initial), solver_(options.solver),
        queries_(view, bindings), walker_(program, queries_, solver_, sources, options.whileLimit),
        model_(view), steps_(program.actions, initial, view), refuter_(queries_, solver_, model_.invariants(program, initial)),
        context_{program, sources, queries_, walker_, asserts_, labels_, refuter_},
        analysis_(refuter_, queries_, labels_, sources, options.nogoods), cursor_(walker_.start()), state_(initial),
        finalDone_(program.final.isTrue()), started_(std::chrono::steady_clock::now()) {
    state_.setJournaling(true);
    plan_.outline = program.name;
    plan_.strategy = "incremental";
    budget_ = smt::Budget::forSearch(started_, options.timeoutSeconds, options.solver.groundMemoryMB);
    queries_.setBudget(&budget_);
    asserts_.setBudget(&budget_);
    // An earlier search's nogoods (planner.h, LearnedNogoods): learned here before the first
    // query, with the entity constants they name.
    if (options.keepLearned) {
      queries_.adopt(options.keepLearned->constants);
      for (const auto& kept : options.keepLearned->entries)
        learned_[kept.position].push_back(Requirement{kept.term, labels_.add(kept.label, kept.label.depth)});
    }
  }

  PlanOutcome run();
  // The answer when a query ran out of time or memory inside grounding or deciding (budget.h).
  PlanOutcome gaveUp(const smt::LimitReached& limit) {
    return finish(unknown(limit.what(), limit.label ? std::vector<std::size_t>{*limit.label} : std::vector<std::size_t>{}));
  }

 private:
  struct Ending {  // an answer that ends the search
    PlanOutcome::Kind kind;
    NoPlan noPlan;
  };

  std::optional<Ending> prepare(Node& node);
  smt::SolveResult solve(Node& node);
  std::optional<NoPlan> atFirstConflict();
  std::optional<NoPlan> measureTravel();
  std::optional<Nogood> analyze(const Node& node, const std::vector<std::size_t>& core);
  std::optional<Ending> backjump(std::optional<Nogood>& nogood, const std::vector<std::size_t>& reason,
                                 const Cursor& failedStart, Node& parent);
  void learnOrBlock(Node& parent, const std::optional<Nogood>& nogood, const std::vector<std::size_t>& reason);
  void restore(Node& parent);
  void commit(Node node);
  void requireTravelFits(const Node& node);
  const std::vector<Requirement>& learnedAt(const Position& position) const;
  std::vector<std::size_t> blameable(const std::vector<std::size_t>& reason) const;

  Ending unknown(std::string reason, const std::vector<std::size_t>& core = {}) const {
    return {PlanOutcome::Kind::Unknown, explainNoPlan(labels_, core, NoPlan::Kind::Unknown, program_.name, sources_,
                                                      std::move(reason))};
  }
  bool timedOut() const { return budget_.expired(); }
  PlanOutcome finish(Ending ending);

  const OutlineProgram& program_;
  const PlanOptions& options_;
  const frontend::SourceManager& sources_;
  const State& initial_;
  smt::Solver solver_;
  QueryBuilder queries_;
  Labels labels_;
  AssertCache asserts_;
  ProgramWalker walker_;
  StdlibModel model_;
  StepRecorder steps_;
  Refuter refuter_;
  SearchContext context_;
  ConflictAnalysis analysis_;

  std::unordered_map<Position, std::vector<Requirement>, PositionHash> learned_;
  bool firstConflictSeen_ = false;
  // Once the first conflict has measured it: the least travel, for the requirement each segment
  // gets from it, and the positions that have that requirement.
  std::optional<LeastTravel> leastTravel_;
  bool travelMeasured_ = false;
  std::unordered_set<Position, PositionHash> travelRequired_;

  // For the blame of "no plan": the `where` of every segment some run got past, and the label
  // each failed segment was blamed on. A conflict closed at the root may carry the blame of a
  // branch that stopped earlier than another one did (blameable).
  std::unordered_set<std::string> completed_;
  std::vector<std::size_t> failures_;

  std::vector<Node> stack_;
  Cursor cursor_;
  State state_;
  Plan plan_;
  bool finalDone_;
  PlanStats stats_;
  std::chrono::steady_clock::time_point started_;
  smt::Budget budget_;  // the deadline and the memory budget, for every query queries_ makes
};

// Depth-first over segments: prepare the next segment, solve it; on a conflict analyse it,
// backjump to a parent that can avoid it, learn (or block the parent's choice), restore the
// parent's state and solve it again; on success execute the choice and go on.
PlanOutcome Search::run() {
  if (options_.travelFirst && options_.boundTravel)
    if (auto tooLong = measureTravel()) return finish({PlanOutcome::Kind::NoPlan, std::move(*tooLong)});
  while (true) {
    if (timedOut()) return finish(unknown("the time limit ran out"));
    Node node;
    if (auto ended = prepare(node)) return finish(std::move(*ended));
    smt::SolveResult result = solve(node);
    while (result.status == smt::Status::Unsat) {
      if (auto impossible = atFirstConflict()) return finish({PlanOutcome::Kind::NoPlan, std::move(*impossible)});
      // The conflict as a nogood over the failed segment's start state; without one (the core
      // holds a blocking clause, or the segment was reached by a state-dependent decision) the
      // parent's choice is blocked: plain chronological backtracking.
      std::optional<Nogood> nogood;
      if (options_.learn && !node.segment.structural) nogood = analyze(node, result.core);
      std::vector<std::size_t> reason = nogood ? std::vector<std::size_t>{nogood->label} : result.core;
      if (auto blamed = labels_.best(reason)) failures_.push_back(*blamed);
      Node parent;
      if (auto ended = backjump(nogood, reason, node.before, parent)) return finish(std::move(*ended));
      learnOrBlock(parent, nogood, reason);
      restore(parent);
      node = std::move(parent);
      result = solve(node);
    }
    if (result.status == smt::Status::Unknown) return finish(unknown(result.reason));
    commit(std::move(node));
  }
}

PlanOutcome Search::finish(Ending ending) {
  auto [kind, noPlan] = std::move(ending);
  PlanOutcome outcome;
  stats_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  stats_.checks = solver_.stats().checks;
  stats_.z3Queries = solver_.stats().z3Queries;
  outcome.kind = kind;
  outcome.stats = stats_;
  if (leastTravel_) outcome.leastTravel = leastTravel_->total;
  if (kind == PlanOutcome::Kind::Found) {
    outcome.plan = std::move(plan_);
    outcome.finalState = std::move(state_);
    outcome.finalState.setJournaling(false);
    outcome.finalState.dropJournal(0);
  } else {
    outcome.noPlan = std::move(noPlan);
  }
  return outcome;
}

// Makes the node for the next segment: the cursor's, or at the end of the program one that only
// checks `require final` when no segment has carried it. An ending when the program is done (a
// plan) or its walk cannot be decided.
std::optional<Search::Ending> Search::prepare(Node& node) {
  node.before = cursor_;
  if (!stack_.empty()) stack_.back().after = Cursor{};  // it is node.before
  node.finalBefore = finalDone_;
  node.journal = state_.mark();
  node.steps = plan_.steps.size();
  Advance next = walker_.next(cursor_, state_);
  if (next.kind == Advance::Kind::Undecided) return unknown(std::move(next.reason));
  if (next.kind == Advance::Kind::End) {
    if (finalDone_) return Ending{PlanOutcome::Kind::Found, {}};
    next.segment = Segment{};
    next.segment.position = Position::final();
    walker_.appendFinal(next.segment);
  } else if (!finalDone_ && walker_.isLast(cursor_)) {
    walker_.appendFinal(next.segment);
  }
  if (next.segment.final) finalDone_ = true;
  node.segment = std::move(next.segment);
  node.after = cursor_;
  labels_.nextSegment(stack_.size());
  node.base = context_.requirementsOf(node.segment);
  node.firstLabel = node.base.empty() ? 0 : node.base.front().label;
  if (leastTravel_) requireTravelFits(node);
  return std::nullopt;
}

const std::vector<Requirement>& Search::learnedAt(const Position& position) const {
  static const std::vector<Requirement> none;
  auto it = learned_.find(position);
  return it != learned_.end() ? it->second : none;
}

smt::SolveResult Search::solve(Node& node) {
  if (options_.progress)
    options_.progress(Progress{stack_.size(), node.segment.loop, node.segment.loopIteration,
                               node.segment.loopIterations, stats_.backtracks});
  GroundQuery q = queries_.make(state_);
  std::vector<Requirement> all = node.base;
  const auto& learned = learnedAt(node.segment.position);
  all.insert(all.end(), learned.begin(), learned.end());
  QueryBuilder::declareHoles(q, all, node.segment.holes);
  model_.preferLeastBlockingSlots(q, node.segment.holes, state_);
  QueryBuilder::assertAll(q, all);
  // Blocking clauses: one earlier choice of this segment's own holes each.
  for (std::size_t k = 0; k < node.blocked.size(); ++k) {
    const auto& choice = node.blocked[k];
    std::vector<smt::GId> differs;
    for (const auto& [name, value] : choice)
      if (auto h = q.findHole(name)) differs.push_back(q.make(smt::GKind::Ne, {q.holeRef(*h), q.constant(value)}));
    Label label;
    label.kind = Label::Kind::Blocking;
    label.cause = node.blockedBecause[k];
    q.addGroundConjunct(q.make(smt::GKind::Or, std::move(differs)), labels_.add(std::move(label)));
  }
  auto result = solver_.solve(q);
  ++stats_.queries;
  if (result.status == smt::Status::Sat) {
    node.model.clear();
    for (const auto& h : node.segment.holes)
      if (auto id = q.findHole(h.name)) node.model.emplace_back(h.name, result.model[*id]);
  }
  return result;
}

std::optional<Nogood> Search::analyze(const Node& node, const std::vector<std::size_t>& core) {
  labels_.atDepth(stack_.size());  // the failed segment is not on the stack; its ancestors are
  auto nogood = analysis_.analyze(Conflict{node.segment, state_, node.base, learnedAt(node.segment.position), core});
  if (nogood) ++stats_.nogoods[static_cast<std::size_t>(nogood->kind)];
  return nogood;
}

// At the first conflict (a plan found without one needs no such check): whether some segment
// fails on every state, or the least travel already breaks a bound, so no search can help.
// Otherwise the least travel guides the search from here on.
std::optional<NoPlan> Search::atFirstConflict() {
  if (firstConflictSeen_) return std::nullopt;
  firstConflictSeen_ = true;
  if (auto impossible = failsEverywhere(context_, initial_)) return impossible;
  if (!options_.boundTravel || travelMeasured_) return std::nullopt;
  return measureTravel();
}

// Measures the least travel (once): "no plan" when it already breaks a bound; otherwise every
// segment from here on, and each one waiting on the stack, gets its requirement. What the
// grounder cannot evaluate was refused before the search (supported.h), so a GroundError here
// is an internal error, as anywhere in the search.
std::optional<NoPlan> Search::measureTravel() {
  travelMeasured_ = true;  // a measurement that gave up gives up again: it reads only the initial state
  leastTravel_ = measureLeastTravel(context_, initial_);
  if (!leastTravel_) return std::nullopt;
  if (auto tooLong = travelExceeds(context_, *leastTravel_, initial_)) return tooLong;
  for (const auto& waiting : stack_) requireTravelFits(waiting);
  return std::nullopt;
}

// Conflict-directed backjumping: a parent that cannot write any cell of the nogood fails with the
// same nogood (its position leads to the failed one whatever it chooses, since the failed segment
// was not reached by a state-dependent decision), so it is skipped. An ending when the stack runs
// out (no plan) or a limit is reached.
std::optional<Search::Ending> Search::backjump(std::optional<Nogood>& nogood, const std::vector<std::size_t>& reason,
                                               const Cursor& failedStart, Node& parent) {
  Cursor after = failedStart;  // the walk after the top of the stack
  while (true) {
    if (stack_.empty())
      return Ending{PlanOutcome::Kind::NoPlan,
                    explainNoPlan(labels_, blameable(reason), NoPlan::Kind::Unsat, program_.name, sources_)};
    Node candidate = std::move(stack_.back());
    stack_.pop_back();
    candidate.after = std::move(after);
    after = candidate.before;
    ++stats_.backtracks;
    if (options_.maxBacktracks && stats_.backtracks > *options_.maxBacktracks)
      return unknown(fmt::format("gave up after {} backtracks", *options_.maxBacktracks), reason);
    if (options_.maxWork && stats_.queries + solver_.stats().checks > *options_.maxWork)
      return unknown(fmt::format("gave up after {} queries and checks", *options_.maxWork), reason);
    if (timedOut()) return unknown("the time limit ran out");
    if (nogood) {
      std::set<std::string> written;
      writtenSymbols(candidate.segment.block, written);
      bool culprit = std::any_of(nogood->symbols.begin(), nogood->symbols.end(),
                                 [&](const std::string& name) { return written.count(name) > 0; });
      if (!culprit) {
        if (candidate.segment.structural) nogood.reset();  // its own position is not fixed
        continue;
      }
    }
    parent = std::move(candidate);
    return std::nullopt;
  }
}

// The conflict to name when the search has closed at the root. Each branch's conflict is named
// where it stopped, and the root's core joins those of several branches: it may name an
// iteration that another branch got past (o1 first stops at iteration 2, o0 first completes it
// and stops at 3), which is not one that "cannot hold". Then the deepest failure whose place no
// run got past is named instead: no run completes that iteration, and its requirement was in the
// conflict proved there.
std::vector<std::size_t> Search::blameable(const std::vector<std::size_t>& reason) const {
  auto best = labels_.best(reason);
  if (!best || !completed_.count(labels_[*best].where) || !labels_.agreeOn(reason, *best)) return reason;
  std::vector<std::size_t> open;
  for (std::size_t id : failures_)
    if (!completed_.count(labels_[id].where)) open.push_back(id);
  auto deepest = labels_.best(open);
  return deepest ? std::vector<std::size_t>{*deepest} : reason;
}

// The parent must not lead into the nogood: ¬wp(parent's effects, nogood) joins its position's
// requirements (a fact about the position, so it is kept for later visits). Without a nogood, or
// past the position's limit, the parent's last choice is blocked instead.
void Search::learnOrBlock(Node& parent, const std::optional<Nogood>& nogood, const std::vector<std::size_t>& reason) {
  if (nogood) {
    auto& list = learned_[parent.segment.position];
    if (list.size() < kMaxLearnedPerPosition) {
      wp::WpContext ctx;
      Term t = wp::wp(effectsOf(parent.segment.block), wp::mkNot(nogood->term), ctx);
      list.push_back(Requirement{std::move(t), labels_.copy(nogood->label)});
      ++stats_.learned;
      if (options_.keepLearned) {
        Label kept = labels_[list.back().label];
        kept.restriction.reset();
        kept.cause.reset();
        options_.keepLearned->entries.push_back({parent.segment.position, list.back().term, std::move(kept)});
        options_.keepLearned->constants = queries_.constants();
      }
      return;
    }
  }
  // Only the holes the execution read: a different value of a hole in a branch not taken gives
  // the same steps and the same state, so the same failure.
  parent.blocked.push_back(parent.read);
  parent.blockedBecause.push_back(labels_.best(reason));
}

void Search::restore(Node& parent) {
  state_.undoTo(parent.journal);
  parent.segment.sites = asserts_.of(parent.segment.block);
  parent.base = labels_.requirementsAgain(parent.segment.sites, parent.firstLabel);
  cursor_ = parent.before;
  plan_.steps.resize(parent.steps);
  finalDone_ = parent.finalBefore;
}

// Executes the chosen values on the state and records the steps.
void Search::commit(Node node) {
  cursor_ = node.after;
  finalDone_ = node.finalBefore || node.segment.final;
  GroundQuery q = queries_.make(state_);
  for (const auto& [name, value] : node.model) q.fixHole(name, value);
  TakenBranches taken;
  execute(node.segment.block, state_, q, plan_, steps_, &taken);
  std::set<std::string> read = holesRead(node.segment.block, taken);
  node.read.clear();
  for (const auto& choice : node.model)
    if (read.count(choice.first)) node.read.push_back(choice);
  ++stats_.segments;
  // Not queried again unless the search backtracks here (restore rebuilds them).
  node.base = {};
  node.segment.sites = {};
  if (!node.segment.where.empty()) completed_.insert(node.segment.where);
  stack_.push_back(std::move(node));
}

// The requirement the least travel gives a segment, learned at its position (once), so conflict
// analysis sees it like any other requirement there.
void Search::requireTravelFits(const Node& node) {
  if (!travelRequired_.insert(node.segment.position).second) return;
  auto more = travelRequirements(context_, *leastTravel_, node.segment);
  auto& here = learned_[node.segment.position];
  here.insert(here.end(), more.begin(), more.end());
}

}  // namespace

PlanOutcome planIncremental(const OutlineProgram& program, const smt::WorldView& view, const State& initial,
                            const std::map<std::string, Value>& bindings, const PlanOptions& options,
                            const frontend::SourceManager& sources) {
  PlanOutcome outcome;
  {
    Search search(program, view, initial, bindings, options, sources);
    try {
      outcome = search.run();
    } catch (const smt::LimitReached& limit) {
      outcome = search.gaveUp(limit);
    }
  }
  if (options.triesRestrictions) tryRestriction(outcome, program, view, initial, bindings, options, sources);
  outcome.noPlan.restriction.reset();
  return outcome;
}

}  // namespace tampc::runtime
