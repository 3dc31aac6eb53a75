// The Z3 half of Solver (solver.h): the encoding of what the finite search left, and the check.
#include <z3++.h>

#include <algorithm>
#include <limits>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <unordered_map>

#include <fmt/format.h>

#include "smt/tuples.h"
#include "smt/z3/module.h"
#include "smt/z3/watchdog.h"

namespace tampc::smt {

namespace {

// Every assignment of `holes` (over their domains) in odometer order; false when there are
// more than `limit`.
template <typename Visit>
bool forEachAssignment(const GroundQuery& query, const std::vector<std::vector<Value>>& domains,
                       std::span<const std::uint32_t> holes, std::size_t limit, Visit&& visit) {
  auto sizeOf = [&](std::size_t i) { return domains[holes[i]].size(); };
  if (!tupleCount(holes.size(), sizeOf, limit)) return false;
  std::vector<std::optional<Value>> assignment(query.holes().size());
  forEachIndexTuple(holes.size(), sizeOf, [&](std::span<const std::size_t> at) {
    for (std::size_t i = 0; i < holes.size(); ++i) assignment[holes[i]] = domains[holes[i]][at[i]];
    visit(at, assignment);
  });
  return true;
}

// How entity values reach Z3: Int constants (the entity's index, `none` -1), or bit-vectors of
// `bits` bits (`none` all ones) when SolverOptions::bitVectors is set. Index variables of holes
// take the same sort. Z3's arithmetic solver pays for every equality atom between integer
// variables (the global strategy's frames, thousands of cells: about 6 ms per conflict), where a
// bit-vector equality is a few clauses of its SAT core.
class EntityCoding {
 public:
  EntityCoding(z3::context& ctx, unsigned bits) : ctx_(ctx), bits_(bits) {}
  bool bitVectors() const { return bits_ > 0; }
  z3::expr value(std::int64_t index) const {
    return bits_ ? ctx_.bv_val(static_cast<std::uint64_t>(index), bits_) : ctx_.int_val(index);
  }
  z3::expr none() const { return bits_ ? ctx_.bv_val(~std::uint64_t{0} >> (64 - bits_), bits_) : ctx_.int_val(-1); }
  z3::expr variable(const std::string& name) const {
    return bits_ ? ctx_.bv_const(name.c_str(), bits_) : ctx_.int_const(name.c_str());
  }
  z3::expr below(const z3::expr& v, std::size_t n) const {
    return bits_ ? z3::ult(v, value(static_cast<std::int64_t>(n))) : v >= 0 && v < static_cast<int>(n);
  }
  // The index a model gives a variable (0 when it gives none).
  std::size_t indexIn(const z3::expr& v) const {
    std::uint64_t u = 0;
    std::int64_t i = 0;
    if (bits_ ? v.is_numeral_u64(u) : (v.is_numeral_i64(i) && i >= 0 && (u = static_cast<std::uint64_t>(i), true)))
      return static_cast<std::size_t>(u);
    return 0;
  }

 private:
  z3::context& ctx_;
  unsigned bits_;
};

// Enough bits for every entity index of `world` and `none` beside them; a Path is numbered
// `from * bases + to` (ground.h).
unsigned entityBits(const WorldView& world) {
  std::uint64_t largest = world.baseCount() * world.baseCount();
  for (int s = 0; s <= static_cast<int>(BaseSort::Error); ++s) {
    auto sort = static_cast<BaseSort>(s);
    if (sort == BaseSort::Int || sort == BaseSort::Bool || sort == BaseSort::None || sort == BaseSort::Error) continue;
    for (const Value& v : world.entities(sort)) largest = std::max<std::uint64_t>(largest, static_cast<std::uint64_t>(v.v) + 1);
  }
  unsigned bits = 1;
  while ((std::uint64_t{1} << bits) < largest + 2) ++bits;
  return bits;
}

// The ground DAG as a Z3 formula, node by node, for a conjunct whose table over its holes would
// be too large (a requirement over many open cells, as conflict generalisation builds, or the
// global strategy's whole outline). A hole is a Z3 variable tied to its index variable's choice
// from its domain (the index itself for a whole entity sort); a Lookup is a case split over the
// argument tuples its arguments can take (computed bottom-up from the holes' domains), with an
// open cell's row being that cell's variable. Every value carries a definedness flag, since an
// atom over an undefined value is false (ground.h). The hole links are asserted in the caller's
// scope.
class StructuralEncoder {
 public:
  StructuralEncoder(z3::context& ctx, z3::solver& solver, GroundQuery& query, const GroundAnswer& residual,
                    const std::vector<z3::expr>& indexVars, std::size_t limit, const EntityCoding& coding)
      : ctx_(ctx), solver_(solver), query_(query), residual_(residual), indexVars_(indexVars), limit_(limit),
        coding_(coding) {}

