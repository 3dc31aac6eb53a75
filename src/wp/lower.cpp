// Lowering the checked AST to guarded commands (lower.h). Expects a unit frontend::checkUnit
// accepted; guarantees for every outline what wp/outline.h promises of its pieces and tree.
#include "wp/lower.h"

#include <algorithm>
#include <map>
#include <stdexcept>

#include "frontend/builtins.h"
#include "wp/defined.h"
#include "wp/initial.h"
#include "wp/print.h"
#include "wp/simplify.h"
#include "wp/subst.h"

namespace tampc::wp {

namespace ast = frontend::ast;
using frontend::DiagKind;

namespace {

Sort noneSort() { return Sort{BaseSort::None, false}; }

// The sort `none` gets where it stands: the optional version of what is expected there.
Sort optionalOf(Sort s) { return s.base == BaseSort::None || s.base == BaseSort::Error ? noneSort() : Sort{s.base, true}; }

std::string paramText(const ast::Param& p) {
  return std::string(p.isOut ? "out " : "") + (p.isHole ? "?" : "") + p.name + ": " + ast::sortName(p.sort.sort);
}

std::string signature(const std::string& name, const std::vector<ast::Param>& params) {
  std::string out = name + "(";
  for (std::size_t i = 0; i < params.size(); ++i) out += (i > 0 ? ", " : "") + paramText(params[i]);
  return out + ")";
}

class Lowerer {
 public:
  explicit Lowerer(frontend::Diagnostics& diags) : diags_(diags) {}

  // -------------------------------------------------------------------------------------------
  // Expressions

  Term expr(const ast::Expr& e, Sort expected = noneSort()) {
    return std::visit([&](const auto& node) { return lower(e, node, expected); }, e.node);
  }

  // -------------------------------------------------------------------------------------------
  // Declarations

  LoweredAction action(const ast::Decl& decl, const ast::ActionDecl& a) {
    LoweredAction out{decl.name, signature(decl.name, a.params), decl.span, {}};
    std::vector<NameSort> outHoles;
    for (const auto& p : a.params)
      if (p.isOut) outHoles.push_back({p.name, p.sort.sort});
    if (!outHoles.empty()) out.body.push_back(gcl::Command{decl.nameSpan, gcl::HoleIntro{outHoles}});
    actionBody(decl.name, a, out.body);
    return out;
  }

  LoweredProgram program(const ast::Decl& decl, const ast::ProgramDecl& p) {
    doIndex_ = 0;
    inProgram_ = true;
    assertIndex_ = 0;
    cutIndex_ = 0;
    callIndex_ = 0;
    resultSorts_.clear();
    for (const auto& r : p.results) resultSorts_[r.name] = r.sort.sort;
    LoweredProgram out{decl.name, signature(decl.name, p.params), {}};
    if (p.procedure) {
      out.procedure = true;
      std::string results;
      for (const auto& r : p.results) results += (results.empty() ? "" : ", ") + paramText(r);
      if (!p.results.empty()) out.signature += " returns (" + results + ")";
    }
    for (std::size_t i = 0; i < p.variables.size(); ++i) {
      const auto& state = std::get<ast::StateDecl>(p.variables[i]->node);
      out.signature += (i == 0 ? " var " : ", ") + p.variables[i]->name + ": ";
      for (const auto& s : state.argSorts) out.signature += ast::sortName(s.sort) + " -> ";
      out.signature += ast::sortName(state.result.sort);
    }
    std::vector<Term> pre, post;
    for (const auto& c : p.preconditions) pre.push_back(expr(*c, Sort{BaseSort::Bool, false}));
    for (const auto& c : p.postconditions) post.push_back(expr(*c, Sort{BaseSort::Bool, false}));
    out.spec.pre = mkAnd(std::move(pre));
    out.spec.post = mkAnd(std::move(post));
    out.spec.body = block(p.body);
    out.spec.span = decl.span;
    out.spec.preSpan = p.preconditions.empty() ? decl.nameSpan : p.preconditions.front()->span;
    out.spec.postSpan = p.postconditions.empty() ? decl.nameSpan : p.postconditions.front()->span;
    inProgram_ = false;
    return out;
  }

