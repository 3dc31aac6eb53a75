#include "runtime/refute.h"

#include <fmt/format.h>

#include <algorithm>

#include "smt/minimize.h"

namespace tampc::runtime {

using smt::GroundQuery;
using smt::Value;

bool CellLess::operator()(const Cell& a, const Cell& b) const {
  if (a.symbol != b.symbol) return a.symbol < b.symbol;
  return std::lexicographical_compare(a.args.begin(), a.args.end(), b.args.begin(), b.args.end(), smt::valueLess);
}

Value RecordingState::read(std::size_t symbol, std::span<const Value> args) const {
  reads_.insert(Cell{symbol, {args.begin(), args.end()}});
  return state_.read(symbol, args);
}

std::vector<std::vector<frontend::Builtin>> entityChains(wp::BaseSort sort) {
  std::vector<std::vector<frontend::Builtin>> out;
  for (const auto& info : frontend::allBuiltins()) {
    if (info.params.size() != 1 || info.params[0] != sort) continue;
    if (info.result == wp::BaseSort::Bool || info.result == wp::BaseSort::Int || info.result == wp::BaseSort::Path)
      continue;
    for (auto tail : entityChains(info.result)) {
      tail.insert(tail.begin(), info.id);
      out.push_back(std::move(tail));
    }
    out.push_back({info.id});
  }
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return out;
}

Value applyChain(const smt::WorldView& view, Value value, const std::vector<frontend::Builtin>& chain) {
  for (auto fn : chain) {
    if (value.tag != Value::Tag::Entity) return Value::undefined();
    value = view.builtin(static_cast<int>(fn), std::span<const Value>(&value, 1));
  }
  return value;
}

std::vector<Value> Refuter::cellValues(const State& state, std::size_t symbol) const {
  if (auto inv = invariants_.find(symbol); inv != invariants_.end()) return inv->second;
  const auto& result = state.symbols()[symbol].result;
  std::vector<Value> values = queries_.view().entities(result.base);
  if (result.optional) values.push_back(Value::none());
  return values;
}

std::vector<Value> Refuter::openDomain(const State& state, const OpenCell& open) const {
  std::vector<Value> domain = cellValues(state, open.cell.symbol);
  if (!open.chain.empty()) {
    Value target = applyChain(queries_.view(), state.read(open.cell.symbol, open.cell.args), open.chain);
    std::erase_if(domain, [&](Value v) { return applyChain(queries_.view(), v, open.chain) != target; });
  }
  return domain;
}

bool Refuter::openable(const State& state, const Cell& cell) {
  return state.symbols()[cell.symbol].result.base != wp::BaseSort::Int;
}

bool Refuter::refutes(const State& state, const smt::StateView& reading, const std::vector<OpenCell>& open,
                      const std::vector<Requirement>& reqs, unsigned z3Resources) {
  std::vector<CellDomain> domains;
  for (const auto& o : open) domains.push_back({o.cell, state.symbols()[o.cell.symbol].result, openDomain(state, o)});
  return unsatisfiable(reading, domains, reqs, z3Resources);
}

bool Refuter::unsatisfiable(const smt::StateView& state, const std::vector<CellDomain>& open,
                            const std::vector<Requirement>& reqs, unsigned z3Resources) {
  // Assignments the finite search tries before Z3 is asked. A solver's first Z3 query also
  // builds its Z3 context, about 40 ms here, as long as some 13,000 assignments take: until then
  // the finite search gets twice as many. The thesis's mutual-blocking case is then decided
  // without Z3 (218 -> 133 ms, 35 -> 9 MB), and a search that needs Z3 anyway pays the extra
  // effort once (the depot's too-short bound: 1.17 -> 1.2 s).
  const std::size_t effort = solver_.stats().z3Queries == 0 ? 40000 : 20000;
  GroundQuery q = queries_.make(state);
  for (std::size_t i = 0; i < open.size(); ++i) {
    auto hole = q.addHole(fmt::format("#cell{}", i), open[i].sort);
    q.holes()[hole].domain = open[i].values;
    q.openCell(open[i].cell.symbol, open[i].cell.args, hole);
  }
  QueryBuilder::declareHoles(q, reqs);
  QueryBuilder::assertAll(q, reqs);
  // The resource units decide, so that the answer does not depend on the machine's load. A
  // wall-clock cut is only a net for the queries where Z3 stops counting units (one of thesis.tp
  // on 20 objects below its optimum ran 26 s on 18.8M units): twice the nominal time at about 5
  // units per microsecond, and never under a second. Small budgets need the floor: the depot's
  // travel-bound queries (200k units) take 85-100 ms here, and a net at 80 ms cut some of them
  // and not others, which changed the nogoods and the run's length from 2 s to over 300 s. Z3
  // is not built with the sanitizers, so the net does not move in a sanitizer build.
  unsigned ms = std::max(1000u, z3Resources / 2500);
  return solver_.check(q, effort, z3Resources, ms) == smt::Status::Unsat;
}

bool Refuter::refutedWithReadsOpen(const State& state, const std::vector<Requirement>& reqs,
                                   std::vector<OpenCell>& open, bool intsFixed, unsigned z3Resources) {
  constexpr int kRounds = 8;
  CellSet opened;
  for (const auto& o : open) opened.insert(o.cell);
  for (int round = 0; round < kRounds; ++round) {
    RecordingState recording(state);
    if (!refutes(state, recording, open, reqs, z3Resources)) return false;
    bool fresh = false;
    for (const auto& cell : recording.reads()) {
      if (opened.count(cell)) continue;
      if (!openable(state, cell)) {
        if (!intsFixed) return false;
        continue;
      }
      opened.insert(cell);
      open.push_back({cell, {}});
      fresh = true;
    }
    if (!fresh) return true;
  }
  return false;
}

// All new cells at once, else by symbol, else one by one; again for the cells that only an
// opened one brings in (loc(o) of every object an open element may be), until none is new. The
// reads of the last refutation that held are kept, so no refutation is decided twice: a round
// starts from the reads of the one that ended the round before.
bool Refuter::openWhileRefuted(const State& state, const std::vector<Requirement>& reqs, std::vector<OpenCell>& open,
                               CellSet& tried, CellSet& reads) {
  auto tryOpen = [&](const std::vector<OpenCell>& more) {
    std::vector<OpenCell> trial = open;
    trial.insert(trial.end(), more.begin(), more.end());
    RecordingState recording(state);
    if (!refutes(state, recording, trial, reqs, kAnalysisBudget)) return false;
    open = std::move(trial);
    reads = recording.reads();
    return true;
  };
  {
    RecordingState recording(state);
    if (!refutes(state, recording, open, reqs, kAnalysisBudget)) return false;
    reads = recording.reads();
  }
  while (true) {
    std::vector<OpenCell> fresh;
    for (const auto& cell : reads)
      if (openable(state, cell) && tried.insert(cell).second) fresh.push_back({cell, {}});
    if (fresh.empty()) return true;
    if (tryOpen(fresh)) continue;
    for (std::size_t i = 0; i < fresh.size();) {
      std::size_t j = i;
      while (j < fresh.size() && fresh[j].cell.symbol == fresh[i].cell.symbol) ++j;
      std::vector<OpenCell> group(fresh.begin() + static_cast<std::ptrdiff_t>(i),
                                  fresh.begin() + static_cast<std::ptrdiff_t>(j));
      // A group that is all of `fresh` was just refused.
      bool whole = group.size() == fresh.size();
      if ((whole || !tryOpen(group)) && group.size() > 1)
        for (const auto& c : group) tryOpen({c});
      i = j;
    }
  }
}

namespace {

// The places `reqs` are written at (a clause's conjuncts share one), each once, in order.
std::vector<frontend::Span> clausesOf(const Labels& labels, const std::vector<Requirement>& reqs) {
  std::vector<frontend::Span> spans;
  for (const auto& r : reqs)
    if (std::find(spans.begin(), spans.end(), labels[r.label].span) == spans.end()) spans.push_back(labels[r.label].span);
  return spans;
}

}  // namespace

std::vector<std::size_t> Refuter::neededLabels(const State& state, const Labels& labels, const std::vector<Requirement>& own,
                                               const std::vector<Requirement>& kept,
                                               const std::vector<Requirement>& conflict, unsigned z3Resources) {
  std::vector<std::size_t> needed;
  for (const auto& span : clausesOf(labels, conflict)) {
    std::vector<Requirement> rest = kept;
    bool dropped = false;
    for (const auto& o : own) {
      if (labels[o.label].span == span) dropped = true;
      else rest.push_back(o);
    }
    if (!dropped || refutes(state, {}, rest, z3Resources)) continue;
    for (const auto& same : conflict)
      if (labels[same.label].span == span &&
          std::any_of(own.begin(), own.end(), [&](const Requirement& o) { return o.label == same.label; }))
        needed.push_back(same.label);
  }
  return needed;
}

std::vector<std::size_t> Refuter::aloneLabels(const State& state, const Labels& labels, const std::vector<Requirement>& own,
                                              unsigned z3Resources) {
  for (const auto& span : clausesOf(labels, own)) {
    std::vector<Requirement> clause;
    std::copy_if(own.begin(), own.end(), std::back_inserter(clause),
                 [&](const Requirement& o) { return labels[o.label].span == span; });
    if (!refutes(state, {}, clause, z3Resources)) continue;
    std::vector<std::size_t> alone;
    for (const auto& o : clause) alone.push_back(o.label);
    return alone;
  }
  return {};
}

void Refuter::minimise(const State& state, const std::vector<OpenCell>& open, std::vector<Requirement>& reqs,
                       unsigned z3Resources) {
  smt::minimizeByDeletion(reqs, [&](const std::vector<Requirement>& trial) { return refutes(state, open, trial, z3Resources); });
}

}  // namespace tampc::runtime
