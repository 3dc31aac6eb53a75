#include "runtime/stdlib_model.h"

#include <algorithm>
#include <stdexcept>

#include "frontend/builtins.h"
#include "runtime/block_facts.h"

namespace tampc::runtime {

namespace gcl = wp::gcl;
using smt::Value;
using wp::Term;

namespace {

// Whether every assignment to the state variable `name` in `block` moves it along a route: it is
// preceded, with nothing in between that changes its meaning, by an assert `?h == route(name, E)`
// and assigns exactly E. Then `name` stays among the bases reachable from its initial value.
bool movesAlongRoutes(const gcl::Block& block, const std::string& name, std::vector<Term> routed) {
  for (const auto& c : block) {
    if (const auto* a = std::get_if<gcl::Assert>(&c.node)) {
      std::vector<Term> parts;
      splitConjuncts(a->condition, parts);
      for (const auto& part : parts) {
        if (part.kind() != wp::Kind::Eq) continue;
        for (int side = 0; side < 2; ++side) {
          const Term& r = part.arg(1 - side);
          if (part.arg(side).kind() == wp::Kind::Hole && r.kind() == wp::Kind::App &&
              r.symbol() == wp::SymbolKind::Builtin && r.builtin() == static_cast<int>(frontend::Builtin::Route) &&
              r.arg(0).kind() == wp::Kind::App && r.arg(0).symbol() == wp::SymbolKind::State &&
              r.arg(0).name() == name && r.arg(0).arity() == 0)
            routed.push_back(r.arg(1));
        }
      }
    } else if (const auto* a = std::get_if<gcl::Assign>(&c.node)) {
      for (std::size_t i = 0; i < a->targets.size(); ++i)
        if (a->targets[i].name() == name &&
            std::find(routed.begin(), routed.end(), a->values[i]) == routed.end())
          return false;
      for (const auto& t : a->targets)
        std::erase_if(routed, [&](const Term& e) { return t.name() == name || readsSymbol(e, t.name()); });
    } else if (const auto* u = std::get_if<gcl::ForallUpdate>(&c.node)) {
      if (u->target.name() == name) return false;
      std::erase_if(routed, [&](const Term& e) { return readsSymbol(e, u->target.name()); });
    } else if (const auto* call = std::get_if<gcl::Call>(&c.node)) {
      if (!movesAlongRoutes(call->body, name, routed)) return false;
      std::set<std::string> written;
      writtenSymbols(call->body, written);
      for (const auto& w : written)
        std::erase_if(routed, [&](const Term& e) { return w == name || readsSymbol(e, w); });
    } else if (const auto* i = std::get_if<gcl::If>(&c.node)) {
      for (const auto& b : i->branches)
        if (!movesAlongRoutes(b.body, name, routed)) return false;
      routed.clear();
    } else if (std::holds_alternative<gcl::Do>(c.node)) {
      return false;
    }
  }
  return true;
}

}  // namespace

StdlibModel::StdlibModel(const smt::WorldView& view) : view_(view) {}

std::optional<std::size_t> StdlibModel::find(const State& state, Physical which) {
  auto id = state.symbolId(std::string(physicalSymbol(which).name));
  if (!id) return std::nullopt;
  const StateSymbol& sym = state.symbols()[*id];
  if (physicalSymbol(sym.name, sym.args, sym.result) != which) return std::nullopt;
  return id;
}

void StdlibModel::preferLeastBlockingSlots(smt::GroundQuery& q, const std::vector<wp::NameSort>& holes,
                                           const State& state) const {
  const auto& domain = view_.world().domain;
  std::vector<std::size_t> blockedFree;  // per slot
  for (const auto& h : holes) {
    if (h.sort.base != wp::BaseSort::Slot) continue;
    if (blockedFree.empty()) {
      std::vector<bool> occupied = state.held(wp::BaseSort::Slot, domain.slots().size());
      blockedFree.assign(domain.slots().size(), 0);
      for (const auto& b : domain.blockings())
        if (!occupied[b.blocked.index]) ++blockedFree[b.blocker.index];
    }
    auto key = [&](const Value& v) -> std::size_t { return v.tag == Value::Tag::Entity ? blockedFree[v.index()] : 0; };
    // A stable counting sort: the keys are small (how many free slots one slot blocks), and a
    // comparison sort of every slot for every query was 3 % of a 1000-object run.
    smt::HoleDomain& holeDomain = q.holes()[*q.findHole(h.name)].domain;
    const auto& current = holeDomain.values();
    std::size_t maxKey = 0;
    for (const Value& v : current) maxKey = std::max(maxKey, key(v));
    std::vector<std::size_t> start(maxKey + 2, 0);
    for (const Value& v : current) ++start[key(v) + 1];
    for (std::size_t k = 1; k < start.size(); ++k) start[k] += start[k - 1];
    std::vector<Value> sorted(current.size());
    for (const Value& v : current) sorted[start[key(v)]++] = v;
    holeDomain = std::move(sorted);
  }
}

std::map<std::size_t, std::vector<Value>> StdlibModel::invariants(const OutlineProgram& program,
                                                                   const State& initial) const {
  std::map<std::size_t, std::vector<Value>> out;
  const auto& symbols = initial.symbols();
  for (std::size_t id = 0; id < symbols.size(); ++id) {
    const auto& sym = symbols[id];
    if (!sym.args.empty() || sym.result.base != wp::BaseSort::Base || sym.result.optional) continue;
    bool routed = true;
    auto check = [&](const ProgramBlock& block, const auto& self) -> void {
      for (const auto& n : block) {
        if (!routed) return;
        std::visit(
            [&](const auto& node) {
              using T = std::decay_t<decltype(node)>;
              if constexpr (std::is_same_v<T, StepsNode>) routed = movesAlongRoutes(node.piece->body, sym.name, {});
              else self(node.body, self);
            },
            n.node);
      }
    };
    check(program.body, check);
    for (const auto& h : program.handlers) check(h.body, check);
    Value start = initial.read(id, {});
    if (!routed || start.tag != Value::Tag::Entity) continue;
    std::vector<Value> reach;
    for (const auto& b : view_.entities(wp::BaseSort::Base))
      if (b == start || view_.routes().reachable(world::BaseId{start.index()}, world::BaseId{b.index()}))
        reach.push_back(b);
    out[id] = std::move(reach);
  }
  return out;
}

}  // namespace tampc::runtime