  LoweredOutline outline(const ast::Decl& decl, const ast::OutlineDecl& o) {
    LoweredOutline out;
    out.name = decl.name;
    out.signature = signature(decl.name, o.params);
    out.span = decl.span;
    for (const auto& p : o.params) out.params.push_back(OutlineParam{p.name, p.isOut, p.isHole, p.sort.sort, p.span});
    always_.clear();
    paths_.clear();
    std::vector<Term> finals;
    for (const auto& r : o.requirements) {
      Term c = expr(*r.condition, Sort{BaseSort::Bool, false});
      if (r.kind == ast::RequireKind::Always) {
        always_.push_back({c, r.span});
      } else if (r.kind == ast::RequireKind::Path) {
        paths_.push_back({c, r.span});
      } else {
        finals.push_back(c);
        out.finalParts.push_back({c, r.span, r.condition->span});
      }
    }
    out.final = mkAnd(std::move(finals));
    loopIndex_ = 0;
    ifIndex_ = 0;
    inOutline_ = true;
    pieces(o.body, {}, "", true, out.final, out.pieces, out.body);
    for (const auto& h : o.handlers) {
      OutlineHandler handler{h.when, h.action, {}, {}};
      std::string title = std::string(h.when == ast::HandlerWhen::Before ? "before " : "after ") + h.action + "(";
      for (const auto& p : h.patterns) {
        title += (handler.patterns.empty() ? "" : ", ") + std::string(p.isHole ? "?" : "") + p.name;
        handler.patterns.push_back(OutlinePattern{p.name, p.wildcard, p.isHole, p.span});
      }
      title += ")";
      loopIndex_ = 0;
      pieces(h.body, {}, title, false, trueTerm(), out.pieces, handler.body);
      out.handlers.push_back(std::move(handler));
    }
    always_.clear();
    paths_.clear();
    inOutline_ = false;
    return out;
  }

 private:
  struct Condition {
    Term term;
    Span span;
  };

  // --- expression cases ---

  Term lower(const ast::Expr&, const ast::IntLiteral& n, Sort) { return intConst(n.value); }
  Term lower(const ast::Expr&, const ast::BoolLiteral& b, Sort) { return boolConst(b.value); }
  Term lower(const ast::Expr&, const ast::NoneLiteral&, Sort expected) { return noneConst(optionalOf(expected)); }
  Term lower(const ast::Expr&, const ast::ErrorExpr&, Sort) {
    throw std::logic_error("lowering an expression the checker rejected");
  }

  Term lower(const ast::Expr& e, const ast::HoleRef& h, Sort) {
    auto it = holeEnv_.find(h.name);
    return it != holeEnv_.end() ? it->second : hole(h.name, e.sort);
  }

  Term local(const std::string& name, Sort sort) const {
    for (auto it = env_.rbegin(); it != env_.rend(); ++it)
      if (it->first == name) return it->second;
    return var(name, sort);
  }

  Term lower(const ast::Expr& e, const ast::NameRef& n, Sort) {
    switch (n.ref) {
      case ast::RefKind::Local: return local(n.name, e.sort);
      case ast::RefKind::State: return stateVar(n.initial ? initialSymbol(n.name) : n.name, e.sort);
      case ast::RefKind::Builtin: return app(SymbolKind::Builtin, n.name, {}, e.sort, n.builtin);
      case ast::RefKind::Predicate:
      case ast::RefKind::Function: return call(n.name, n.decl, {}, e.sort);
      default: throw std::logic_error("lowering an unresolved name");
    }
  }

  std::vector<Sort> paramSorts(const ast::Apply& a) const {
    std::vector<Sort> sorts;
    if (a.ref == ast::RefKind::Builtin) {
      for (auto s : frontend::builtinInfo(static_cast<frontend::Builtin>(a.builtin)).params) sorts.push_back(Sort{s, false});
    } else if (a.decl != nullptr) {
      std::visit(
          [&](const auto& d) {
            using T = std::decay_t<decltype(d)>;
            if constexpr (std::is_same_v<T, ast::StateDecl>) {
              for (const auto& s : d.argSorts) sorts.push_back(s.sort);
            } else if constexpr (std::is_same_v<T, ast::PredicateDecl> || std::is_same_v<T, ast::FunctionDecl>) {
              for (const auto& p : d.params) sorts.push_back(p.sort.sort);
            }
          },
          a.decl->node);
    }
    sorts.resize(a.args.size(), noneSort());
    return sorts;
  }

  Term lower(const ast::Expr& e, const ast::Apply& a, Sort) {
    if (a.ref == ast::RefKind::Builtin && a.builtin < 0)  // `ite(c, a, b)` (checker_expr.cpp)
      return ite(expr(*a.args[0], Sort{BaseSort::Bool, false}), expr(*a.args[1], e.sort), expr(*a.args[2], e.sort));
    std::vector<Sort> sorts = paramSorts(a);
    std::vector<Term> args;
    for (std::size_t i = 0; i < a.args.size(); ++i) args.push_back(expr(*a.args[i], sorts[i]));
    switch (a.ref) {
      case ast::RefKind::State:
        return app(SymbolKind::State, a.initial ? initialSymbol(a.callee) : a.callee, std::move(args), e.sort);
      case ast::RefKind::Builtin: return app(SymbolKind::Builtin, a.callee, std::move(args), e.sort, a.builtin);
      case ast::RefKind::Predicate:
      case ast::RefKind::Function: return call(a.callee, a.decl, std::move(args), e.sort);
      default: throw std::logic_error("lowering an unresolved application");
    }
  }

