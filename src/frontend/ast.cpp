#include "frontend/ast.h"

namespace tampc::frontend::ast {

bool Sort::isEntity() const {
  switch (base) {
    case BaseSort::Object: case BaseSort::Slot: case BaseSort::Base:
    case BaseSort::Region: case BaseSort::Area: case BaseSort::Path:
      return true;
    default:
      return false;
  }
}

namespace {
struct SortSpelling { BaseSort sort; const char* name; };
constexpr SortSpelling kSortNames[] = {
    {BaseSort::Object, "Object"}, {BaseSort::Slot, "Slot"}, {BaseSort::Base, "Base"},
    {BaseSort::Region, "Region"}, {BaseSort::Area, "Area"}, {BaseSort::Path, "Path"},
    {BaseSort::Int, "Int"},       {BaseSort::Bool, "Bool"},
};
}  // namespace

std::string sortName(Sort sort) {
  if (sort.base == BaseSort::None) return "none";
  if (sort.base == BaseSort::Error) return "<error>";
  for (const auto& entry : kSortNames)
    if (entry.sort == sort.base) return std::string(entry.name) + (sort.optional ? "?" : "");
  return "<error>";
}

std::optional<BaseSort> sortFromName(const std::string& name) {
  for (const auto& entry : kSortNames)
    if (name == entry.name) return entry.sort;
  return std::nullopt;
}

const char* opSpelling(UnaryOp op) { return op == UnaryOp::Not ? "!" : "-"; }

const char* opSpelling(BinaryOp op) {
  switch (op) {
    case BinaryOp::Mul: return "*";
    case BinaryOp::Add: return "+";
    case BinaryOp::Sub: return "-";
    case BinaryOp::Eq: return "==";
    case BinaryOp::Ne: return "!=";
    case BinaryOp::Lt: return "<";
    case BinaryOp::Le: return "<=";
    case BinaryOp::Gt: return ">";
    case BinaryOp::Ge: return ">=";
    case BinaryOp::And: return "&&";
    case BinaryOp::Or: return "||";
    case BinaryOp::Implies: return "==>";
    case BinaryOp::Iff: return "<==>";
    case BinaryOp::Div: return "div";
    case BinaryOp::Mod: return "mod";
  }
  return "?";
}

const char* quantifierSpelling(Quantifier q) { return q == Quantifier::Forall ? "forall" : "exists"; }

const char* rangeOpSpelling(RangeOp op) {
  switch (op) {
    case RangeOp::Sum: return "sum";
    case RangeOp::Prod: return "prod";
    case RangeOp::Count: return "count";
    case RangeOp::Min: return "min";
    case RangeOp::Max: return "max";
  }
  return "?";
}

const char* requireKindSpelling(RequireKind kind) {
  switch (kind) {
    case RequireKind::Final: return "final";
    case RequireKind::Always: return "always";
    case RequireKind::Path: return "path";
  }
  return "?";
}

void forEachChild(const Expr& e, const std::function<void(const Expr&)>& visit) {
  std::visit(
      [&](const auto& n) {
        using T = std::decay_t<decltype(n)>;
        if constexpr (std::is_same_v<T, Apply>) {
          for (const auto& a : n.args) visit(*a);
        } else if constexpr (std::is_same_v<T, Unary>) {
          visit(*n.operand);
        } else if constexpr (std::is_same_v<T, Binary>) {
          visit(*n.lhs);
          visit(*n.rhs);
        } else if constexpr (std::is_same_v<T, Quantified>) {
          visit(*n.body);
        } else if constexpr (std::is_same_v<T, RangeQuantified>) {
          visit(*n.lo);
          visit(*n.hi);
          visit(*n.body);
        }
      },
      e.node);
}

}  // namespace tampc::frontend::ast
