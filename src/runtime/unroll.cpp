#include "runtime/unroll.h"

#include <fmt/format.h>

#include <functional>

#include "wp/print.h"
#include "wp/subst.h"

namespace tampc::runtime {

namespace ast = frontend::ast;
using wp::Term;
namespace gcl = wp::gcl;

namespace {

// Adapter: wp/lower.h lowers whole declarations only, but the runtime needs the terms of a
// `foreach` condition and of `require final`, which no piece carries when the outline ends with
// a loop. The expression is moved into a one-declaration unit as a program's `requires`,
// lowered there (its names keep their checked references, which point into the real unit) and
// moved back. Asked of the wp helper: a public `lowerExpression`.
Term lowerExpression(ast::ExprPtr& slot, frontend::Diagnostics& diags) {
  ast::Unit scratch;
  scratch.modules.emplace_back();
  auto decl = std::make_unique<ast::Decl>();
  decl->name = "expression";
  ast::ProgramDecl program;
  program.preconditions.push_back(std::move(slot));
  decl->node = std::move(program);
  scratch.modules.back().decls.push_back(std::move(decl));
  Term result;
  try {
    result = wp::lowerUnit(scratch, diags).programs.at(0).spec.pre;
  } catch (...) {
    slot = std::move(std::get<ast::ProgramDecl>(scratch.modules.back().decls[0]->node).preconditions[0]);
    throw;
  }
  slot = std::move(std::get<ast::ProgramDecl>(scratch.modules.back().decls[0]->node).preconditions[0]);
  return result;
}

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
  std::size_t pieceIndex = 0;
  bool failed = false;

  const wp::OutlinePiece* nextPiece() {
    if (pieceIndex >= program.lowered.pieces.size()) {
      failed = true;
      return nullptr;
    }
    return &program.lowered.pieces[pieceIndex++];
  }

  // Mirrors wp::lowerUnit's cut of a block into pieces: a run of statements between loops is
  // one piece, and a `while exists` body's first run always is one (it holds the condition).
  // At the top level, `require final` after a final loop gets a piece of its own, which the
  // planner does not need (it asserts `require final` itself).
  void walk(ast::Block& block, bool hasPrefix, ProgramBlock& out, bool top = false) {
    bool pending = hasPrefix;
    auto flush = [&] {
      if (pending) out.push_back(ProgramNode{StepsNode{nextPiece()}});
      pending = false;
    };
    for (auto& s : block) {
      if (auto* f = std::get_if<ast::Foreach>(&s->node)) {
        flush();
        ForeachNode node;
        node.var = f->var.name;
        node.sort = f->var.sort.sort;
        node.where = f->where ? lowerExpression(f->where, diags) : wp::trueTerm();
        node.staticSet = !readsState(node.where);
        node.remaining = fmt::format("#remaining{}", program.remainingSymbols.size() + 1);
        node.title = fmt::format("foreach {} in {}{}", f->var.name, ast::sortName(node.sort),
                                 f->where ? " where " + wp::print(node.where) : "");
        node.span = s->span;
        program.remainingSymbols.push_back(node.remaining);
        program.remainingSorts.push_back(node.sort);
        walk(f->body, false, node.body);
        out.push_back(ProgramNode{std::move(node)});
      } else if (auto* w = std::get_if<ast::WhileExists>(&s->node)) {
        flush();
        // Built in place: moving a filled WhileNode into the variant trips GCC 12's
        // -Wmaybe-uninitialized (a false positive in <variant>).
        auto& node = std::get<WhileNode>(out.emplace_back(ProgramNode{WhileNode{}}).node);
        node.span = s->span;
        for (const auto& h : w->holes) node.holes.push_back({h.name, h.sort.sort});
        node.condition = lowerExpression(w->condition, diags);
        std::string binders;
        for (const auto& h : node.holes) binders += (binders.empty() ? "?" : ", ?") + h.name;
        node.title = fmt::format("while exists {}. {}", binders, wp::print(node.condition));
        walk(w->body, true, node.body);
      } else {
        pending = true;
      }
    }
    if (top && !pending && !program.final.isTrue()) nextPiece();
    flush();
  }
};

Term renameTerm(const Term& t, const Renaming& r) {
  if (t.isNull()) return t;
  wp::Substitution s;
  for (const auto& [name, term] : r.vars) s.bindVar(name, term);
  for (const auto& [name, term] : r.holes) s.bindHole(name, term);
  return s.apply(t);
}

}  // namespace