  // A predicate or defined function is a macro: its body with the parameters replaced by the
  // arguments (evaluated in the caller's scope, so the body sees only its parameters).
  Term call(const std::string& name, const ast::Decl* decl, std::vector<Term> args, Sort sort) {
    const ast::Expr* body = nullptr;
    const std::vector<ast::Param>* params = nullptr;
    if (const auto* p = decl ? std::get_if<ast::PredicateDecl>(&decl->node) : nullptr) {
      body = p->body.get();
      params = &p->params;
    } else if (const auto* f = decl ? std::get_if<ast::FunctionDecl>(&decl->node) : nullptr) {
      body = f->body.get();
      params = &f->params;
    }
    if (body == nullptr)  // an uninterpreted function
      return app(SymbolKind::Function, name, std::move(args), sort);
    std::vector<std::pair<std::string, Term>> saved;
    std::swap(saved, env_);
    for (std::size_t i = 0; i < params->size() && i < args.size(); ++i) env_.emplace_back((*params)[i].name, args[i]);
    auto savedHoles = std::move(holeEnv_);
    holeEnv_.clear();
    Term result = expr(*body, sort);
    env_ = std::move(saved);
    holeEnv_ = std::move(savedHoles);
    return result;
  }

  Term lower(const ast::Expr&, const ast::Unary& u, Sort) {
    Term operand = expr(*u.operand);
    return u.op == ast::UnaryOp::Not ? mkNot(std::move(operand)) : neg(std::move(operand));
  }

  Term lower(const ast::Expr&, const ast::Binary& b, Sort) {
    Term lhs, rhs;
    // `none` on one side of a comparison takes the sort of the other side.
    if (std::holds_alternative<ast::NoneLiteral>(b.lhs->node)) {
      rhs = expr(*b.rhs);
      lhs = expr(*b.lhs, rhs.sort());
    } else {
      lhs = expr(*b.lhs);
      rhs = expr(*b.rhs, lhs.sort());
    }
    switch (b.op) {
      case ast::BinaryOp::Mul: return mul(lhs, rhs);
      case ast::BinaryOp::Add: return add(lhs, rhs);
      case ast::BinaryOp::Sub: return sub(lhs, rhs);
      case ast::BinaryOp::Eq: return compare(Kind::Eq, lhs, rhs);
      case ast::BinaryOp::Ne: return compare(Kind::Ne, lhs, rhs);
      case ast::BinaryOp::Lt: return compare(Kind::Lt, lhs, rhs);
      case ast::BinaryOp::Le: return compare(Kind::Le, lhs, rhs);
      case ast::BinaryOp::Gt: return compare(Kind::Gt, lhs, rhs);
      case ast::BinaryOp::Ge: return compare(Kind::Ge, lhs, rhs);
      case ast::BinaryOp::And: return junction(Kind::And, lhs, rhs);
      case ast::BinaryOp::Or: return junction(Kind::Or, lhs, rhs);
      case ast::BinaryOp::Implies: return implies(lhs, rhs);
      case ast::BinaryOp::Iff: return iff(lhs, rhs);
      case ast::BinaryOp::Div: return intDiv(lhs, rhs);
      case ast::BinaryOp::Mod: return intMod(lhs, rhs);
    }
    throw std::logic_error("unknown binary operator");
  }

  // `a && b && c` parses as (a && b) && c; as a formula it is one conjunction of three.
  static Term junction(Kind kind, const Term& lhs, const Term& rhs) {
    std::vector<Term> args;
    for (const Term* side : {&lhs, &rhs}) {
      if (side->kind() == kind) args.insert(args.end(), side->args().begin(), side->args().end());
      else args.push_back(*side);
    }
    return kind == Kind::And ? mkAnd(std::move(args)) : mkOr(std::move(args));
  }

  // Binders enter scope; one is renamed where it would capture a variable of an inlined argument.
  std::vector<Binder> bind(const std::vector<ast::Binder>& binders) {
    std::vector<std::string> visibleFree;
    std::vector<std::string> shadowed;
    for (const auto& b : binders) shadowed.push_back(b.name);
    for (auto it = env_.rbegin(); it != env_.rend(); ++it) {
      if (std::find(shadowed.begin(), shadowed.end(), it->first) != shadowed.end()) continue;
      shadowed.push_back(it->first);  // an outer entry of the same name is not visible
      for (const auto& v : freeVars(it->second)) visibleFree.push_back(v.name);
    }
    std::vector<Binder> out;
    std::vector<std::string> taken = visibleFree;
    for (const auto& b : binders) taken.push_back(b.name);
    for (const auto& b : binders) {
      bool captures = std::find(visibleFree.begin(), visibleFree.end(), b.name) != visibleFree.end();
      std::string name = captures ? freshName(b.name, taken) : b.name;
      taken.push_back(name);
      out.push_back(Binder{name, b.sort.sort});
      env_.emplace_back(b.name, var(name, b.sort.sort));
    }
    return out;
  }

