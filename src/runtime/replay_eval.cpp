#include "runtime/replay_eval.h"

#include <fmt/format.h>

#include <algorithm>
#include <set>

#include "runtime/initial_values.h"

namespace tampc::runtime {

namespace ast = frontend::ast;
using ast::BaseSort;

ReplayState::ReplayState(const ast::Unit& unit, const WorldFunctions& world, const world::Scene& scene,
                         std::vector<const ast::Decl*>& noValue)
    : world_(world) {
  for (const auto& module : unit.modules) {
    for (const auto& decl : module.decls) {
      const auto* s = std::get_if<ast::StateDecl>(&decl->node);
      if (s == nullptr) continue;
      Table table;
      for (const auto& a : s->argSorts) table.args.push_back(a.sort);
      ast::Sort result = s->result.sort;
      table.zero = initialZero<CheckValue>(result).value_or(CheckValue::undefined());
      makeDense(table);
      bool valued = initialCells<CheckValue>(decl->name, table.args, result, scene,
                                             [&](const std::vector<CheckValue>& args, CheckValue v) {
                                               if (table.dims.empty()) table.cells[args] = v;
                                               else if (fits(table, args)) table.dense[denseIndex(table, args)] = v;
                                             });
      if (!valued) noValue.push_back(decl.get());
      if (auto p = physicalSymbol(decl->name, table.args, result)) physical_[*p] = decl.get();
      tables_[decl.get()] = std::move(table);
    }
  }
}

bool ReplayState::fits(const Table& table, const std::vector<CheckValue>& args) const {
  if (args.size() != table.args.size()) return false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    BaseSort sort = table.args[i].base;
    const CheckValue& a = args[i];
    if (sort == BaseSort::Int) {
      if (a.tag != CheckValue::Tag::Int) return false;
      continue;
    }
    if (sort == BaseSort::Bool) {
      if (a.tag != CheckValue::Tag::Bool) return false;
      continue;
    }
    if (a.tag != CheckValue::Tag::Entity || a.sort != sort) return false;
    // Every sort's domain but Path's (the reachable pairs only) lists its entities by index.
    const auto& domain = world_.domain(sort);
    bool listed = a.index() < domain.size() && domain[a.index()] == a;
    if (!listed && !std::binary_search(domain.begin(), domain.end(), a)) return false;
  }
  return true;
}

void ReplayState::makeDense(Table& table) const {
  std::size_t cells = 1;
  std::vector<std::size_t> dims;
  for (const auto& sort : table.args) {
    if (sort.base == BaseSort::Int || sort.base == BaseSort::Bool) return;
    const auto& domain = world_.domain(sort.base);
    dims.push_back(domain.empty() ? 0 : domain.back().index() + std::size_t{1});  // sorted by index
    cells *= std::max<std::size_t>(dims.back(), 1);
    if (cells > kDenseCells) return;
  }
  if (dims.empty()) dims.push_back(1);  // a constant: one cell
  table.dims = std::move(dims);
  table.dense.assign(cells, table.zero);
}

std::size_t ReplayState::denseIndex(const Table& table, const std::vector<CheckValue>& args) {
  std::size_t index = 0;
  for (std::size_t i = 0; i < args.size(); ++i) index = index * table.dims[i] + args[i].index();
  return index;
}

CheckValue ReplayState::read(const ast::Decl* decl, const std::vector<CheckValue>& args) const {
  auto table = tables_.find(decl);
  if (table == tables_.end() || !fits(table->second, args)) return CheckValue::undefined();
  if (!table->second.dims.empty()) return table->second.dense[denseIndex(table->second, args)];
  auto cell = table->second.cells.find(args);
  return cell == table->second.cells.end() ? table->second.zero : cell->second;
}

void ReplayState::write(const ast::Decl* decl, const std::vector<CheckValue>& args, const CheckValue& value) {
  auto table = tables_.find(decl);
  if (table == tables_.end() || !fits(table->second, args)) return;
  if (!table->second.dims.empty()) table->second.dense[denseIndex(table->second, args)] = value;
  else table->second.cells[args] = value;
}

const ast::Decl* ReplayState::physical(Physical which) const {
  auto it = physical_.find(which);
  return it == physical_.end() ? nullptr : it->second;
}

// ---------------------------------------------------------------------------------------------

