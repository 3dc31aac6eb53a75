#pragma once
// Deciding a grounded query without Z3, where grounding leaves little to decide (DESIGN.md §4:
// Z3 costs ~0.5 ms per query even when reused, so the planner must not call it for what
// propagation settles).
//
//   1. a conjunct that grounded to a constant decides itself;
//   2. a conjunct `?h == T` defines the hole (a Path hole is always `?p == route(..)`): ?h is
//      replaced by T everywhere and the conjunct becomes `T ∈ domain(?h)`;
//   3. a conjunct over one hole filters that hole's domain (unary facts: `free(?slot)`);
//   4. what is left is a finite existential, ∃h1..hn ∈ D1×..×Dn, decided by backtracking over
//      the remaining holes with every conjunct checked as soon as its holes are assigned.
// Step 4 stops after `effortLimit` assignments and answers `TooLarge`; the caller then asks Z3.
#include <cstddef>
#include <vector>

#include "smt/ground.h"

namespace tampc::smt {

struct GroundAnswer {
  enum class Status { Sat, Unsat, TooLarge };
  Status status = Status::TooLarge;
  std::vector<Value> model;         // Sat: a value per hole of the query
  std::vector<std::size_t> failed;  // Unsat: indices (into the subset) that propagation refuted
  // Unsat: indices (into the subset) of conjuncts that are unsatisfiable on their own: what the
  // decision used (definitions, domains narrowed, the conjunct refuted or those searched).
  std::vector<std::size_t> involved;
  // TooLarge: what propagation left, for Z3: one root per conjunct of the subset (after the
  // defined holes were replaced), the narrowed domains, and each defined hole's definition.
  std::vector<GId> roots;
  std::vector<std::vector<Value>> domains;
  std::vector<std::optional<GId>> defs;
};

// Decides the conjunction of `query.conjuncts()[i]` for i in `subset`.
GroundAnswer decideGround(GroundQuery& query, const std::vector<std::size_t>& subset, std::size_t effortLimit);

// Shrinks an unsatisfiable subset to a minimal one (no conjunct can be dropped), by deletion
// from the last conjunct to the first, so that the earliest requirements are kept.
// `refutedAlready` (conjunct indices) is a set known to be unsatisfiable, if any: a trial that
// holds it, or holds what refuted an earlier trial, is not decided again.
std::vector<std::size_t> minimizeCore(GroundQuery& query, std::vector<std::size_t> subset, std::size_t effortLimit,
                                      std::vector<std::size_t> refutedAlready = {});

}  // namespace tampc::smt