  void unbind(std::size_t count) { env_.resize(env_.size() - count); }

  Term lower(const ast::Expr&, const ast::Quantified& q, Sort) {
    std::vector<Binder> binders = bind(q.binders);
    Term body = expr(*q.body, Sort{BaseSort::Bool, false});
    unbind(binders.size());
    return quantified(q.quantifier == ast::Quantifier::Forall ? Kind::Forall : Kind::Exists, std::move(binders),
                      std::move(body));
  }

  // The bounds are read outside the variable's scope, the body inside it (wp/range.h).
  Term lower(const ast::Expr&, const ast::RangeQuantified& r, Sort) {
    static const Kind kinds[] = {Kind::Sum, Kind::Prod, Kind::Count, Kind::Min, Kind::Max};
    Term lo = expr(*r.lo, intSort()), hi = expr(*r.hi, intSort());
    std::vector<Binder> binders = bind({r.var});
    Term body = expr(*r.body, r.op == ast::RangeOp::Count ? boolSort() : intSort());
    unbind(binders.size());
    return rangeQuantifier(kinds[static_cast<int>(r.op)], std::move(lo), std::move(hi), binders.front(), std::move(body));
  }

  // -------------------------------------------------------------------------------------------
  // Statements

  gcl::Block block(const ast::Block& b) {
    gcl::Block out;
    for (const auto& s : b) stmt(*s, out);
    return out;
  }

  Term target(const ast::LValue& lv) {
    const auto* state = lv.decl ? std::get_if<ast::StateDecl>(&lv.decl->node) : nullptr;
    if (state == nullptr) {  // a program variable; a procedure's results have their declared sorts
      auto result = resultSorts_.find(lv.name);
      return var(lv.name, result != resultSorts_.end() ? result->second : Sort{BaseSort::Int, false});
    }
    std::vector<Term> args;
    for (std::size_t i = 0; i < lv.args.size(); ++i)
      args.push_back(expr(*lv.args[i], i < state->argSorts.size() ? state->argSorts[i].sort : noneSort()));
    return app(SymbolKind::State, lv.name, std::move(args), state->result.sort);
  }

  std::vector<gcl::Guarded> branches(const std::vector<ast::GuardedCommand>& gs) {
    std::vector<gcl::Guarded> out;
    for (const auto& g : gs) out.push_back(gcl::Guarded{expr(*g.guard, Sort{BaseSort::Bool, false}), block(g.body), g.span});
    return out;
  }

  void stmt(const ast::Stmt& s, gcl::Block& out) {
    std::visit([&](const auto& node) { lowerStmt(s, node, out); }, s.node);
  }

  void lowerStmt(const ast::Stmt& s, const ast::Skip&, gcl::Block& out) { out.push_back({s.span, gcl::Skip{}}); }
  void lowerStmt(const ast::Stmt& s, const ast::Abort&, gcl::Block& out) { out.push_back({s.span, gcl::Abort{}}); }

  // In a teaching program, `a div b` and `a mod b` must have a value where they are evaluated,
  // as Gries's wp(x := E, R) = domain(E) cand R[x := E]: an assert of `b != 0` (divisorsNonZero,
  // defined.h) before the statement that evaluates them. Outlines and actions need none: there
  // an undefined value makes its atoms false, and an effect's value is a requirement already
  // (definedEffect).
  void definedDivisions(const std::vector<Term>& evaluated, Span span, gcl::Block& out) {
    if (!inProgram_) return;
    std::vector<Term> parts;
    for (const auto& t : evaluated) parts.push_back(divisorsNonZero(t));
    Term condition = simplify(mkAnd(std::move(parts)));
    if (condition.isTrue()) return;
    out.push_back({span, gcl::Assert{gcl::AssertKind::Requires, condition, "divisor not 0"}});
  }

  static std::vector<Term> guardsOf(const std::vector<gcl::Guarded>& branches) {
    std::vector<Term> guards;
    for (const auto& b : branches) guards.push_back(b.guard);
    return guards;
  }

  void lowerStmt(const ast::Stmt& s, const ast::Assign& a, gcl::Block& out) {
    if (const auto* call = a.values.size() == 1 ? std::get_if<ast::Apply>(&a.values.front()->node) : nullptr;
        call != nullptr && call->ref == ast::RefKind::Procedure)
      return procedureCall(s, a, *call, out);
    gcl::Assign g;
    for (std::size_t i = 0; i < a.targets.size(); ++i) {
      g.targets.push_back(target(a.targets[i]));
      g.values.push_back(expr(*a.values[i], g.targets.back().sort()));
    }
    std::vector<Term> evaluated = g.values;
    for (const auto& t : g.targets)
      for (const auto& arg : t.args()) evaluated.push_back(arg);
    definedDivisions(evaluated, s.span, out);
    out.push_back({s.span, std::move(g)});
  }