  // Nothing when a Lookup's arguments take more than `limit` values.
  std::optional<z3::expr> formula(GId id) {
    auto e = encode(id);
    if (!e) return std::nullopt;
    return e->sort == ZSort::Bool ? e->defined && e->value : ctx_.bool_val(false);
  }

 private:
  // An undefined constant has no sort of its own: `as` gives it the one its use needs.
  enum class ZSort : std::uint8_t { Bool, Int, Entity, Undefined };
  struct Encoded {
    z3::expr value;
    z3::expr defined;
    ZSort sort;
  };

  Encoded constant(Value v) {
    switch (v.tag) {
      case Value::Tag::Bool: return {ctx_.bool_val(v.isTrue()), ctx_.bool_val(true), ZSort::Bool};
      case Value::Tag::None: return {coding_.none(), ctx_.bool_val(true), ZSort::Entity};
      case Value::Tag::Int: return {ctx_.int_val(static_cast<int64_t>(v.v)), ctx_.bool_val(true), ZSort::Int};
      case Value::Tag::Entity: return {coding_.value(v.v), ctx_.bool_val(true), ZSort::Entity};
      case Value::Tag::Undefined: break;
    }
    return {ctx_.int_val(0), ctx_.bool_val(false), ZSort::Undefined};
  }

  // `e` in Z3 sort `sort`: itself, or undefined when it has another (an undefined value).
  Encoded as(Encoded e, ZSort sort) {
    if (e.sort == sort) return e;
    switch (sort) {
      case ZSort::Bool: return {ctx_.bool_val(false), ctx_.bool_val(false), ZSort::Bool};
      case ZSort::Entity: return {coding_.value(0), ctx_.bool_val(false), ZSort::Entity};
      default: return {ctx_.int_val(0), ctx_.bool_val(false), sort};
    }
  }
  // The sort two values are compared or joined in: the first that has one.
  static ZSort joined(const Encoded& a, const Encoded& b) { return a.sort != ZSort::Undefined ? a.sort : b.sort; }
  static ZSort sortOf(const Value& v) {
    return v.tag == Value::Tag::Bool ? ZSort::Bool : v.tag == Value::Tag::Int ? ZSort::Int : ZSort::Entity;
  }

  std::optional<Encoded> hole(std::uint32_t h) {
    if (residual_.defs[h]) return encode(*residual_.defs[h]);
    if (auto it = holes_.find(h); it != holes_.end()) return it->second;
    if (!query_.holes()[h].finite) {  // an Int hole is its own variable, with no domain to index
      Encoded e{indexVars_[h], ctx_.bool_val(true), ZSort::Int};
      holes_.emplace(h, e);
      return e;
    }
    const auto& domain = residual_.domains[h];
    ZSort sort = domain.empty() ? ZSort::Undefined : sortOf(domain.front());
    // A domain of a whole entity sort (a frame's cell, a hole nothing narrowed) lists the
    // entities by index, `none` last: the value is the index itself, with no table to link them.
    std::size_t entities = domain.size();
    if (entities > 0 && domain.back().tag == Value::Tag::None) --entities;
    bool byIndex = entities > 0;
    for (std::size_t i = 0; i < entities && byIndex; ++i)
      byIndex = domain[i].tag == Value::Tag::Entity && domain[i].v == static_cast<std::int64_t>(i);
    if (byIndex) {
      const z3::expr& index = indexVars_[h];
      z3::expr value = entities == domain.size()
                           ? index
                           : z3::ite(index == coding_.value(static_cast<std::int64_t>(entities)), coding_.none(), index);
      Encoded e{value, ctx_.bool_val(true), ZSort::Entity};
      holes_.emplace(h, e);
      return e;
    }
    std::string name = fmt::format("v{}", h);
    z3::expr v = sort == ZSort::Bool   ? ctx_.bool_const(name.c_str())
                 : sort == ZSort::Int ? ctx_.int_const(name.c_str())
                                      : coding_.variable(name);
    z3::expr_vector among(ctx_);
    for (std::size_t i = 0; i < domain.size(); ++i) {
      z3::expr value = as(constant(domain[i]), sort).value;
      solver_.add(z3::implies(indexVars_[h] == coding_.value(static_cast<std::int64_t>(i)), v == value));
      among.push_back(v == value);
    }
    if (!domain.empty()) solver_.add(z3::mk_or(among));
    Encoded e{v, ctx_.bool_val(!domain.empty()), sort};
    holes_.emplace(h, e);
    return e;
  }

