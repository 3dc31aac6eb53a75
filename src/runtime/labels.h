#pragma once
// Requirements and their labels: what the search asserts about one segment, and where each
// conjunct comes from, so that a conflict can be explained in the outline's own words.
//
// Expects: a segment's assert sites (block_facts.h) over the state at the segment's start.
// Guarantees: every requirement carries a label id into one `Labels` table that lives as long as
// the search; a label's `sequence` is the segment (in execution order) that first asserted it,
// which `Labels::best` uses to name the requirement whose failure closed a conflict. The kind of
// a label comes from the assert's kind (gcl::AssertKind), never from its wording.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "frontend/source.h"
#include "wp/formula.h"

namespace tampc::runtime {

struct AssertSite;

struct Label {
  enum class Kind { Requirement, Element, Final, Blocking };
  Kind kind = Kind::Requirement;
  frontend::Span span;    // where the requirement is written
  std::string origin;     // "`requires` of `place`"
  std::string where;      // "iteration 3 of `foreach ...` (line 13)"
  std::optional<std::uint64_t> iteration;
  std::size_t sequence = 0;  // the segment (in execution order) it was first asserted in
};

struct Requirement {
  wp::Term term;  // over the state at the start of its segment; holes existential
  std::size_t label = 0;
};

class Labels {
 public:
  // A new label of the current segment.
  std::size_t add(Label label);
  // A copy of `id` (a learned requirement keeps the label of the conflict it came from).
  std::size_t copy(std::size_t id);
  const Label& operator[](std::size_t id) const { return labels_[id]; }
  // The next segment in execution order begins.
  void nextSegment() { ++sequence_; }

  // A written requirement (not the loop's element, not a blocking clause) of the latest segment,
  // and of those the latest in it: the one whose failure closed the conflict (the route after the
  // slot, the bound after the route).
  std::optional<std::size_t> best(const std::vector<std::size_t>& core) const;

  // The requirements of a segment's assert sites: each top-level conjunct its own requirement
  // (so propagation sees each part and cores name only the parts that conflict), labelled with
  // the segment's `where` and `iteration`.
  std::vector<Requirement> requirementsOf(const std::vector<AssertSite>& sites, const std::string& where,
                                          std::optional<std::uint64_t> iteration);

 private:
  std::vector<Label> labels_;
  std::size_t sequence_ = 0;
};

}  // namespace tampc::runtime