  void lowerStmt(const ast::Stmt& s, const ast::ForallUpdate& u, gcl::Block& out) {
    std::vector<Binder> binders = bind(u.binders);
    Term guard = u.guard ? expr(*u.guard, Sort{BaseSort::Bool, false}) : trueTerm();
    Term t = target(u.target);
    Term value = expr(*u.value, t.sort());
    unbind(binders.size());
    // The update is a function of its binders only when the target's arguments are exactly them.
    std::vector<std::string> used;
    bool exact = t.kind() == Kind::App && t.arity() == binders.size();
    for (const auto& a : t.args()) {
      bool isBinder = a.kind() == Kind::Var && std::any_of(binders.begin(), binders.end(),
                                                           [&](const Binder& b) { return b.name == a.name(); });
      exact = exact && isBinder && std::find(used.begin(), used.end(), a.name()) == used.end();
      used.push_back(a.name());
    }
    if (!exact) {
      diags_.error(DiagKind::WpBadForallUpdate, u.target.span,
                   "the arguments of `{}` must be exactly the variables the `forall` binds, each once",
                   u.target.name);
      return;
    }
    out.push_back({s.span, gcl::ForallUpdate{std::move(binders), guard, t, value}});
  }

  // A program's `if` is Dijkstra's. An outline's is the solver's choice (gcl.h): n-1 hidden Bool
  // holes `?ifK_1`, ..., `?ifK_(n-1)` (K numbers the outline's `if`s in source order, handlers
  // included), where branch j < n is selected when `?ifK_j` holds and no earlier hole does, and
  // the last when none does; each guard is conjoined with its selector, so one value of the holes
  // enables at most one branch, and the model names the branch execution must take.
  void lowerStmt(const ast::Stmt& s, const ast::If& i, gcl::Block& out) {
    if (!inOutline_) {
      gcl::If dijkstra{branches(i.branches)};
      definedDivisions(guardsOf(dijkstra.branches), s.span, out);
      out.push_back({s.span, std::move(dijkstra)});
      return;
    }
    std::string name = "if" + std::to_string(++ifIndex_);
    gcl::If choice;
    choice.angelic = true;
    choice.branches = branches(i.branches);
    std::vector<NameSort> holes;
    std::vector<Term> notEarlier;
    for (std::size_t j = 0; j < choice.branches.size(); ++j) {
      std::vector<Term> selector = notEarlier;
      if (j + 1 < choice.branches.size()) {
        holes.push_back({name + "_" + std::to_string(j + 1), Sort{BaseSort::Bool, false}});
        Term pick = hole(holes.back().name, holes.back().sort);
        selector.push_back(pick);
        notEarlier.push_back(mkNot(pick));
      }
      if (!choice.branches[j].guard.isTrue()) selector.push_back(choice.branches[j].guard);
      choice.branches[j].guard = mkAnd(std::move(selector));
    }
    if (!holes.empty()) out.push_back({s.span, gcl::HoleIntro{std::move(holes)}});
    out.push_back({s.span, std::move(choice)});
  }

  void lowerStmt(const ast::Stmt& s, const ast::Do& d, gcl::Block& out) {
    gcl::Do loop;
    loop.index = ++doIndex_;
    if (!d.invariant) {
      diags_.error(DiagKind::WpMissingInvariant, s.span,
                   "this `do` loop needs an `invariant` (and a `decreases` bound for termination)");
      return;
    }
    loop.invariant = expr(*d.invariant, Sort{BaseSort::Bool, false});
    loop.invariantSpan = d.invariant->span;
    if (d.bound) {
      loop.bound = expr(*d.bound, Sort{BaseSort::Int, false});
      loop.boundSpan = d.bound->span;
    }
    loop.branches = branches(d.branches);
    // The guards are evaluated before every iteration: on entry, and again after each body.
    std::vector<Term> guards = guardsOf(loop.branches);
    definedDivisions(guards, s.span, out);
    for (auto& b : loop.branches) definedDivisions(guards, s.span, b.body);
    out.push_back({s.span, std::move(loop)});
  }