  std::optional<Encoded> encode(GId id) {
    if (auto it = memo_.find(id); it != memo_.end()) return it->second;
    auto e = build(id);
    if (e) memo_.emplace(id, *e);
    return e;
  }

  std::optional<Encoded> build(GId id) {
    const GNode& n = query_.node(id);
    if (n.kind == GKind::Const) return constant(n.value);
    if (n.kind == GKind::Hole) return hole(n.a);
    if (n.kind == GKind::Lookup) return lookup(n);
    std::vector<Encoded> args;
    for (GId a : n.args) {
      auto e = encode(a);
      if (!e) return std::nullopt;
      args.push_back(*e);
    }
    z3::expr yes = ctx_.bool_val(true);
    auto truth = [&](const Encoded& a) { return a.sort == ZSort::Bool ? a.defined && a.value : ctx_.bool_val(false); };
    auto defined = [&] {
      z3::expr d = yes;
      for (const auto& a : args) d = d && a.defined;
      return d;
    };
    switch (n.kind) {
      case GKind::Not: return Encoded{!truth(args[0]), yes, ZSort::Bool};
      case GKind::And:
      case GKind::Or: {
        z3::expr_vector parts(ctx_);
        for (const auto& a : args) parts.push_back(truth(a));
        return Encoded{n.kind == GKind::And ? z3::mk_and(parts) : z3::mk_or(parts), yes, ZSort::Bool};
      }
      case GKind::Ite: {
        ZSort sort = joined(args[1], args[2]);
        Encoded a = as(args[1], sort), b = as(args[2], sort);
        z3::expr c = truth(args[0]);
        return Encoded{z3::ite(c, a.value, b.value), z3::ite(c, a.defined, b.defined), sort};
      }
      case GKind::Eq:
      case GKind::Ne: {
        ZSort sort = joined(args[0], args[1]);
        if (sort == ZSort::Undefined) return Encoded{ctx_.bool_val(false), yes, ZSort::Bool};
        Encoded a = as(args[0], sort), b = as(args[1], sort);
        z3::expr atom = n.kind == GKind::Eq ? a.value == b.value : a.value != b.value;
        return Encoded{a.defined && b.defined && atom, yes, ZSort::Bool};
      }
      case GKind::Lt:
      case GKind::Le: {  // over Int only (the checker refuses another sort)
        Encoded a = as(args[0], ZSort::Int), b = as(args[1], ZSort::Int);
        z3::expr atom = n.kind == GKind::Lt ? a.value < b.value : a.value <= b.value;
        return Encoded{a.defined && b.defined && atom, yes, ZSort::Bool};
      }
      case GKind::Add:
      case GKind::Mul:
      case GKind::Sub:
      case GKind::Neg: {
        // Mathematical integers, each step undefined outside 64 bits, as the grounder's checked
        // arithmetic (wp/arith.h): Z3 cannot choose an Int hole whose sum overflows.
        z3::expr inRange = yes;
        auto fits = [&](const z3::expr& e) {
          inRange = inRange && e >= ctx_.int_val(INT64_MIN) && e <= ctx_.int_val(INT64_MAX);
        };
        z3::expr total = as(args[0], ZSort::Int).value;
        if (n.kind == GKind::Neg) {
          total = -total;
          fits(total);
        }
        for (std::size_t i = 1; i < args.size(); ++i) {
          z3::expr next = as(args[i], ZSort::Int).value;
          total = n.kind == GKind::Add ? total + next : n.kind == GKind::Sub ? total - next : total * next;
          fits(total);
        }
        return Encoded{total, defined() && inRange, ZSort::Int};
      }
      case GKind::Div:
      case GKind::Mod: {
        // Z3's Euclidean div and mod, defined where the divisor is not 0 and (div) the quotient
        // fits in 64 bits, as the grounder's checkedDiv and checkedMod.
        z3::expr a = as(args[0], ZSort::Int).value, b = as(args[1], ZSort::Int).value;
        z3::expr q = n.kind == GKind::Div ? a / b : z3::mod(a, b);
        z3::expr ok = b != ctx_.int_val(0) && q >= ctx_.int_val(INT64_MIN) && q <= ctx_.int_val(INT64_MAX);
        return Encoded{q, defined() && ok, ZSort::Int};
      }
      case GKind::InDomain: {
        const HoleInfo& info = query_.holes()[n.a];
        if (!info.finite) return Encoded{args[0].defined, yes, ZSort::Bool};
        z3::expr_vector in(ctx_);
        for (const Value& v : info.domain) {
          Encoded c = constant(v), a = as(args[0], c.sort);
          in.push_back(a.defined && a.value == c.value);
        }
        return Encoded{args[0].defined && (in.empty() ? ctx_.bool_val(false) : z3::mk_or(in)), yes, ZSort::Bool};
      }
      case GKind::Member: {  // as the expansion it stands for: one equality per value of the set
        const MemberSet& set = query_.memberSet(n.a);
        z3::expr_vector in(ctx_);
        for (const Value& v : set.values) {
          Encoded c = constant(v), a = as(args[0], c.sort);
          in.push_back(a.defined && a.value == c.value);
        }
        z3::expr member = in.empty() ? ctx_.bool_val(false) : z3::mk_or(in);
        z3::expr test = set.negate ? !member : member;
        return Encoded{z3::ite(args[0].defined, test, ctx_.bool_val(set.whenUndefined)), yes, ZSort::Bool};
      }
      default: break;
    }
    return std::nullopt;
  }

