#pragma once
// The passive form of wp for checking: a formula whose size is linear in the program, where the
// expanded wp (wp.h) of `k` sequential `if`s repeats the postcondition 2^k times and a sequence
// of `n` assignments `x := x*y + 1` is n levels deep.
//
// Method (the idea of Boogie's passification and of Flanagan and Saxe's "Avoiding exponential
// explosion", POPL 2001, written from the published rules): the block is read forwards, and each
// assignment `x := E` names the new state: a fresh variable x_k with the definition x_k == E
// (E read in the current names), after which `x` means x_k. Where the branches of an `if`
// assign differently, a fresh x_k is joined by x_k == (the branch's name) under each branch. A
// passive statement S has two formulas: N(S), "no assertion in S fails", and W(S), "S can end
// normally"; then wp(S, R) = N(S) ∧ (W(S) ⇒ R) with R read in the final names, and
//   N(S1; S2) = N1 ∧ (W1 ⇒ N2)          W(S1; S2) = W1 ∧ W2
//   N(if Bj -> Sj fi) = BB ∧ ∧j (Bj ⇒ Nj)  W(if) = ∨j (Bj ∧ Wj ∧ join_j)
//   N(assert C) = C, W = true;  N(abort) = W(abort) = false;  assignments: N = W = true.
// R occurs once. Definitions are not under any guard: each fresh name is defined exactly once
// in terms of earlier names, so ∀x_k. (x_k == E ⇒ F) is F[x_k := E] wherever F sits, and they
// are all gathered into one antecedent: passiveWp = Defs ⇒ N ∧ (W ⇒ R').
//
// Guarantee: with the fresh names (free in the result) read as universally quantified, the
// result is equivalent to the expanded wp. That is exactly what a validity check decides (it
// reads every free variable universally), and it survives being put in a positive position
// (a consequent, a conjunct) of another formula whose other parts do not mention the fresh
// names: which is where wp's rules and the loop obligations put postconditions.
//
// Expects: a block without loops and without function or `forall` updates (the arity-0 state
// variables are passive like program variables); anything else throws PassiveUnsupported and the
// caller keeps the expanded form. Holes are left alone (programs have none).
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "wp/gcl.h"

namespace tampc::wp {

class PassiveUnsupported : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Fresh names x_1, x_2, ... that none of the names given (every name of the program) takes.
class PassiveNames {
 public:
  explicit PassiveNames(std::vector<std::string> taken);
  void take(const gcl::Block& block);  // adds every name the block's terms mention
  void take(const Term& t);
  Term fresh(const std::string& base, Sort sort);

 private:
  std::unordered_set<std::string> taken_;
  std::unordered_map<std::string, std::size_t> next_;
};

Term passiveWp(const gcl::Block& block, const Term& post, PassiveNames& names);

}  // namespace tampc::wp