  void lowerStmt(const ast::Stmt& s, const ast::Call& c, gcl::Block& out) {
    const auto* a = c.decl ? std::get_if<ast::ActionDecl>(&c.decl->node) : nullptr;
    if (a == nullptr) throw std::logic_error("lowering a call of no action");
    gcl::Call call{c.action, {}, {}};
    std::vector<NameSort> newHoles;
    for (std::size_t i = 0; i < c.args.size() && i < a->params.size(); ++i) {
      call.args.push_back(expr(*c.args[i], a->params[i].sort.sort));
      if (a->params[i].isOut && call.args.back().kind() == Kind::Hole)
        newHoles.push_back({call.args.back().name(), call.args.back().sort()});
    }
    if (!newHoles.empty()) call.body.push_back({c.actionSpan, gcl::HoleIntro{newHoles}});
    if (c.where)
      call.body.push_back({c.where->span, gcl::Assert{gcl::AssertKind::Where, expr(*c.where, Sort{BaseSort::Bool, false}),
                                                      "`where` of the call"}});
    definedArguments(c, *a, call);
    // The action's body sees its parameters bound to the arguments, nothing of the caller.
    std::vector<std::pair<std::string, Term>> savedEnv;
    std::swap(savedEnv, env_);
    auto savedHoles = std::move(holeEnv_);
    holeEnv_.clear();
    for (std::size_t i = 0; i < call.args.size(); ++i) {
      if (a->params[i].isOut) holeEnv_[a->params[i].name] = call.args[i];
      else env_.emplace_back(a->params[i].name, call.args[i]);
    }
    gcl::Block inlined;
    actionBody(c.action, *a, inlined);
    env_ = std::move(savedEnv);
    holeEnv_ = std::move(savedHoles);
    // `require path` holds of every Path hole, from the moment the call's `requires` fix it.
    std::size_t effectsAt = 0;
    while (effectsAt < inlined.size() && std::holds_alternative<gcl::Assert>(inlined[effectsAt].node)) ++effectsAt;
    gcl::Block paths;
    for (const auto& h : newHoles) {
      if (h.sort.base != BaseSort::Path) continue;
      for (const auto& p : paths_) {
        Substitution rename;
        for (const auto& placeholder : holes(p.term)) rename.bindHole(placeholder.name, hole(h.name, h.sort));
        paths.push_back({p.span, gcl::Assert{gcl::AssertKind::Path, rename.apply(p.term), "`require path`"}});
      }
    }
    inlined.insert(inlined.begin() + static_cast<std::ptrdiff_t>(effectsAt), paths.begin(), paths.end());
    call.body.insert(call.body.end(), inlined.begin(), inlined.end());
    for (const auto& r : always_)
      call.body.push_back({r.span, gcl::Assert{gcl::AssertKind::Always, r.term, "`require always`"}});
    out.push_back({s.span, std::move(call)});
  }

  void lowerStmt(const ast::Stmt& s, const ast::Assert& a, gcl::Block& out) {
    Term condition = expr(*a.condition, Sort{BaseSort::Bool, false});
    if (a.intermediate) {
      out.push_back({s.span, gcl::Cut{condition, "assertion" + std::to_string(++cutIndex_)}});
      return;
    }
    out.push_back({s.span, gcl::Assert{gcl::AssertKind::Check, condition, "the assertion holds where it stands",
                                       "assert" + std::to_string(++assertIndex_)}});
  }

  // `x, y := p(e1, e2)`: p's precondition at the arguments, an assert with its own obligation,
  // then x and y get values of which p's `ensures` at the arguments is all that is known. The
  // contract is read with the parameters bound to the arguments (terms of the caller's state
  // before the call) and the results to placeholders no name of the caller's takes.
  void procedureCall(const ast::Stmt& s, const ast::Assign& a, const ast::Apply& call, gcl::Block& out) {
    const auto& p = std::get<ast::ProgramDecl>(call.decl->node);
    gcl::Havoc havoc;
    havoc.procedure = call.callee;
    for (std::size_t i = 0; i < call.args.size() && i < p.params.size(); ++i)
      havoc.args.push_back(expr(*call.args[i], p.params[i].sort.sort));
    std::vector<std::string> taken;
    for (const auto& arg : havoc.args)
      for (const auto& v : freeVars(arg)) taken.push_back(v.name);
    for (const auto& t : a.targets) taken.push_back(t.name);
    for (const auto& r : p.results) taken.push_back(r.name);
    for (const auto& q : p.params) taken.push_back(q.name);
    std::vector<std::pair<std::string, Term>> saved;
    std::swap(saved, env_);
    for (std::size_t i = 0; i < havoc.args.size(); ++i) env_.emplace_back(p.params[i].name, havoc.args[i]);
    Term pre = mkAnd(lowerAll(p.preconditions));
    for (std::size_t i = 0; i < p.results.size() && i < a.targets.size(); ++i) {
      std::string placeholder = freshName(p.results[i].name, taken);
      taken.push_back(placeholder);
      havoc.results.push_back(Binder{placeholder, p.results[i].sort.sort});
      havoc.targets.push_back(var(a.targets[i].name, p.results[i].sort.sort));
      env_.emplace_back(p.results[i].name, var(placeholder, p.results[i].sort.sort));
    }
    havoc.post = mkAnd(lowerAll(p.postconditions));
    env_ = std::move(saved);
    std::string name = "call" + std::to_string(++callIndex_);
    out.push_back({s.span, gcl::Assert{gcl::AssertKind::Check, pre,
                                       "the arguments meet the precondition of `" + call.callee + "`", name}});
    out.push_back({s.span, std::move(havoc)});
  }

  std::vector<Term> lowerAll(const std::vector<ast::ExprPtr>& conditions) {
    std::vector<Term> out;
    for (const auto& c : conditions) out.push_back(expr(*c, Sort{BaseSort::Bool, false}));
    return out;
  }

