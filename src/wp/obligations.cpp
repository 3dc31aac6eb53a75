#include "wp/obligations.h"

#include <algorithm>
#include <map>
#include <string>
#include <tuple>

#include "wp/limits.h"
#include "wp/passive.h"
#include "wp/simplify.h"
#include "wp/subst.h"

namespace tampc::wp {

namespace {

// `hypothesis ⇒ goal` with both sides simplified on their own: the goal is not simplified under
// the hypothesis, so the claim still shows what has to be proved (Z3 decides it, not us).
Term claimOf(const Term& hypothesis, const Term& goal) {
  Term h = simplify(hypothesis);
  Term g = simplify(goal);
  if (h.isFalse() || g.isTrue()) return trueTerm();
  if (h.isTrue()) return g;
  return implies(h, g);
}

// Builds one obligation `hypothesis ⇒ wp(block, post)`, recording its derivation when asked.
// Loops met inside `block` put their own obligations into `nested`.
class Builder {
 public:
  Builder(const WpContext& parent, std::vector<Obligation>& nested) : parent_(parent), nested_(nested) {}

  Obligation make(std::string name, std::string equation, std::string description, const Term& hypothesis,
                  const gcl::Block& block, const Term& post, Span span) {
    Obligation o{std::move(name), std::move(equation), std::move(description), Term{}, span, {}, 0};
    WpContext ctx = parent_;  // the same form and limits
    ctx.steps = parent_.steps != nullptr ? &o.steps : nullptr;
    ctx.obligations = &nested_;
    std::vector<PendingAssert> asserts;  // those of `block` that reach its start are claims from `hypothesis`
    ctx.asserts = &asserts;
    Term goal = wp(block, post, ctx);
    o.formula = close(hypothesis, goal);
    for (auto& a : asserts) closeAssert(a, hypothesis, a.formula, ctx);
    o.parts.hypothesis = hypothesis;
    o.parts.body = block;
    o.parts.goal = post;
    return o;
  }

  Obligation claim(std::string name, std::string equation, std::string description, const Term& hypothesis,
                   const Term& goal, Span span) {
    Obligation o{std::move(name), std::move(equation), std::move(description), close(hypothesis, goal), span, {}, 0};
    o.parts.hypothesis = hypothesis;
    o.parts.goal = goal;
    return o;
  }

 private:
  Term close(const Term& hypothesis, const Term& goal) const { return parent_.simplify ? claimOf(hypothesis, goal) : implies(hypothesis, goal); }

