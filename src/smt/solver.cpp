#include "smt/solver.h"

#include <z3++.h>

#include <functional>
#include <optional>

#include <fmt/format.h>

#include "smt/ground_solve.h"

namespace tampc::smt {

const char* statusName(Status status) {
  switch (status) {
    case Status::Sat: return "sat";
    case Status::Unsat: return "unsat";
    case Status::Unknown: return "unknown";
  }
  return "unknown";
}

// One Z3 context and one reused solver for the whole run.
class Solver::Z3Session {
 public:
  explicit Z3Session(unsigned timeoutMs) : solver_(z3::tactic(context_, "smt").mk_solver()) {
    z3::params p(context_);
    if (timeoutMs > 0) p.set("timeout", timeoutMs);
    p.set("unsat_core", true);
    solver_.set(p);
  }

  // Everything asserted inside a Scope is retracted when it ends, so one query never sees
  // another's assertions.
  class Scope {
   public:
    explicit Scope(Z3Session& session) : session_(session) { session_.solver_.push(); }
    ~Scope() { session_.solver_.pop(); }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    Z3Session& session_;
  };

  z3::context& context() { return context_; }
  z3::solver& solver() { return solver_; }

 private:
  z3::context context_;
  z3::solver solver_;
};

Solver::Solver(SolverOptions options) : options_(options) {}
Solver::~Solver() = default;

SolveResult Solver::solve(GroundQuery& query) {
  ++stats_.queries;
  std::vector<std::size_t> all(query.conjuncts().size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  std::size_t effort = options_.alwaysZ3 ? 0 : options_.effortLimit;
  GroundAnswer answer = decideGround(query, all, effort);
  if (answer.status == GroundAnswer::Status::Sat) {
    SolveResult result;
    result.status = Status::Sat;
    result.model = std::move(answer.model);
    return result;
  }
  if (answer.status == GroundAnswer::Status::Unsat) {
    // Start the minimisation from what propagation refuted, when that alone is refuted.
    std::vector<std::size_t> start = all;
    if (!answer.failed.empty() && decideGround(query, answer.failed, effort).status == GroundAnswer::Status::Unsat)
      start = answer.failed;
    SolveResult result;
    result.status = Status::Unsat;
    for (std::size_t i : minimizeCore(query, start, effort)) result.core.push_back(query.conjuncts()[i].label);
    return result;
  }
  try {
    return solveWithZ3(query, answer);
  } catch (const z3::exception& e) {
    SolveResult result;
    result.reason = e.msg();
    return result;
  }
}

namespace {

// Every assignment of `holes` (over their domains) in odometer order; false when there are
// more than `limit`.
bool forEachAssignment(const GroundQuery& query, const std::vector<std::vector<Value>>& domains,
                       const std::vector<std::uint32_t>& holes, std::size_t limit,
                       const std::function<void(const std::vector<std::size_t>&,
                                                const std::vector<std::optional<Value>>&)>& visit) {
  std::size_t product = 1;
  for (auto h : holes) {
    std::size_t size = domains[h].size();
    if (size == 0) return true;
    if (product > limit / size) return false;
    product *= size;
  }
  std::vector<std::size_t> at(holes.size(), 0);
  std::vector<std::optional<Value>> assignment(query.holes().size());
  while (true) {
    for (std::size_t i = 0; i < holes.size(); ++i) assignment[holes[i]] = domains[holes[i]][at[i]];
    visit(at, assignment);
    std::size_t i = holes.size();
    while (i > 0 && ++at[i - 1] == domains[holes[i - 1]].size()) at[--i] = 0;
    if (i == 0) return true;
  }
}

}  // namespace

SolveResult Solver::solveWithZ3(GroundQuery& query, const GroundAnswer& residual) {
  ++stats_.z3Queries;
  SolveResult result;
  result.usedZ3 = true;
  const auto& holes = query.holes();
  if (residual.roots.size() != query.conjuncts().size()) {
    result.reason = "a hole of sort Int cannot be grounded";
    return result;
  }
  if (!z3_) z3_ = std::make_unique<Z3Session>(options_.timeoutMs);
  z3::context& ctx = z3_->context();
  z3::solver& solver = z3_->solver();
  Z3Session::Scope scope(*z3_);

  // Holes that propagation did not define, each an index into its narrowed domain.
  const auto& domains = residual.domains;
  std::vector<z3::expr> vars;
  for (std::size_t h = 0; h < holes.size(); ++h) {
    vars.push_back(ctx.int_const(fmt::format("h{}", h).c_str()));
    if (!residual.defs[h]) solver.add(vars.back() >= 0 && vars.back() < static_cast<int>(domains[h].size()));
  }
  z3::expr_vector assumptions(ctx);
  for (std::size_t c = 0; c < residual.roots.size(); ++c) {
    GId rootId = residual.roots[c];
    const GNode& root = query.node(rootId);
    z3::expr table = ctx.bool_val(false);
    if (root.kind == GKind::Const) {
      table = ctx.bool_val(root.value.isTrue());
    } else {
      z3::expr_vector rows(ctx);
      bool fits = forEachAssignment(query, domains, root.holes, options_.tableLimit,
                                    [&](const std::vector<std::size_t>& at, const std::vector<std::optional<Value>>& a) {
                                      auto v = query.eval(rootId, a);
                                      if (!v || !v->isTrue()) return;
                                      z3::expr row = ctx.bool_val(true);
                                      for (std::size_t i = 0; i < at.size(); ++i)
                                        row = row && vars[root.holes[i]] == static_cast<int>(at[i]);
                                      rows.push_back(row);
                                    });
      if (!fits) {
        result.reason = "a requirement is too large to ground over its holes";
        return result;
      }
      table = rows.empty() ? ctx.bool_val(false) : z3::mk_or(rows);
    }
    // Tracked: the literal names the conjunct, so the unsat core maps back to its label.
    z3::expr tracker = ctx.bool_const(fmt::format("conjunct_{}", c).c_str());
    solver.add(z3::implies(tracker, table));
    assumptions.push_back(tracker);
  }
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
      break;
  }
  return result;
}

}  // namespace tampc::smt
