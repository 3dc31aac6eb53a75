#include "runtime/unroll.h"

#include <fmt/format.h>

#include <algorithm>
#include <functional>
#include <set>

#include "wp/print.h"
#include "wp/subst.h"

namespace tampc::runtime {

namespace ast = frontend::ast;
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

struct Builder {
  OutlineProgram& program;
  frontend::Diagnostics& diags;
  std::set<std::string> handled = {};  // actions with a handler
  std::size_t pieceIndex = 0;
  std::size_t loops = 0;  // foreach loops so far, which number their synthetic state
  bool failed = false;
  // Per enclosing hole scope (the outline or handler body, each loop body): the holes first
  // used there, with the piece that uses them first.
  std::vector<std::map<std::string, std::size_t>> scopes = {{}};

  const wp::OutlinePiece* nextPiece() {
    if (pieceIndex >= program.lowered.pieces.size()) {
      failed = true;
      return nullptr;
    }
    return &program.lowered.pieces[pieceIndex++];
  }

  std::string carrierOf(std::size_t piece, const wp::NameSort& hole) {
    auto& carriers = program.carriers[piece];
    auto [it, added] = carriers.emplace(hole.name, fmt::format("#carry{}.{}", piece, hole.name));
    if (added) program.synthetic.push_back(StateSymbol{it->second, {}, wp::Sort{hole.sort.base, true}});
    return it->second;
  }

  // A piece is cut when one of its calls has a handler (calls inside handlers are never cut);
  // every hole of a cut piece is carried, since any later segment of it may use it.
  StepsNode steps(bool inHandler) {
    StepsNode node{nextPiece(), pieceIndex - 1, inHandler, {}, {}};
    if (!node.piece) return node;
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

  void walk(const ast::Block& block, bool hasPrefix, ProgramBlock& out, bool inHandler, bool top = false) {
    bool pending = hasPrefix;
    auto flush = [&] {
      if (pending) out.push_back(ProgramNode{steps(inHandler)});
      pending = false;
    };
    for (const auto& s : block) {
      if (const auto* f = std::get_if<ast::Foreach>(&s->node)) {
        flush();
        ForeachNode node;
        node.var = f->var.name;
        node.sort = f->var.sort.sort;
        node.where = f->where ? wp::lowerExpression(*f->where, diags) : wp::trueTerm();
        node.staticSet = !readsState(node.where);
        std::size_t number = ++loops;
        node.remaining = fmt::format("#remaining{}", number);
        node.title = fmt::format("foreach {} in {}{}", f->var.name, ast::sortName(node.sort),
                                 f->where ? " where " + wp::print(node.where) : "");
        node.span = s->span;
        program.synthetic.push_back(StateSymbol{node.remaining, {node.sort}, wp::boolSort()});
        scopes.emplace_back();
        walk(f->body, false, node.body, inHandler);
        scopes.pop_back();
        if (!oneSegment(node.body)) {
          node.carrier = fmt::format("#element{}", number);
          program.synthetic.push_back(StateSymbol{node.carrier, {}, wp::Sort{node.sort.base, true}});
        }
        out.push_back(ProgramNode{std::move(node)});
      } else if (const auto* w = std::get_if<ast::WhileExists>(&s->node)) {
        flush();
        // Built in place: moving a filled WhileNode into the variant trips GCC 12's
        // -Wmaybe-uninitialized (a false positive in <variant>).
        auto& node = std::get<WhileNode>(out.emplace_back(ProgramNode{WhileNode{}}).node);
        node.span = s->span;
        for (const auto& h : w->holes) node.holes.push_back({h.name, h.sort.sort});
        node.condition = wp::lowerExpression(*w->condition, diags);
        std::string binders;
        for (const auto& h : node.holes) binders += (binders.empty() ? "?" : ", ?") + h.name;
        node.title = fmt::format("while exists {}. {}", binders, wp::print(node.condition));
        scopes.emplace_back();
        walk(w->body, true, node.body, inHandler);
        scopes.pop_back();
      } else {
        pending = true;
      }
    }
    if (top && !pending && !program.final.isTrue()) nextPiece();
    flush();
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

std::optional<OutlineProgram> buildProgram(const ast::Unit& unit, const ast::Decl& outline, frontend::Diagnostics& diags) {
  const auto& decl = std::get<ast::OutlineDecl>(outline.node);
  OutlineProgram program;
  program.name = outline.name;
  for (const auto& p : decl.params) program.params.push_back(ast::Param{p.name, p.isOut, p.isHole, p.sort, p.span});
  // The lowered pieces of this outline (lowerUnit lowers the whole root module).
  wp::LoweredUnit lowered = wp::lowerUnit(unit, diags);
  if (diags.hasErrors()) return std::nullopt;
  for (auto& o : lowered.outlines)
    if (o.name == outline.name) program.lowered = std::move(o);
  std::vector<Term> finals;
  for (const auto& r : decl.requirements)
    if (r.kind == ast::RequireKind::Final) {
      finals.push_back(wp::lowerExpression(*r.condition, diags));
      if (!program.finalSpan.valid()) program.finalSpan = r.span;
    }
  program.final = wp::mkAnd(std::move(finals));
  Builder builder{program, diags};
  for (const auto& h : decl.handlers) builder.handled.insert(h.action);
  builder.walk(decl.body, false, program.body, false, true);
  for (const auto& h : decl.handlers) {
    HandlerProgram handler{h.when, h.action, {}, {}};
    for (const auto& p : h.patterns) handler.patterns.push_back(p);
    builder.scopes = {{}};  // a handler sees the outline's holes only through its patterns
    builder.walk(h.body, false, handler.body, true);
    program.handlers.push_back(std::move(handler));
  }
  if (builder.failed || builder.pieceIndex != program.lowered.pieces.size())
    throw std::logic_error("the outline's lowered pieces do not match its statements");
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

}  // namespace tampc::runtime
