#pragma once
// The global strategy's formula (global.h) in frames: the state between the segments of the
// unrolled outline as solver constants, one frame per segment start, so the formula grows
// linearly with the segments.
//
// Frame 0 is the initial state. Frame k+1 has a fresh hole for every cell of every symbol that
// segment k may write (`loc(o2)` of every object when the segment writes `loc(?o#3)`), and a
// *transition* conjunct holds it to its value after the segment: wp(effects of segment k,
// `loc(o2) == ?#f4.loc.2`), grounded in frame k. A cell that segment k does not write is frame
// k's (the same hole, or the initial value when no segment before wrote it). Each segment's
// requirements are grounded in the frame of its start. Regressing every requirement through
// every earlier segment instead (the encoding this replaced) copied each effect into every later
// requirement, and Z3 drowned in the copies: no 10-object pair of the thesis finished in 60 s.
//
// How: one GroundQuery, whose state view numbers the symbols of frame k apart (k * symbols + id,
// every id reading the initial state), with the cells written before frame k opened there as
// the holes of their latest frame (GroundQuery::openCell). The frame holes are `keep` holes
// (ground.h), never eliminated by their defining transition, and those of Int cells (`traveled`)
// are Z3 integers.
//
// Expects: the segments of the whole unrolled outline in program order (the cursor's), each
// with its requirements over the state at its start, holes renamed apart. Guarantees: the query
// is satisfiable exactly when some choice of the segments' holes satisfies every requirement
// on the states the segments' effects reach, and its model's values of those holes are such a
// choice; transitions carry labels of kind Element, which no no-plan message names.
#include <memory>
#include <vector>

#include "runtime/cursor.h"
#include "runtime/labels.h"
#include "runtime/query.h"
#include "runtime/state.h"
#include "smt/ground.h"

namespace tampc::runtime {

// The view of one frame: symbol ids numbered apart per frame, every one reading the initial
// state (the cells a frame does not open are the initial ones).
class FrameView : public smt::StateView {
 public:
  explicit FrameView(const State& initial) : initial_(initial), symbols_(initial.symbols().size()) {}
  void setFrame(std::size_t frame) { frame_ = frame; }
  std::size_t id(std::size_t frame, std::size_t symbol) const { return frame * symbols_ + symbol; }

  Value read(std::size_t symbol, std::span<const Value> args) const override {
    return initial_.read(symbol % symbols_, args);
  }
  std::optional<std::size_t> symbolId(const std::string& name) const override {
    auto symbol = initial_.symbolId(name);
    if (!symbol) return std::nullopt;
    return id(frame_, *symbol);
  }

 private:
  const State& initial_;
  std::size_t symbols_;
  std::size_t frame_ = 0;
};

// The query and the view it reads through, which must outlive it: made together, never moved.
struct FramedQuery {
  FramedQuery(const State& initial, smt::GroundQuery q) : view(initial), query(std::move(q)) { query.setState(view); }
  FramedQuery(const FramedQuery&) = delete;
  FramedQuery& operator=(const FramedQuery&) = delete;
  FrameView view;
  smt::GroundQuery query;
};

// The whole outline's query: `own[k]` are the requirements of `segments[k]` (labelled in
// `labels`), grounded in frame k, with the transitions between the frames. Throws what grounding
// throws (smt::LimitReached on the budget of `queries`).
std::unique_ptr<FramedQuery> framedQuery(const std::vector<Segment>& segments,
                                         const std::vector<std::vector<Requirement>>& own, const State& initial,
                                         QueryBuilder& queries, Labels& labels);

}  // namespace tampc::runtime