  // The values a node can take under its holes' domains, computed bottom-up (so a Lookup inside
  // a Lookup costs the product of its own arguments' value sets, not of every hole below);
  // nothing past `limit`.
  std::optional<std::vector<Value>> values(GId id) {
    if (auto it = values_.find(id); it != values_.end()) return it->second;
    auto v = computeValues(id);
    if (v) values_.emplace(id, *v);
    return v;
  }

  std::optional<std::vector<Value>> computeValues(GId id) {
    const GNode& n = query_.node(id);
    std::vector<Value> out;
    auto add = [&](Value v) {
      if (std::find(out.begin(), out.end(), v) == out.end()) out.push_back(v);
    };
    switch (n.kind) {
      case GKind::Const: return std::vector<Value>{n.value};
      case GKind::Hole: return holeValues(n.a);
      case GKind::Not: case GKind::And: case GKind::Or: case GKind::Eq: case GKind::Ne:
      case GKind::Lt: case GKind::Le: case GKind::InDomain: case GKind::Member:
        return std::vector<Value>{Value::boolean(false), Value::boolean(true)};
      case GKind::Ite:
        for (std::size_t i = 1; i < 3; ++i) {
          auto branch = values(n.args[i]);
          if (!branch) return std::nullopt;
          for (const Value& v : *branch) add(v);
        }
        return out;
      default: break;
    }
    // A Lookup: over the product of its arguments' value sets. (No world or state function
    // takes an Int, so arithmetic never stands as an argument.)
    if (n.kind != GKind::Lookup) return std::nullopt;
    auto sets = argumentSets(n);
    if (!sets) return std::nullopt;
    if (!query_.lookupIsState(n.a)) {
      const WorldRows& rows = worldRows(n.a, *sets);
      for (const auto& [v, tuples] : rows.byValue) out.push_back(v);
      if (rows.undefined) out.push_back(Value::undefined());
      return out;
    }
    bool fits = forEachTuple(*sets, [&](std::span<const Value> tuple) {
      if (auto open = query_.openCellHole(n.a, tuple)) {
        auto cell = holeValues(*open);
        if (!cell) return false;
        for (const Value& v : *cell) add(v);
      } else {
        add(query_.lookup(n.a, tuple));
      }
      return out.size() <= limit_;
    });
    if (!fits) return std::nullopt;
    return out;
  }

  std::optional<std::vector<Value>> holeValues(std::uint32_t h) {
    if (residual_.defs[h]) return values(*residual_.defs[h]);
    return residual_.domains[h];
  }

