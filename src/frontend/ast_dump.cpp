// `tampc parse --dump-ast`: one node per line, indented by depth, each with its span as
// `[line:col-line:col]` (end exclusive). The format is canonical so golden files stay stable.
#include <sstream>

#include "frontend/frontend.h"

namespace tampc::frontend {

using namespace ast;

namespace {

class Dumper {
 public:
  Dumper(const SourceManager& sources, std::ostringstream& out) : sources_(sources), out_(out) {}

  void module(const Module& m) {
    line(0, fmt::format("module \"{}\"", sources_.file(m.file).path()), {});
    for (const auto& decl : m.decls) this->decl(1, *decl);
  }

 private:
  std::string where(Span span) const {
    if (!span.valid()) return "";
    const SourceFile& file = sources_.file(span.file);
    LineCol from = file.lineCol(span.begin), to = file.lineCol(span.end);
    return fmt::format(" [{}:{}-{}:{}]", from.line, from.column, to.line, to.column);
  }
  void line(int depth, const std::string& text, Span span) {
    out_ << std::string(static_cast<std::size_t>(depth) * 2, ' ') << text << where(span) << "\n";
  }
  static std::string sortText(const SortRef& ref) {
    return ref.sort.base == BaseSort::Error ? ref.written + " (unknown)" : sortName(ref.sort);
  }

  void params(int depth, const std::vector<Param>& ps) {
    for (const auto& p : ps)
      line(depth, fmt::format("param {}{}{}: {}", p.isOut ? "out " : "", p.isHole ? "?" : "", p.name, sortText(p.sort)),
           p.span);
  }
  void binders(int depth, const std::vector<Binder>& bs) {
    for (const auto& b : bs)
      line(depth, fmt::format("bind {}{}: {}", b.isHole ? "?" : "", b.name, sortText(b.sort)), b.span);
  }

