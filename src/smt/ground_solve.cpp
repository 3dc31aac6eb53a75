#include "smt/ground_solve.h"

#include <algorithm>
#include <numeric>
#include <optional>

namespace tampc::smt {
namespace {

struct Work {
  GroundQuery& q;
  std::vector<GId> roots;                 // one per conjunct of the subset
  std::vector<std::optional<GId>> defs;   // per hole: the term that defines it
  std::vector<std::vector<Value>> domains;
};

bool mentions(const GNode& n, std::uint32_t hole) {
  return std::binary_search(n.holes.begin(), n.holes.end(), hole);
}

// Step 2: eliminate holes defined by a top-level equation.
void eliminateDefinitions(Work& w) {
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t i = 0; i < w.roots.size() && !changed; ++i) {
      const GNode& n = w.q.node(w.roots[i]);
      if (n.kind != GKind::Eq) continue;
      for (int side = 0; side < 2 && !changed; ++side) {
        const GNode& h = w.q.node(n.args[side]);
        GId other = n.args[1 - side];
        if (h.kind != GKind::Hole || w.defs[h.a] || mentions(w.q.node(other), h.a)) continue;
        std::uint32_t hole = h.a;
        w.defs[hole] = other;
        for (std::size_t j = 0; j < w.roots.size(); ++j)
          if (j != i) w.roots[j] = w.q.substitute(w.roots[j], hole, other);
        for (auto& def : w.defs)
          if (def && mentions(w.q.node(*def), hole)) def = w.q.substitute(*def, hole, other);
        w.roots[i] = w.q.make(GKind::InDomain, {other}, hole);
        changed = true;
      }
    }
  }
}

struct Search {
  Work& w;
  std::vector<std::size_t> order;                  // holes to assign, in order
  std::vector<std::vector<std::size_t>> checkAt;   // per depth: roots with a hole assigned by then
  std::vector<std::optional<Value>> assignment;
  std::size_t effort = 0;
  std::size_t limit = 0;
  bool exhausted = false;

  bool run(std::size_t depth) {
    if (depth == order.size()) return true;
    std::uint32_t hole = static_cast<std::uint32_t>(order[depth]);
    for (const Value& v : w.domains[hole]) {
      if (++effort > limit) {
        exhausted = true;
        return false;
      }
      assignment[hole] = v;
      bool ok = true;
      bool complete = depth + 1 == order.size();
      for (std::size_t r : checkAt[depth]) {
        auto value = w.q.eval(w.roots[r], assignment);
        if (value ? !value->isTrue() : complete) {
          ok = false;
          break;
        }
      }
      if (ok && run(depth + 1)) return true;
      if (exhausted) return false;
    }
    assignment[hole].reset();
    return false;
  }
};

}  // namespace

GroundAnswer decideGround(GroundQuery& query, const std::vector<std::size_t>& subset, std::size_t effortLimit) {
  GroundAnswer answer;
  const auto& holes = query.holes();
  Work w{query, {}, std::vector<std::optional<GId>>(holes.size()), {}};
  for (std::size_t i : subset) w.roots.push_back(query.conjuncts()[i].root);
  // Step 1.
  for (std::size_t i = 0; i < w.roots.size(); ++i) {
    const GNode& n = query.node(w.roots[i]);
    if (n.kind == GKind::Const && !n.value.isTrue()) {
      answer.status = GroundAnswer::Status::Unsat;
      answer.failed = {i};
      return answer;
    }
  }
  eliminateDefinitions(w);
  for (const auto& h : holes) w.domains.push_back(h.domain);
  // Step 3, and the holes step 4 must still choose.
  std::vector<std::size_t> multi;
  std::vector<bool> needed(holes.size(), false);
  for (std::size_t i = 0; i < w.roots.size(); ++i) {
    const GNode& n = query.node(w.roots[i]);
    if (n.kind == GKind::Const) {
      if (!n.value.isTrue()) {
        answer.status = GroundAnswer::Status::Unsat;
        answer.failed = {i};
        return answer;
      }
      continue;
    }
    for (auto h : n.holes)
      if (!holes[h].finite) return answer;  // an Int hole: Z3's job
    if (n.holes.size() == 1) {
      std::uint32_t h = n.holes[0];
      std::vector<std::optional<Value>> assignment(holes.size());
      std::vector<Value> kept;
      for (const Value& v : w.domains[h]) {
        assignment[h] = v;
        auto value = query.eval(w.roots[i], assignment);
        if (value && value->isTrue()) kept.push_back(v);
      }
      w.domains[h] = std::move(kept);
      if (w.domains[h].empty()) {
        answer.status = GroundAnswer::Status::Unsat;
        answer.failed = {i};
        return answer;
      }
      needed[h] = true;
      continue;
    }
    multi.push_back(i);
    for (auto h : n.holes) needed[h] = true;
  }
  // Step 4.
  Search search{w, {}, {}, std::vector<std::optional<Value>>(holes.size()), 0, effortLimit, false};
  for (std::size_t h = 0; h < holes.size(); ++h)
    if (needed[h] && !w.defs[h]) search.order.push_back(h);
  std::stable_sort(search.order.begin(), search.order.end(),
                   [&](std::size_t a, std::size_t b) { return w.domains[a].size() < w.domains[b].size(); });
  std::vector<std::size_t> position(holes.size(), 0);
  for (std::size_t d = 0; d < search.order.size(); ++d) position[search.order[d]] = d;
  search.checkAt.resize(search.order.size());
  // Three-valued evaluation refutes a partly assigned conjunct as soon as one of its parts is
  // false, so each conjunct is checked from its first assigned hole on.
  for (std::size_t r : multi) {
    std::size_t first = search.order.size();
    for (auto h : query.node(w.roots[r]).holes) first = std::min(first, position[h]);
    for (std::size_t d = first; d < search.order.size(); ++d) search.checkAt[d].push_back(r);
  }
  auto giveUp = [&] {
    answer.roots = w.roots;
    answer.domains = w.domains;
    answer.defs = w.defs;
    return answer;
  };
  if (search.order.empty() && !multi.empty()) return giveUp();
  if (!search.run(0)) {
    if (search.exhausted) return giveUp();
    answer.status = GroundAnswer::Status::Unsat;
    answer.failed = multi;
    return answer;
  }
  // A model: the search's values, any value for holes nothing constrains, and the defined
  // holes evaluated from their definitions.
  for (std::size_t h = 0; h < holes.size(); ++h) {
    if (search.assignment[h] || w.defs[h]) continue;
    if (w.domains[h].empty()) {  // ∃ over an empty sort
      answer.status = GroundAnswer::Status::Unsat;
      return answer;
    }
    search.assignment[h] = w.domains[h].front();
  }
  for (std::size_t h = 0; h < holes.size(); ++h)
    if (w.defs[h]) search.assignment[h] = query.eval(*w.defs[h], search.assignment);
  answer.status = GroundAnswer::Status::Sat;
  for (auto& v : search.assignment) answer.model.push_back(v.value_or(Value::undefined()));
  return answer;
}

std::vector<std::size_t> minimizeCore(GroundQuery& query, std::vector<std::size_t> subset, std::size_t effortLimit) {
  for (std::size_t k = subset.size(); k-- > 0;) {
    std::vector<std::size_t> trial = subset;
    trial.erase(trial.begin() + static_cast<std::ptrdiff_t>(k));
    if (decideGround(query, trial, effortLimit).status == GroundAnswer::Status::Unsat) subset = std::move(trial);
  }
  return subset;
}

}  // namespace tampc::smt
