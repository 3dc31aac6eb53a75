#include "wp/formula.h"

#include <algorithm>
#include <stdexcept>
#include <tuple>
#include <unordered_set>

namespace tampc::wp {

namespace {

std::size_t mix(std::size_t seed, std::size_t value) {
  return seed ^ (value + 0x9e3779b97f4a7c15ULL + (seed << 6) + (seed >> 2));
}

std::size_t sortHash(Sort s) { return static_cast<std::size_t>(s.base) * 2 + (s.optional ? 1 : 0); }

// Builders only fail on programming errors (a wrong arity from our own code), never on user data.
void require(bool condition, const char* what) {
  if (!condition) throw std::logic_error(what);
}

TermNode node(Kind kind, Sort sort, std::vector<Term> args = {}) {
  TermNode n;
  n.kind = kind;
  n.sort = sort;
  n.args = std::move(args);
  return n;
}

}  // namespace

Term makeTerm(TermNode node) {
  std::size_t h = mix(static_cast<std::size_t>(node.kind), sortHash(node.sort));
  h = mix(h, static_cast<std::size_t>(node.symbol));
  h = mix(h, static_cast<std::size_t>(node.builtin + 1));
  h = mix(h, std::hash<std::int64_t>{}(node.value));
  h = mix(h, std::hash<std::string>{}(node.name));
  for (const auto& b : node.binders) h = mix(mix(h, std::hash<std::string>{}(b.name)), sortHash(b.sort));
  std::uint32_t depth = 0;
  std::uint64_t size = 1;
  for (const auto& a : node.args) {
    h = mix(h, a.hash());
    depth = std::max(depth, a.depth());
    size = std::min<std::uint64_t>(size + a.treeSize(), UINT64_MAX / 2);  // saturates, never wraps
  }
  node.hash = h;
  node.depth = depth + 1;
  node.treeSize = size;
  return Term(std::make_shared<const TermNode>(std::move(node)));
}

const std::vector<Term> TermNode::kNoArgs;
const std::vector<Binder> TermNode::kNoBinders;
const std::string TermNode::kNoName;

bool Term::isTrue() const {
  return (node_->kind == Kind::BoolConst && node_->value != 0) || (node_->kind == Kind::And && node_->args.empty());
}
bool Term::isFalse() const {
  return (node_->kind == Kind::BoolConst && node_->value == 0) || (node_->kind == Kind::Or && node_->args.empty());
}

bool Term::operator==(const Term& other) const {
  if (node_ == other.node_) return true;
  if (!node_ || !other.node_) return false;
  const TermNode& a = *node_;
  const TermNode& b = *other.node_;
  return a.hash == b.hash && a.kind == b.kind && a.sort == b.sort && a.symbol == b.symbol &&
         a.builtin == b.builtin && a.value == b.value && a.name == b.name && a.binders == b.binders &&
         a.args == b.args;
}

namespace {

// The structural order as a three-way comparison, so that each pair of subterms is visited once:
// `a != b ? a < b` at every level made comparing two deep terms quadratic in their depth.
int compareNodes(const TermNode* a, const TermNode* b) {
  if (a == b) return 0;
  if (a == nullptr || b == nullptr) return a == nullptr ? -1 : 1;
  auto key = [](const TermNode& n) {
    return std::make_tuple(n.kind, n.sort.base, n.sort.optional, n.symbol, n.builtin, n.value, std::cref(n.name),
                           n.args.size(), n.binders.size());
  };
  if (key(*a) != key(*b)) return key(*a) < key(*b) ? -1 : 1;
  for (std::size_t i = 0; i < a->binders.size(); ++i) {
    const Binder& x = a->binders[i];
    const Binder& y = b->binders[i];
    if (x.name != y.name) return x.name < y.name ? -1 : 1;
    auto sx = std::make_pair(x.sort.base, x.sort.optional), sy = std::make_pair(y.sort.base, y.sort.optional);
    if (sx != sy) return sx < sy ? -1 : 1;
  }
  for (std::size_t i = 0; i < a->args.size(); ++i)
    if (int c = compareNodes(a->args[i].node(), b->args[i].node()); c != 0) return c;
  return 0;
}

}  // namespace

bool Term::operator<(const Term& other) const { return compareNodes(node_.get(), other.node_.get()) < 0; }

// ---------------------------------------------------------------------------------------------

Term intConst(std::int64_t value) {
  TermNode n = node(Kind::IntConst, intSort());
  n.value = value;
  return makeTerm(std::move(n));
}

Term boolConst(bool value) {
  TermNode n = node(Kind::BoolConst, boolSort());
  n.value = value ? 1 : 0;
  return makeTerm(std::move(n));
}

Term trueTerm() { return boolConst(true); }
Term falseTerm() { return boolConst(false); }
Term noneConst(Sort optionalSort) { return makeTerm(node(Kind::NoneConst, optionalSort)); }

Term var(std::string name, Sort sort) {
  TermNode n = node(Kind::Var, sort);
  n.name = std::move(name);
  return makeTerm(std::move(n));
}

Term hole(std::string name, Sort sort) {
  TermNode n = node(Kind::Hole, sort);
  n.name = std::move(name);
  return makeTerm(std::move(n));
}

Term app(SymbolKind symbol, std::string name, std::vector<Term> args, Sort result, int builtin) {
  TermNode n = node(Kind::App, result, std::move(args));
  n.symbol = symbol;
  n.builtin = builtin;
  n.name = std::move(name);
  return makeTerm(std::move(n));
}

Term stateVar(std::string name, Sort sort) { return app(SymbolKind::State, std::move(name), {}, sort); }

Term ite(Term condition, Term then, Term otherwise) {
  Sort sort = then.sort();
  // `ite(c, none, s)`: the literal's sort may be the bare None; the other branch knows better.
  if (sort.base == BaseSort::None) sort = otherwise.sort();
  return makeTerm(node(Kind::Ite, sort, std::vector<Term>{std::move(condition), std::move(then), std::move(otherwise)}));
}

Term mkNot(Term a) { return makeTerm(node(Kind::Not, boolSort(), std::vector<Term>{std::move(a)})); }

Term mkAnd(std::vector<Term> args) {
  if (args.empty()) return trueTerm();
  if (args.size() == 1) return std::move(args.front());
  return makeTerm(node(Kind::And, boolSort(), std::move(args)));
}

Term mkOr(std::vector<Term> args) {
  if (args.empty()) return falseTerm();
  if (args.size() == 1) return std::move(args.front());
  return makeTerm(node(Kind::Or, boolSort(), std::move(args)));
}

Term mkAnd(Term a, Term b) { return mkAnd(std::vector<Term>{std::move(a), std::move(b)}); }
Term mkOr(Term a, Term b) { return mkOr(std::vector<Term>{std::move(a), std::move(b)}); }
Term implies(Term a, Term b) {
  return makeTerm(node(Kind::Implies, boolSort(), std::vector<Term>{std::move(a), std::move(b)}));
}
Term iff(Term a, Term b) { return makeTerm(node(Kind::Iff, boolSort(), std::vector<Term>{std::move(a), std::move(b)})); }

Term compare(Kind op, Term a, Term b) {
  require(op >= Kind::Eq && op <= Kind::Ge, "compare: not a comparison");
  return makeTerm(node(op, boolSort(), std::vector<Term>{std::move(a), std::move(b)}));
}
Term eq(Term a, Term b) { return compare(Kind::Eq, std::move(a), std::move(b)); }

Term add(std::vector<Term> args) {
  if (args.empty()) return intConst(0);
  if (args.size() == 1) return std::move(args.front());
  return makeTerm(node(Kind::Add, intSort(), std::move(args)));
}
Term add(Term a, Term b) { return add(std::vector<Term>{std::move(a), std::move(b)}); }
Term sub(Term a, Term b) { return makeTerm(node(Kind::Sub, intSort(), std::vector<Term>{std::move(a), std::move(b)})); }
Term mul(std::vector<Term> args) {
  if (args.empty()) return intConst(1);
  if (args.size() == 1) return std::move(args.front());
  return makeTerm(node(Kind::Mul, intSort(), std::move(args)));
}
Term mul(Term a, Term b) { return mul(std::vector<Term>{std::move(a), std::move(b)}); }
Term neg(Term a) { return makeTerm(node(Kind::Neg, intSort(), std::vector<Term>{std::move(a)})); }
Term intDiv(Term a, Term b) { return makeTerm(node(Kind::Div, intSort(), std::vector<Term>{std::move(a), std::move(b)})); }
Term intMod(Term a, Term b) { return makeTerm(node(Kind::Mod, intSort(), std::vector<Term>{std::move(a), std::move(b)})); }

Term quantified(Kind q, std::vector<Binder> binders, Term body) {
  require(isBinding(q), "quantified: not a quantifier");
  if (binders.empty()) return body;
  Sort sort = q == Kind::Lambda ? body.sort() : boolSort();
  TermNode n = node(q, sort, std::vector<Term>{std::move(body)});
  n.binders = std::move(binders);
  return makeTerm(std::move(n));
}
Term forall(std::vector<Binder> binders, Term body) { return quantified(Kind::Forall, std::move(binders), std::move(body)); }
Term exists(std::vector<Binder> binders, Term body) { return quantified(Kind::Exists, std::move(binders), std::move(body)); }

Term rangeQuantifier(Kind q, Term lo, Term hi, Binder i, Term body) {
  require(isRangeQuantifier(q), "rangeQuantifier: not a range quantifier");
  Term lambda = quantified(Kind::Lambda, {std::move(i)}, std::move(body));
  return makeTerm(node(q, intSort(), std::vector<Term>{std::move(lo), std::move(hi), std::move(lambda)}));
}

Term withArgs(const Term& t, std::vector<Term> args) {
  const TermNode& n = *t.node();
  require(args.size() == n.args.size() || n.kind == Kind::And || n.kind == Kind::Or || n.kind == Kind::Add ||
              n.kind == Kind::Mul,
          "withArgs: wrong arity");
  if (args == n.args) return t;
  TermNode copy = n;
  copy.args = std::move(args);
  if (copy.kind == Kind::Ite && copy.sort.base == BaseSort::None) copy.sort = copy.args[2].sort();
  if (copy.kind == Kind::Lambda) copy.sort = copy.args[0].sort();
  return makeTerm(std::move(copy));
}

// ---------------------------------------------------------------------------------------------

void walk(const Term& t, const std::function<bool(const Term&)>& visit) {
  // An explicit stack, children pushed last to first: the same preorder as recursion, without
  // its depth (a program's value may be a sum of thousands of terms nested by substitution).
  std::vector<const Term*> todo{&t};
  while (!todo.empty()) {
    const Term* u = todo.back();
    todo.pop_back();
    if (!visit(*u)) continue;
    const auto& args = u->args();
    for (auto a = args.rbegin(); a != args.rend(); ++a) todo.push_back(&*a);
  }
}

std::size_t termSize(const Term& t) {
  std::size_t n = 0;
  walk(t, [&](const Term&) { ++n; return true; });
  return n;
}

namespace {

void collectFree(const Term& t, Kind wanted, std::vector<std::string>& bound, std::vector<NameSort>& out) {
  switch (t.kind()) {
    case Kind::Var:
    case Kind::Hole:
      if (t.kind() == wanted && std::find(bound.rbegin(), bound.rend(), t.name()) == bound.rend()) {
        NameSort ns{t.name(), t.sort()};
        if (std::find(out.begin(), out.end(), ns) == out.end()) out.push_back(ns);
      }
      return;
    case Kind::Forall:
    case Kind::Exists:
    case Kind::Lambda: {
      // Holes are never bound by quantifiers; only variables are.
      std::size_t mark = bound.size();
      if (wanted == Kind::Var)
        for (const auto& b : t.binders()) bound.push_back(b.name);
      collectFree(t.body(), wanted, bound, out);
      bound.resize(mark);
      return;
    }
    default:
      for (const auto& a : t.args()) collectFree(a, wanted, bound, out);
  }
}

}  // namespace

std::vector<NameSort> freeVars(const Term& t) {
  std::vector<std::string> bound;
  std::vector<NameSort> out;
  collectFree(t, Kind::Var, bound, out);
  return out;
}

std::vector<NameSort> holes(const Term& t) {
  std::vector<std::string> bound;
  std::vector<NameSort> out;
  collectFree(t, Kind::Hole, bound, out);
  return out;
}

bool occursFree(const std::string& varName, const Term& t) {
  for (const auto& v : freeVars(t))
    if (v.name == varName) return true;
  return false;
}

std::vector<SymbolUse> symbols(const Term& t) {
  std::vector<SymbolUse> out;
  std::unordered_set<std::string> seen;
  walk(t, [&](const Term& s) {
    if (s.kind() == Kind::App && seen.insert(s.name()).second) {
      SymbolUse use{s.symbol(), s.name(), {}, s.sort(), s.builtin()};
      for (const auto& a : s.args()) use.argSorts.push_back(a.sort());
      out.push_back(std::move(use));
    }
    return true;
  });
  return out;
}

}  // namespace tampc::wp
