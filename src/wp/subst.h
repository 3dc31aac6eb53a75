#pragma once
// Simultaneous, capture-avoiding substitution: the one operation behind every assignment rule.
//
// A Substitution maps variables and holes (by name) to terms, and state symbols to updates. It is
// applied in one pass, so `x, y := y, x` swaps (each replacement is taken in the state before the
// assignment, none is substituted again). Under a quantifier (or a range quantifier's Lambda,
// wp/range.h), a binder that shadows a mapped name hides it, and a binder that would capture a
// free variable of some replacement is renamed.
#include <string>
#include <unordered_map>
#include <vector>

#include "wp/formula.h"

namespace tampc::wp {

// `f(args) := value` (binders empty), or the guarded parallel update
// `forall binders. guard ==> f(args) := value`, where args are exactly the binders' variables.
// A state variable is the arity-0 case. Every occurrence f(t) in a formula becomes
// ite(t = args, value, f(t)) resp. ite(guard[binders := t], value[binders := t], f(t)).
struct StateUpdate {
  std::string symbol;
  std::vector<Binder> binders;
  std::vector<Term> args;
  Term guard;  // null for a point update
  Term value;
};

class Substitution {
 public:
  void bindVar(const std::string& name, Term value);
  void bindHole(const std::string& name, Term value);
  void update(StateUpdate u);
  bool empty() const { return vars_.empty() && holes_.empty() && updates_.empty(); }

  Term apply(const Term& t) const;

 private:
  Term apply(const Term& t, const std::unordered_map<std::string, Term>& vars) const;
  Term applyUpdates(const Term& application, std::vector<Term> newArgs) const;
  void noteInserted(std::vector<std::string> names);  // into insertedFree_

  std::unordered_map<std::string, Term> vars_;
  std::unordered_map<std::string, Term> holes_;
  std::vector<StateUpdate> updates_;
  // The variables free in anything this substitution inserts (a superset, when a binding is
  // replaced): only a binder among them can capture, so only such a binder needs renaming.
  std::vector<std::string> insertedFree_;
};

// t[name := value] for one variable.
Term substituteVar(const Term& t, const std::string& name, const Term& value);

// A name based on `base` that is none of `taken` (base itself when free): x, x1, x2, ...
std::string freshName(const std::string& base, const std::vector<std::string>& taken);

}  // namespace tampc::wp
