#include "runtime/block_facts.h"

#include <fmt/format.h>

#include <algorithm>

#include "wp/subst.h"
#include "wp/wp.h"

namespace tampc::runtime {

namespace gcl = wp::gcl;
using wp::Term;

namespace {

// The conjuncts of a block: for each assert C, wp(prefix, C), where the prefix is the commands
// before it without their asserts (wp is conjunctive and an assert only adds its condition, so
// the block's wp is exactly the conjunction of these).
// An `if` counts as one command whose inner asserts stay inside its wp.
void collectAsserts(const gcl::Block& block, gcl::Block& prefix, std::vector<AssertSite>& out,
                    const std::string& action, smt::Budget* budget) {
  for (const auto& c : block) {
    if (budget) budget->checkClock();  // a wp over the prefix costs far more than the clock
    if (const auto* a = std::get_if<gcl::Assert>(&c.node)) {
      wp::WpContext ctx;
      std::string origin = a->origin;
      if (a->kind == gcl::AssertKind::Where || a->kind == gcl::AssertKind::Path ||
          a->kind == gcl::AssertKind::Always)
        if (!action.empty()) origin += fmt::format(" at `{}`", action);
      out.push_back({wp::wp(prefix, a->condition, ctx), c.span, a->kind, origin});
      continue;  // its own conjunct: later ones need not repeat it
    } else if (const auto* call = std::get_if<gcl::Call>(&c.node)) {
      collectAsserts(call->body, prefix, out, call->action, budget);
      continue;
    } else if (std::holds_alternative<gcl::If>(c.node)) {
      wp::WpContext ctx;
      prefix.push_back(c);
      out.push_back({wp::wp(prefix, wp::trueTerm(), ctx), c.span, gcl::AssertKind::Requires, "`if` guards"});
      continue;
    }
    prefix.push_back(c);
  }
}

}  // namespace

gcl::Block effectsOf(const gcl::Block& block) {
  gcl::Block out;
  for (const auto& c : block) {
    if (std::holds_alternative<gcl::Assert>(c.node)) continue;
    if (const auto* call = std::get_if<gcl::Call>(&c.node)) {
      gcl::Block inner = effectsOf(call->body);
      out.insert(out.end(), inner.begin(), inner.end());
      continue;
    }
    out.push_back(c);
  }
  return out;
}

// Top-level conjunctions become separate requirements, so that propagation sees each part (a
// `?p == route(..)` inside a larger `requires` still defines ?p) and cores name only the parts
// that conflict.
void splitConjuncts(const Term& t, std::vector<Term>& out) {
  if (t.kind() == wp::Kind::And) {
    for (const auto& a : t.args()) splitConjuncts(a, out);
    return;
  }
  if (!t.isTrue()) out.push_back(t);
}

bool readsSymbol(const Term& t, const std::string& name) {
  bool found = false;
  wp::walk(t, [&](const Term& s) {
    if (s.kind() == wp::Kind::App && s.symbol() == wp::SymbolKind::State && s.name() == name) found = true;
    return !found;
  });
  return found;
}

// Whether `t` grows (weakly) with the Int state variable `name`: a sum of it and of terms that do
// not read it.
bool growsWith(const Term& t, const std::string& name) {
  if (!readsSymbol(t, name)) return true;
  if (t.kind() == wp::Kind::App && t.symbol() == wp::SymbolKind::State && t.name() == name && t.arity() == 0)
    return true;
  if (t.kind() == wp::Kind::Add)
    return std::all_of(t.args().begin(), t.args().end(), [&](const Term& a) { return growsWith(a, name); });
  return false;
}

// Whether a larger value of `name` can only make `t` false (at `positive` polarity): every
// occurrence is on the growing side of an upper bound, as in `traveled + length(?p) < max`.
// Then a conflict at value v is a conflict at every value >= v.
bool antiMonotone(const Term& t, const std::string& name, bool positive) {
  if (!readsSymbol(t, name)) return true;
  auto bound = [&](const Term& small, const Term& large) {
    // `small < large` is harder when small grows (positive) or easier when large grows.
    return positive ? growsWith(small, name) && !readsSymbol(large, name)
                    : growsWith(large, name) && !readsSymbol(small, name);
  };
  switch (t.kind()) {
    case wp::Kind::Not: return antiMonotone(t.arg(0), name, !positive);
    case wp::Kind::And:
    case wp::Kind::Or:
      return std::all_of(t.args().begin(), t.args().end(), [&](const Term& a) { return antiMonotone(a, name, positive); });
    case wp::Kind::Implies: return antiMonotone(t.arg(0), name, !positive) && antiMonotone(t.arg(1), name, positive);
    case wp::Kind::Forall:
    case wp::Kind::Exists: return antiMonotone(t.body(), name, positive);
    case wp::Kind::Lt:
    case wp::Kind::Le: return bound(t.arg(0), t.arg(1));
    case wp::Kind::Gt:
    case wp::Kind::Ge: return bound(t.arg(1), t.arg(0));
    default: return false;
  }
}

// The symbols a block may write, under any values of its holes.
void writtenSymbols(const gcl::Block& block, std::set<std::string>& out) {
  for (const auto& c : block) {
    if (const auto* a = std::get_if<gcl::Assign>(&c.node)) {
      for (const auto& t : a->targets) out.insert(t.name());
    } else if (const auto* u = std::get_if<gcl::ForallUpdate>(&c.node)) {
      out.insert(u->target.name());
    } else if (const auto* call = std::get_if<gcl::Call>(&c.node)) {
      writtenSymbols(call->body, out);
    } else if (const auto* i = std::get_if<gcl::If>(&c.node)) {
      for (const auto& b : i->branches) writtenSymbols(b.body, out);
    }
  }
}


// Whether every write of `block` to a state function with an argument of the loop's element sort
// is at the element itself (`loc(?o#3) := ...`), apart from the loop's own `#remaining` set:
// then an iteration changes no other element's cells, so an element's cells stay as they are
// until its own iteration, and those of an element done stay so for the rest of the loop.
// Collects the symbols written.
bool writesOnlyAtElement(const gcl::Block& block, const Term& element, const std::string& remaining,
                         std::set<std::string>& written) {
  auto atElement = [&](const Term& target) {
    return std::all_of(target.args().begin(), target.args().end(),
                       [&](const Term& a) { return a.sort().base != element.sort().base || a == element; });
  };
  for (const auto& c : block) {
    if (const auto* a = std::get_if<gcl::Assign>(&c.node)) {
      for (const auto& t : a->targets) {
        if (t.name() == remaining) continue;
        if (!atElement(t)) return false;
        written.insert(t.name());
      }
    } else if (const auto* u = std::get_if<gcl::ForallUpdate>(&c.node)) {
      if (u->target.name() == remaining) continue;
      if (!atElement(u->target)) return false;
      written.insert(u->target.name());
    } else if (const auto* call = std::get_if<gcl::Call>(&c.node)) {
      if (!writesOnlyAtElement(call->body, element, remaining, written)) return false;
    } else if (const auto* i = std::get_if<gcl::If>(&c.node)) {
      for (const auto& b : i->branches)
        if (!writesOnlyAtElement(b.body, element, remaining, written)) return false;
    } else if (std::holds_alternative<gcl::Do>(c.node)) {
      return false;
    }
  }
  return true;
}

// Whether `reqs` tell elements of the sort `element` apart by a world function applied to one
// (the thesis's `size(o2) <= size(o)`), other than to the one named `except`.
bool appliesWorldFunctionTo(const std::vector<Requirement>& reqs, wp::BaseSort element, const std::string& except) {
  for (const auto& r : reqs) {
    bool applies = false;
    wp::walk(r.term, [&](const Term& t) {
      if (t.kind() == wp::Kind::App && t.symbol() != wp::SymbolKind::State)
        for (const auto& a : t.args())
          applies = applies || (a.sort().base == element && !(a.kind() == wp::Kind::Var && a.name() == except));
      return !applies;
    });
    if (applies) return true;
  }
  return false;
}

std::optional<Term> iterationElement(const gcl::Block& block, const std::string& remaining) {
  for (const auto& c : block)
    if (const auto* a = std::get_if<gcl::Assign>(&c.node))
      for (const auto& t : a->targets)
        if (t.name() == remaining && t.arity() == 1 && t.arg(0).kind() == wp::Kind::Hole) return t.arg(0);
  return std::nullopt;
}

// Whether `t` reads an Int state cell. Such a cell cannot be opened (it has no finite domain), so
// checks that hold for every state leave out the requirements that read one.
bool readsIntState(const Term& t) {
  bool found = false;
  wp::walk(t, [&](const Term& s) {
    found = found || (s.kind() == wp::Kind::App && s.symbol() == wp::SymbolKind::State && s.sort().base == wp::BaseSort::Int);
    return !found;
  });
  return found;
}

// Whether `t` reads a state cell of an element of `sort` other than `element` (a slot being free
// reads where every object stands).
bool readsOtherElements(const Term& t, wp::BaseSort sort, const Term& element) {
  bool others = false;
  wp::walk(t, [&](const Term& sub) {
    if (sub.kind() == wp::Kind::App && sub.symbol() == wp::SymbolKind::State)
      for (const auto& a : sub.args()) others = others || (a.sort().base == sort && a != element);
    return !others;
  });
  return others;
}

// The requirements on the loop element's own cells and on state no element indexes, after
// `renaming` (which may fix the element): an iteration checked on its own, whatever the other
// elements' iterations do.
std::vector<Requirement> ownRequirements(const std::vector<Requirement>& reqs, const Renaming& renaming,
                                         wp::BaseSort sort, const Term& element) {
  std::vector<Requirement> own;
  for (const auto& r : reqs) {
    Term t = rename(r.term, renaming);
    if (!readsOtherElements(t, sort, element)) own.push_back(Requirement{std::move(t), r.label});
  }
  return own;
}

// The cells a block assigns (`loc(?o#3)`, `robot`, in order of first write) and the symbols it
// updates for every argument at once.
void writeTargets(const gcl::Block& block, std::vector<Term>& assigned, std::set<std::string>& updated) {
  for (const auto& c : block) {
    if (const auto* a = std::get_if<gcl::Assign>(&c.node)) {
      for (const auto& t : a->targets)
        if (std::find(assigned.begin(), assigned.end(), t) == assigned.end()) assigned.push_back(t);
    } else if (const auto* u = std::get_if<gcl::ForallUpdate>(&c.node)) {
      updated.insert(u->target.name());
    } else if (const auto* call = std::get_if<gcl::Call>(&c.node)) {
      writeTargets(call->body, assigned, updated);
    } else if (const auto* i = std::get_if<gcl::If>(&c.node)) {
      for (const auto& b : i->branches) writeTargets(b.body, assigned, updated);
    }
  }
}

// The `require always` conditions a block asserts, with where they are written.
void alwaysConditions(const gcl::Block& block, std::vector<std::pair<Term, frontend::Span>>& out) {
  for (const auto& c : block) {
    if (const auto* a = std::get_if<gcl::Assert>(&c.node); a && a->kind == gcl::AssertKind::Always) {
      bool known = std::any_of(out.begin(), out.end(), [&](const auto& o) { return o.second == c.span; });
      if (!known) out.emplace_back(a->condition, c.span);
    } else if (const auto* call = std::get_if<gcl::Call>(&c.node)) {
      alwaysConditions(call->body, out);
    } else if (const auto* i = std::get_if<gcl::If>(&c.node)) {
      for (const auto& b : i->branches) alwaysConditions(b.body, out);
    }
  }
}

std::vector<AssertSite> AssertCache::of(const gcl::Block& block) {
  Renaming byPosition, back;
  std::vector<wp::NameSort> holes = introducedHoles(block);
  for (std::size_t i = 0; i < holes.size(); ++i) {
    std::string position = fmt::format("%{}", i);  // no hole of an outline can be named so
    byPosition.holes[holes[i].name] = wp::hole(position, holes[i].sort);
    back.holes[position] = wp::hole(holes[i].name, holes[i].sort);
  }
  auto [shape, added] = byShape_.try_emplace(rename(block, byPosition));
  if (added) {
    gcl::Block prefix;
    collectAsserts(shape->first, prefix, shape->second, "", budget_);
  }
  std::vector<AssertSite> sites = shape->second;
  wp::Substitution named = substitutionOf(back);
  for (auto& site : sites) site.term = named.apply(site.term);
  return sites;
}

}  // namespace tampc::runtime