  // The value sets of a Lookup's arguments, whose product is the tuples it can be read at;
  // nothing when an argument has no value set or the product exceeds `limit`.
  std::optional<std::vector<std::vector<Value>>> argumentSets(const GNode& n) {
    std::vector<std::vector<Value>> sets;
    std::size_t product = 1;
    for (GId a : n.args) {
      auto v = values(a);
      if (!v || v->empty() || product > limit_ / v->size()) return std::nullopt;
      product *= v->size();
      sets.push_back(std::move(*v));
    }
    return sets;
  }

  // The table as a case split on the arguments, over every tuple they can take: a Bool function
  // is the disjunction of the tuples where it holds (most world relations hold on few tuples:
  // `blocks`), any other the values' ite chain, tuples of one value joined. An uninterpreted
  // function defined row by row said the same, but Z3 propagated nothing back from its value
  // to its arguments: the global strategy's frames drowned in congruence closure.
  std::optional<Encoded> lookup(const GNode& n) {
    auto sets = argumentSets(n);
    if (!sets) return std::nullopt;
    std::vector<Encoded> args;
    for (GId a : n.args) {
      auto e = encode(a);
      if (!e) return std::nullopt;
      args.push_back(*e);
    }
    // By the table's sort, not only by its rows: at arguments that are all undefined there are
    // no rows, and a Bool function read as an Int made `false == in(loc(holding), ?m)` false
    // with the hand empty (the differential test of test_goal.cpp found it).
    if (!query_.lookupIsState(n.a)) return worldLookup(n, *sets, args);
    ZSort sort = query_.lookupIsBool(n.a) ? ZSort::Bool : ZSort::Undefined;
    std::vector<std::pair<z3::expr, Encoded>> rows;  // (the arguments are this tuple, the row)
    bool encoded = forEachTuple(*sets, [&](std::span<const Value> tuple) {
      if (std::any_of(tuple.begin(), tuple.end(), [](const Value& v) { return !v.defined(); })) return true;
      auto open = query_.openCellHole(n.a, tuple);
      std::optional<Encoded> row = open ? hole(*open) : constant(query_.lookup(n.a, tuple));
      if (!row) return false;
      if (sort == ZSort::Undefined) sort = row->sort;
      rows.emplace_back(match(args, tuple), *row);
      return true;
    });
    if (!encoded) return std::nullopt;
    z3::expr all = ctx_.bool_val(true);
    for (const auto& a : args) all = all && a.defined;
    return joinRows(rows, sort, all);
  }

  // A world function's rows over a product of argument sets, grouped by value: computed once per
  // function and sets, since every frame reads `base(loc(o))` and `blocks(loc(o), ?slot)` again
  // (a relation over two slots has 10^4 tuples, of which tens hold).
  struct WorldRows {
    std::vector<std::pair<Value, std::vector<std::vector<Value>>>> byValue;  // defined values only
    bool undefined = false;  // some tuple has no value
  };
  struct SetsLess {
    bool operator()(const std::pair<std::uint32_t, std::vector<std::vector<Value>>>& a,
                    const std::pair<std::uint32_t, std::vector<std::vector<Value>>>& b) const {
      if (a.first != b.first) return a.first < b.first;
      return std::lexicographical_compare(a.second.begin(), a.second.end(), b.second.begin(), b.second.end(),
                                          [](const auto& x, const auto& y) {
                                            return std::lexicographical_compare(x.begin(), x.end(), y.begin(), y.end(), valueLess);
                                          });
    }
  };
  const WorldRows& worldRows(std::uint32_t table, const std::vector<std::vector<Value>>& sets) {
    auto key = std::pair{table, sets};
    if (auto it = worldRows_.find(key); it != worldRows_.end()) return it->second;
    WorldRows rows;
    forEachTuple(sets, [&](std::span<const Value> tuple) {
      // A world function of ⊥ is ⊥: such a tuple has no row, but the value set must say that the
      // lookup can be undefined (an empty set made `route(base(loc(holding)), here)` with the
      // hand empty "too large to ground" for the Lookup above it).
      bool undefinedArgument = std::any_of(tuple.begin(), tuple.end(), [](const Value& v) { return !v.defined(); });
      Value v = undefinedArgument ? Value::undefined() : query_.lookup(table, tuple);
      if (!v.defined()) {
        rows.undefined = true;
        return true;
      }
      auto same = std::find_if(rows.byValue.begin(), rows.byValue.end(), [&](const auto& r) { return r.first == v; });
      if (same == rows.byValue.end()) same = rows.byValue.insert(rows.byValue.end(), {v, {}});
      same->second.emplace_back(tuple.begin(), tuple.end());
      return true;
    });
    return worldRows_.emplace(std::move(key), std::move(rows)).first->second;
  }

