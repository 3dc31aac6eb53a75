#include "smt/ground_solve.h"

#include <algorithm>
#include <numeric>
#include <optional>
#include <unordered_map>

#include "smt/minimize.h"
#include "smt/tuples.h"

namespace tampc::smt {
namespace {

struct Work {
  GroundQuery& q;
  std::vector<GId> roots;                 // one per conjunct of the subset
  std::vector<std::optional<GId>> defs;   // per hole: the term that defines it
  std::vector<HoleDomain> domains;
  // Per conjunct: whether the answer so far used it (a definition, a domain it narrowed). What
  // was never used can be dropped without changing the answer (GroundAnswer::involved).
  std::vector<bool> used;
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
        if (h.kind != GKind::Hole || w.defs[h.a] || w.q.holes()[h.a].keep || mentions(w.q.node(other), h.a)) continue;
        std::uint32_t hole = h.a;
        w.defs[hole] = other;
        w.used[i] = true;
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

// The one value node `id` takes under every assignment of `hs` from their domains, if there is
// one. Not inlined into foldOverDomains, which recurses and would carry this loop's stack space
// on every level.
[[gnu::noinline]] std::optional<Value> commonValue(Work& w, GId id, std::span<const std::uint32_t> hs) {
  std::vector<std::optional<Value>> assignment(w.domains.size());
  std::optional<Value> common;
  // Over an empty domain there is no assignment, so no common value.
  bool same = forEachTuple(
      hs.size(), [&](std::size_t i) -> const std::vector<Value>& { return w.domains[hs[i]].values(); },
      [&](std::span<const Value> tuple) {
        for (std::size_t i = 0; i < hs.size(); ++i) assignment[hs[i]] = tuple[i];
        auto v = w.q.eval(id, assignment);
        if (!v || (common && !(*v == *common))) return false;
        common = v;
        return true;
      });
  if (!same) return std::nullopt;
  return common;
}

// After unary facts narrowed the domains, a subterm over a few holes may take one value on all
// of them (`base(?slot)` when every remaining slot is in the machine): it becomes that value,
// so the holes drop out of the conjuncts that only used them there.
GId foldOverDomains(Work& w, GId id, std::unordered_map<GId, GId>& done) {
  // Copies, not references: make() may grow the node list (the spans stay valid).
  const GKind kind = w.q.node(id).kind;
  if (w.q.node(id).holes.empty() || kind == GKind::Hole) return id;
  if (auto it = done.find(id); it != done.end()) return it->second;
  const std::span<const GId> original = w.q.node(id).args;
  const std::uint32_t a = w.q.node(id).a;
  std::vector<GId> args;
  bool changed = false;
  for (GId arg : original) {
    args.push_back(foldOverDomains(w, arg, done));
    changed = changed || args.back() != arg;
  }
  GId current = changed ? w.q.make(kind, std::move(args), a) : id;
  const std::span<const std::uint32_t> hs = w.q.node(current).holes;
  std::size_t product = 1;
  for (auto h : hs) product *= std::max<std::size_t>(w.domains[h].size(), 1);
  if (w.q.node(current).kind != GKind::Const && !hs.empty() && hs.size() <= 2 && product <= 64) {
    if (auto common = commonValue(w, current, hs)) current = w.q.constant(*common);
  }
  done[id] = current;
  return current;
}

struct Search {
  Work& w;
  std::vector<std::size_t> order;                  // holes to assign, in order
  std::vector<std::vector<std::size_t>> checkAt;   // per depth: roots with a hole assigned by then
  std::vector<std::optional<Value>> assignment;
  std::size_t effort = 0;
  std::size_t limit = 0;
  bool exhausted = false;

  // The unassigned hole whose value the three-valued evaluation of `id` waits for first.
  std::optional<std::uint32_t> waitingFor(GId id) const {
    const GNode& n = w.q.node(id);
    if (n.kind == GKind::Hole) return assignment[n.a] ? std::nullopt : std::optional<std::uint32_t>(n.a);
    if (n.kind == GKind::Ite) {
      auto c = w.q.eval(n.args[0], assignment);
      if (!c) return waitingFor(n.args[0]);
      return waitingFor(n.args[c->isTrue() ? 1 : 2]);
    }
    for (GId arg : n.args)
      if (!w.q.eval(arg, assignment)) return waitingFor(arg);
    // Every argument is known: a Lookup of an open cell waits for that cell's hole.
    for (auto h : n.holes)
      if (!assignment[h]) return h;
    return std::nullopt;
  }

