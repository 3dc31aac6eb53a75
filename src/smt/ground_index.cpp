// Quantifiers answered from indexes instead of being expanded element by element (issue 14).
//
// The stdlib's `free(s)` is `forall o: Object. loc(o) != s` and `clear(s)` is
// `forall o: Object. !blocks(loc(o), s)`. Expanded, each costs one instance per object at every
// use, and the finite search then evaluates every instance for every candidate slot: the cube of
// the world's size over a run. Both depend on the objects only through the values of `loc`, so
// each is one test of the other side against a set of the function's values on the query's
// state (its multiset kept between queries by an IndexKeeper and updated from the cells written
// since, StateView::changesSince):
//
//   forall x. f(x) != T        T not in {f(x)}                    (undefined T: false)
//   exists x. f(x) == T        T in {f(x)}                        (undefined T: false)
//   forall x. !blocks(f(x), T) T not in {b | blocks(f(x), b)}     (T not an entity: true)
//   exists x. blocks(f(x), T)  T in that set                      (T not an entity: false)
//   and the same with blocks' arguments swapped (the blockers of the values).
//
// A second shape narrows a quantifier's range instead: in `forall s: Slot. in(s, R) && ... ==>
// ...` (and `exists s: Slot. in(s, R) && ...`) with R known, the slots outside R give true
// (false) instances, so only R's slots are visited, in the same order.
//
// Expects: f a state function of one argument, the binder itself; the query's state fixed for
// its life. Guarantees exactly the value the expansion has, including undefined and `none`
// (ground.h's rules); a shape that does not match, a state function with an open cell, an
// undefined value of f, or an empty range falls back to the expansion.
#include <algorithm>
#include <map>
#include <tuple>
#include <unordered_map>

#include "frontend/builtins.h"
#include "smt/ground.h"