  std::optional<Encoded> worldLookup(const GNode& n, const std::vector<std::vector<Value>>& sets,
                                     const std::vector<Encoded>& args) {
    const WorldRows& table = worldRows(n.a, sets);
    ZSort sort = query_.lookupIsBool(n.a) ? ZSort::Bool : ZSort::Undefined;
    std::vector<std::pair<z3::expr, Encoded>> rows;
    for (const auto& [v, tuples] : table.byValue) {
      Encoded c = constant(v);
      if (sort == ZSort::Bool && !v.isTrue()) continue;  // the disjunction needs the tuples that hold
      if (sort == ZSort::Undefined) sort = c.sort;
      z3::expr_vector matches(ctx_);
      for (const auto& tuple : tuples) matches.push_back(match(args, tuple));
      rows.emplace_back(z3::mk_or(matches), c);
    }
    z3::expr all = ctx_.bool_val(true);
    for (const auto& a : args) all = all && a.defined;
    return joinRows(rows, sort, all);
  }

  // The arguments are `tuple`.
  z3::expr match(const std::vector<Encoded>& args, std::span<const Value> tuple) {
    z3::expr_vector at(ctx_);
    for (std::size_t i = 0; i < tuple.size(); ++i) {
      Encoded c = constant(tuple[i]);
      at.push_back(as(args[i], c.sort).value == c.value);
    }
    return z3::mk_and(at);
  }

  // A Lookup from its rows (when the arguments match, the row's value), with `all` the
  // arguments' definedness.
  Encoded joinRows(std::vector<std::pair<z3::expr, Encoded>>& rows, ZSort sort, const z3::expr& all) {
    if (sort == ZSort::Bool) {  // a formula, never undefined: false where an argument or the cell is
      z3::expr_vector holds(ctx_);
      for (auto& [when, row] : rows) {
        Encoded r = as(row, ZSort::Bool);
        if (r.value.is_false() || r.defined.is_false()) continue;
        holds.push_back(when && r.defined && r.value);
      }
      return Encoded{all && (holds.empty() ? ctx_.bool_val(false) : z3::mk_or(holds)), ctx_.bool_val(true), ZSort::Bool};
    }
    if (sort == ZSort::Undefined) return constant(Value::undefined());  // undefined at every tuple
    // Rows of one known value share a branch; a row of an open cell is its own.
    std::vector<std::pair<z3::expr, z3::expr_vector>> byValue;  // (value, the tuples that give it)
    z3::expr value = as(constant(Value::undefined()), sort).value;
    z3::expr_vector defined(ctx_);
    for (auto& [when, row] : rows) {
      Encoded r = as(row, sort);
      if (r.defined.is_false()) continue;
      defined.push_back(r.defined.is_true() ? when : when && r.defined);
      if (!r.defined.is_true() || !r.value.is_numeral()) {
        value = z3::ite(when, r.value, value);
        continue;
      }
      auto same = std::find_if(byValue.begin(), byValue.end(), [&](const auto& b) { return z3::eq(b.first, r.value); });
      if (same == byValue.end()) same = byValue.insert(byValue.end(), {r.value, z3::expr_vector(ctx_)});
      same->second.push_back(when);
    }
    for (auto& [known, matches] : byValue) value = z3::ite(z3::mk_or(matches), known, value);
    return Encoded{value, all && (defined.empty() ? ctx_.bool_val(false) : z3::mk_or(defined)), sort};
  }

  z3::context& ctx_;
  z3::solver& solver_;
  GroundQuery& query_;
  const GroundAnswer& residual_;
  const std::vector<z3::expr>& indexVars_;
  std::size_t limit_;
  const EntityCoding& coding_;
  std::unordered_map<GId, Encoded> memo_;
  std::unordered_map<std::uint32_t, Encoded> holes_;
  std::unordered_map<GId, std::vector<Value>> values_;
  std::map<std::pair<std::uint32_t, std::vector<std::vector<Value>>>, WorldRows, SetsLess> worldRows_;
};

// One Z3 context and one reused solver for the whole run.
class Z3Session final : public Z3ResidualSolver {
 public:
  explicit Z3Session(const SolverOptions& options)
      : options_(options), solver_(makeSolver(context_, options)) {
    z3::params p(context_);
    if (options_.timeoutMs > 0) p.set("timeout", options_.timeoutMs);
    p.set("unsat_core", true);
    solver_.set(p);
  }

