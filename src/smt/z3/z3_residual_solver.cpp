// The Z3 half of Solver (solver.h): the encoding of what the finite search left, and the check.
#include <z3++.h>

#include <algorithm>
#include <limits>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <unordered_map>

#include <fmt/format.h>

#include "smt/tuples.h"
#include "smt/z3/module.h"

namespace tampc::smt {

namespace {

// Every assignment of `holes` (over their domains) in odometer order; false when there are
// more than `limit`.
template <typename Visit>
bool forEachAssignment(const GroundQuery& query, const std::vector<std::vector<Value>>& domains,
                       std::span<const std::uint32_t> holes, std::size_t limit, Visit&& visit) {
  auto sizeOf = [&](std::size_t i) { return domains[holes[i]].size(); };
  if (!tupleCount(holes.size(), sizeOf, limit)) return false;
  std::vector<std::optional<Value>> assignment(query.holes().size());
  forEachIndexTuple(holes.size(), sizeOf, [&](std::span<const std::size_t> at) {
    for (std::size_t i = 0; i < holes.size(); ++i) assignment[holes[i]] = domains[holes[i]][at[i]];
    visit(at, assignment);
  });
  return true;
}

// The ground DAG as a Z3 formula, node by node, for a conjunct whose table over its holes would
// be too large (a requirement over many open cells, as conflict generalisation builds). A hole
// is a Z3 variable tied to its index variable's choice from its domain; a Lookup is an
// uninterpreted function defined, by one equation each, on the argument tuples its arguments can
// take (computed bottom-up from the holes' domains), with an open cell's row being that cell's
// variable. Every value carries a definedness flag, since an atom over an undefined value is
// false (ground.h). The equations are asserted in the caller's scope.
class StructuralEncoder {
 public:
  StructuralEncoder(z3::context& ctx, z3::solver& solver, GroundQuery& query, const GroundAnswer& residual,
                    const std::vector<z3::expr>& indexVars, std::size_t limit)
      : ctx_(ctx), solver_(solver), query_(query), residual_(residual), indexVars_(indexVars), limit_(limit) {}

  // Nothing when a Lookup's arguments take more than `limit` values.
  std::optional<z3::expr> formula(GId id) {
    auto e = encode(id);
    if (!e) return std::nullopt;
    return e->boolean ? e->defined && e->value : ctx_.bool_val(false);
  }

 private:
  struct Encoded {
    z3::expr value;
    z3::expr defined;
    bool boolean;
  };

  Encoded constant(Value v) {
    switch (v.tag) {
      case Value::Tag::Bool: return {ctx_.bool_val(v.isTrue()), ctx_.bool_val(true), true};
      case Value::Tag::None: return {ctx_.int_val(-1), ctx_.bool_val(true), false};
      case Value::Tag::Int:
      case Value::Tag::Entity: return {ctx_.int_val(static_cast<int64_t>(v.v)), ctx_.bool_val(true), false};
      case Value::Tag::Undefined: break;
    }
    return {ctx_.int_val(0), ctx_.bool_val(false), false};
  }

  // `e` with a Z3 sort matching `boolean` (an undefined value has no sort of its own).
  Encoded as(Encoded e, bool boolean) {
    if (e.boolean == boolean) return e;
    return boolean ? Encoded{ctx_.bool_val(false), ctx_.bool_val(false), true}
                   : Encoded{ctx_.int_val(0), ctx_.bool_val(false), false};
  }

  std::optional<Encoded> hole(std::uint32_t h) {
    if (residual_.defs[h]) return encode(*residual_.defs[h]);
    if (auto it = holes_.find(h); it != holes_.end()) return it->second;
    const auto& domain = residual_.domains[h];
    bool boolean = !domain.empty() && domain.front().tag == Value::Tag::Bool;
    z3::expr v = boolean ? ctx_.bool_const(fmt::format("v{}", h).c_str()) : ctx_.int_const(fmt::format("v{}", h).c_str());
    z3::expr_vector among(ctx_);
    for (std::size_t i = 0; i < domain.size(); ++i) {
      z3::expr value = as(constant(domain[i]), boolean).value;
      solver_.add(z3::implies(indexVars_[h] == static_cast<int>(i), v == value));
      among.push_back(v == value);
    }
    if (!domain.empty()) solver_.add(z3::mk_or(among));
    Encoded e{v, ctx_.bool_val(!domain.empty()), boolean};
    holes_.emplace(h, e);
    return e;
  }

