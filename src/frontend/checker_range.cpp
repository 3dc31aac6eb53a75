// The checker's range quantifiers, `sum i: Int | lo <= i < hi . e` and `prod`, `count`, `min`,
// `max` (checker_internal.h; wp/range.h gives their meaning).
//
// Expects: the builder has taken the range apart into lo and hi. Guarantees: i is an `Int`
// (E0240 otherwise), lo and hi are `Int` and do not mention i (E0240: they are read outside its
// scope, so `i` there would be some other i), the body is `Int` (`Bool` for count) with i in
// scope, and the expression is `Int` (Error after an error in the body).
#include <functional>
#include <string>

#include "frontend/checker_internal.h"

namespace tampc::frontend::check_detail {

namespace {

// Where `e` names `name` as a variable or calls it: the first such span.
const Expr* mentions(const Expr& e, const std::string& name) {
  if (const auto* ref = std::get_if<NameRef>(&e.node); ref && ref->name == name) return &e;
  if (const auto* apply = std::get_if<Apply>(&e.node); apply && apply->callee == name) return &e;
  // An inner binder of the same name hides it.
  if (const auto* q = std::get_if<Quantified>(&e.node))
    for (const auto& b : q->binders)
      if (b.name == name) return nullptr;
  const Expr* found = nullptr;
  const auto* range = std::get_if<RangeQuantified>(&e.node);
  forEachChild(e, [&](const Expr& child) {
    if (found != nullptr) return;
    if (range && &child == range->body.get() && range->var.name == name) return;
    found = mentions(child, name);
  });
  return found;
}

}  // namespace

Sort Checker::sortOf(Expr&, RangeQuantified& range, const Expect&) {
  const char* word = rangeOpSpelling(range.op);
  Sort sort = resolveSort(range.var.sort, "the sort a quantifier ranges over");
  if (sort.base != BaseSort::Int && sort.base != BaseSort::Error)
    diags_.error(DiagKind::BadRange, range.var.sort.span, "`{}` ranges over `Int`, not `{}`", word, sortName(sort));
  for (Expr* bound : {range.lo.get(), range.hi.get()}) {
    if (const Expr* use = mentions(*bound, range.var.name)) {
      diags_.error(DiagKind::BadRange, use->span,
                   "the bounds of `{}` cannot mention `{}`, the variable it binds", word, range.var.name);
      bound->sort = kErrorSort;
      continue;
    }
    checkExpr(*bound, Expect{kIntSort, false, fmt::format("a bound of `{}`", word)});
  }
  std::size_t mark = locals_.size();
  locals_.push_back(Local{range.var.name, kIntSort, range.var.span});
  bool count = range.op == RangeOp::Count;
  Sort body = checkExpr(*range.body,
            Expect{count ? kBoolSort : kIntSort, false,
                   fmt::format("the body of `{}` (it reaches as far as it can: put the whole `{}` in parentheses "
                               "to end it sooner)",
                               word, word)});
  locals_.resize(mark);
  // A body of the wrong sort is one mistake: the sum then fits where it stands.
  return body.base == BaseSort::Error ? kErrorSort : kIntSort;
}

}  // namespace tampc::frontend::check_detail