  SolveResult solve(GroundQuery& query, const GroundAnswer& residual, unsigned resourceLimit,
                    unsigned timeLimitMs) override {
    try {
      return check(query, residual, resourceLimit, timeLimitMs);
    } catch (const z3::exception& e) {
      SolveResult result;
      result.reason = e.msg();
      return result;
    }
  }

 private:
  // Everything asserted inside a Scope is retracted when it ends, so one query never sees
  // another's assertions.
  class Scope {
   public:
    explicit Scope(z3::solver& solver) : solver_(solver) { solver_.push(); }
    ~Scope() { solver_.pop(); }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    z3::solver& solver_;
  };

  SolveResult check(GroundQuery& query, const GroundAnswer& residual, unsigned resourceLimit, unsigned timeLimitMs) {
    SolveResult result;
    result.usedZ3 = true;
    const auto& holes = query.holes();
    z3::context& ctx = context_;
    z3::solver& solver = solver_;
    Scope scope(solver);

    // Holes that propagation did not define, each an index into its narrowed domain.
    const auto& domains = residual.domains;
    EntityCoding coding(ctx, options_.bitVectors ? entityBits(query.world()) : 0);
    std::vector<z3::expr> vars;
    // An Int hole's variable is its value (structural encoding only: it has no table).
    for (std::size_t h = 0; h < holes.size(); ++h) {
      std::string name = fmt::format("h{}", h);
      vars.push_back(holes[h].finite ? coding.variable(name) : ctx.int_const(name.c_str()));
      if (!residual.defs[h] && holes[h].finite) solver.add(coding.below(vars.back(), domains[h].size()));
    }
    z3::expr_vector assumptions(ctx);
    StructuralEncoder structural(ctx, solver, query, residual, vars, options_.valueLimit, coding);
    for (std::size_t c = 0; c < residual.roots.size(); ++c) {
      GId rootId = residual.roots[c];
      const GNode& root = query.node(rootId);
      z3::expr table = ctx.bool_val(false);
      if (root.kind == GKind::Const) {
        table = ctx.bool_val(root.value.isTrue());
      } else {
        z3::expr_vector rows(ctx);
        auto addRow = [&](std::span<const std::size_t> at, const std::vector<std::optional<Value>>& a) {
          auto v = query.eval(rootId, a);
          if (!v || !v->isTrue()) return;
          z3::expr row = ctx.bool_val(true);
          for (std::size_t i = 0; i < at.size(); ++i)
            row = row && vars[root.holes[i]] == coding.value(static_cast<std::int64_t>(at[i]));
          rows.push_back(row);
        };
        bool overInt = std::any_of(root.holes.begin(), root.holes.end(), [&](std::uint32_t h) { return !holes[h].finite; });
        bool fits = !options_.alwaysStructural && !overInt &&
                    forEachAssignment(query, domains, root.holes, options_.tableLimit, addRow);
        if (fits) {
          table = rows.empty() ? ctx.bool_val(false) : z3::mk_or(rows);
        } else if (auto formula = structural.formula(rootId)) {
          table = *formula;
        } else {
          result.reason = "a requirement is too large to ground over its holes";
          return result;
        }
      }
      // Tracked: the literal names the conjunct, so the unsat core maps back to its label.
      z3::expr tracker = ctx.bool_const(fmt::format("conjunct_{}", c).c_str());
      solver.add(z3::implies(tracker, table));
      assumptions.push_back(tracker);
    }
    // The limit applies to this check only.
    struct ResourceLimit {
      z3::context& ctx;
      z3::solver& solver;
      bool set;
      ResourceLimit(z3::context& c, z3::solver& s, unsigned limit) : ctx(c), solver(s), set(limit > 0) {
        if (set) apply(limit);
      }
      ~ResourceLimit() {
        if (set) apply(0);
      }
      void apply(unsigned limit) {
        z3::params p(ctx);
        p.set("rlimit", limit);
        solver.set(p);
      }
    } limit(ctx, solver, resourceLimit);
    // No query may outlast the search's deadline: the per-query timeout shrinks to what is left,
    // and to the caller's limit on this one.
    unsigned timeout = options_.timeoutMs;
    auto tighten = [&](unsigned ms) { timeout = timeout > 0 ? std::min(timeout, ms) : ms; };
    if (const Budget* budget = query.budget())
      if (auto left = budget->remainingMs()) tighten(*left);
    if (timeLimitMs > 0) tighten(timeLimitMs);
    // Set for this check only, like the resource limit: the solver is reused for every query.
    struct TimeLimit {
      z3::context& ctx;
      z3::solver& solver;
      unsigned restore;
      bool set;
      TimeLimit(z3::context& c, z3::solver& s, unsigned ms, unsigned usual) : ctx(c), solver(s), restore(usual), set(ms > 0) {
        if (set) apply(ms);
      }
      ~TimeLimit() {
        if (set) apply(restore);
      }
      void apply(unsigned ms) {
        z3::params p(ctx);
        p.set("timeout", ms);
        solver.set(p);
      }
    } timeLimit(ctx, solver, timeout,
                options_.timeoutMs > 0 ? options_.timeoutMs : std::numeric_limits<unsigned>::max());
    z3::check_result verdict;
    {
      Watchdog watchdog(ctx, timeout);
      verdict = solver.check(assumptions);
    }
    switch (verdict) {
      case z3::sat: {
        result.status = Status::Sat;
        z3::model model = solver.get_model();
        std::vector<std::optional<Value>> assignment(holes.size());
        for (std::size_t h = 0; h < holes.size(); ++h) {
          if (!residual.defs[h] && !holes[h].finite) {
            z3::expr v = model.eval(vars[h], true);
            std::int64_t value = 0;
            if (v.is_numeral()) v.is_numeral_i64(value);
            assignment[h] = Value::integer(value);
            continue;
          }
          if (residual.defs[h] || domains[h].empty()) continue;
          std::size_t index = coding.indexIn(model.eval(vars[h], true));
          if (index >= domains[h].size()) index = 0;
          assignment[h] = domains[h][index];
        }
        for (std::size_t h = 0; h < holes.size(); ++h)
          if (residual.defs[h]) assignment[h] = query.eval(*residual.defs[h], assignment);
        for (auto& v : assignment) result.model.push_back(v.value_or(Value::undefined()));
        break;
      }
      case z3::unsat: {
        result.status = Status::Unsat;
        z3::expr_vector core = solver.unsat_core();
        for (unsigned i = 0; i < core.size(); ++i) {
          std::string name = core[i].decl().name().str();
          std::size_t index = std::stoul(name.substr(name.find('_') + 1));
          result.core.push_back(query.conjuncts()[index].label);
        }
        break;
      }
      case z3::unknown:
        result.status = Status::Unknown;
        result.reason = solver.reason_unknown();
        // The watchdog's interrupt says `interrupted`, Z3's own timer `canceled` or `timeout`.
        if (result.reason == "canceled" || result.reason == "interrupted") result.reason = "timeout";
        if (query.budget() && query.budget()->expired()) result.reason = "the time limit ran out";
        break;
    }
    return result;
  }

  // With bit-vector entities (the global strategy's one query), equalities that define a frame's
  // cells are solved away and the rest bit-blasted before the SMT core sees it: the thesis's
  // 10-object pair took 37 s in the plain `smt` tactic, 1.1 s so (z3 4.8.12, the dumped query).
  static z3::solver makeSolver(z3::context& ctx, const SolverOptions& options) {
    if (!options.bitVectors) return z3::tactic(ctx, "smt").mk_solver();
    z3::tactic pipeline = z3::tactic(ctx, "simplify") & z3::tactic(ctx, "propagate-values") &
                          z3::tactic(ctx, "solve-eqs") & z3::tactic(ctx, "bit-blast") & z3::tactic(ctx, "smt");
    return pipeline.mk_solver();
  }

  SolverOptions options_;
  z3::context context_;
  z3::solver solver_;
};

}  // namespace

std::unique_ptr<Z3ResidualSolver> makeZ3ResidualSolver(const SolverOptions& options) {
  return std::make_unique<Z3Session>(options);
}

}  // namespace tampc::smt
