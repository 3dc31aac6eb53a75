// The runtime's program of one lowered outline (unroll.h). Expects the IR of wp/outline.h and
// reads nothing else: no AST, no second lowering. Adds what only the runtime needs (the
// `#remaining` sets, the carriers of cut pieces and loop elements), numbered in source order.
#include "runtime/unroll.h"

#include <fmt/format.h>

#include <algorithm>
#include <functional>
#include <optional>
#include <set>

#include "wp/subst.h"

namespace tampc::runtime {

using wp::Term;
namespace gcl = wp::gcl;

namespace {

bool readsState(const Term& t) {
  bool found = false;
  wp::walk(t, [&](const Term& s) {
    if (s.kind() == wp::Kind::App && s.symbol() == wp::SymbolKind::State) found = true;
    return !found;
  });
  return found;
}

// Walks the IR's tree once, in source order (the outline's body, then each handler's), so loops
// and carriers are numbered as the pieces are.
struct Builder {
  OutlineProgram& program;
  std::set<std::string> handled = {};  // actions with a handler
  std::size_t loops = 0;  // foreach loops so far, which number their synthetic state
  // Per enclosing hole scope (the outline or handler body, each loop body): the holes first
  // used there, with the piece that uses them first.
  std::vector<std::map<std::string, std::size_t>> scopes = {{}};

  std::string carrierOf(std::size_t piece, const wp::NameSort& hole) {
    auto& carriers = program.carriers[piece];
    auto [it, added] = carriers.emplace(hole.name, fmt::format("#carry{}.{}", piece, hole.name));
    if (added) program.synthetic.push_back(StateSymbol{it->second, {}, wp::Sort{hole.sort.base, true}});
    return it->second;
  }

  // A piece is cut when one of its calls has a handler (calls inside handlers are never cut);
  // every hole of a cut piece is carried, since any later segment of it may use it.
  StepsNode steps(const wp::OutlineSteps& s, bool inHandler) {
    StepsNode node{&program.lowered.pieces[s.piece], s.piece, inHandler, {}, {}};
    node.holes = introducedHoles(node.piece->body);
    bool cut = !inHandler && std::any_of(node.piece->body.begin(), node.piece->body.end(), [&](const gcl::Command& c) {
      const auto* call = std::get_if<gcl::Call>(&c.node);
      return call && handled.count(call->action);
    });
    for (const auto& h : node.holes) {
      std::optional<std::size_t> earlier;
      for (const auto& scope : scopes)
        if (auto it = scope.find(h.name); it != scope.end()) earlier = it->second;
      if (earlier && *earlier != node.index) {
        node.reads[h.name] = carrierOf(*earlier, h);
        continue;
      }
      scopes.back()[h.name] = node.index;
      if (cut) carrierOf(node.index, h);
    }
    return node;
  }

  // Whether a loop body runs as one segment: a single piece that no handler cuts.
  bool oneSegment(const ProgramBlock& block) const {
    if (block.size() != 1) return block.empty();
    const auto* steps = std::get_if<StepsNode>(&block.front().node);
    return steps && !program.carriers.count(steps->index);
  }

  void foreachLoop(const wp::OutlineForeach& f, ProgramBlock& out, bool inHandler) {
    ForeachNode node;
    node.var = f.var;
    node.sort = f.sort;
    node.where = f.where;
    node.staticSet = !readsState(node.where);
    std::size_t number = ++loops;
    node.remaining = fmt::format("#remaining{}", number);
    node.title = f.title;
    node.span = f.span;
    program.synthetic.push_back(StateSymbol{node.remaining, {node.sort}, wp::boolSort()});
    scopes.emplace_back();
    walk(f.body, node.body, inHandler);
    scopes.pop_back();
    if (!oneSegment(node.body)) {
      node.carrier = fmt::format("#element{}", number);
      program.synthetic.push_back(StateSymbol{node.carrier, {}, wp::Sort{node.sort.base, true}});
    }
    out.push_back(ProgramNode{std::move(node)});
  }