std::optional<OutlineProgram> buildProgram(ast::Unit& unit, ast::Decl& outline, frontend::Diagnostics& diags) {
  auto& decl = std::get<ast::OutlineDecl>(outline.node);
  OutlineProgram program;
  program.name = outline.name;
  for (const auto& p : decl.params) program.params.push_back(ast::Param{p.name, p.isOut, p.isHole, p.sort, p.span});
  // The lowered pieces of this outline (lowerUnit lowers the whole root module).
  wp::LoweredUnit lowered = wp::lowerUnit(unit, diags);
  if (diags.hasErrors()) return std::nullopt;
  for (auto& o : lowered.outlines)
    if (o.name == outline.name) program.lowered = std::move(o);
  std::vector<Term> finals;
  for (auto& r : decl.requirements)
    if (r.kind == ast::RequireKind::Final) {
      finals.push_back(lowerExpression(r.condition, diags));
      if (!program.finalSpan.valid()) program.finalSpan = r.span;
    }
  program.final = wp::mkAnd(std::move(finals));
  Builder builder{program, diags};
  builder.walk(decl.body, false, program.body, true);
  for (auto& h : decl.handlers) {
    HandlerProgram handler{h.when, h.action, {}, {}};
    for (const auto& p : h.patterns) handler.patterns.push_back(p);
    builder.walk(h.body, false, handler.body);
    program.handlers.push_back(std::move(handler));
  }
  if (builder.failed || builder.pieceIndex != program.lowered.pieces.size())
    throw std::logic_error("the outline's lowered pieces do not match its statements");
  return program;
}

gcl::Block rename(const gcl::Block& block, const Renaming& r) {
  gcl::Block out;
  out.reserve(block.size());
  for (const auto& c : block) {
    gcl::Command copy{c.span, gcl::Skip{}};
    std::visit(
        [&](const auto& n) {
          using T = std::decay_t<decltype(n)>;
          if constexpr (std::is_same_v<T, gcl::Assign>) {
            gcl::Assign a;
            for (const auto& t : n.targets) a.targets.push_back(renameTerm(t, r));
            for (const auto& v : n.values) a.values.push_back(renameTerm(v, r));
            copy.node = std::move(a);
          } else if constexpr (std::is_same_v<T, gcl::ForallUpdate>) {
            Renaming inner = r;  // the binders shadow
            for (const auto& b : n.binders) inner.vars.erase(b.name);
            copy.node = gcl::ForallUpdate{n.binders, renameTerm(n.guard, inner), renameTerm(n.target, inner),
                                          renameTerm(n.value, inner)};
          } else if constexpr (std::is_same_v<T, gcl::Assert>) {
            copy.node = gcl::Assert{n.kind, renameTerm(n.condition, r), n.origin};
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
            gcl::Call call{n.action, {}, rename(n.body, r)};
            for (const auto& a : n.args) call.args.push_back(renameTerm(a, r));
            copy.node = std::move(call);
          } else if constexpr (std::is_same_v<T, gcl::If>) {
            gcl::If i;
            for (const auto& b : n.branches) i.branches.push_back({renameTerm(b.guard, r), rename(b.body, r), b.span});
            copy.node = std::move(i);
          } else if constexpr (std::is_same_v<T, gcl::Do>) {
            gcl::Do d = n;
            d.branches.clear();
            for (const auto& b : n.branches) d.branches.push_back({renameTerm(b.guard, r), rename(b.body, r), b.span});
            d.invariant = renameTerm(n.invariant, r);
            d.bound = renameTerm(n.bound, r);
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

std::vector<wp::NameSort> introducedHoles(const gcl::Block& block) {
  std::vector<wp::NameSort> out;
  for (const auto& c : block) {
    if (const auto* h = std::get_if<gcl::HoleIntro>(&c.node)) {
      for (const auto& ns : h->holes)
        if (std::find(out.begin(), out.end(), ns) == out.end()) out.push_back(ns);
    } else if (const auto* call = std::get_if<gcl::Call>(&c.node)) {
      for (const auto& ns : introducedHoles(call->body))
        if (std::find(out.begin(), out.end(), ns) == out.end()) out.push_back(ns);
    }
  }
  return out;
}

}  // namespace tampc::runtime