  const WpContext& parent_;
  std::vector<Obligation>& nested_;
};

const gcl::If* soleIf(const gcl::Block& block) {
  if (block.size() != 1) return nullptr;
  return std::get_if<gcl::If>(&block.front().node);
}

// P ∧ B ⇒ wp(S, P), split at an `if` the way the thesis splits (2.60) into (2.61)-(2.63).
void preserve(Builder& builder, const std::string& name, const Term& hypothesis, const gcl::Block& body,
              const Term& invariant, Span span, const char* equation, std::vector<Obligation>& out) {
  if (const gcl::If* inner = soleIf(body)) {
    out.push_back(builder.claim(name + ".guards", "2.61", "some guard of the `if` holds (it does not abort)",
                                hypothesis, gcl::guardsDisjunction(inner->branches), body.front().span));
    for (std::size_t k = 0; k < inner->branches.size(); ++k) {
      const gcl::Guarded& branch = inner->branches[k];
      preserve(builder, name + "." + std::to_string(k + 1), mkAnd(hypothesis, branch.guard), branch.body, invariant,
               branch.span, k == 0 ? "2.62" : "2.63", out);
    }
    return;
  }
  out.push_back(builder.make(name, equation, "the body keeps the invariant", hypothesis, body, invariant, span));
}

// Obligations of this loop get its index and its place; those of loops nested in it keep theirs,
// and those of its asserts and intermediate assertions keep their places. Each of the loop's own
// is told what its goal is, for the counterexample's words (explain.h).
void markLoop(std::vector<Obligation>& out, std::size_t first, const gcl::Do& loop, Span loopSpan,
              const std::string& ghost = {}) {
  const std::string prefix = "loop" + std::to_string(loop.index) + ".";
  for (std::size_t i = first; i < out.size(); ++i) {
    Obligation& o = out[i];
    if (o.loop != 0) continue;
    o.loop = loop.index;
    if (o.position == 0) o.position = loopSpan.begin;
    if (!o.name.starts_with(prefix)) continue;  // an assert or assertion in the body: its own words
    std::string kind = o.name.substr(prefix.size());
    if (kind == "exit") {
      o.parts.what = "the loop's postcondition";
    } else if (kind.ends_with("guards")) {
      o.parts.what = "the disjunction of the guards";
      o.parts.goalSpan = o.span;
    } else if (kind.starts_with("preserve")) {
      o.parts.what = "the invariant";
      o.parts.goalSpan = loop.invariantSpan;
    } else {  // bound, decrease
      o.parts.what = "the bound's condition";
      o.parts.goalSpan = loop.boundSpan;
      o.parts.bound = loop.bound;
      if (kind == "decrease") o.parts.ghost = ghost;
    }
  }
}

}  // namespace

void assignedTargets(const gcl::Block& block, std::vector<Term>& out) {
  auto add = [&](const Term& target) {
    bool seen = std::any_of(out.begin(), out.end(),
                            [&](const Term& t) { return t.kind() == target.kind() && t.name() == target.name(); });
    if (!seen) out.push_back(target);
  };
  auto guarded = [&](const std::vector<gcl::Guarded>& branches) {
    for (const auto& b : branches) assignedTargets(b.body, out);
  };
  for (const auto& c : block) {
    std::visit(
        [&](const auto& n) {
          using T = std::decay_t<decltype(n)>;
          if constexpr (std::is_same_v<T, gcl::Assign> || std::is_same_v<T, gcl::Havoc>) {
            for (const auto& t : n.targets) add(t);
          } else if constexpr (std::is_same_v<T, gcl::ForallUpdate>) {
            add(n.target);
          } else if constexpr (std::is_same_v<T, gcl::Call>) {
            assignedTargets(n.body, out);
          } else if constexpr (std::is_same_v<T, gcl::If> || std::is_same_v<T, gcl::Do>) {
            guarded(n.branches);
          }
        },
        c.node);
  }
}

Term framedLoop(const gcl::Do& loop, const Term& post) {
  std::vector<Term> targets;
  for (const auto& b : loop.branches) assignedTargets(b.body, targets);
  Term exit = implies(mkAnd(loop.invariant, mkNot(gcl::guardsDisjunction(loop.branches))), post);
  std::vector<std::string> taken = namesIn({gcl::Command{Span{}, loop}});
  for (const auto& v : freeVars(post)) taken.push_back(v.name);
  for (const auto& u : symbols(post)) taken.push_back(u.name);
  for (const auto& u : symbols(loop.invariant)) taken.push_back(u.name);
  std::vector<Binder> binders;
  Substitution fresh;
  for (const auto& t : targets) {
    if (t.kind() == Kind::Var) {
      binders.push_back(Binder{t.name(), t.sort()});
      continue;
    }
    std::string name = freshName(t.name(), taken);
    taken.push_back(name);
    if (t.arity() == 0) {
      binders.push_back(Binder{name, t.sort()});
      fresh.update(StateUpdate{t.name(), {}, {}, Term{}, var(name, t.sort())});
      continue;
    }
    // f(x1, ..., xn) := f'(x1, ..., xn) everywhere: f' is a new, unconstrained function.
    std::vector<Binder> xs;
    std::vector<Term> args;
    for (std::size_t k = 0; k < t.arity(); ++k) {
      std::string x = freshName("x", taken);
      taken.push_back(x);
      xs.push_back(Binder{x, t.arg(k).sort()});
      args.push_back(var(x, t.arg(k).sort()));
    }
    fresh.update(StateUpdate{t.name(), xs, args, trueTerm(), app(SymbolKind::State, name, args, t.sort())});
  }
  Term body = fresh.empty() ? exit : fresh.apply(exit);
  Term framed = binders.empty() ? body : forall(std::move(binders), body);
  return mkAnd(loop.invariant, framed);
}

void addLoopObligations(const gcl::Do& loop, Span loopSpan, const Term& post, WpContext& context) {
  std::vector<Obligation>& out = *context.obligations;
  std::size_t first = out.size();
  const std::string prefix = "loop" + std::to_string(loop.index);
  const Term& p = loop.invariant;
  Term bb = gcl::guardsDisjunction(loop.branches);
  Term pAndBB = mkAnd(p, bb);
  Builder builder(context, out);
  Span invariantSpan = loop.invariantSpan.valid() ? loop.invariantSpan : loopSpan;

  out.push_back(builder.make(prefix + ".exit", "2.57", "on exit the invariant and the negated guard give what follows the loop",
                             mkAnd(p, mkNot(bb)), {}, post, loopSpan));

  if (loop.branches.size() == 1) {
    preserve(builder, prefix + ".preserve", pAndBB, loop.branches.front().body, p, invariantSpan, "2.60", out);
  } else {
    for (std::size_t j = 0; j < loop.branches.size(); ++j)
      preserve(builder, prefix + ".preserve." + std::to_string(j + 1), mkAnd(p, loop.branches[j].guard),
               loop.branches[j].body, p, loop.branches[j].span, "2.60", out);
  }

  if (loop.bound.isNull()) {
    markLoop(out, first, loop, loopSpan);
    return;
  }
  Span boundSpan = loop.boundSpan.valid() ? loop.boundSpan : loopSpan;
  const Term& t = loop.bound;
  out.push_back(builder.claim(prefix + ".bound", "2.64", "the bound is non-negative while the loop runs", pAndBB,
                              compare(Kind::Ge, t, intConst(0)), boundSpan));

  // wp("t0 := t; IF", t < t0) with t0 a name the loop does not use. t0 is a ghost no statement
  // assigns, so a loop nested in the body stands for its framed form here (the frame carries t0
  // and whatever else it leaves alone across it); its own obligations were met in `preserve`.
  std::vector<std::string> taken = namesIn({gcl::Command{loopSpan, loop}});
  for (const auto& v : freeVars(post)) taken.push_back(v.name);
  Term t0 = var(freshName("t0", taken), intSort());
  gcl::Block decrease{gcl::Command{boundSpan, gcl::Assign{{t0}, {t}}}, gcl::Command{loopSpan, gcl::If{loop.branches}}};
  WpContext framing = context;
  framing.frameLoops = true;  // and the asserts of the body are assumed: `preserve` proves them
  Builder decreaseBuilder(framing, out);
  out.push_back(decreaseBuilder.make(prefix + ".decrease", "2.65", "every iteration decreases the bound", pAndBB,
                                     decrease, compare(Kind::Lt, t, t0), boundSpan));
  markLoop(out, first, loop, loopSpan, t0.name());
}

void closeAssert(PendingAssert& p, const Term& hypothesis, const Term& formula, WpContext& context) {
  ++p.closed;
  if (context.obligations == nullptr) return;
  Term claim = context.simplify ? claimOf(hypothesis, formula) : implies(hypothesis, formula);
  Obligation o{p.name, "", p.description, claim, p.span, {}, 0};
  o.position = p.span.begin;
  context.obligations->push_back(std::move(o));
}

void addCutObligation(const gcl::Cut& cut, Span span, const Term& post, WpContext& context) {
  Obligation o{cut.name, "", "what follows the intermediate assertion holds from it", Term{}, span, {}, 0};
  o.formula = context.simplify ? claimOf(cut.condition, post) : implies(cut.condition, post);
  o.position = span.begin;
  context.obligations->push_back(std::move(o));
}

namespace {

// What the first obligation leads to: the first loops and intermediate assertions on the paths
// from the start (none: it is `post`).
void firstCuts(const gcl::Block& block, bool& loop, bool& assertion) {
  for (const auto& c : block) {
    if (std::holds_alternative<gcl::Do>(c.node)) {
      loop = true;
      return;
    }
    if (std::holds_alternative<gcl::Cut>(c.node)) {
      assertion = true;
      return;
    }
    if (const auto* i = std::get_if<gcl::If>(&c.node))
      for (const auto& b : i->branches) firstCuts(b.body, loop, assertion);
  }
}

// An assert carried to two cuts (a loop in one branch, the start in another) has two claims:
// the second is `assert1.2`, so that every name is one obligation (smt2 defines them by name).
void uniqueNames(std::vector<Obligation>& out) {
  std::map<std::string, int> seen;
  for (auto& o : out)
    if (int n = ++seen[o.name]; n > 1) o.name += "." + std::to_string(n);
}

std::vector<Obligation> obligationsIn(const ProgramSpec& program, WpContext ctx) {
  std::vector<Obligation> loops;
  std::vector<Step> steps;
  if (ctx.steps != nullptr) ctx.steps = &steps;
  ctx.obligations = &loops;
  std::vector<PendingAssert> asserts;
  ctx.asserts = &asserts;
  Term entry = wp(program.body, program.post, ctx);
  for (auto& a : asserts) closeAssert(a, program.pre, a.formula, ctx);
  bool loop = false, assertion = false;
  firstCuts(program.body, loop, assertion);
  bool cut = loop || assertion;
  Obligation first{cut ? "init" : "post", cut ? "2.52" : "2.5",
                   !cut        ? "the precondition guarantees the postcondition"
                   : !assertion ? "the precondition establishes the first loop's invariant"
                   : !loop      ? "the precondition establishes the first intermediate assertion"
                                : "the precondition establishes the first loop's invariant or intermediate assertion",
                   ctx.simplify ? claimOf(program.pre, entry) : implies(program.pre, entry),
                   program.preSpan.valid() ? program.preSpan : program.span, std::move(steps), 0};
  first.parts = Obligation::Parts{program.pre, program.body, program.post, "the postcondition", program.postSpan, {}, {}};
  std::vector<Obligation> out{std::move(first)};
  // Loops and asserts are met last-first by the backward computation; list them in source
  // order, keeping each loop's own order (exit, preserve, bound, decrease).
  std::stable_sort(loops.begin(), loops.end(),
                   [](const Obligation& a, const Obligation& b) {
                     return std::tie(a.position, a.loop) < std::tie(b.position, b.loop);
                   });
  for (auto& o : loops) out.push_back(std::move(o));
  for (auto& o : out) o.passive = ctx.passive != nullptr;
  uniqueNames(out);
  return out;
}

std::size_t statementCount(const gcl::Block& block) {
  std::size_t n = 0;
  for (const auto& c : block) {
    ++n;
    std::visit(
        [&](const auto& node) {
          using T = std::decay_t<decltype(node)>;
          if constexpr (std::is_same_v<T, gcl::Call>) n += statementCount(node.body);
          if constexpr (std::is_same_v<T, gcl::If> || std::is_same_v<T, gcl::Do>)
            for (const auto& b : node.branches) n += statementCount(b.body);
        },
        c.node);
  }
  return n;
}

}  // namespace

std::vector<Obligation> programObligations(const ProgramSpec& program, bool recordSteps, Format format, WpForm form) {
  std::vector<Step> unused;
  WpContext expanded{recordSteps ? &unused : nullptr, nullptr, true, format};
  if (form == WpForm::Auto && statementCount(program.body) <= kMaxExpandedStatements) {
    expanded.sizeBudget = kMaxExpandedNodes;
    try {
      return obligationsIn(program, expanded);
    } catch (const ExpandedTooLarge&) {
      expanded.sizeBudget = 0;  // too large: passive, or expanded without a budget if it must be
    }
  }
  if (form != WpForm::Expanded) {
    // Fresh names avoid every name of the program, so they capture nothing and mean nothing else.
    PassiveNames names({});
    names.take(program.body);
    names.take(program.pre);
    names.take(program.post);
    WpContext passive{nullptr, nullptr, false, format};
    passive.passive = &names;
    try {
      return obligationsIn(program, passive);
    } catch (const PassiveUnsupported&) {
    }
  }
  return obligationsIn(program, expanded);
}

}  // namespace tampc::wp
