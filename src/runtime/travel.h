#pragma once
// The least travel of every plan, a lower bound on what the measured Int state variable
// (`traveled`) must grow by, and the two uses of it (docs/planner.md, "The least travel"):
//   - travelExceeds: when the bound already breaks a `require always` bound on the variable, no
//     plan exists, and no search is needed (it would try every order of the objects to see it);
//   - travelRequirements: each segment's choices must leave room for the travel still to come,
//     regressed through its effects, so the search prunes an order as soon as it is too long.
//
// Expects: the initial state; requirements as the search has them. Guarantees: the bound is
// sound (no plan travels less): each loop iteration costs at least its cheapest choice on any
// state in which it can start (states over-approximated cell by cell), measured under a subset
// of its requirements (dropping requirements only lowers the bound); where iterations each leave
// their element on a slot no other object holds and a loop's bases have too few slots for every
// element's cheapest, by the least-cost assignment of elements to bases (assignment.h), which
// is only asked for once it is proved that no two end on one slot. It gives up (nothing) on
// outlines it cannot measure: a `while`, a nested or cut loop, a loop whose body writes other
// elements' cells, another written Int, a growth that may be negative.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "runtime/context.h"
#include "runtime/plan_writer.h"

namespace tampc::runtime {

// The Int state variable a travel bound measures (`traveled`) and the `require always`
// conditions that bound it from above.
struct TravelBound {
  std::string symbol;
  std::vector<std::pair<wp::Term, frontend::Span>> bounds;
};

// The least travel of every plan from the initial state, and what it is made of: per loop, the
// least cost of each element's iteration when it is not the loop's first (it then starts where
// an iteration ends), and the least travel after the loop; the same after each straight
// segment (by position). So after any segment the travel still to come is bounded by what its
// state says is left.
struct LeastTravel {
  TravelBound bound;
  std::int64_t total = 0;
  struct Loop {
    std::vector<std::pair<smt::Value, std::int64_t>> later;
    std::int64_t after = 0;
    std::int64_t firstExtra = 0;  // the first iteration's least cost minus its element's later one
    // When each iteration takes a slot of its own and the bases have too few for every element
    // to take its cheapest (travel.cpp, matchedLeast): the bases with their slots, which world
    // function gives the classes (`base`), the assignment's least and its costs' range. Empty
    // when the sum of each element's least is as strong.
    std::vector<std::pair<smt::Value, std::size_t>> ends;
    std::string endsChain;
    std::int64_t endsLeast = 0;
    std::optional<std::int64_t> endsLow, endsHigh;
  };
  std::map<const ForeachNode*, Loop> loops;
  std::unordered_map<Position, std::int64_t, PositionHash> afterSegment;
  // What the total is made of, in program order, for the no-plan that names it: each loop's
  // least (its later costs and its first's extra) and each straight segment's least growth.
  struct Part {
    const ForeachNode* loop = nullptr;  // none: a straight segment
    std::int64_t least = 0;
  };
  std::vector<Part> parts;
};

std::optional<LeastTravel> measureLeastTravel(SearchContext& context, const State& initial);

// What the least travel is made of, for messages: "120 in the 20 iterations of `foreach ...`
// (line 20), each at least 6; ...", from `start`, the variable's initial value.
std::string travelTerms(const SearchContext& context, const LeastTravel& travel, std::int64_t start);

// "no plan" when the least travel breaks a bound on the measured variable, the message saying
// what the bound is made of (travelTerms).
// "no plan" when the least travel breaks a bound on the measured variable.
std::optional<NoPlan> travelExceeds(const SearchContext& context, const LeastTravel& travel, const State& initial);

// The requirements the least travel gives a segment: `traveled + (the least cost of each element
// still remaining) + (the least travel after the loop)` must keep each bound, regressed through
// the segment's effects. Every completion of a state that breaks one breaks `require always` at
// its end, so no plan is lost.
std::vector<Requirement> travelRequirements(SearchContext& context, const LeastTravel& travel, const Segment& segment);

}  // namespace tampc::runtime