  std::optional<Encoded> encode(GId id) {
    if (auto it = memo_.find(id); it != memo_.end()) return it->second;
    auto e = build(id);
    if (e) memo_.emplace(id, *e);
    return e;
  }

  std::optional<Encoded> build(GId id) {
    const GNode& n = query_.node(id);
    if (n.kind == GKind::Const) return constant(n.value);
    if (n.kind == GKind::Hole) return hole(n.a);
    if (n.kind == GKind::Lookup) return lookup(n);
    std::vector<Encoded> args;
    for (GId a : n.args) {
      auto e = encode(a);
      if (!e) return std::nullopt;
      args.push_back(*e);
    }
    z3::expr yes = ctx_.bool_val(true);
    auto truth = [&](const Encoded& a) { return a.boolean ? a.defined && a.value : ctx_.bool_val(false); };
    auto defined = [&] {
      z3::expr d = yes;
      for (const auto& a : args) d = d && a.defined;
      return d;
    };
    switch (n.kind) {
      case GKind::Not: return Encoded{!truth(args[0]), yes, true};
      case GKind::And:
      case GKind::Or: {
        z3::expr_vector parts(ctx_);
        for (const auto& a : args) parts.push_back(truth(a));
        return Encoded{n.kind == GKind::And ? z3::mk_and(parts) : z3::mk_or(parts), yes, true};
      }
      case GKind::Ite: {
        bool boolean = args[1].boolean || args[2].boolean;
        Encoded a = as(args[1], boolean), b = as(args[2], boolean);
        z3::expr c = truth(args[0]);
        return Encoded{z3::ite(c, a.value, b.value), z3::ite(c, a.defined, b.defined), boolean};
      }
      case GKind::Eq:
      case GKind::Ne:
      case GKind::Lt:
      case GKind::Le: {
        bool boolean = args[0].boolean && args[1].boolean;
        Encoded a = as(args[0], boolean), b = as(args[1], boolean);
        z3::expr atom = n.kind == GKind::Eq   ? a.value == b.value
                        : n.kind == GKind::Ne ? a.value != b.value
                        : n.kind == GKind::Lt ? a.value < b.value
                                              : a.value <= b.value;
        return Encoded{defined() && atom, yes, true};
      }
      case GKind::Add:
      case GKind::Mul:
      case GKind::Sub:
      case GKind::Neg: {
        // Mathematical integers, each step undefined outside 64 bits, as the grounder's checked
        // arithmetic (wp/arith.h): Z3 cannot choose an Int hole whose sum overflows.
        z3::expr inRange = yes;
        auto fits = [&](const z3::expr& e) {
          inRange = inRange && e >= ctx_.int_val(INT64_MIN) && e <= ctx_.int_val(INT64_MAX);
        };
        z3::expr total = as(args[0], false).value;
        if (n.kind == GKind::Neg) {
          total = -total;
          fits(total);
        }
        for (std::size_t i = 1; i < args.size(); ++i) {
          z3::expr next = as(args[i], false).value;
          total = n.kind == GKind::Add ? total + next : n.kind == GKind::Sub ? total - next : total * next;
          fits(total);
        }
        return Encoded{total, defined() && inRange, false};
      }
      case GKind::Div:
      case GKind::Mod: {
        // Z3's Euclidean div and mod, defined where the divisor is not 0 and (div) the quotient
        // fits in 64 bits, as the grounder's checkedDiv and checkedMod.
        z3::expr a = as(args[0], false).value, b = as(args[1], false).value;
        z3::expr q = n.kind == GKind::Div ? a / b : z3::mod(a, b);
        z3::expr ok = b != ctx_.int_val(0) && q >= ctx_.int_val(INT64_MIN) && q <= ctx_.int_val(INT64_MAX);
        return Encoded{q, defined() && ok, false};
      }
      case GKind::InDomain: {
        const HoleInfo& info = query_.holes()[n.a];
        if (!info.finite) return Encoded{args[0].defined, yes, true};
        z3::expr_vector in(ctx_);
        for (const Value& v : info.domain) in.push_back(args[0].value == as(constant(v), args[0].boolean).value);
        return Encoded{args[0].defined && (in.empty() ? ctx_.bool_val(false) : z3::mk_or(in)), yes, true};
      }
      case GKind::Member: {  // as the expansion it stands for: one equality per value of the set
        const MemberSet& set = query_.memberSet(n.a);
        z3::expr_vector in(ctx_);
        for (const Value& v : set.values) in.push_back(args[0].value == as(constant(v), args[0].boolean).value);
        z3::expr member = in.empty() ? ctx_.bool_val(false) : z3::mk_or(in);
        z3::expr test = set.negate ? !member : member;
        return Encoded{z3::ite(args[0].defined, test, ctx_.bool_val(set.whenUndefined)), yes, true};
      }
      default: break;
    }
    return std::nullopt;
  }