std::vector<std::string> unjudgeable(const ast::Expr& expr) {
  std::vector<std::string> problems;
  std::set<const ast::Decl*> seen;  // bodies already looked through
  auto note = [&](std::string problem) {
    if (std::find(problems.begin(), problems.end(), problem) == problems.end()) problems.push_back(std::move(problem));
  };
  auto visit = [&](auto& self, const ast::Expr& e) -> void {
    auto callee = [&](const ast::Decl* decl) {
      if (decl == nullptr || !seen.insert(decl).second) return;
      if (const auto* p = std::get_if<ast::PredicateDecl>(&decl->node)) {
        if (p->body) self(self, *p->body);
      } else if (const auto* f = std::get_if<ast::FunctionDecl>(&decl->node)) {
        if (f->body) self(self, *f->body);
        else note(fmt::format("it calls `{}`, a function without a body", decl->name));
      }
    };
    std::visit(
        [&](const auto& n) {
          using T = std::decay_t<decltype(n)>;
          if constexpr (std::is_same_v<T, ast::Apply>) {
            ast::forEachChild(e, [&](const ast::Expr& child) { self(self, child); });  // the arguments first
            if (n.ref == ast::RefKind::Predicate || n.ref == ast::RefKind::Function) callee(n.decl);
            return;
          } else if constexpr (std::is_same_v<T, ast::NameRef>) {
            if (n.ref == ast::RefKind::Predicate || n.ref == ast::RefKind::Function) callee(n.decl);
          } else if constexpr (std::is_same_v<T, ast::Quantified>) {
            for (const auto& b : n.binders)
              if (b.sort.sort.base == BaseSort::Int)
                note(fmt::format("its quantifier over `{}: Int` has no finite range", b.name));
          } else if constexpr (std::is_same_v<T, ast::RangeQuantified>) {
            note(fmt::format("its `{}` over `{}: Int` has no finite range", ast::rangeOpSpelling(n.op), n.var.name));
          } else if constexpr (std::is_same_v<T, ast::ErrorExpr>) {
            note("it did not pass the frontend's checks");
          }
        },
        e.node);
    if (!std::holds_alternative<ast::Apply>(e.node)) ast::forEachChild(e, [&](const ast::Expr& child) { self(self, child); });
  };
  visit(visit, expr);
  return problems;
}

namespace {

const CheckValue* lookup(const std::vector<std::pair<std::string_view, CheckValue>>& names, std::string_view name) {
  for (auto it = names.rbegin(); it != names.rend(); ++it)
    if (it->first == name) return &it->second;
  return nullptr;
}

}  // namespace

CheckValue ExprEvaluator::call(const ast::Decl* decl, const std::vector<CheckValue>& args,
                               const ReplayState& state) const {
  if (decl == nullptr) return CheckValue::undefined();
  // A body sees its parameters and nothing of the caller.
  auto body = [&](const std::vector<ast::Param>& params, const ast::Expr& e) {
    Bindings inner;
    for (std::size_t i = 0; i < params.size() && i < args.size(); ++i) inner.locals.emplace_back(params[i].name, args[i]);
    return evaluate(e, state, inner);
  };
  if (const auto* p = std::get_if<ast::PredicateDecl>(&decl->node); p && p->body) return body(p->params, *p->body);
  if (const auto* f = std::get_if<ast::FunctionDecl>(&decl->node); f && f->body) return body(f->params, *f->body);
  return CheckValue::undefined();  // a function without a body: rejected by `unjudgeable`
}

CheckValue ExprEvaluator::binary(const ast::Binary& b, const ReplayState& state, Bindings& env) const {
  auto lhs = [&] { return evaluate(*b.lhs, state, env); };
  auto rhs = [&] { return evaluate(*b.rhs, state, env); };
  auto part = [&](std::size_t i) { return i == 0 ? lhs() : rhs(); };
  switch (b.op) {
    case ast::BinaryOp::And: return conjunction(2, part);
    case ast::BinaryOp::Or: return disjunction(2, part);
    case ast::BinaryOp::Implies: return implication(lhs(), rhs);
    default: break;
  }
  CheckValue l = lhs(), r = rhs();
  switch (b.op) {
    case ast::BinaryOp::Mul: return arithmetic(Arithmetic::Mul, l, r);
    case ast::BinaryOp::Add: return arithmetic(Arithmetic::Add, l, r);
    case ast::BinaryOp::Sub: return arithmetic(Arithmetic::Sub, l, r);
    case ast::BinaryOp::Div: return arithmetic(Arithmetic::Div, l, r);
    case ast::BinaryOp::Mod: return arithmetic(Arithmetic::Mod, l, r);
    case ast::BinaryOp::Eq:
    case ast::BinaryOp::Iff: return compare(Comparison::Eq, l, r);
    case ast::BinaryOp::Ne: return compare(Comparison::Ne, l, r);
    case ast::BinaryOp::Lt: return compare(Comparison::Lt, l, r);
    case ast::BinaryOp::Le: return compare(Comparison::Le, l, r);
    case ast::BinaryOp::Gt: return compare(Comparison::Lt, r, l);  // `a > b` is `b < a`
    case ast::BinaryOp::Ge: return compare(Comparison::Le, r, l);
    case ast::BinaryOp::And:
    case ast::BinaryOp::Or:
    case ast::BinaryOp::Implies: break;
  }
  return CheckValue::undefined();
}