namespace tampc::smt {

using frontend::Builtin;
using wp::Kind;
using wp::Term;

bool MemberSet::contains(const Value& v) const {
  return std::binary_search(values.begin(), values.end(), v, valueLess);
}

std::uint32_t GroundQuery::addMemberSet(MemberSet set) {
  sets_.push_back(std::move(set));
  return static_cast<std::uint32_t>(sets_.size() - 1);
}

struct GroundQuery::IndexedShape {
  enum class Kind : std::uint8_t { Values, BlockedBy, Blockers };  // what the set holds
  Kind kind = Kind::Values;
  bool negate = false;         // forall (not in) or exists (in)
  const Term* function = nullptr;  // f(x)
  const Term* other = nullptr;     // T
  std::size_t symbol = 0;      // f's state symbol
  // f updated at one point, as wp leaves it after `f(U) := V`: the body reads
  // ite(x == U, V, f(x)) where it reads f(x) (forall only).
  const Term* at = nullptr;     // U
  const Term* value = nullptr;  // V
};

namespace {

bool isBinderApp(const Term& t, const std::string& binder) {
  return t.kind() == Kind::App && t.symbol() == wp::SymbolKind::State && t.arity() == 1 &&
         t.arg(0).kind() == Kind::Var && t.arg(0).name() == binder;
}

// ite(x == U, V, f(x)) (or U == x) with U, V free of x and U of x's sort, not optional: U's
// value is then one element of x's range or undefined.
bool isUpdatedApp(const Term& t, const std::string& binder, const wp::Sort& sort) {
  if (t.kind() != Kind::Ite || t.arg(0).kind() != Kind::Eq || !isBinderApp(t.arg(2), binder)) return false;
  const Term& eq = t.arg(0);
  for (int side = 0; side < 2; ++side) {
    const Term& x = eq.arg(side);
    const Term& u = eq.arg(1 - side);
    if (x.kind() == Kind::Var && x.name() == binder && !wp::occursFree(binder, u) && u.sort() == sort &&
        !wp::occursFree(binder, t.arg(1)))
      return true;
  }
  return false;
}

// Which side of a two-argument body is f(x) (0 or 1), or f updated at one point, when the other
// does not mention x.
std::optional<int> binderSide(const Term& body, const std::string& binder, const wp::Sort& sort, bool updated) {
  for (int side = 0; side < 2; ++side) {
    const Term& f = body.arg(side);
    if ((updated ? isUpdatedApp(f, binder, sort) : isBinderApp(f, binder)) &&
        !wp::occursFree(binder, body.arg(1 - side)))
      return side;
  }
  return std::nullopt;
}

}  // namespace

std::optional<GroundQuery::IndexedShape> GroundQuery::indexedShape(const Term& t) {
  if (!indexing_) return std::nullopt;
  // A quantifier that does not match is met once per instance of the quantifiers around it:
  // the cache remembers the failure by node. A match is rebuilt, which is cheap.
  if (shapeCache_.count(t.node()) > 0) return std::nullopt;
  auto fail = [&]() -> std::optional<IndexedShape> {
    shapeCache_.emplace(t.node(), t);
    return std::nullopt;
  };
  if (t.binders().size() != 1) return fail();
  const std::string& x = t.binders()[0].name;
  const bool isForall = t.kind() == Kind::Forall;
  const Term* body = &t.body();
  bool negated = false;
  if (body->kind() == Kind::Not) {
    negated = true;
    body = &body->arg(0);
  }
  IndexedShape shape;
  shape.negate = isForall;
  if (body->kind() == Kind::Eq || body->kind() == Kind::Ne) {
    // forall: f(x) != T or !(f(x) == T); exists: f(x) == T or !(f(x) != T).
    bool equal = (body->kind() == Kind::Eq) != negated;
    if (equal == isForall) return fail();
    shape.kind = IndexedShape::Kind::Values;
  } else if (body->kind() == Kind::App && body->symbol() == wp::SymbolKind::Builtin &&
             body->builtin() == static_cast<int>(Builtin::Blocks) && body->arity() == 2) {
    if (negated != isForall) return fail();  // forall !blocks(..), exists blocks(..)
    shape.kind = IndexedShape::Kind::BlockedBy;
  } else {
    return fail();
  }
  const wp::Sort& sort = t.binders()[0].sort;
  auto side = binderSide(*body, x, sort, false);
  bool updated = !side && isForall && (side = binderSide(*body, x, sort, true)).has_value();
  if (!side) return fail();
  if (shape.kind == IndexedShape::Kind::BlockedBy && *side == 1) shape.kind = IndexedShape::Kind::Blockers;
  shape.function = &body->arg(*side);
  shape.other = &body->arg(1 - *side);
  if (updated) {
    const Term& eq = shape.function->arg(0);
    shape.at = eq.arg(0).kind() == Kind::Var && eq.arg(0).name() == x ? &eq.arg(1) : &eq.arg(0);
    shape.value = &shape.function->arg(1);
    shape.function = &shape.function->arg(2);
  }
  shape.symbol = stateSymbol(*shape.function);
  if (world_.entities(t.binders()[0].sort.base).empty()) return fail();
  if (openHoles_.count(shape.symbol)) return fail();
  return shape;
}

// A shape's multiset by its function and what the set holds; its sets add `once` and `negate`.
std::uint64_t GroundQuery::multisetKey(const IndexedShape& shape) {
  return (static_cast<std::uint64_t>(shape.symbol) << 4) | (static_cast<std::uint64_t>(shape.kind) << 1);
}

// What element x contributes to the shape's multiset when f(x) is `v` (defined): the value
// itself, or the slots it blocks (is blocked by).
void GroundQuery::contribute(const IndexedShape& shape, const Value& v, std::vector<Value>& out) const {
  if (shape.kind == IndexedShape::Kind::Values) {
    out.push_back(v);
  } else if (v.tag == Value::Tag::Entity && v.sort == BaseSort::Slot) {
    world::SlotId s{v.index()};
    const auto& near =
        shape.kind == IndexedShape::Kind::BlockedBy ? world_.blockedBy(s) : world_.world().domain.blockersOf(s);
    for (world::SlotId n : near) out.push_back(Value::entity(BaseSort::Slot, n.index));
  }
}

// The multiset of the shape's function over every element, from the keeper when the state can
// say what changed since the keeper's entry was made (a search's state a segment later: a few
// cells), else evaluated at every element. Both give the same multiset (test_ground_index).
const IndexKeeper::Entry& GroundQuery::indexValues(const IndexedShape& shape) {
  const std::uint64_t key = multisetKey(shape);
  IndexKeeper& keeper = keeper_ ? *keeper_ : ownKeeper_;
  const LookupFn fn{true, shape.symbol, shape.function->isBool()};
  const std::optional<StateToken> now = state_->token();
  IndexKeeper::Entry* entry = keeper.find(key);
  std::vector<ChangedCell> changed;
  if (entry && entry->token && now && state_->changesSince(*entry->token, shape.symbol, changed)) {
    std::vector<Value> gone, come;
    bool consistent = true;
    for (const auto& c : changed) {
      if (budget_) budget_->tick();
      // The old value as apply() would have read it (a Bool function is false where undefined).
      Value old = fn.boolean && !c.old.defined() ? Value::boolean(false) : c.old;
      Value v = apply(fn, std::span<const Value>(&c.arg, 1));
      if (old.defined()) contribute(shape, old, gone);
      else if (entry->undefined > 0) --entry->undefined;
      else consistent = false;
      if (v.defined()) contribute(shape, v, come);
      else ++entry->undefined;
    }
    auto& values = entry->values;
    for (const Value& g : gone) {
      auto it = std::lower_bound(values.begin(), values.end(), g, valueLess);
      if (it == values.end() || !(*it == g)) {
        consistent = false;
        break;
      }
      values.erase(it);
    }
    for (const Value& c : come) values.insert(std::upper_bound(values.begin(), values.end(), c, valueLess), c);
    entry->token = now;
    if (consistent) return *entry;
  }
  IndexKeeper::Entry fresh;
  fresh.token = now;
  for (const Value& x : world_.entities(shape.function->arg(0).sort().base)) {
    if (budget_) budget_->tick();
    Value v = apply(fn, std::span<const Value>(&x, 1));
    if (v.defined()) contribute(shape, v, fresh.values);
    else ++fresh.undefined;
  }
  std::sort(fresh.values.begin(), fresh.values.end(), valueLess);
  return keeper.put(key, std::move(fresh));
}

// The set of `shape`, from the state; nothing when some f(x) is undefined where the expansion
// would be false for it (the Values shapes). With `once`, the values that exactly one element
// gives (for the updated shapes), tested positively.
const MemberSet* GroundQuery::indexedSet(const IndexedShape& shape, bool once) {
  const std::uint64_t key = multisetKey(shape) | (once ? 8 : 0) | (shape.negate ? 1 : 0);
  if (auto it = indexCache_.find(key); it != indexCache_.end())
    return it->second == ~std::uint32_t{0} ? nullptr : &sets_[it->second];
  const IndexKeeper::Entry& all = indexValues(shape);
  MemberSet set;
  set.negate = shape.negate && !once;
  // Values: an undefined T makes every instance false; blocks of a non-entity is false.
  set.whenUndefined = shape.kind != IndexedShape::Kind::Values && set.negate;
  const bool ok = shape.kind != IndexedShape::Kind::Values || all.undefined == 0;
  const auto& values = all.values;
  for (std::size_t i = 0; ok && i < values.size();) {
    std::size_t j = i;
    while (j < values.size() && values[j] == values[i]) ++j;
    if (!once || j - i == 1) set.values.push_back(values[i]);  // once: the values that occur exactly once
    i = j;
  }
  std::uint32_t id = ok ? addMemberSet(std::move(set)) : ~std::uint32_t{0};
  indexCache_.emplace(key, id);
  return ok ? &sets_[id] : nullptr;
}

std::optional<GId> GroundQuery::groundIndexed(const Term& t, Env& env) {
  auto shape = indexedShape(t);
  if (!shape) return std::nullopt;
  // Indices, not pointers: each set computed may move the others.
  const MemberSet* set = indexedSet(*shape, false);
  if (!set) return std::nullopt;
  const auto id = static_cast<std::uint32_t>(set - sets_.data());
  std::uint32_t once = 0;
  if (shape->at) {
    const MemberSet* single = indexedSet(*shape, true);
    if (!single) return std::nullopt;
    once = static_cast<std::uint32_t>(single - sets_.data());
  }
  GId other = ground(*shape->other, env);
  GId member = make(GKind::Member, {other}, id);
  if (!shape->at) return member;
  // forall x. F(x) ~ T with F = f updated at U to V, ~ the body's test:
  //   (U defined ==> V ~ T) && (T passes for every f(x) || T fails for f(U) alone, and f(U) ~ T fails)
  // where "fails for f(U) alone" is T among the values exactly one element gives.
  GId u = ground(*shape->at, env);
  GId v = ground(*shape->value, env);
  GId fu = make(GKind::Lookup, {u}, lookupTable(true, shape->symbol, shape->function->isBool()));
  const std::uint32_t blocks = lookupTable(false, static_cast<std::size_t>(Builtin::Blocks), true);
  auto fails = [&](GId of) {  // the body's test failing for the value `of`
    switch (shape->kind) {
      case IndexedShape::Kind::Values: return make(GKind::Eq, {of, other});
      case IndexedShape::Kind::BlockedBy: return make(GKind::Lookup, {of, other}, blocks);
      case IndexedShape::Kind::Blockers: return make(GKind::Lookup, {other, of}, blocks);
    }
    return false_;
  };
  auto passes = [&](GId of) {
    if (shape->kind == IndexedShape::Kind::Values) return make(GKind::Ne, {of, other});
    return make(GKind::Not, {fails(of)});
  };
  GId atU = make(GKind::Ite, {make(GKind::Eq, {u, u}), passes(v), true_});
  GId alone = make(GKind::And, {make(GKind::Member, {other}, once), fails(fu)});
  return make(GKind::And, {atU, make(GKind::Or, {member, alone})});
}

std::optional<Value> GroundQuery::valueIndexed(const Term& t, Env& env) {
  // Everything is known here, so the grounded form is a constant (making only constants).
  auto g = groundIndexed(t, env);
  if (!g || nodes_[*g].kind != GKind::Const) return std::nullopt;
  return nodes_[*g].value;
}

}  // namespace tampc::smt