  // The values a node can take under its holes' domains, computed bottom-up (so a Lookup inside
  // a Lookup costs the product of its own arguments' value sets, not of every hole below);
  // nothing past `limit`.
  std::optional<std::vector<Value>> values(GId id) {
    if (auto it = values_.find(id); it != values_.end()) return it->second;
    auto v = computeValues(id);
    if (v) values_.emplace(id, *v);
    return v;
  }

  std::optional<std::vector<Value>> computeValues(GId id) {
    const GNode& n = query_.node(id);
    std::vector<Value> out;
    auto add = [&](Value v) {
      if (std::find(out.begin(), out.end(), v) == out.end()) out.push_back(v);
    };
    switch (n.kind) {
      case GKind::Const: return std::vector<Value>{n.value};
      case GKind::Hole: return holeValues(n.a);
      case GKind::Not: case GKind::And: case GKind::Or: case GKind::Eq: case GKind::Ne:
      case GKind::Lt: case GKind::Le: case GKind::InDomain: case GKind::Member:
        return std::vector<Value>{Value::boolean(false), Value::boolean(true)};
      case GKind::Ite:
        for (std::size_t i = 1; i < 3; ++i) {
          auto branch = values(n.args[i]);
          if (!branch) return std::nullopt;
          for (const Value& v : *branch) add(v);
        }
        return out;
      default: break;
    }
    // A Lookup: over the product of its arguments' value sets. (No world or state function
    // takes an Int, so arithmetic never stands as an argument.)
    if (n.kind != GKind::Lookup) return std::nullopt;
    auto sets = argumentSets(n);
    if (!sets) return std::nullopt;
    bool fits = forEachTuple(*sets, [&](std::span<const Value> tuple) {
      if (auto open = query_.openCellHole(n.a, tuple)) {
        auto cell = holeValues(*open);
        if (!cell) return false;
        for (const Value& v : *cell) add(v);
      } else {
        add(query_.lookup(n.a, tuple));
      }
      return out.size() <= limit_;
    });
    if (!fits) return std::nullopt;
    return out;
  }

  std::optional<std::vector<Value>> holeValues(std::uint32_t h) {
    if (residual_.defs[h]) return values(*residual_.defs[h]);
    return residual_.domains[h];
  }

  // The value sets of a Lookup's arguments, whose product is the tuples it can be read at;
  // nothing when an argument has no value set or the product exceeds `limit`.
  std::optional<std::vector<std::vector<Value>>> argumentSets(const GNode& n) {
    std::vector<std::vector<Value>> sets;
    std::size_t product = 1;
    for (GId a : n.args) {
      auto v = values(a);
      if (!v || v->empty() || product > limit_ / v->size()) return std::nullopt;
      product *= v->size();
      sets.push_back(std::move(*v));
    }
    return sets;
  }

  // The table as an uninterpreted function with its definedness, defined on every tuple the
  // arguments can take.
  std::optional<Encoded> lookup(const GNode& n) {
    auto sets = argumentSets(n);
    if (!sets) return std::nullopt;
    std::vector<Encoded> args;
    for (GId a : n.args) {
      auto e = encode(a);
      if (!e) return std::nullopt;
      args.push_back(*e);
    }
    std::vector<std::pair<std::vector<Value>, Encoded>> rows;
    bool encoded = forEachTuple(*sets, [&](std::span<const Value> tuple) {
      if (std::any_of(tuple.begin(), tuple.end(), [](const Value& v) { return !v.defined(); })) return true;
      auto open = query_.openCellHole(n.a, tuple);
      std::optional<Encoded> row = open ? hole(*open) : constant(query_.lookup(n.a, tuple));
      if (!row) return false;
      rows.emplace_back(std::vector<Value>(tuple.begin(), tuple.end()), *row);
      return true;
    });
    if (!encoded) return std::nullopt;
    // By the table's sort, not only by its rows: at arguments that are all undefined there are
    // no rows, and a Bool function read as an Int made `false == in(loc(holding), ?m)` false
    // with the hand empty (the differential test of test_goal.cpp found it).
    bool boolean = query_.lookupIsBool(n.a) ||
                   std::any_of(rows.begin(), rows.end(), [](const auto& r) { return r.second.boolean; });
    std::string key = fmt::format("f{}_{}", n.a, boolean ? "b" : "i");
    z3::sort_vector domain(ctx_);
    for (const auto& a : args) domain.push_back(a.boolean ? ctx_.bool_sort() : ctx_.int_sort());
    for (const auto& a : args) key += a.boolean ? "b" : "i";
    z3::func_decl f = ctx_.function(key.c_str(), domain, boolean ? ctx_.bool_sort() : ctx_.int_sort());
    z3::func_decl d = ctx_.function((key + "_defined").c_str(), domain, ctx_.bool_sort());
    auto& done = defined_[key];
    for (const auto& [tuple, row] : rows) {
      if (!done.insert(tuple).second) continue;
      z3::expr_vector at(ctx_);
      for (std::size_t i = 0; i < tuple.size(); ++i) at.push_back(as(constant(tuple[i]), args[i].boolean).value);
      Encoded r = as(row, boolean);
      solver_.add(f(at) == r.value);
      solver_.add(d(at) == r.defined);
    }
    z3::expr_vector at(ctx_);
    z3::expr all = ctx_.bool_val(true);
    for (const auto& a : args) {
      at.push_back(a.value);
      all = all && a.defined;
    }
    // A Bool function is a formula, never ⊥: false where an argument or the cell is undefined.
    if (boolean) return Encoded{all && d(at) && f(at), ctx_.bool_val(true), true};
    return Encoded{f(at), all && d(at), boolean};
  }