  void whileLoop(const wp::OutlineWhile& w, ProgramBlock& out, bool inHandler) {
    // Built in place: moving a filled WhileNode into the variant trips GCC 12's
    // -Wmaybe-uninitialized (a false positive in <variant>).
    auto& node = std::get<WhileNode>(out.emplace_back(ProgramNode{WhileNode{}}).node);
    node.title = w.title;
    node.span = w.span;
    node.condition = w.condition;
    node.holes = w.holes;
    scopes.emplace_back();
    walk(w.body, node.body, inHandler);
    scopes.pop_back();
  }

  void walk(const wp::OutlineBlock& block, ProgramBlock& out, bool inHandler) {
    for (const auto& s : block) {
      if (const auto* piece = std::get_if<wp::OutlineSteps>(&s.node)) out.push_back(ProgramNode{steps(*piece, inHandler)});
      else if (const auto* f = std::get_if<wp::OutlineForeach>(&s.node)) foreachLoop(*f, out, inHandler);
      else whileLoop(std::get<wp::OutlineWhile>(s.node), out, inHandler);
    }
  }
};

}  // namespace

wp::Substitution substitutionOf(const Renaming& r) {
  wp::Substitution s;
  for (const auto& [name, term] : r.vars) s.bindVar(name, term);
  for (const auto& [name, term] : r.holes) s.bindHole(name, term);
  return s;
}

namespace {

Term applyTo(const Term& t, const wp::Substitution& s) { return t.isNull() ? t : s.apply(t); }

// `rename` of a block, with the renaming's substitution built once.
gcl::Block renameBlock(const gcl::Block& block, const Renaming& r, const wp::Substitution& s);

}  // namespace

Term rename(const Term& t, const Renaming& r) { return applyTo(t, substitutionOf(r)); }

OutlineProgram buildProgram(wp::LoweredOutline outline) {
  OutlineProgram program;
  program.name = outline.name;
  program.params = outline.params;
  program.final = outline.final;
  program.finalParts = outline.finalParts;
  program.lowered = std::move(outline);
  const wp::LoweredOutline& ir = program.lowered;
  Builder builder{program};
  for (const auto& h : ir.handlers) builder.handled.insert(h.action);
  builder.walk(ir.body, program.body, false);
  for (const auto& h : ir.handlers) {
    HandlerProgram handler{h.when, h.action, h.patterns, {}};
    builder.scopes = {{}};  // a handler sees the outline's holes only through its patterns
    builder.walk(h.body, handler.body, true);
    program.handlers.push_back(std::move(handler));
  }
  return program;
}

gcl::Block rename(const gcl::Block& block, const Renaming& r) { return renameBlock(block, r, substitutionOf(r)); }

namespace {

gcl::Block renameBlock(const gcl::Block& block, const Renaming& r, const wp::Substitution& s) {
  auto rename = [&](const Term& t) { return applyTo(t, s); };
  gcl::Block out;
  out.reserve(block.size());
  for (const auto& c : block) {
    gcl::Command copy{c.span, gcl::Skip{}};
    std::visit(
        [&](const auto& n) {
          using T = std::decay_t<decltype(n)>;
          if constexpr (std::is_same_v<T, gcl::Assign>) {
            gcl::Assign a;
            for (const auto& t : n.targets) a.targets.push_back(rename(t));
            for (const auto& v : n.values) a.values.push_back(rename(v));
            copy.node = std::move(a);
          } else if constexpr (std::is_same_v<T, gcl::ForallUpdate>) {
            Renaming inner = r;  // the binders shadow
            for (const auto& b : n.binders) inner.vars.erase(b.name);
            wp::Substitution shadowed = substitutionOf(inner);
            copy.node = gcl::ForallUpdate{n.binders, applyTo(n.guard, shadowed), applyTo(n.target, shadowed),
                                          applyTo(n.value, shadowed)};
          } else if constexpr (std::is_same_v<T, gcl::Assert>) {
            copy.node = gcl::Assert{n.kind, rename(n.condition), n.origin};
          } else if constexpr (std::is_same_v<T, gcl::HoleIntro>) {
            gcl::HoleIntro h;
            for (const auto& ns : n.holes) {
              auto it = r.holes.find(ns.name);
              h.holes.push_back(it != r.holes.end() && it->second.kind() == wp::Kind::Hole
                                    ? wp::NameSort{it->second.name(), ns.sort}
                                    : ns);
            }
            copy.node = std::move(h);
          } else if constexpr (std::is_same_v<T, gcl::Call>) {
            gcl::Call call{n.action, {}, renameBlock(n.body, r, s)};
            for (const auto& a : n.args) call.args.push_back(rename(a));
            copy.node = std::move(call);
          } else if constexpr (std::is_same_v<T, gcl::If>) {
            gcl::If i;
            i.angelic = n.angelic;
            for (const auto& b : n.branches) i.branches.push_back({rename(b.guard), renameBlock(b.body, r, s), b.span});
            copy.node = std::move(i);
          } else if constexpr (std::is_same_v<T, gcl::Do>) {
            gcl::Do d = n;
            d.branches.clear();
            for (const auto& b : n.branches) d.branches.push_back({rename(b.guard), renameBlock(b.body, r, s), b.span});
            d.invariant = rename(n.invariant);
            d.bound = rename(n.bound);
            copy.node = std::move(d);
          } else {
            copy.node = n;
          }
        },
        c.node);
    out.push_back(std::move(copy));
  }
  return out;
}

}  // namespace

std::vector<wp::NameSort> introducedHoles(const gcl::Block& block) {
  std::vector<wp::NameSort> out;
  auto add = [&](const wp::NameSort& ns) {
    if (std::find_if(out.begin(), out.end(), [&](const wp::NameSort& o) { return o.name == ns.name; }) == out.end())
      out.push_back(ns);
  };
  auto addTerm = [&](const Term& t) {
    if (!t.isNull())
      for (const auto& ns : wp::holes(t)) add(ns);
  };
  for (const auto& c : block) {
    std::visit(
        [&](const auto& n) {
          using T = std::decay_t<decltype(n)>;
          if constexpr (std::is_same_v<T, gcl::HoleIntro>) {
            for (const auto& ns : n.holes) add(ns);
          } else if constexpr (std::is_same_v<T, gcl::Call>) {
            for (const auto& a : n.args) addTerm(a);
            for (const auto& ns : introducedHoles(n.body)) add(ns);
          } else if constexpr (std::is_same_v<T, gcl::Assign>) {
            for (const auto& t : n.targets) addTerm(t);
            for (const auto& v : n.values) addTerm(v);
          } else if constexpr (std::is_same_v<T, gcl::ForallUpdate>) {
            addTerm(n.guard);
            addTerm(n.target);
            addTerm(n.value);
          } else if constexpr (std::is_same_v<T, gcl::Assert>) {
            addTerm(n.condition);
          } else if constexpr (std::is_same_v<T, gcl::If> || std::is_same_v<T, gcl::Do>) {
            for (const auto& b : n.branches) {
              addTerm(b.guard);
              for (const auto& ns : introducedHoles(b.body)) add(ns);
            }
          }
        },
        c.node);
  }
  return out;
}

OutlineProgram rebuiltWith(const OutlineProgram& program, const std::function<void(wp::gcl::Block&)>& edit) {
  wp::LoweredOutline lowered = program.lowered;
  for (auto& piece : lowered.pieces) edit(piece.body);
  OutlineProgram out = buildProgram(std::move(lowered));
  out.actions = program.actions;
  return out;
}

}  // namespace tampc::runtime