  void decl(int depth, const Decl& d) {
    std::visit([&](const auto& node) { declNode(depth, d, node); }, d.node);
  }
  void declNode(int depth, const Decl& d, const Import& node) {
    line(depth, fmt::format("import \"{}\"", node.path), d.span);
  }
  void declNode(int depth, const Decl& d, const StateDecl& node) {
    std::string sorts;
    for (const auto& s : node.argSorts) sorts += (sorts.empty() ? "" : ", ") + sortText(s);
    line(depth, fmt::format("state {}: {}{}", d.name, sorts.empty() ? "" : sorts + " -> ", sortText(node.result)), d.span);
  }
  void declNode(int depth, const Decl& d, const PredicateDecl& node) {
    line(depth, fmt::format("predicate {}", d.name), d.span);
    params(depth + 1, node.params);
    expr(depth + 1, *node.body);
  }
  void declNode(int depth, const Decl& d, const FunctionDecl& node) {
    line(depth, fmt::format("function {}: {}", d.name, sortText(node.result)), d.span);
    params(depth + 1, node.params);
    if (node.body) expr(depth + 1, *node.body);
  }
  void declNode(int depth, const Decl& d, const AxiomDecl& node) {
    line(depth, d.name.empty() ? "axiom" : fmt::format("axiom {}", d.name), d.span);
    expr(depth + 1, *node.body);
  }
  void declNode(int depth, const Decl& d, const ActionDecl& node) {
    line(depth, fmt::format("action {}", d.name), d.span);
    params(depth + 1, node.params);
    for (const auto& r : node.preconditions) {
      line(depth + 1, "requires", r.span);
      expr(depth + 2, *r.condition);
    }
    line(depth + 1, "effects", {});
    block(depth + 2, node.effects);
  }
  void declNode(int depth, const Decl& d, const OutlineDecl& node) {
    line(depth, fmt::format("outline {}", d.name), d.span);
    params(depth + 1, node.params);
    for (const auto& r : node.requirements) {
      line(depth + 1, fmt::format("require {}", requireKindSpelling(r.kind)), r.span);
      expr(depth + 2, *r.condition);
    }
    for (const auto& h : node.handlers) {
      std::string patterns;
      for (const auto& p : h.patterns) patterns += (patterns.empty() ? "" : ", ") + std::string(p.isHole ? "?" : "") + p.name;
      line(depth + 1, fmt::format("{} {}({})", h.when == HandlerWhen::Before ? "before" : "after", h.action, patterns), h.span);
      block(depth + 2, h.body);
    }
    line(depth + 1, "body", {});
    block(depth + 2, node.body);
  }
  void declNode(int depth, const Decl& d, const ProgramDecl& node) {
    line(depth, fmt::format("{} {}", node.procedure ? "procedure" : "program", d.name), d.span);
    params(depth + 1, node.params);
    for (const auto& v : node.variables) {
      const auto& state = std::get<StateDecl>(v->node);
      line(depth + 1, fmt::format("var {}: {}{}", v->name, state.argSorts.empty() ? "" : sortText(state.argSorts[0]) + " -> ",
                                  sortText(state.result)),
           v->span);
    }
    if (node.procedure) {
      line(depth + 1, "returns", {});
      params(depth + 2, node.results);
    }
    for (const auto& r : node.preconditions) {
      line(depth + 1, "requires", {});
      expr(depth + 2, *r);
    }
    for (const auto& e : node.postconditions) {
      line(depth + 1, "ensures", {});
      expr(depth + 2, *e);
    }
    line(depth + 1, "body", {});
    block(depth + 2, node.body);
  }
  static std::string point(const std::optional<Point>& p) {
    return p ? fmt::format(" at ({}, {})", p->x, p->y) : "";
  }
  void declNode(int depth, const Decl& d, const DomainDecl& node) {
    line(depth, fmt::format("domain {}", d.name), d.span);
    for (const auto& item : node.items) {
      std::string text = std::visit(
          [&](const auto& i) -> std::string {
            using T = std::decay_t<decltype(i)>;
            if constexpr (std::is_same_v<T, RegionItem>) return fmt::format("region {}{}", i.name, point(i.at));
            else if constexpr (std::is_same_v<T, AreaItem>) return fmt::format("area {}", i.name);
            else if constexpr (std::is_same_v<T, BaseItem>) return fmt::format("base {} in {}{}", i.name, i.region, point(i.at));
            else if constexpr (std::is_same_v<T, SlotItem>) return fmt::format("slot {} at {}{}", i.name, i.base, point(i.at));
            else if constexpr (std::is_same_v<T, PathItem>) {
              std::string crosses;
              for (const auto& a : i.crosses) crosses += (crosses.empty() ? " crosses " : ", ") + a;
              return fmt::format("path {} -- {} length {}{}", i.from, i.to, i.length, crosses);
            } else return fmt::format("blocks {} -> {}", i.blocker, i.blocked);
          },
          item.node);
      line(depth + 1, text, item.span);
    }
  }
  void declNode(int depth, const Decl& d, const SceneDecl& node) {
    line(depth, fmt::format("scene {} of {}", d.name, node.domain), d.span);
    for (const auto& item : node.items) {
      if (const auto* robot = std::get_if<RobotItem>(&item.node)) {
        line(depth + 1, fmt::format("robot at {}", robot->base), item.span);
      } else if (const auto* object = std::get_if<ObjectItem>(&item.node)) {
        std::string attrs;
        for (const auto& a : object->attributes) attrs += fmt::format(" {} {}", a.name, a.value);
        line(depth + 1, fmt::format("object {} {}{}", object->name, object->slot ? "at " + *object->slot : "held", attrs),
             item.span);
      }
    }
  }