  z3::context& ctx_;
  z3::solver& solver_;
  GroundQuery& query_;
  const GroundAnswer& residual_;
  const std::vector<z3::expr>& indexVars_;
  std::size_t limit_;
  std::unordered_map<GId, Encoded> memo_;
  std::unordered_map<std::uint32_t, Encoded> holes_;
  std::unordered_map<GId, std::vector<Value>> values_;
  struct TupleLess {
    bool operator()(const std::vector<Value>& a, const std::vector<Value>& b) const {
      return std::lexicographical_compare(a.begin(), a.end(), b.begin(), b.end(), valueLess);
    }
  };
  std::map<std::string, std::set<std::vector<Value>, TupleLess>> defined_;
};

// One Z3 context and one reused solver for the whole run.
class Z3Session final : public Z3ResidualSolver {
 public:
  explicit Z3Session(const SolverOptions& options)
      : options_(options), solver_(z3::tactic(context_, "smt").mk_solver()) {
    z3::params p(context_);
    if (options_.timeoutMs > 0) p.set("timeout", options_.timeoutMs);
    p.set("unsat_core", true);
    solver_.set(p);
  }

  SolveResult solve(GroundQuery& query, const GroundAnswer& residual, unsigned resourceLimit,
                    unsigned timeLimitMs) override {
    try {
      return check(query, residual, resourceLimit, timeLimitMs);
    } catch (const z3::exception& e) {
      SolveResult result;
      result.reason = e.msg();
      return result;
    }
  }

 private:
  // Everything asserted inside a Scope is retracted when it ends, so one query never sees
  // another's assertions.
  class Scope {
   public:
    explicit Scope(z3::solver& solver) : solver_(solver) { solver_.push(); }
    ~Scope() { solver_.pop(); }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    z3::solver& solver_;
  };