namespace tampc::smt {

// The range of the second shape: R's slots when `t`'s one Slot binder s is guarded by a known
// `in(s, R)` (a conjunct of a forall's antecedent, or of an exists' body); nothing otherwise.
const std::vector<Value>* GroundQuery::narrowedRange(const Term& t, Env& env) {
  if (!indexing_) return nullptr;
  if (t.binders().size() != 1 || t.binders()[0].sort.base != BaseSort::Slot) return nullptr;
  const std::string& s = t.binders()[0].name;
  const Term* guard = &t.body();
  if (t.kind() == Kind::Forall) {
    if (guard->kind() != Kind::Implies) return nullptr;
    guard = &guard->arg(0);
  }
  auto isIn = [&](const Term& c) {
    return c.kind() == Kind::App && c.symbol() == wp::SymbolKind::Builtin &&
           c.builtin() == static_cast<int>(Builtin::In) && c.arity() == 2 && c.arg(0).kind() == Kind::Var &&
           c.arg(0).name() == s && !wp::occursFree(s, c.arg(1));
  };
  const Term* in = nullptr;
  if (isIn(*guard)) in = guard;
  else if (guard->kind() == Kind::And)
    for (const auto& c : guard->args())
      if (isIn(c)) {
        in = &c;
        break;
      }
  if (!in) return nullptr;
  GId r = ground(in->arg(1), env);
  const GNode& n = nodes_[r];
  if (n.kind != GKind::Const || n.value.tag != Value::Tag::Entity || n.value.sort != BaseSort::Region) return nullptr;
  return &world_.slotsIn(n.value.index());
}

}  // namespace tampc::smt

