#include "wp/wp.h"

#include <algorithm>
#include <stdexcept>

#include "wp/defined.h"
#include "wp/limits.h"
#include "wp/obligations.h"
#include "wp/passive.h"
#include "wp/print.h"
#include "wp/simplify.h"
#include "wp/subst.h"

namespace tampc::wp {

Term gcl::guardsDisjunction(const std::vector<Guarded>& branches) {
  std::vector<Term> guards;
  for (const auto& b : branches) guards.push_back(b.guard);
  return mkOr(std::move(guards));
}

void gcl::forEachTerm(const Block& block, const std::function<void(const Term&)>& visit,
                      const std::function<bool(const If&, const Guarded&)>& enter) {
  auto term = [&](const Term& t) {
    if (!t.isNull()) visit(t);
  };
  for (const auto& c : block) {
    std::visit(
        [&](const auto& n) {
          using T = std::decay_t<decltype(n)>;
          if constexpr (std::is_same_v<T, Assign>) {
            for (const auto& t : n.targets) term(t);
            for (const auto& v : n.values) term(v);
          } else if constexpr (std::is_same_v<T, ForallUpdate>) {
            term(n.guard);
            term(n.target);
            term(n.value);
          } else if constexpr (std::is_same_v<T, Assert> || std::is_same_v<T, Cut>) {
            term(n.condition);
          } else if constexpr (std::is_same_v<T, Havoc>) {
            for (const auto& a : n.args) term(a);
            for (const auto& t : n.targets) term(t);
            term(n.post);
          } else if constexpr (std::is_same_v<T, Call>) {
            for (const auto& a : n.args) term(a);
            forEachTerm(n.body, visit, enter);
          } else if constexpr (std::is_same_v<T, If>) {
            for (const auto& b : n.branches) {
              if (enter && !enter(n, b)) continue;
              term(b.guard);
              forEachTerm(b.body, visit, enter);
            }
          } else if constexpr (std::is_same_v<T, Do>) {
            for (const auto& b : n.branches) {
              term(b.guard);
              forEachTerm(b.body, visit, enter);
            }
            term(n.invariant);
            term(n.bound);
          }
        },
        c.node);
  }
}

std::size_t gcl::BlockHash::operator()(const Block& block) const {
  std::size_t h = block.size();
  auto mix = [&](std::size_t v) { h ^= v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2); };
  auto terms = [&](const std::vector<Term>& ts) {
    for (const auto& t : ts) mix(t.hash());
  };
  for (const auto& c : block) {
    mix(c.node.index());
    mix((static_cast<std::size_t>(c.span.begin) << 32) ^ c.span.end);
    std::visit(
        [&](const auto& n) {
          using T = std::decay_t<decltype(n)>;
          if constexpr (std::is_same_v<T, Assign>) {
            terms(n.targets);
            terms(n.values);
          } else if constexpr (std::is_same_v<T, ForallUpdate>) {
            terms({n.guard, n.target, n.value});
          } else if constexpr (std::is_same_v<T, Assert> || std::is_same_v<T, Cut>) {
            mix(n.condition.hash());
          } else if constexpr (std::is_same_v<T, Havoc>) {
            terms(n.targets);
            mix(n.post.hash());
          } else if constexpr (std::is_same_v<T, Call>) {
            terms(n.args);
            mix((*this)(n.body));
          } else if constexpr (std::is_same_v<T, If> || std::is_same_v<T, Do>) {
            for (const auto& b : n.branches) {
              mix(b.guard.hash());
              mix((*this)(b.body));
            }
          }
        },
        c.node);
  }
  return h;
}

namespace {

// Records one rule application and returns its (optionally simplified) result. The limits are
// checked on the raw result, before the simplifier (which recurses on it) sees it.
Term finish(WpContext& ctx, int depth, std::string rule, const char* equation, std::string command,
            const Term& post, const Term& raw, Span span) {
  if (raw.depth() > kMaxTermDepth) throw TermTooDeep(span, raw.depth());
  if (ctx.sizeBudget != 0 && raw.treeSize() > ctx.sizeBudget) throw ExpandedTooLarge();
  if (ctx.steps == nullptr) return ctx.simplify ? simplify(raw) : raw;
  std::vector<SimplifyRewrite> rewrites;
  Term result = ctx.simplify ? simplify(raw, &rewrites) : raw;
  ctx.steps->push_back(Step{std::move(rule), equation, std::move(command), post, raw, result, depth,
                            simplificationRows(raw, result, rewrites)});
  return result;
}

// The state update a target `x` / `f(a)` := value describes.
void addTarget(Substitution& s, const Term& target, const Term& value) {
  if (target.kind() == Kind::Var) {
    s.bindVar(target.name(), value);
  } else if (target.kind() == Kind::App && target.symbol() == SymbolKind::State) {
    s.update(StateUpdate{target.name(), {}, target.args(), Term{}, value});
  } else {
    throw std::logic_error("assignment target is neither a variable nor state");
  }
}

class Transformer {
 public:
  explicit Transformer(WpContext& ctx) : ctx_(ctx) {}