CheckValue ExprEvaluator::evaluate(const ast::Expr& expr, const ReplayState& state, Bindings& env) const {
  // `initial(f)` reads f in the scene's state; its arguments are evaluated where it stands.
  auto of = [&](bool initial, const ReplayState& current) -> const ReplayState& {
    return initial && initial_ ? *initial_ : current;
  };
  return std::visit(
      [&](const auto& n) -> CheckValue {
        using T = std::decay_t<decltype(n)>;
        if constexpr (std::is_same_v<T, ast::IntLiteral>) {
          return CheckValue::integer(n.value);
        } else if constexpr (std::is_same_v<T, ast::BoolLiteral>) {
          return CheckValue::boolean(n.value);
        } else if constexpr (std::is_same_v<T, ast::NoneLiteral>) {
          return CheckValue::none();
        } else if constexpr (std::is_same_v<T, ast::HoleRef>) {
          const CheckValue* v = lookup(env.holes, n.name);
          return v ? *v : CheckValue::undefined();
        } else if constexpr (std::is_same_v<T, ast::NameRef>) {
          switch (n.ref) {
            case ast::RefKind::Local: {
              const CheckValue* v = lookup(env.locals, n.name);
              return v ? *v : CheckValue::undefined();
            }
            case ast::RefKind::Hole: {
              const CheckValue* v = lookup(env.holes, n.name);
              return v ? *v : CheckValue::undefined();
            }
            case ast::RefKind::State: return boolAtom(expr.sort.base == BaseSort::Bool, of(n.initial, state).read(n.decl, {}));
            case ast::RefKind::Predicate:
            case ast::RefKind::Function: return call(n.decl, {}, state);
            case ast::RefKind::Builtin: return world_.apply(n.builtin, {});
            case ast::RefKind::Procedure:  // teaching programs only; the checker refuses it elsewhere
            case ast::RefKind::Unresolved: break;
          }
          return CheckValue::undefined();
        } else if constexpr (std::is_same_v<T, ast::Apply>) {
          // `ite(c, a, b)` is a Builtin reference without a world function (checker_expr.cpp).
          if (n.ref == ast::RefKind::Builtin && n.builtin < 0 && n.args.size() == 3)
            return evaluate(*n.args[evaluate(*n.args[0], state, env).isTrue() ? 1 : 2], state, env);
          std::vector<CheckValue> args;
          args.reserve(n.args.size());
          for (const auto& a : n.args) args.push_back(evaluate(*a, state, env));
          bool isBool = expr.sort.base == BaseSort::Bool;
          switch (n.ref) {
            case ast::RefKind::State: return boolAtom(isBool, of(n.initial, state).read(n.decl, args));
            case ast::RefKind::Predicate:
            case ast::RefKind::Function: return boolAtom(isBool, call(n.decl, args, state));
            case ast::RefKind::Builtin: return boolAtom(isBool, world_.apply(n.builtin, args));
            default: return CheckValue::undefined();
          }
        } else if constexpr (std::is_same_v<T, ast::Unary>) {
          CheckValue v = evaluate(*n.operand, state, env);
          return n.op == ast::UnaryOp::Not ? logicalNot(v) : negate(v);
        } else if constexpr (std::is_same_v<T, ast::Binary>) {
          return binary(n, state, env);
        } else if constexpr (std::is_same_v<T, ast::Quantified>) {
          std::vector<BaseSort> sorts;
          for (const auto& b : n.binders) {
            if (b.sort.sort.base == BaseSort::Int) return CheckValue::undefined();  // rejected by `unjudgeable`
            sorts.push_back(b.sort.sort.base);
          }
          std::size_t mark = env.locals.size();
          for (const auto& b : n.binders) env.locals.emplace_back(b.name, CheckValue::undefined());
          CheckValue result = quantify(
              n.quantifier == ast::Quantifier::Forall, sorts, world_,
              [&](std::size_t i, const CheckValue& v) { env.locals[mark + i].second = v; },
              [&] { return evaluate(*n.body, state, env); });
          env.locals.resize(mark);
          return result;
        } else if constexpr (std::is_same_v<T, ast::RangeQuantified>) {
          return CheckValue::undefined();  // rejected by `unjudgeable`
        } else {
          static_assert(std::is_same_v<T, ast::ErrorExpr>);
          return CheckValue::undefined();  // rejected by `unjudgeable`
        }
      },
      expr.node);
}

}  // namespace tampc::runtime
