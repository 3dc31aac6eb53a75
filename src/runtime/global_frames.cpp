#include "runtime/global_frames.h"

#include <fmt/format.h>

#include <map>
#include <set>

#include "runtime/block_facts.h"
#include "smt/tuples.h"
#include "wp/wp.h"

namespace tampc::runtime {

namespace {

namespace gcl = wp::gcl;

// One cell of a written symbol, with the term that reads it in a frame.
struct CellInfo {
  std::size_t symbol = 0;
  std::vector<Value> args;
  wp::Term term;  // `loc(#Object2)`
  wp::Sort sort;
};

// Every cell of every symbol any segment writes, made before the query (QueryBuilder binds the
// entity constants made before `make`).
class Cells {
 public:
  Cells(const State& initial, QueryBuilder& queries) : initial_(initial), queries_(queries) {}

  // The cells of `symbol` (an id of `initial`), indices into all().
  const std::vector<std::size_t>& of(std::size_t symbol) {
    if (auto it = bySymbol_.find(symbol); it != bySymbol_.end()) return it->second;
    std::vector<std::size_t>& out = bySymbol_[symbol];
    const StateSymbol& s = initial_.symbols()[symbol];
    std::vector<const std::vector<Value>*> domains;
    for (const auto& sort : s.args) domains.push_back(&queries_.view().entities(sort.base));
    smt::forEachTuple(
        domains.size(), [&](std::size_t i) -> const std::vector<Value>& { return *domains[i]; },
        [&](std::span<const Value> tuple) {
          std::vector<wp::Term> args;
          for (std::size_t i = 0; i < tuple.size(); ++i) args.push_back(queries_.constant(tuple[i], s.args[i]));
          out.push_back(cells_.size());
          cells_.push_back(CellInfo{symbol, {tuple.begin(), tuple.end()},
                                    wp::app(wp::SymbolKind::State, s.name, std::move(args), s.result), s.result});
          return true;
        });
    return out;
  }
  const CellInfo& operator[](std::size_t cell) const { return cells_[cell]; }

 private:
  const State& initial_;
  QueryBuilder& queries_;
  std::vector<CellInfo> cells_;
  std::map<std::size_t, std::vector<std::size_t>> bySymbol_;
};

// The cells segment `block` may write, under any values of its holes: every cell of each
// symbol it assigns (a target's arguments may be holes).
std::vector<std::size_t> writtenCells(const gcl::Block& block, const State& initial, Cells& cells) {
  std::set<std::string> names;
  writtenSymbols(block, names);
  std::vector<std::size_t> out;
  for (const auto& name : names)
    if (auto symbol = initial.symbolId(name)) {
      const auto& of = cells.of(*symbol);
      out.insert(out.end(), of.begin(), of.end());
    }
  return out;
}

}  // namespace

std::unique_ptr<FramedQuery> framedQuery(const std::vector<Segment>& segments,
                                         const std::vector<std::vector<Requirement>>& own, const State& initial,
                                         QueryBuilder& queries, Labels& labels) {
  Cells cells(initial, queries);
  std::vector<std::vector<std::size_t>> writes(segments.size());
  for (std::size_t k = 0; k < segments.size(); ++k) writes[k] = writtenCells(segments[k].block, initial, cells);
  auto framed = std::make_unique<FramedQuery>(initial, queries.make(initial));
  smt::GroundQuery& q = framed->query;

  // The frame holes, and each frame's open cells: the latest hole of every cell written before.
  // Frame k + 1's holes are those of the cells segment k writes.
  std::map<std::size_t, std::uint32_t> latest;  // cell -> its hole in the current frame
  std::vector<std::vector<std::pair<std::size_t, std::uint32_t>>> after(segments.size());  // (cell, hole)
  for (std::size_t k = 0; k < segments.size(); ++k) {
    for (std::size_t cell : writes[k]) {
      const CellInfo& c = cells[cell];
      auto hole = q.addHole(fmt::format("#f{}.{}", k + 1, cell), c.sort);
      q.holes()[hole].keep = true;
      after[k].emplace_back(cell, hole);
    }
    for (const auto& [cell, hole] : after[k]) latest[cell] = hole;
    if (k + 1 == segments.size()) break;
    for (const auto& [cell, hole] : latest) q.openCell(framed->view.id(k + 1, cells[cell].symbol), cells[cell].args, hole);
  }
  for (std::size_t k = 0; k < segments.size(); ++k) QueryBuilder::declareHoles(q, own[k], segments[k].holes);

  wp::WpContext ctx;
  for (std::size_t k = 0; k < segments.size(); ++k) {
    framed->view.setFrame(k);
    q.setState(framed->view);
    QueryBuilder::assertAll(q, own[k]);
    if (after[k].empty()) continue;
    // The transition: each cell written equals its hole of frame k + 1 after the effects.
    std::vector<wp::Term> post;
    for (const auto& [cell, hole] : after[k]) post.push_back(wp::eq(cells[cell].term, wp::hole(q.holes()[hole].name, cells[cell].sort)));
    std::vector<wp::Term> parts;
    splitConjuncts(wp::wp(effectsOf(segments[k].block), wp::mkAnd(std::move(post)), ctx), parts);
    Label label;
    label.kind = Label::Kind::Element;  // a definition, not a requirement: never named
    label.origin = "the state after the segment";
    label.where = segments[k].where;
    label.iteration = segments[k].iteration;
    std::size_t id = labels.add(label);
    for (const auto& part : parts) q.addConjunct(part, id);
  }
  return framed;
}

}  // namespace tampc::runtime