  Term block(const gcl::Block& b, const Term& post, int depth) {
    if (ctx_.passive != nullptr) return passiveBlock(b, post, depth);
    if (b.size() <= 1) return b.empty() ? post : command(b.front(), post, depth);
    // wp(S1; S2; ...; Sn, R) = wp(S1, wp(S2, ... wp(Sn, R))), recorded once for the whole sequence,
    // after its statements (innermost first, as a derivation on paper reads).
    Term r = post;
    // The asserts this block's later statements left pending go back through each earlier one.
    const std::size_t mark = ctx_.asserts != nullptr ? ctx_.asserts->size() : 0;
    for (auto it = b.rbegin(); it != b.rend(); ++it) {
      std::vector<PendingAssert> later;
      if (ctx_.asserts != nullptr) {
        auto from = ctx_.asserts->begin() + static_cast<std::ptrdiff_t>(mark);
        later.assign(std::make_move_iterator(from), std::make_move_iterator(ctx_.asserts->end()));
        ctx_.asserts->erase(from, ctx_.asserts->end());
      }
      r = command(*it, r, depth + 1);
      for (auto& p : later) {
        carry(*it, p);
        if (p.closed == 0 || !p.formula.isTrue()) ctx_.asserts->push_back(std::move(p));
      }
    }
    if (ctx_.steps != nullptr) ctx_.steps->push_back(Step{"sequence", "2.21", print(b, ctx_.format), post, r, r, depth, {}});
    return r;
  }

  // Carries a pending assert back through `c` by the liberal rules (WpContext::carrying).
  void carry(const gcl::Command& c, PendingAssert& p) {
    WpContext liberal = ctx_;
    liberal.steps = nullptr;
    liberal.asserts = nullptr;
    liberal.frameLoops = false;
    liberal.carrying = &p;
    p.formula = Transformer(liberal).command(c, p.formula, 0);
  }

  // The passive form (passive.h) for each stretch between the loops at this level; a loop
  // stands for its invariant and gets its obligations for the passive wp of what follows it.
  Term passiveBlock(const gcl::Block& b, const Term& post, int depth) {
    Term r = post;
    auto end = b.end();
    for (auto it = b.end(); it != b.begin();) {
      --it;
      if (!std::holds_alternative<gcl::Do>(it->node)) continue;
      if (it + 1 != end) r = passiveWp(gcl::Block(it + 1, end), r, *ctx_.passive);
      r = command(*it, r, depth + 1);
      end = it;
    }
    return b.begin() == end ? r : passiveWp(gcl::Block(b.begin(), end), r, *ctx_.passive);
  }

  Term command(const gcl::Command& c, const Term& post, int depth) {
    return std::visit([&](const auto& node) { return rule(node, c, post, depth); }, c.node);
  }

 private:
  Term rule(const gcl::Skip&, const gcl::Command& c, const Term& post, int depth) {
    return finish(ctx_, depth, "skip", "2.17", print(c, ctx_.format), post, post, c.span);
  }

  Term rule(const gcl::Abort&, const gcl::Command& c, const Term& post, int depth) {
    return finish(ctx_, depth, "abort", "2.18", print(c, ctx_.format), post,
                  ctx_.carrying != nullptr ? trueTerm() : falseTerm(), c.span);
  }

  Term rule(const gcl::Assign& a, const gcl::Command& c, const Term& post, int depth) {
    Substitution s;
    bool function = false;
    for (std::size_t i = 0; i < a.targets.size(); ++i) {
      addTarget(s, a.targets[i], a.values[i]);
      function = function || a.targets[i].arity() > 0;
    }
    return finish(ctx_, depth, function ? "function update" : "assignment", function ? "" : "2.20", print(c, ctx_.format), post,
                  s.apply(post), c.span);
  }