  SolveResult check(GroundQuery& query, const GroundAnswer& residual, unsigned resourceLimit, unsigned timeLimitMs) {
    SolveResult result;
    result.usedZ3 = true;
    const auto& holes = query.holes();
    z3::context& ctx = context_;
    z3::solver& solver = solver_;
    Scope scope(solver);

    // Holes that propagation did not define, each an index into its narrowed domain.
    const auto& domains = residual.domains;
    std::vector<z3::expr> vars;
    for (std::size_t h = 0; h < holes.size(); ++h) {
      vars.push_back(ctx.int_const(fmt::format("h{}", h).c_str()));
      if (!residual.defs[h]) solver.add(vars.back() >= 0 && vars.back() < static_cast<int>(domains[h].size()));
    }
    z3::expr_vector assumptions(ctx);
    StructuralEncoder structural(ctx, solver, query, residual, vars, options_.valueLimit);
    for (std::size_t c = 0; c < residual.roots.size(); ++c) {
      GId rootId = residual.roots[c];
      const GNode& root = query.node(rootId);
      z3::expr table = ctx.bool_val(false);
      if (root.kind == GKind::Const) {
        table = ctx.bool_val(root.value.isTrue());
      } else {
        z3::expr_vector rows(ctx);
        auto addRow = [&](std::span<const std::size_t> at, const std::vector<std::optional<Value>>& a) {
          auto v = query.eval(rootId, a);
          if (!v || !v->isTrue()) return;
          z3::expr row = ctx.bool_val(true);
          for (std::size_t i = 0; i < at.size(); ++i) row = row && vars[root.holes[i]] == static_cast<int>(at[i]);
          rows.push_back(row);
        };
        bool fits = !options_.alwaysStructural &&
                    forEachAssignment(query, domains, root.holes, options_.tableLimit, addRow);
        if (fits) {
          table = rows.empty() ? ctx.bool_val(false) : z3::mk_or(rows);
        } else if (auto formula = structural.formula(rootId)) {
          table = *formula;
        } else {
          result.reason = "a requirement is too large to ground over its holes";
          return result;
        }
      }
      // Tracked: the literal names the conjunct, so the unsat core maps back to its label.
      z3::expr tracker = ctx.bool_const(fmt::format("conjunct_{}", c).c_str());
      solver.add(z3::implies(tracker, table));
      assumptions.push_back(tracker);
    }
    // The limit applies to this check only.
    struct ResourceLimit {
      z3::context& ctx;
      z3::solver& solver;
      bool set;
      ResourceLimit(z3::context& c, z3::solver& s, unsigned limit) : ctx(c), solver(s), set(limit > 0) {
        if (set) apply(limit);
      }
      ~ResourceLimit() {
        if (set) apply(0);
      }
      void apply(unsigned limit) {
        z3::params p(ctx);
        p.set("rlimit", limit);
        solver.set(p);
      }
    } limit(ctx, solver, resourceLimit);
    // No query may outlast the search's deadline: the per-query timeout shrinks to what is left,
    // and to the caller's limit on this one.
    unsigned timeout = options_.timeoutMs;
    auto tighten = [&](unsigned ms) { timeout = timeout > 0 ? std::min(timeout, ms) : ms; };
    if (const Budget* budget = query.budget())
      if (auto left = budget->remainingMs()) tighten(*left);
    if (timeLimitMs > 0) tighten(timeLimitMs);
    // Set for this check only, like the resource limit: the solver is reused for every query.
    struct TimeLimit {
      z3::context& ctx;
      z3::solver& solver;
      unsigned restore;
      bool set;
      TimeLimit(z3::context& c, z3::solver& s, unsigned ms, unsigned usual) : ctx(c), solver(s), restore(usual), set(ms > 0) {
        if (set) apply(ms);
      }
      ~TimeLimit() {
        if (set) apply(restore);
      }
      void apply(unsigned ms) {
        z3::params p(ctx);
        p.set("timeout", ms);
        solver.set(p);
      }
    } timeLimit(ctx, solver, timeout,
                options_.timeoutMs > 0 ? options_.timeoutMs : std::numeric_limits<unsigned>::max());
    switch (solver.check(assumptions)) {
      case z3::sat: {
        result.status = Status::Sat;
        z3::model model = solver.get_model();
        std::vector<std::optional<Value>> assignment(holes.size());
        for (std::size_t h = 0; h < holes.size(); ++h) {
          if (residual.defs[h] || domains[h].empty()) continue;
          z3::expr v = model.eval(vars[h], true);
          int index = v.is_numeral() ? v.get_numeral_int() : 0;
          if (index < 0 || static_cast<std::size_t>(index) >= domains[h].size()) index = 0;
          assignment[h] = domains[h][static_cast<std::size_t>(index)];
        }
        for (std::size_t h = 0; h < holes.size(); ++h)
          if (residual.defs[h]) assignment[h] = query.eval(*residual.defs[h], assignment);
        for (auto& v : assignment) result.model.push_back(v.value_or(Value::undefined()));
        break;
      }
      case z3::unsat: {
        result.status = Status::Unsat;
        z3::expr_vector core = solver.unsat_core();
        for (unsigned i = 0; i < core.size(); ++i) {
          std::string name = core[i].decl().name().str();
          std::size_t index = std::stoul(name.substr(name.find('_') + 1));
          result.core.push_back(query.conjuncts()[index].label);
        }
        break;
      }
      case z3::unknown:
        result.status = Status::Unknown;
        result.reason = solver.reason_unknown();
        if (query.budget() && query.budget()->expired()) result.reason = "the time limit ran out";
        break;
    }
    return result;
  }

  SolverOptions options_;
  z3::context context_;
  z3::solver solver_;
};

}  // namespace

std::unique_ptr<Z3ResidualSolver> makeZ3ResidualSolver(const SolverOptions& options) {
  return std::make_unique<Z3Session>(options);
}

}  // namespace tampc::smt
