#pragma once
// Deletion-based minimisation: shrinks a list for which a property holds (an unsatisfiable set of
// conjuncts, a refuted set of requirements) to one from which no single item can be dropped.
//
//   minimizeByDeletion(items, stillHolds)
//
// Tries to drop each item once, from the last to the first, and keeps it dropped when
// `stillHolds(trial)` is true for `trial` = the current items without it. The items kept stay
// in their original order.
//
// Expects: the property holds for `items` on entry (it is not checked again); `stillHolds` takes
// a `const std::vector<T>&` and returns bool; it may be expensive (a solver call), so it is
// called exactly items.size() times, once per item.
// Guarantees: the result is a subsequence of the input for which the property holds (it held on
// entry, and every accepted deletion kept it). When the property is monotone (it holds for every
// superset of a list it holds for), the result is minimal: no proper subset of it has the
// property. Since the last items are tried first, the earliest items survive where there is a
// choice: a core keeps the first requirements the planner stated. The order of the calls is part
// of the contract: callers' results (unsat cores, and through them the goldens) depend on it.
#include <cstddef>
#include <utility>
#include <vector>

namespace tampc::smt {

template <typename T, typename StillHolds>
void minimizeByDeletion(std::vector<T>& items, StillHolds&& stillHolds) {
  for (std::size_t k = items.size(); k-- > 0;) {
    std::vector<T> trial;
    trial.reserve(items.size() - 1);
    trial.insert(trial.end(), items.begin(), items.begin() + static_cast<std::ptrdiff_t>(k));
    trial.insert(trial.end(), items.begin() + static_cast<std::ptrdiff_t>(k) + 1, items.end());
    if (stillHolds(static_cast<const std::vector<T>&>(trial))) items = std::move(trial);
  }
}

}  // namespace tampc::smt