  Term rule(const gcl::ForallUpdate& u, const gcl::Command& c, const Term& post, int depth) {
    Substitution s;
    s.update(StateUpdate{u.target.name(), u.binders, u.target.args(), u.guard, u.value});
    return finish(ctx_, depth, "forall update", "", print(c, ctx_.format), post, s.apply(post), c.span);
  }

  Term rule(const gcl::Assert& a, const gcl::Command& c, const Term& post, int depth) {
    bool assumed = ctx_.carrying != nullptr ||
                   (a.kind == gcl::AssertKind::Check && (ctx_.asserts != nullptr || ctx_.frameLoops));
    if (assumed) {
      if (ctx_.asserts != nullptr && ctx_.carrying == nullptr && !ctx_.frameLoops)
        ctx_.asserts->push_back(PendingAssert{a.obligation, a.origin, a.condition, c.span});
      std::string rule = a.obligation.empty() ? "assumption" : "assumption (" + a.obligation + " proves it)";
      return finish(ctx_, depth, std::move(rule), "", print(c, ctx_.format), post,
                    implies(a.condition, post), c.span);
    }
    return finish(ctx_, depth, a.origin.empty() ? "assert" : a.origin, "", print(c, ctx_.format), post,
                  mkAnd(a.condition, post), c.span);
  }

  Term rule(const gcl::HoleIntro&, const gcl::Command& c, const Term& post, int depth) {
    return finish(ctx_, depth, "hole", "", print(c, ctx_.format), post, post, c.span);
  }

  Term rule(const gcl::Call& call, const gcl::Command& c, const Term& post, int depth) {
    Term inner;
    try {
      inner = block(call.body, post, depth + 1);
    } catch (TermTooDeep& e) {
      if (!e.call.valid()) e.call = c.span;  // the innermost call: where the action is used
      throw;
    }
    return finish(ctx_, depth, "call", "", print(c, ctx_.format), post, inner, c.span);
  }

  Term rule(const gcl::If& i, const gcl::Command& c, const Term& post, int depth) {
    if (i.angelic) {
      std::vector<Term> choices;
      for (const auto& branch : i.branches) choices.push_back(mkAnd(branch.guard, block(branch.body, post, depth + 1)));
      return finish(ctx_, depth, "choice", "", print(c, ctx_.format), post, mkOr(std::move(choices)), c.span);
    }
    std::vector<Term> parts;
    if (ctx_.carrying == nullptr) parts.push_back(gcl::guardsDisjunction(i.branches));
    for (const auto& branch : i.branches) {
      const std::size_t mark = ctx_.asserts != nullptr ? ctx_.asserts->size() : 0;
      parts.push_back(implies(branch.guard, block(branch.body, post, depth + 1)));
      // An assert in this branch is reached only where its guard holds.
      for (std::size_t k = mark; ctx_.asserts != nullptr && k < ctx_.asserts->size(); ++k) {
        Term& f = (*ctx_.asserts)[k].formula;
        f = ctx_.simplify ? simplify(implies(branch.guard, f)) : implies(branch.guard, f);
      }
    }
    return finish(ctx_, depth, "if", "2.26", print(c, ctx_.format), post, mkAnd(std::move(parts)), c.span);
  }

  Term rule(const gcl::Do& d, const gcl::Command& c, const Term& post, int depth) {
    if (d.invariant.isNull()) throw std::logic_error("wp of a loop without invariant");
    if (ctx_.carrying != nullptr) {  // a cut: the assert's claim starts from the loop's exit
      closeAssert(*ctx_.carrying, mkAnd(d.invariant, mkNot(gcl::guardsDisjunction(d.branches))), post, ctx_);
      return trueTerm();
    }
    if (ctx_.frameLoops)
      return finish(ctx_, depth, "loop invariant and frame", "", print(c, ctx_.format), post, framedLoop(d, post), c.span);
    if (ctx_.obligations != nullptr) addLoopObligations(d, c.span, post, ctx_);
    return finish(ctx_, depth, "loop invariant", "2.40", print(c, ctx_.format), post, d.invariant, c.span);
  }

  Term rule(const gcl::Cut& cut, const gcl::Command& c, const Term& post, int depth) {
    if (ctx_.frameLoops)  // nothing is assigned at a cut, so its frame is all of R
      return finish(ctx_, depth, "intermediate assertion", "", print(c, ctx_.format), post, mkAnd(cut.condition, post),
                    c.span);
    if (ctx_.carrying != nullptr) {
      closeAssert(*ctx_.carrying, cut.condition, post, ctx_);
      return trueTerm();
    }
    if (ctx_.obligations != nullptr) addCutObligation(cut, c.span, post, ctx_);
    return finish(ctx_, depth, "intermediate assertion", "", print(c, ctx_.format), post, cut.condition, c.span);
  }