  void lowerStmt(const ast::Stmt&, const ast::Foreach&, gcl::Block&) {
    throw std::logic_error("a loop inside a piece; pieces() splits at loops");
  }
  void lowerStmt(const ast::Stmt&, const ast::WhileExists&, gcl::Block&) {
    throw std::logic_error("a loop inside a piece; pieces() splits at loops");
  }

  void actionBody(const std::string& name, const ast::ActionDecl& a, gcl::Block& out) {
    for (const auto& r : a.preconditions)
      out.push_back({r.span, gcl::Assert{gcl::AssertKind::Requires, expr(*r.condition, Sort{BaseSort::Bool, false}),
                                         "`requires` of `" + name + "`"}});
    for (const auto& s : a.effects) {
      gcl::Block effect;
      stmt(*s, effect);
      definedEffect(name, effect, s->span, out);
      out.insert(out.end(), std::make_move_iterator(effect.begin()), std::make_move_iterator(effect.end()));
    }
  }

  // A call passes values: an argument that may be undefined (`route(a, b)` between bases no path
  // joins, `loc(o)` of an object in the hand, an overflow) makes `e == e`, true exactly when e
  // is defined, a requirement of the call at the argument, so that "no plan" names it and a plan
  // never records a step without its argument's value. Out-holes get their values from the
  // search, and Bool arguments always have one (docs/language.md, "Undefined values").
  void definedArguments(const ast::Call& c, const ast::ActionDecl& a, gcl::Call& call) {
    for (std::size_t i = 0; i < call.args.size(); ++i) {
      const Term& value = call.args[i];
      if (a.params[i].isOut || value.isBool() || provablyDefined(value)) continue;
      call.body.push_back({c.args[i]->span, gcl::Assert{gcl::AssertKind::Requires, eq(value, value),
                                                        "the argument `" + a.params[i].name + "` of `" + c.action +
                                                            "`, which must have a value,"}});
    }
  }

  // An effect's arithmetic must have a value (docs/language.md, "Undefined values"): for each
  // value that may overflow, `e == e` (true exactly when e is defined) is a requirement of the
  // call, at the effect's line, so that a plan never drives state into an overflow and "no
  // plan" names the effect. Checked before the effects of the statement, in the state they read.
  static bool hasArithmetic(const Term& t) {
    bool found = false;
    walk(t, [&](const Term& u) {
      if (u.kind() == Kind::Add || u.kind() == Kind::Sub || u.kind() == Kind::Mul || u.kind() == Kind::Neg ||
          u.kind() == Kind::Div || u.kind() == Kind::Mod)
        found = true;
      return !found;
    });
    return found;
  }
  void definedEffect(const std::string& action, const gcl::Block& effect, Span span, gcl::Block& out) {
    const std::string origin = "the effect of `" + action + "`, whose arithmetic must not overflow 64 bits";
    auto require = [&](const Term& value, const std::vector<Binder>& binders, const Term& guard) {
      if (value.isBool() || provablyDefined(value) || !hasArithmetic(value)) return;
      bool divides = !divisorsNonZero(value).isTrue();
      Term condition = eq(value, value);
      if (!binders.empty()) condition = forall(binders, guard.isTrue() ? condition : implies(guard, condition));
      out.push_back({span, gcl::Assert{gcl::AssertKind::Requires, condition, origin + (divides ? " or divide by 0," : ",")}});
    };
    for (const auto& c : effect) {
      if (const auto* a = std::get_if<gcl::Assign>(&c.node)) {
        for (const auto& v : a->values) require(v, {}, trueTerm());
        for (const auto& t : a->targets)
          for (const auto& arg : t.args()) require(arg, {}, trueTerm());
      } else if (const auto* u = std::get_if<gcl::ForallUpdate>(&c.node)) {
        require(u->value, u->binders, u->guard);
      }
    }
  }

  // -------------------------------------------------------------------------------------------
  // Outline pieces

  std::string lineOf(Span span) const {
    if (!span.valid()) return "";
    return "line " + std::to_string(diags_.sources().file(span.file).lineCol(span.begin).line);
  }

