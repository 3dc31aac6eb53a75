#pragma once
// The outline-aware checker's concrete state and its evaluator of the checked AST (part of the
// checker, replay.h). It reads expressions as the frontend left them (names resolved, sorts
// set), never their wp lowering, so a lowering bug cannot hide a wrong plan; the meaning of each
// operator is check_value.h's, shared with the goal evaluator (goal.h).
//
// The state has one table per `state` declaration of the unit, started by the rules of
// initial_values.h (the planner's own), and any argument sorts (a sparse table: a cell never
// written holds the declaration's zero). A read or write whose arguments are not values of the
// declared sorts (`loc(holding)` with an empty hand) reads undefined and writes nothing, as in
// the planner's state.
//
// Predicates and functions with a body are evaluated by value (the language is pure, so this is
// the macro expansion's meaning). What the checker cannot evaluate exactly — a `function` without
// a body, a quantifier over Int — is found by `unjudgeable` before an expression is evaluated,
// and the caller reports it instead of guessing.
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "frontend/ast.h"
#include "runtime/check_value.h"
#include "runtime/stdlib_symbols.h"
#include "world/world.h"

namespace tampc::runtime {

class ReplayState {
 public:
  // The scene's initial state for every `state` declaration of `unit`; `noValue` receives the
  // declarations without an initial value (E0510 in the planner), which then read undefined.
  ReplayState(const frontend::ast::Unit& unit, const WorldFunctions& world, const world::Scene& scene,
              std::vector<const frontend::ast::Decl*>& noValue);

  CheckValue read(const frontend::ast::Decl* decl, const std::vector<CheckValue>& args) const;
  void write(const frontend::ast::Decl* decl, const std::vector<CheckValue>& args, const CheckValue& value);
  // The declaration of the stdlib's physical symbol, if the unit declares it (by signature).
  const frontend::ast::Decl* physical(Physical which) const;

 private:
  struct CellHash {
    std::size_t operator()(const std::vector<CheckValue>& args) const {
      std::size_t h = args.size();
      for (const auto& a : args)
        h = h * 1000003u ^ (static_cast<std::size_t>(a.v) * 31u + static_cast<std::size_t>(a.tag) * 7u +
                            static_cast<std::size_t>(a.sort));
      return h;
    }
  };
  // A table over entity sorts whose indexes span at most kDenseCells cells is an array (`loc`
  // is read at every object by each `free` the replay evaluates); the others hash their cells.
  static constexpr std::size_t kDenseCells = std::size_t{1} << 20;
  struct Table {
    std::vector<frontend::ast::Sort> args;
    CheckValue zero;
    std::vector<std::size_t> dims;   // dense: each argument's index range
    std::vector<CheckValue> dense;   // by mixed-radix index, when `dims` is set
    std::unordered_map<std::vector<CheckValue>, CheckValue, CellHash> cells;
  };
  bool fits(const Table& table, const std::vector<CheckValue>& args) const;
  // The position of `args` (which fit) in a dense table's cells.
  static std::size_t denseIndex(const Table& table, const std::vector<CheckValue>& args);
  void makeDense(Table& table) const;

  const WorldFunctions& world_;
  std::map<const frontend::ast::Decl*, Table> tables_;
  std::map<Physical, const frontend::ast::Decl*> physical_;
};

// The values of the names an expression may use besides state: locals (parameters, bound
// variables) and holes (an action's out-parameters, the hole of a `require path`).
struct Bindings {
  std::vector<std::pair<std::string_view, CheckValue>> locals;  // innermost last
  std::vector<std::pair<std::string_view, CheckValue>> holes;
};

// Why `expr` cannot be evaluated exactly, one sentence part per problem (empty: it can), looking
// through the bodies of the predicates and functions it uses.
std::vector<std::string> unjudgeable(const frontend::ast::Expr& expr);

class ExprEvaluator {
 public:
  explicit ExprEvaluator(const WorldFunctions& world) : world_(world) {}

  // `expr` must have passed `unjudgeable`.
  CheckValue evaluate(const frontend::ast::Expr& expr, const ReplayState& state, Bindings& env) const;

  const WorldFunctions& world() const { return world_; }
  // The state `initial(f)` reads; it must outlive the evaluator's use.
  void setInitial(const ReplayState* initial) { initial_ = initial; }

 private:
  CheckValue call(const frontend::ast::Decl* decl, const std::vector<CheckValue>& args, const ReplayState& state) const;
  CheckValue binary(const frontend::ast::Binary& b, const ReplayState& state, Bindings& env) const;

  const WorldFunctions& world_;
  const ReplayState* initial_ = nullptr;
};

}  // namespace tampc::runtime