  // ∀x'. post[results := x'] ⇒ R[x := x'], where x' is x itself unless x is free in `post` (an
  // argument of the call), and then a fresh name.
  Term rule(const gcl::Havoc& h, const gcl::Command& c, const Term& post, int depth) {
    std::vector<std::string> inPost;
    for (const auto& v : freeVars(h.post)) inPost.push_back(v.name);
    std::vector<std::string> taken = inPost;
    for (const auto& v : freeVars(post)) taken.push_back(v.name);
    for (const auto& t : h.targets) taken.push_back(t.name());
    Substitution results, targets;
    std::vector<Binder> binders;
    for (std::size_t i = 0; i < h.targets.size(); ++i) {
      const Term& target = h.targets[i];
      std::string name = target.name();
      if (std::find(inPost.begin(), inPost.end(), name) != inPost.end()) {
        name = freshName(name, taken);
        taken.push_back(name);
      }
      binders.push_back(Binder{name, target.sort()});
      results.bindVar(h.results[i].name, var(name, target.sort()));
      if (name != target.name()) targets.bindVar(target.name(), var(name, target.sort()));
    }
    Term contract = results.apply(h.post);
    std::vector<Term> known = contract.kind() == Kind::And ? contract.args() : std::vector<Term>{contract};
    Term rest = targets.empty() ? post : targets.apply(post);
    binders = onePoint(std::move(binders), known, rest);
    Term body = implies(mkAnd(std::move(known)), rest);
    return finish(ctx_, depth, "procedure call", "", print(c, ctx_.format), post,
                  binders.empty() ? body : forall(std::move(binders), body), c.span);
  }

  // ∀x. (x == e ∧ P ⇒ R) is (P ⇒ R)[x := e] when e mentions no bound name and has a value (an
  // undefined e makes the left side false, not the substitution's): a call whose contract says
  // what a result is reads as the assignment it amounts to. Returns the binders that remain.
  static std::vector<Binder> onePoint(std::vector<Binder> binders, std::vector<Term>& known, Term& rest) {
    std::vector<Binder> kept;
    auto bound = [&](const Term& e) {
      for (const auto& v : freeVars(e))
        for (const auto& b : binders)
          if (b.name == v.name) return true;
      return false;
    };
    for (const auto& b : binders) {
      auto defines = [&](const Term& t, Term& value) {
        if (t.kind() != Kind::Eq) return false;
        for (std::size_t side = 0; side < 2; ++side) {
          const Term& x = t.arg(side);
          const Term& e = t.arg(1 - side);
          if (x.kind() == Kind::Var && x.name() == b.name && !bound(e) && provablyDefined(e)) {
            value = e;
            return true;
          }
        }
        return false;
      };
      Term value;
      auto it = std::find_if(known.begin(), known.end(), [&](const Term& t) { return defines(t, value); });
      if (it == known.end()) {
        kept.push_back(b);
        continue;
      }
      known.erase(it);
      Substitution s;
      s.bindVar(b.name, value);
      for (auto& k : known) k = s.apply(k);
      rest = s.apply(rest);
    }
    return kept;
  }

  WpContext& ctx_;
};

void collectNames(const Term& t, std::vector<std::string>& out) {
  if (t.isNull()) return;
  walk(t, [&](const Term& s) {
    if (s.kind() == Kind::Var && std::find(out.begin(), out.end(), s.name()) == out.end()) out.push_back(s.name());
    for (const auto& b : s.binders())
      if (std::find(out.begin(), out.end(), b.name) == out.end()) out.push_back(b.name);
    return true;
  });
}

void collectNames(const gcl::Block& block, std::vector<std::string>& out) {
  gcl::forEachTerm(block, [&](const Term& t) { collectNames(t, out); });
}

}  // namespace

Term wp(const gcl::Block& block, const Term& post, WpContext& context) {
  return Transformer(context).block(block, post, 0);
}

Term wp(const gcl::Command& command, const Term& post, WpContext& context) {
  return Transformer(context).command(command, post, 0);
}

std::vector<std::string> namesIn(const gcl::Block& block) {
  std::vector<std::string> out;
  collectNames(block, out);
  return out;
}

}  // namespace tampc::wp