  // The assigned holes the three-valued evaluation of `id` actually consults (the argument that
  // decides an And/Or, the branch an Ite takes, the one open cell a Lookup reads).
  void consulted(GId id, std::vector<std::uint32_t>& out) const {
    const GNode& n = w.q.node(id);
    if (n.holes.empty()) return;
    if (n.kind == GKind::Hole) {
      if (assignment[n.a]) out.push_back(n.a);
      return;
    }
    if (n.kind == GKind::And || n.kind == GKind::Or) {
      for (GId arg : n.args) {
        auto v = w.q.eval(arg, assignment);
        if (v && v->isTrue() != (n.kind == GKind::And)) {  // this argument alone decides
          consulted(arg, out);
          return;
        }
      }
      for (GId arg : n.args) consulted(arg, out);
      return;
    }
    if (n.kind == GKind::Ite) {
      auto c = w.q.eval(n.args[0], assignment);
      consulted(n.args[0], out);
      if (c) consulted(n.args[c->isTrue() ? 1 : 2], out);
      return;
    }
    for (GId arg : n.args) consulted(arg, out);
    if (n.kind == GKind::Lookup) {  // an open cell read at these arguments
      std::vector<std::uint32_t> own;
      for (GId arg : n.args) consulted(arg, own);
      for (auto h : n.holes)
        if (assignment[h] && std::find(own.begin(), own.end(), h) == own.end()) {
          auto without = assignment;
          without[h].reset();
          if (!w.q.eval(id, without)) out.push_back(h);
        }
    }
  }