namespace tampc::smt {

namespace {

// One conjunct of an And seen as a condition on one node's value.
struct Exclusion {
  enum class Kind : std::uint8_t { Set, Lower, LowerStrict, Upper, UpperStrict } kind = Kind::Set;
  GId of = 0;                 // the node whose value is tested
  bool whenUndefined = false;  // Set: the conjunct's value when that node is undefined
  std::vector<Value> values;   // Set: the values it excludes
  std::int64_t bound = 0;      // the others: the Int bound
};

}  // namespace

// make(And)'s: conjuncts that each exclude constants from one node's values (`X != c`,
// `!blocks(c, X)`, `!blocks(X, c)`, `X == c || !blocks(X, c)`: what an expanded `free`, `clear`
// or the thesis's slot rule leaves) become one Member node per node and undefined behaviour, and
// Int bounds on one node (`c <= X`, the size rule) become the tightest. Each conjunct's value
// depends on that node's value alone and is unknown exactly when it is, so the three-valued
// value of the And is unchanged. kNoNode when nothing combines.
GId GroundQuery::combineExclusions(std::span<const GId> scratch) {
  if (!indexing_) return kNoNode;
  const std::vector<GId> args(scratch.begin(), scratch.end());  // make() below reuses the scratch
  const auto& d = world_.world().domain;
  auto constOf = [&](GId id) -> const Value* {
    return nodes_[id].kind == GKind::Const ? &nodes_[id].value : nullptr;
  };
  auto isBlocks = [&](const GNode& n) {
    return n.kind == GKind::Lookup && !lookups_[n.a].state &&
           lookups_[n.a].symbol == static_cast<std::size_t>(Builtin::Blocks) && n.args.size() == 2;
  };
  // !blocks(c, X) or !blocks(X, c) with c a slot.
  auto notBlocks = [&](const GNode& n, Exclusion& e) {
    if (n.kind != GKind::Not || !isBlocks(nodes_[n.args[0]])) return false;
    const GNode& b = nodes_[n.args[0]];
    for (int side = 0; side < 2; ++side) {
      const Value* c = constOf(b.args[side]);
      if (!c || constOf(b.args[1 - side]) || c->tag != Value::Tag::Entity || c->sort != BaseSort::Slot) continue;
      world::SlotId s{c->index()};
      const auto& near = side == 0 ? world_.blockedBy(s) : d.blockersOf(s);
      e.kind = Exclusion::Kind::Set;
      e.of = b.args[1 - side];
      e.whenUndefined = true;  // blocks of a non-entity is false
      e.values.clear();
      for (world::SlotId x : near) e.values.push_back(Value::entity(BaseSort::Slot, x.index));
      return true;
    }
    return false;
  };
  // X != c, or X == c as the first part of an Or (`value` says which).
  auto compared = [&](const GNode& n, GKind kind, GId& of, Value& c) {
    if (n.kind != kind) return false;
    for (int side = 0; side < 2; ++side)
      if (const Value* v = constOf(n.args[side]); v && v->defined() && !constOf(n.args[1 - side])) {
        of = n.args[1 - side];
        c = *v;
        return true;
      }
    return false;
  };
  auto parse = [&](GId id, Exclusion& e) {
    const GNode& n = nodes_[id];
    GId of = 0;
    Value c;
    if (compared(n, GKind::Ne, of, c)) {
      e = Exclusion{Exclusion::Kind::Set, of, false, {c}, 0};
      return true;
    }
    if (notBlocks(n, e)) return true;
    if ((n.kind == GKind::Lt || n.kind == GKind::Le)) {
      for (int side = 0; side < 2; ++side) {
        const Value* v = constOf(n.args[side]);
        if (!v || v->tag != Value::Tag::Int || constOf(n.args[1 - side])) continue;
        bool strict = n.kind == GKind::Lt;
        e.kind = side == 0 ? (strict ? Exclusion::Kind::LowerStrict : Exclusion::Kind::Lower)
                           : (strict ? Exclusion::Kind::UpperStrict : Exclusion::Kind::Upper);
        e.of = n.args[1 - side];
        e.bound = v->v;
        return true;
      }
      return false;
    }
    // X == c || E, or !(X != c) || E, with E an exclusion of X: E's values but c.
    if (n.kind == GKind::Or && n.args.size() == 2) {
      const GNode& first = nodes_[n.args[0]];
      bool eq = compared(first, GKind::Eq, of, c);
      bool notNe = !eq && first.kind == GKind::Not && compared(nodes_[first.args[0]], GKind::Ne, of, c);
      if ((!eq && !notNe) || !notBlocks(nodes_[n.args[1]], e) || e.of != of) return false;
      e.values.erase(std::remove(e.values.begin(), e.values.end(), c), e.values.end());
      // X undefined: `X == c` is false and E true; `!(X != c)` is true.
      return true;
    }
    return false;
  };
  std::vector<Exclusion> parsed(args.size());
  std::vector<bool> is(args.size(), false);
  std::size_t count = 0;
  for (std::size_t i = 0; i < args.size(); ++i) count += (is[i] = parse(args[i], parsed[i])) ? 1 : 0;
  if (count < 2) return kNoNode;
  // Each instance of a quantifier grounds its own copy of the bounded node (`size(?o)` once per
  // object of the size rule), so the nodes are grouped by what they are, not by their ids: the
  // same kind and table over the same argument nodes evaluate alike. Without this the 1000
  // bounds of the size rule on 1000 objects stayed 1000 conjuncts, each evaluated for every
  // candidate object.
  std::map<std::tuple<GKind, std::uint32_t, std::vector<GId>>, GId> same;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (!is[i]) continue;
    const GNode& of = nodes_[parsed[i].of];
    auto key = std::make_tuple(of.kind, of.a, std::vector<GId>(of.args.begin(), of.args.end()));
    parsed[i].of = same.emplace(std::move(key), parsed[i].of).first->second;
  }
  // Groups by (node, kind, undefined behaviour); the first member's place takes the group.
  std::vector<Exclusion> groups;
  std::vector<std::size_t> members;
  std::unordered_map<std::uint64_t, std::size_t> groupOf;
  std::vector<std::optional<std::size_t>> slot(args.size());  // the group that takes arg i's place
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (!is[i]) continue;
    const Exclusion& e = parsed[i];
    const std::uint64_t key = static_cast<std::uint64_t>(e.of) | (static_cast<std::uint64_t>(e.kind) << 32) |
                              (static_cast<std::uint64_t>(e.whenUndefined) << 35);
    auto [it, fresh] = groupOf.emplace(key, groups.size());
    if (fresh) {
      groups.push_back(e);
      members.push_back(1);
      slot[i] = it->second;
      continue;
    }
    Exclusion& group = groups[it->second];
    ++members[it->second];
    if (e.kind == Exclusion::Kind::Set) group.values.insert(group.values.end(), e.values.begin(), e.values.end());
    else if (e.kind == Exclusion::Kind::Lower || e.kind == Exclusion::Kind::LowerStrict) group.bound = std::max(group.bound, e.bound);
    else group.bound = std::min(group.bound, e.bound);
  }
  bool combined = false;
  for (std::size_t m : members) combined = combined || m > 1;
  if (!combined) return kNoNode;
  std::vector<GId> out;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (!is[i]) {
      out.push_back(args[i]);
      continue;
    }
    if (!slot[i]) continue;  // a later member of a group
    const std::size_t g = *slot[i];
    if (members[g] == 1) {
      out.push_back(args[i]);
      continue;
    }
    Exclusion& group = groups[g];
    switch (group.kind) {
      case Exclusion::Kind::Set: {
        MemberSet set;
        set.negate = true;
        set.whenUndefined = group.whenUndefined;
        set.values = std::move(group.values);
        std::sort(set.values.begin(), set.values.end(), valueLess);
        set.values.erase(std::unique(set.values.begin(), set.values.end()), set.values.end());
        out.push_back(make(GKind::Member, {group.of}, addMemberSet(std::move(set))));
        break;
      }
      case Exclusion::Kind::Lower: out.push_back(make(GKind::Le, {constant(Value::integer(group.bound)), group.of})); break;
      case Exclusion::Kind::LowerStrict: out.push_back(make(GKind::Lt, {constant(Value::integer(group.bound)), group.of})); break;
      case Exclusion::Kind::Upper: out.push_back(make(GKind::Le, {group.of, constant(Value::integer(group.bound))})); break;
      case Exclusion::Kind::UpperStrict: out.push_back(make(GKind::Lt, {group.of, constant(Value::integer(group.bound))})); break;
    }
  }
  return make(GKind::And, out);
}

}  // namespace tampc::smt
