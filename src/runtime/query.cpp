#include "runtime/query.h"

#include <fmt/format.h>

#include <stdexcept>

#include "frontend/ast.h"

namespace tampc::runtime {

using smt::GroundQuery;
using smt::Value;

GroundQuery QueryBuilder::make(const smt::StateView& state) const {
  GroundQuery q(view_, state);
  q.setBudget(budget_);
  q.setIndexKeeper(&keeper_);
  for (const auto& [name, value] : bindings_) q.bindVar(name, value);
  for (const auto& [name, value] : entities_) q.bindVar(name, value);
  return q;
}

void QueryBuilder::assertAll(GroundQuery& q, const std::vector<Requirement>& reqs) {
  for (const auto& r : reqs) q.addConjunct(r.term, r.label);
}

void QueryBuilder::declareHoles(GroundQuery& q, const std::vector<Requirement>& reqs,
                                const std::vector<wp::NameSort>& own) {
  for (const auto& h : own)
    if (!q.findHole(h.name)) q.addHole(h.name, h.sort);
  for (const auto& r : reqs)
    for (const auto& h : wp::holes(r.term))
      if (!q.findHole(h.name)) q.addHole(h.name, h.sort);
}

wp::Term QueryBuilder::constant(Value value, wp::Sort sort) {
  switch (value.tag) {
    case Value::Tag::Bool: return wp::boolConst(value.isTrue());
    case Value::Tag::Int: return wp::intConst(value.v);
    case Value::Tag::None: return wp::noneConst(wp::Sort{sort.base, true});
    case Value::Tag::Entity: {
      std::string name = fmt::format("#{}{}", frontend::ast::sortName(wp::Sort{value.sort, false}), value.index());
      entities_.emplace(name, value);
      return wp::var(name, wp::Sort{value.sort, false});
    }
    case Value::Tag::Undefined: break;
  }
  throw std::logic_error("a state cell without a value");
}

bool holdsOn(const wp::Term& formula, const smt::WorldView& view, const smt::StateView& state,
             const std::map<std::string, Value>& bindings) {
  return QueryBuilder(view, bindings).make(state).evaluate(formula).isTrue();
}

}  // namespace tampc::runtime