  // With open cells a Lookup depends on many holes of which one value of its arguments reads
  // only one; a fixed order would enumerate all of them. So the next hole is the one the first
  // undecided conjunct waits for, the search ends as soon as every conjunct holds, and a failure
  // jumps back over holes that none of the refuted conjuncts consulted (conflict-directed
  // backjumping), so holes assigned for unrelated conjuncts are not re-enumerated.
  // Returns nothing when a solution was found, else the conflict: the holes it depends on.
  std::optional<std::vector<std::uint32_t>> runDynamic(const std::vector<std::size_t>& roots) {
    std::optional<std::uint32_t> next;
    bool undecided = false;
    for (std::size_t r : roots) {
      auto value = w.q.eval(w.roots[r], assignment);
      if (value && !value->isTrue()) {
        std::vector<std::uint32_t> conflict;
        consulted(w.roots[r], conflict);
        return conflict;
      }
      if (value || next) continue;
      undecided = true;
      next = waitingFor(w.roots[r]);
      for (auto h : w.q.node(w.roots[r]).holes)
        if (!next && !assignment[h]) next = h;
    }
    if (!next) {
      if (!undecided) return std::nullopt;
      std::vector<std::uint32_t> all;
      for (std::uint32_t h = 0; h < assignment.size(); ++h)
        if (assignment[h]) all.push_back(h);
      return all;
    }
    std::vector<std::uint32_t> conflict;
    for (const Value& v : w.domains[*next]) {
      if (++effort > limit) {
        exhausted = true;
        break;
      }
      assignment[*next] = v;
      auto sub = runDynamic(roots);
      if (!sub) return std::nullopt;
      if (exhausted) break;
      if (std::find(sub->begin(), sub->end(), *next) == sub->end()) {  // this hole is no culprit
        assignment[*next].reset();
        return sub;
      }
      for (auto h : *sub)
        if (h != *next && std::find(conflict.begin(), conflict.end(), h) == conflict.end()) conflict.push_back(h);
    }
    assignment[*next].reset();
    return conflict;
  }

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

// The subset is refuted, and these conjuncts refute it: those the answer used, and `also`.
GroundAnswer refutedBy(const Work& w, const std::vector<std::size_t>& also) {
  GroundAnswer answer;
  answer.status = GroundAnswer::Status::Unsat;
  if (w.q.hasOpenCells()) {  // not followed through the search over open cells: all of them
    answer.involved.resize(w.roots.size());
    std::iota(answer.involved.begin(), answer.involved.end(), 0);
    return answer;
  }
  std::vector<bool> in = w.used;
  for (std::size_t i : also) in[i] = true;
  for (std::size_t i = 0; i < in.size(); ++i)
    if (in[i]) answer.involved.push_back(i);
  return answer;
}

// The answer that conjunct `i` of the subset is refuted (with the domains narrowed so far).
GroundAnswer refutedAt(const Work& w, std::size_t i) {
  GroundAnswer answer = refutedBy(w, {i});
  answer.failed = {i};
  return answer;
}

// Step 1: a conjunct that grounded to false refutes the subset.
std::optional<GroundAnswer> refuteConstants(const Work& w) {
  for (std::size_t i = 0; i < w.roots.size(); ++i) {
    const GNode& n = w.q.node(w.roots[i]);
    if (n.kind == GKind::Const && !n.value.isTrue()) return refutedAt(w, i);
  }
  return std::nullopt;
}

// Step 3 for conjunct `i`, which has the one hole `h`: keeps the values of its domain that
// satisfy it. Returns whether the domain narrowed.
bool filterUnary(Work& w, std::size_t i, std::uint32_t h) {
  std::vector<std::optional<Value>> assignment(w.domains.size());
  std::vector<Value> kept;
  for (const Value& v : w.domains[h]) {
    assignment[h] = v;
    auto value = w.q.eval(w.roots[i], assignment);
    if (value && value->isTrue()) kept.push_back(v);
  }
  bool narrowed = kept.size() != w.domains[h].size();
  if (narrowed) w.domains[h] = std::move(kept);  // an unchanged domain stays shared (ground.h)
  return narrowed;
}

// Step 3 to a fixpoint: filter domains by unary conjuncts, fold what the narrowed domains
// decide, and look again (folding can leave a conjunct with one hole). Leaves in `multi` the
// conjuncts over several holes and marks in `needed` the holes the search must assign. Returns
// an answer when propagation already decides (or an Int hole leaves it to Z3).
std::optional<GroundAnswer> propagate(Work& w, std::vector<std::size_t>& multi, std::vector<bool>& needed) {
  const auto& holes = w.q.holes();
  std::vector<bool> applied(w.roots.size(), false);
  // The first pass folds even when no domain narrowed: a part over one open cell whose every
  // value agrees (`region(base(loc(o)))` over the slots of one region) is decided already.
  for (bool progress = true, first = true; progress; first = false) {
    progress = false;
    multi.clear();
    for (std::size_t i = 0; i < w.roots.size(); ++i) {
      if (applied[i]) continue;
      const GNode& n = w.q.node(w.roots[i]);
      if (n.kind == GKind::Const) {
        if (!n.value.isTrue()) return refutedAt(w, i);
        applied[i] = true;
        continue;
      }
      // A conjunct over an Int hole has no domain to filter or search: Z3's job.
      bool overInt = std::any_of(n.holes.begin(), n.holes.end(), [&](std::uint32_t h) { return !holes[h].finite; });
      if (n.holes.size() == 1 && !overInt) {
        std::uint32_t h = n.holes[0];
        if (filterUnary(w, i, h)) progress = w.used[i] = true;  // one that narrows nothing is implied
        applied[i] = true;
        needed[h] = true;
        if (w.domains[h].empty()) return refutedAt(w, i);
        continue;
      }
      multi.push_back(i);
    }
    if (progress || (first && w.q.hasOpenCells())) {
      progress = true;
      std::unordered_map<GId, GId> done;
      for (std::size_t i : multi) w.roots[i] = foldOverDomains(w, w.roots[i], done);
    }
  }
  for (std::size_t i : multi)
    for (auto h : w.q.node(w.roots[i]).holes) needed[h] = true;
  for (std::size_t h = 0; h < needed.size(); ++h)
    if (needed[h] && !holes[h].finite) return GroundAnswer{};  // TooLarge: decideGround hands it to Z3
  return std::nullopt;
}

// Step 4's plan: the holes to assign, smallest domain first, and per depth the conjuncts to
// check. Three-valued evaluation refutes a partly assigned conjunct as soon as one of its parts
// is false, so each conjunct is checked from its first assigned hole on.
void planSearch(Search& search, const std::vector<std::size_t>& multi, const std::vector<bool>& needed) {
  const Work& w = search.w;
  const std::size_t holeCount = needed.size();
  // Without a conjunct over several holes, every value left in a domain works: no search.
  for (std::size_t h = 0; h < holeCount && !multi.empty(); ++h)
    if (needed[h] && !w.defs[h]) search.order.push_back(h);
  std::stable_sort(search.order.begin(), search.order.end(),
                   [&](std::size_t a, std::size_t b) { return w.domains[a].size() < w.domains[b].size(); });
  std::vector<std::size_t> position(holeCount, 0);
  for (std::size_t d = 0; d < search.order.size(); ++d) position[search.order[d]] = d;
  search.checkAt.resize(search.order.size());
  for (std::size_t r : multi) {
    std::size_t first = search.order.size();
    for (auto h : w.q.node(w.roots[r]).holes) first = std::min(first, position[h]);
    for (std::size_t d = first; d < search.order.size(); ++d) search.checkAt[d].push_back(r);
  }
}

// A model: the search's values, any value for holes nothing constrains, and the defined holes
// evaluated from their definitions.
GroundAnswer modelOf(Search& search) {
  GroundAnswer answer;
  const Work& w = search.w;
  const std::size_t holeCount = search.assignment.size();
  const auto& holes = w.q.holes();
  for (std::size_t h = 0; h < holeCount; ++h) {
    if (search.assignment[h] || w.defs[h]) continue;
    // An Int hole has no domain to take a value from, and no conjunct here reads it (those that
    // do go to Z3): any number is a model. Taken for an empty sort, it made every subset without
    // its conjuncts "unsat", so minimised cores came out empty (the global strategy's frame holes
    // of Int state: "no choice satisfies the outline" instead of the requirement).
    if (!holes[h].finite) {
      search.assignment[h] = Value::integer(0);
      continue;
    }
    if (w.domains[h].empty()) {  // ∃ over an empty sort
      answer.status = GroundAnswer::Status::Unsat;
      return answer;
    }
    search.assignment[h] = w.domains[h].front();
  }
  for (std::size_t h = 0; h < holeCount; ++h)
    if (w.defs[h]) search.assignment[h] = w.q.eval(*w.defs[h], search.assignment);
  answer.status = GroundAnswer::Status::Sat;
  for (auto& v : search.assignment) answer.model.push_back(v.value_or(Value::undefined()));
  return answer;
}

// What propagation left, handed to Z3 (GroundAnswer::Status::TooLarge).
GroundAnswer leftForZ3(const Work& w) {
  GroundAnswer answer;
  answer.roots = w.roots;
  for (const auto& d : w.domains) answer.domains.push_back(d.values());
  answer.defs = w.defs;
  return answer;
}

}  // namespace

GroundAnswer decideGround(GroundQuery& query, const std::vector<std::size_t>& subset, std::size_t effortLimit) {
  const auto& holes = query.holes();
  Work w{query, {}, std::vector<std::optional<GId>>(holes.size()), {}, std::vector<bool>(subset.size(), false)};
  for (std::size_t i : subset) w.roots.push_back(query.conjuncts()[i].root);
  if (auto decided = refuteConstants(w)) return std::move(*decided);  // step 1
  eliminateDefinitions(w);                                           // step 2
  for (const auto& h : holes) w.domains.push_back(h.domain);
  std::vector<std::size_t> multi;
  std::vector<bool> needed(holes.size(), false);
  if (auto decided = propagate(w, multi, needed)) {  // step 3
    if (decided->status == GroundAnswer::Status::TooLarge) return leftForZ3(w);  // an Int hole
    return std::move(*decided);
  }
  // Step 4.
  Search search{w, {}, {}, std::vector<std::optional<Value>>(holes.size()), 0, effortLimit, false};
  planSearch(search, multi, needed);
  bool found = query.hasOpenCells() ? !search.runDynamic(multi) : search.run(0);
  if (found) return modelOf(search);
  if (search.exhausted) return leftForZ3(w);  // too large for this search
  GroundAnswer answer = refutedBy(w, multi);
  answer.failed = multi;
  return answer;
}

std::vector<std::size_t> minimizeCore(GroundQuery& query, std::vector<std::size_t> subset, std::size_t effortLimit,
                                      std::vector<std::size_t> refutedAlready) {
  // Unsat is monotone: a trial that holds a set already refuted is refuted without a decision.
  // Each decision of an unsat trial is an exhaustive search, and most trials of a long subset
  // (a segment's requirements and the nogoods learned there) hold what refuted the first one.
  std::vector<std::vector<std::size_t>> refuted;
  if (!refutedAlready.empty()) refuted.push_back(std::move(refutedAlready));
  std::vector<bool> inTrial(query.conjuncts().size(), false);
  minimizeByDeletion(subset, [&](const std::vector<std::size_t>& trial) {
    for (std::size_t i : trial) inTrial[i] = true;
    bool known = std::any_of(refuted.begin(), refuted.end(), [&](const std::vector<std::size_t>& set) {
      return std::all_of(set.begin(), set.end(), [&](std::size_t i) { return inTrial[i]; });
    });
    for (std::size_t i : trial) inTrial[i] = false;
    if (known) return true;
    GroundAnswer answer = decideGround(query, trial, effortLimit);
    if (answer.status != GroundAnswer::Status::Unsat) return false;
    std::vector<std::size_t> set;
    for (std::size_t i : answer.involved) set.push_back(trial[i]);
    refuted.push_back(std::move(set));
    return true;
  });
  return subset;
}

}  // namespace tampc::smt
