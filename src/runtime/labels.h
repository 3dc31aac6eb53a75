#pragma once
// Requirements and their labels: what the search asserts about one segment, and where each
// conjunct comes from, so that a conflict can be explained in the outline's own words.
//
// Expects: a segment's assert sites (block_facts.h) over the state at the segment's start.
// Guarantees: every requirement carries a label id into one `Labels` table that lives as long as
// the search; a label's `depth` is how many segments the run had done before the segment that
// asserted it (its place in program order: a later visit of an earlier position is not deeper),
// which `Labels::best` uses to name the requirement whose failure closed a conflict. The kind of
// a label comes from the assert's kind (gcl::AssertKind), never from its wording.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "frontend/source.h"
#include "wp/formula.h"

namespace tampc::runtime {

struct AssertSite;

// An immutable string that copies share: the twenty-odd labels of a segment name the same place,
// and a 1000-object run keeps some 30,000 labels, whose own copies were 6 MB.
class Text {
 public:
  Text() = default;
  Text(std::string s) : text_(s.empty() ? nullptr : std::make_shared<const std::string>(std::move(s))) {}  // NOLINT
  Text(const char* s) : Text(std::string(s)) {}                                                          // NOLINT
  const std::string& str() const {
    static const std::string none;
    return text_ ? *text_ : none;
  }
  operator const std::string&() const { return str(); }  // NOLINT: a Text reads as its string
  bool empty() const { return !text_; }
  friend bool operator==(const Text& a, const Text& b) { return a.text_ == b.text_ || a.str() == b.str(); }

 private:
  std::shared_ptr<const std::string> text_;
};
inline std::string operator+(const std::string& a, const Text& b) { return a + b.str(); }
inline std::string operator+(const char* a, const Text& b) { return a + b.str(); }

// The depth of a failure that comes at the end of every run it stands for (labels.h, `depth`).
inline constexpr std::size_t kAtTheEnd = std::size_t{1} << 40;

struct Label {
  enum class Kind { Requirement, Element, Final, Blocking };
  Kind kind = Kind::Requirement;
  frontend::Span span;    // where the requirement is written
  Text origin;     // "`requires` of `place`"
  Text where;      // "iteration 3 of `foreach ...` (line 13)"
  std::optional<std::uint64_t> iteration;
  // Set when `where` names an element still to come ("the iteration of `foreach ...` that takes
  // o3") rather than an iteration: the loop alone, "`foreach ...` (line 13)". Such a claim holds
  // on the state of the branch that found it, so it is named only when every branch agrees.
  Text loop;
  // A requirement of an earlier segment that every conflict of that segment's state needed, and
  // that left only choices leading here: maybe the one to drop, which the planner decides by
  // planning without it (planner.cpp), since the choices it excluded were never tried.
  std::optional<std::size_t> restriction;
  std::size_t sequence = 0;  // the segment (in the order of the search's visits) it was first asserted in
  std::size_t depth = 0;     // segments the run had done before that segment
  // Written in the outline as a restriction of a choice (a `where` clause, `require always`,
  // `require path`), not an action's `requires`: among the requirements of one segment that
  // conflict together, this is the one a user can drop, so it is named first.
  bool outlineRule = false;
  // A blocking clause: the requirement the blocked choice led into (a failed later segment's
  // blame), named in its place; none when not known.
  std::optional<std::size_t> cause;
};

struct Requirement {
  wp::Term term;  // over the state at the start of its segment; holes existential
  std::size_t label = 0;
};

class Labels {
 public:
  // A new label of the current segment.
  std::size_t add(Label label);
  // The same at a given depth (a label that stands for a deeper segment's conflict).
  std::size_t add(Label label, std::size_t depth);
  // A copy of `id` (a learned requirement keeps the label of the conflict it came from).
  std::size_t copy(std::size_t id);
  const Label& operator[](std::size_t id) const { return labels_[id]; }
  // The next segment in execution order begins; it has `depth` segments of its run before it.
  void nextSegment(std::size_t depth) {
    ++sequence_;
    depth_ = depth;
  }
  // Labels added from now on (by conflict analysis) are of a segment at `depth`.
  void atDepth(std::size_t depth) { depth_ = depth; }

  // A written requirement (not the loop's element, not a blocking clause) of the deepest segment
  // in program order (a learned requirement keeps the depth of the conflict it came from, so the
  // blame stays with the later iteration that cannot be done); within it an outline rule before
  // an action's `requires`, then the latest asserted (the route after the slot, the bound after
  // the route).
  std::optional<std::size_t> best(const std::vector<std::size_t>& core) const;
  // Whether every requirement the core stands for (a blocked choice for the conflict it led
  // into) is named in the same place as `id`: an element's iteration found stuck in one branch is
  // where every run fails only if the other branches failed there too.
  bool agreeOn(const std::vector<std::size_t>& core, std::size_t id) const;

  // The requirements of a segment's assert sites: each top-level conjunct its own requirement
  // (so propagation sees each part and cores name only the parts that conflict), labelled with
  // the segment's `where` and `iteration`.
  std::vector<Requirement> requirementsOf(const std::vector<AssertSite>& sites, const std::string& where,
                                          std::optional<std::uint64_t> iteration);
  // The same requirements again (the same sites, as AssertCache::of gives them for the same
  // block), with the labels `requirementsOf` gave them, from `first` on: a search keeps a
  // segment's requirements only while it may query the segment, and rebuilds them when it
  // backtracks to it.
  std::vector<Requirement> requirementsAgain(const std::vector<AssertSite>& sites, std::size_t first) const;

 private:
  std::size_t resolve(std::size_t id) const;

  std::deque<Label> labels_;  // not a vector: tens of thousands, never moved when more come
  std::size_t sequence_ = 0;
  std::size_t depth_ = 0;
};

}  // namespace tampc::runtime
