#include "runtime/state.h"

#include "runtime/initial_values.h"
#include "wp/initial.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>

namespace tampc::runtime {

using frontend::ast::BaseSort;
using frontend::ast::Sort;

std::size_t State::add(StateSymbol symbol, const smt::WorldView& world, Value initial) {
  std::size_t id = symbols_.size();
  std::vector<std::size_t> dims;
  std::size_t cells = 1;
  for (const auto& s : symbol.args) {
    // A cell per value's index: a Path's is `from * bases + to` over every ordered pair, while
    // the sort lists only the reachable ones (a count of those would misplace or drop cells).
    dims.push_back(s.base == BaseSort::Path ? world.baseCount() * world.baseCount() : world.entities(s.base).size());
    cells *= dims.back();
  }
  ++epoch_;  // a new table: no history covers it
  offsets_.push_back(cells_.size());
  dims_.push_back(std::move(dims));
  cells_.resize(cells_.size() + cells, initial);
  ids_[symbol.name] = id;
  symbols_.push_back(std::move(symbol));
  return id;
}

std::optional<std::size_t> State::symbolId(const std::string& name) const {
  auto it = ids_.find(name);
  if (it == ids_.end()) return std::nullopt;
  return it->second;
}

std::optional<std::size_t> State::cellIndex(std::size_t symbol, std::span<const Value> args) const {
  const auto& dims = dims_[symbol];
  if (args.size() != dims.size()) return std::nullopt;
  std::size_t index = 0;
  for (std::size_t i = 0; i < dims.size(); ++i) {
    if (args[i].tag != Value::Tag::Entity && args[i].tag != Value::Tag::Bool) return std::nullopt;
    if (args[i].index() >= dims[i]) return std::nullopt;
    index = index * dims[i] + args[i].index();
  }
  return offsets_[symbol] + index;
}

Value State::read(std::size_t symbol, std::span<const Value> args) const {
  auto cell = cellIndex(symbol, args);
  return cell ? cells_[*cell] : Value::undefined();
}

void State::set(std::size_t cell, Value value) {
  if (cells_[cell] == value) return;
  if (journaling_) journal_.push_back(Change{cell, cells_[cell], ++sequence_});
  else ++epoch_;
  cells_[cell] = value;
}

std::uint64_t State::Identity::next() {
  static std::atomic<std::uint64_t> count{0};
  return ++count;
}

std::optional<smt::StateToken> State::token() const {
  return smt::StateToken{identity_.value, epoch_, journal_.size(), journal_.empty() ? 0 : journal_.back().sequence};
}

bool State::changesSince(const smt::StateToken& since, std::size_t symbol, std::vector<smt::ChangedCell>& out) const {
  if (since.state != identity_.value || since.epoch != epoch_ || since.size > journal_.size()) return false;
  if (since.size > 0 && journal_[since.size - 1].sequence != since.last) return false;  // undone past it
  if (symbol >= symbols_.size() || dims_[symbol].size() != 1) return false;
  const smt::BaseSort sort = symbols_[symbol].args[0].base;
  if (sort == smt::BaseSort::Bool || sort == smt::BaseSort::Int) return false;
  const std::size_t first = offsets_[symbol], count = dims_[symbol][0];
  std::vector<bool> seen;
  for (std::size_t i = since.size; i < journal_.size(); ++i) {
    const Change& c = journal_[i];
    if (c.cell < first || c.cell >= first + count) continue;
    if (seen.empty()) seen.assign(count, false);
    if (seen[c.cell - first]) continue;  // its value at the token is the first entry's
    seen[c.cell - first] = true;
    out.push_back({Value::entity(sort, static_cast<std::uint32_t>(c.cell - first)), c.old});
  }
  return true;
}

void State::write(std::size_t symbol, std::span<const Value> args, Value value) {
  if (auto cell = cellIndex(symbol, args)) set(*cell, value);
}

void State::fill(std::size_t symbol, Value value) {
  std::size_t end = symbol + 1 < offsets_.size() ? offsets_[symbol + 1] : cells_.size();
  for (std::size_t i = offsets_[symbol]; i < end; ++i) set(i, value);
}

void State::undoTo(std::size_t mark) {
  while (journal_.size() > mark) {
    cells_[journal_.back().cell] = journal_.back().old;
    journal_.pop_back();
  }
}

Value State::At::read(std::size_t symbol, std::span<const Value> args) const {
  auto cell = state_.cellIndex(symbol, args);
  if (!cell) return Value::undefined();
  // The first change after the mark holds the value the cell had at the mark.
  for (std::size_t i = mark_; i < state_.journal_.size(); ++i)
    if (state_.journal_[i].cell == *cell) return state_.journal_[i].old;
  return state_.cells_[*cell];
}

std::optional<State> initialState(const frontend::ast::Unit& unit, const smt::WorldView& world,
                                  frontend::Diagnostics& diags) {
  State state;
  bool ok = true;
  const auto& scene = *world.world().scene;
  for (const auto& module : unit.modules) {
    for (const auto& decl : module.decls) {
      const auto* s = std::get_if<frontend::ast::StateDecl>(&decl->node);
      if (s == nullptr) continue;
      StateSymbol symbol{decl->name, {}, s->result.sort};
      for (const auto& a : s->argSorts) symbol.args.push_back(a.sort);
      Sort r = symbol.result;
      std::size_t id = state.add(symbol, world, initialZero<Value>(r).value_or(Value::undefined()));
      bool valued = initialCells<Value>(symbol.name, symbol.args, r, scene,
                                        [&](const std::vector<Value>& args, Value v) { state.write(id, args, v); });
      if (!valued) {
        // Every such declaration is reported, so that one run names them all.
        diags.error(frontend::DiagKind::PlanNoInitialValue, decl->nameSpan,
                    "state `{}` has no initial value: the scene gives none and `{}` has no zero; "
                    "declare it `{}?` to start at `none`",
                    decl->name, frontend::ast::sortName(r), frontend::ast::sortName(r));
        ok = false;
      }
    }
  }
  if (!ok) return std::nullopt;
  // `initial(f)` (wp/initial.h) for every declared f: a copy of f's initial table that nothing
  // assigns. Added for all, not only for those the outline reads, because the symbols are few
  // and small, and the lowered terms are not at hand here.
  std::size_t declared = state.symbols().size();
  for (std::size_t id = 0; id < declared; ++id) {
    StateSymbol snapshot = state.symbols()[id];
    snapshot.name = wp::initialSymbol(snapshot.name);
    std::size_t copy = state.add(std::move(snapshot), world, Value::undefined());
    state.copyCells(id, copy);
  }
  return state;
}

void State::copyCells(std::size_t from, std::size_t to) {
  auto end = [&](std::size_t symbol) { return symbol + 1 < offsets_.size() ? offsets_[symbol + 1] : cells_.size(); };
  for (std::size_t i = offsets_[from], j = offsets_[to]; i < end(from); ++i, ++j) set(j, cells_[i]);
}

std::vector<bool> State::held(smt::BaseSort sort, std::size_t entityCount) const {
  std::vector<bool> out(entityCount, false);
  for (std::size_t symbol = 0; symbol < symbols_.size(); ++symbol) {
    if (wp::initialOf(symbols_[symbol].name)) continue;  // what stood there at the start
    std::size_t end = symbol + 1 < offsets_.size() ? offsets_[symbol + 1] : cells_.size();
    for (std::size_t i = offsets_[symbol]; i < end; ++i) {
      const Value& v = cells_[i];
      if (v.tag == Value::Tag::Entity && v.sort == sort && v.index() < entityCount) out[v.index()] = true;
    }
  }
  return out;
}

}  // namespace tampc::runtime
