#pragma once
// The one place a search query is set up: a GroundQuery over a state with the outline's
// parameters bound, and the entity constants that nogoods mention (`#Slot3`) bound to their
// entities. Nogoods name entities by such constants because wp terms have no entity literals;
// the builder owns the table, so every query it makes sees every constant made so far, and no
// other part invents one.
//
// Expects: `view` and `bindings` outlive the builder. Guarantees: `constant` gives the same term
// for the same value, and `make` binds every constant `constant` has given out.
#include <map>
#include <string>
#include <vector>

#include "runtime/labels.h"
#include "smt/ground.h"
#include "wp/formula.h"

namespace tampc::runtime {

class QueryBuilder {
 public:
  QueryBuilder(const smt::WorldView& view, const std::map<std::string, smt::Value>& bindings)
      : view_(view), bindings_(bindings) {}

  const smt::WorldView& view() const { return view_; }
  const std::map<std::string, smt::Value>& bindings() const { return bindings_; }

  // Every query made draws on `budget` (smt/budget.h) when one is set; it must outlive them.
  smt::GroundQuery make(const smt::StateView& state) const;
  void setBudget(smt::Budget* budget) { budget_ = budget; }
  // Declares the holes of `own` and then of `reqs` that `q` does not have yet (`own` first, in
  // order, so a segment's holes are numbered as it introduces them). Holes whose domains a
  // caller narrows (open cells, slot preferences) are declared before the requirements are
  // asserted, so assertAll comes last.
  static void declareHoles(smt::GroundQuery& q, const std::vector<Requirement>& reqs,
                           const std::vector<wp::NameSort>& own = {});
  static void assertAll(smt::GroundQuery& q, const std::vector<Requirement>& reqs);

  // A value as a term: a literal for Bool, Int and none, an entity constant for an entity.
  wp::Term constant(smt::Value value, wp::Sort sort);
  // The constants given out so far, and those of another builder's table taken over (the
  // nogoods one search hands to the next mention them; planner.h, LearnedNogoods).
  const std::map<std::string, smt::Value>& constants() const { return entities_; }
  void adopt(const std::map<std::string, smt::Value>& constants) { entities_.insert(constants.begin(), constants.end()); }

 private:
  const smt::WorldView& view_;
  const std::map<std::string, smt::Value>& bindings_;
  std::map<std::string, smt::Value> entities_;
  smt::Budget* budget_ = nullptr;
  // The indexed quantifiers' value sets, kept from one query to the next: a search's queries are
  // on its state a segment apart, a few cells, where rebuilding walked every object (issue 14).
  mutable smt::IndexKeeper keeper_;
};

// Evaluates a closed requirement (such as `require final`) on a state.
bool holdsOn(const wp::Term& formula, const smt::WorldView& view, const smt::StateView& state,
             const std::map<std::string, smt::Value>& bindings);

}  // namespace tampc::runtime