  void block(int depth, const Block& b) {
    for (const auto& s : b) stmt(depth, *s);
  }
  void lvalue(int depth, const LValue& target) {
    line(depth, fmt::format("target {}", target.name), target.span);
    for (const auto& a : target.args) expr(depth + 1, *a);
  }
  void guarded(int depth, const GuardedCommand& g) {
    line(depth, "guard", g.span);
    expr(depth + 1, *g.guard);
    block(depth + 1, g.body);
  }
  void stmt(int depth, const Stmt& s) {
    std::visit(
        [&](const auto& node) {
          using T = std::decay_t<decltype(node)>;
          if constexpr (std::is_same_v<T, Skip>) {
            line(depth, "skip", s.span);
          } else if constexpr (std::is_same_v<T, Abort>) {
            line(depth, "abort", s.span);
          } else if constexpr (std::is_same_v<T, Assign>) {
            line(depth, "assign", s.span);
            for (const auto& t : node.targets) lvalue(depth + 1, t);
            for (const auto& v : node.values) expr(depth + 1, *v);
          } else if constexpr (std::is_same_v<T, ForallUpdate>) {
            line(depth, "forall-update", s.span);
            binders(depth + 1, node.binders);
            if (node.guard) {
              line(depth + 1, "when", {});
              expr(depth + 2, *node.guard);
            }
            lvalue(depth + 1, node.target);
            expr(depth + 1, *node.value);
          } else if constexpr (std::is_same_v<T, Call>) {
            line(depth, fmt::format("call {}", node.action), s.span);
            for (const auto& a : node.args) expr(depth + 1, *a);
            if (node.where) {
              line(depth + 1, "where", {});
              expr(depth + 2, *node.where);
            }
          } else if constexpr (std::is_same_v<T, If>) {
            line(depth, "if", s.span);
            for (const auto& g : node.branches) guarded(depth + 1, g);
          } else if constexpr (std::is_same_v<T, Do>) {
            line(depth, "do", s.span);
            if (node.invariant) {
              line(depth + 1, "invariant", {});
              expr(depth + 2, *node.invariant);
            }
            if (node.bound) {
              line(depth + 1, "decreases", {});
              expr(depth + 2, *node.bound);
            }
            for (const auto& g : node.branches) guarded(depth + 1, g);
          } else if constexpr (std::is_same_v<T, Foreach>) {
            line(depth, fmt::format("foreach {}: {}", node.var.name, sortText(node.var.sort)), s.span);
            if (node.where) {
              line(depth + 1, "where", {});
              expr(depth + 2, *node.where);
            }
            block(depth + 1, node.body);
          } else if constexpr (std::is_same_v<T, WhileExists>) {
            line(depth, "while-exists", s.span);
            binders(depth + 1, node.holes);
            expr(depth + 1, *node.condition);
            block(depth + 1, node.body);
          } else if constexpr (std::is_same_v<T, Assert>) {
            line(depth, node.intermediate ? "assertion" : "assert", s.span);
            expr(depth + 1, *node.condition);
          }
        },
        s.node);
  }

  void expr(int depth, const Expr& e) {
    std::visit(
        [&](const auto& node) {
          using T = std::decay_t<decltype(node)>;
          if constexpr (std::is_same_v<T, IntLiteral>) {
            line(depth, fmt::format("int {}", node.value), e.span);
          } else if constexpr (std::is_same_v<T, BoolLiteral>) {
            line(depth, node.value ? "true" : "false", e.span);
          } else if constexpr (std::is_same_v<T, NoneLiteral>) {
            line(depth, "none", e.span);
          } else if constexpr (std::is_same_v<T, HoleRef>) {
            line(depth, fmt::format("hole ?{}", node.name), e.span);
          } else if constexpr (std::is_same_v<T, NameRef>) {
            line(depth, node.initial ? fmt::format("name initial({})", node.name) : fmt::format("name {}", node.name), e.span);
          } else if constexpr (std::is_same_v<T, Apply>) {
            line(depth, node.initial ? fmt::format("apply initial({})", node.callee) : fmt::format("apply {}", node.callee), e.span);
            for (const auto& a : node.args) expr(depth + 1, *a);
          } else if constexpr (std::is_same_v<T, Unary>) {
            line(depth, fmt::format("unary {}", opSpelling(node.op)), e.span);
            expr(depth + 1, *node.operand);
          } else if constexpr (std::is_same_v<T, Binary>) {
            line(depth, fmt::format("binary {}", opSpelling(node.op)), e.span);
            expr(depth + 1, *node.lhs);
            expr(depth + 1, *node.rhs);
          } else if constexpr (std::is_same_v<T, Quantified>) {
            line(depth, quantifierSpelling(node.quantifier), e.span);
            binders(depth + 1, node.binders);
            expr(depth + 1, *node.body);
          } else if constexpr (std::is_same_v<T, RangeQuantified>) {
            line(depth, rangeOpSpelling(node.op), e.span);
            binders(depth + 1, std::vector<Binder>{node.var});
            expr(depth + 1, *node.lo);
            expr(depth + 1, *node.hi);
            expr(depth + 1, *node.body);
          } else {
            line(depth, "error", e.span);
          }
        },
        e.node);
  }

  const SourceManager& sources_;
  std::ostringstream& out_;
};

}  // namespace

std::string dumpAst(const Module& module, const SourceManager& sources) {
  std::ostringstream out;
  Dumper(sources, out).module(module);
  return out.str();
}

}  // namespace tampc::frontend