  // Cuts `b` at its loops into `out`, and records in `tree` the steps (by their index in `out`)
  // and the loops. `prefix` starts the first piece (a `while exists` iteration's holes and
  // condition); `context` names the enclosing loop or handler.
  void pieces(const ast::Block& b, gcl::Block prefix, const std::string& context, bool top, const Term& finalPost,
              std::vector<OutlinePiece>& out, OutlineBlock& tree) {
    gcl::Block current = std::move(prefix);
    Span currentSpan;
    auto titled = [&](const std::string& what) { return context.empty() ? what : context + ", " + what; };
    auto flush = [&](bool last) {
      // After a final loop, `require final` still has to hold: it gets a piece of its own, for
      // the wp report (the tree carries `final` itself, so the piece is not in it).
      if (current.empty() && top && last && !finalPost.isTrue()) {
        out.push_back(OutlinePiece{"at the end", Span{}, {}, finalPost});
        return;
      }
      if (current.empty()) return;
      tree.push_back(OutlineStmt{OutlineSteps{out.size()}});
      std::string what = top ? "steps from " + lineOf(currentSpan) : context.empty() ? "body" : "";
      out.push_back(OutlinePiece{what.empty() ? context : titled(what), currentSpan, std::move(current),
                                 top && last ? finalPost : trueTerm()});
      current.clear();
      currentSpan = Span{};
    };
    // The wp report's name of a loop's pieces: its number in the outline or handler, its line,
    // then the loop's one title.
    auto heading = [&](const ast::Stmt& s, const std::string& title) {
      return titled("loop " + std::to_string(++loopIndex_) + " (" + lineOf(s.span) + "): " + title);
    };
    // Loops are built in place: moving a filled loop into the variant trips GCC 12's
    // -Wmaybe-uninitialized (a false positive in <variant>).
    for (const auto& s : b) {
      if (const auto* f = std::get_if<ast::Foreach>(&s->node)) {
        flush(false);
        auto& loop = std::get<OutlineForeach>(tree.emplace_back(OutlineStmt{OutlineForeach{}}).node);
        std::vector<Binder> bound = bind({f->var});
        loop.var = bound.front().name;  // what the body's terms call the element
        loop.sort = bound.front().sort;
        loop.where = f->where ? expr(*f->where, Sort{BaseSort::Bool, false}) : trueTerm();
        loop.title = "foreach " + loop.var + " in " + printSort(loop.sort) + (f->where ? " where " + print(loop.where) : "");
        loop.span = s->span;
        pieces(f->body, {}, heading(*s, loop.title), false, trueTerm(), out, loop.body);
        unbind(1);
      } else if (const auto* w = std::get_if<ast::WhileExists>(&s->node)) {
        flush(false);
        auto& loop = std::get<OutlineWhile>(tree.emplace_back(OutlineStmt{OutlineWhile{}}).node);
        std::string binders;
        for (const auto& h : w->holes) {
          loop.holes.push_back({h.name, h.sort.sort});
          binders += (binders.empty() ? "?" : ", ?") + h.name + ": " + printSort(h.sort.sort);
        }
        loop.condition = expr(*w->condition, Sort{BaseSort::Bool, false});
        loop.title = "while exists " + binders + ". " + print(loop.condition);
        loop.span = s->span;
        gcl::Block start{
            {s->span, gcl::HoleIntro{loop.holes}},
            {w->condition->span, gcl::Assert{gcl::AssertKind::LoopCondition, loop.condition, "loop condition"}}};
        pieces(w->body, std::move(start), heading(*s, loop.title), false, trueTerm(), out, loop.body);
      } else {
        if (!currentSpan.valid()) currentSpan = s->span;
        stmt(*s, current);
      }
    }
    flush(true);
  }

  frontend::Diagnostics& diags_;
  std::vector<std::pair<std::string, Term>> env_;  // locals to their terms, innermost last
  std::map<std::string, Term> holeEnv_;            // an inlined action's `out` holes
  std::vector<Condition> always_;
  std::vector<Condition> paths_;
  int doIndex_ = 0;
  int assertIndex_ = 0;  // a program's `assert`s, intermediate assertions and procedure calls so far,
  int cutIndex_ = 0;     // which name their obligations
  int callIndex_ = 0;
  std::map<std::string, Sort> resultSorts_;  // the results of the procedure being lowered
  int loopIndex_ = 0;
  int ifIndex_ = 0;         // the outline's `if`s so far, which name their choice holes
  bool inOutline_ = false;  // an `if` here is the solver's choice, not Dijkstra's
  bool inProgram_ = false;  // a teaching program: `div` and `mod` bring a definedness assert
};

}  // namespace

LoweredUnit lowerUnit(const ast::Unit& unit, frontend::Diagnostics& diags) {
  Lowerer lowerer(diags);
  LoweredUnit out;
  for (const auto& module : unit.modules)
    for (const auto& decl : module.decls)
      if (const auto* axiom = std::get_if<ast::AxiomDecl>(&decl->node))
        out.axioms.push_back(lowerer.expr(*axiom->body, Sort{BaseSort::Bool, false}));
  for (const auto& decl : unit.root().decls) {
    if (const auto* a = std::get_if<ast::ActionDecl>(&decl->node)) out.actions.push_back(lowerer.action(*decl, *a));
    else if (const auto* o = std::get_if<ast::OutlineDecl>(&decl->node)) out.outlines.push_back(lowerer.outline(*decl, *o));
    else if (const auto* p = std::get_if<ast::ProgramDecl>(&decl->node)) out.programs.push_back(lowerer.program(*decl, *p));  // and procedures
  }
  return out;
}

}  // namespace tampc::wp
