#include "wp/passive.h"


#include <algorithm>
#include <map>

#include "wp/limits.h"
#include "wp/subst.h"

namespace tampc::wp {

PassiveNames::PassiveNames(std::vector<std::string> taken) : taken_(taken.begin(), taken.end()) {}

void PassiveNames::take(const Term& t) {
  if (t.isNull()) return;
  walk(t, [&](const Term& s) {
    if (s.kind() == Kind::Var || s.kind() == Kind::Hole || s.kind() == Kind::App) taken_.insert(s.name());
    for (const auto& b : s.binders()) taken_.insert(b.name);
    return true;
  });
}

void PassiveNames::take(const gcl::Block& block) {
  for (const auto& c : block) {
    std::visit(
        [&](const auto& n) {
          using T = std::decay_t<decltype(n)>;
          if constexpr (std::is_same_v<T, gcl::Assign>) {
            for (const auto& t : n.targets) take(t);
            for (const auto& v : n.values) take(v);
          } else if constexpr (std::is_same_v<T, gcl::ForallUpdate>) {
            take(n.guard);
            take(n.target);
            take(n.value);
          } else if constexpr (std::is_same_v<T, gcl::Assert> || std::is_same_v<T, gcl::Cut>) {
            take(n.condition);
          } else if constexpr (std::is_same_v<T, gcl::Havoc>) {
            take(n.post);
            for (const auto& t : n.targets) take(t);
          } else if constexpr (std::is_same_v<T, gcl::Call>) {
            take(n.body);
          } else if constexpr (std::is_same_v<T, gcl::If> || std::is_same_v<T, gcl::Do>) {
            for (const auto& b : n.branches) {
              take(b.guard);
              take(b.body);
            }
            if constexpr (std::is_same_v<T, gcl::Do>) {
              take(n.invariant);
              take(n.bound);
            }
          }
        },
        c.node);
  }
}

Term PassiveNames::fresh(const std::string& base, Sort sort) {
  std::size_t& k = next_[base];
  std::string name;
  do name = base + "_" + std::to_string(++k);
  while (taken_.count(name) != 0);
  taken_.insert(name);
  return var(std::move(name), sort);
}

namespace {

// Whether a program's value may be ⊥ in ℤ, where `--check` reads it: a division, or the least or
// greatest value of a range that may be empty (defined.h). Other terms always have a value there,
// and their definitions stay plain equations (a guard would only lengthen the formula).
bool mayLackValue(const Term& value) {
  bool partial = false;
  walk(value, [&](const Term& t) {
    partial = partial || t.kind() == Kind::Div || t.kind() == Kind::Mod || t.kind() == Kind::Min || t.kind() == Kind::Max;
    return !partial;
  });
  return partial;
}

// "No assertion fails" and "can end normally" of a passive statement (passive.h).
struct Passive {
  Term n;
  Term w;
};

// The current name of each assigned program variable or state variable; a name not here still
// means itself.
using Names = std::map<std::string, Term>;

class Passifier {
 public:
  explicit Passifier(PassiveNames& names) : names_(names) {}

  Term run(const gcl::Block& block, const Term& post) {
    Names current;
    Passive p = sequence(block, current);
    Term goal = p.w.isTrue() ? read(post, current) : implies(p.w, read(post, current));
    Term body = p.n.isTrue() ? goal : mkAnd(p.n, goal);
    return defs_.empty() ? body : implies(mkAnd(std::move(defs_)), body);
  }

 private:
  // `t` read in the current names: one simultaneous substitution (values are names or leaves).
  Term read(const Term& t, const Names& current) const {
    if (current.empty()) return t;
    Substitution s;
    for (const auto& [name, value] : current) {
      const Term& target = targets_.at(name);
      if (target.kind() == Kind::Var) s.bindVar(name, value);
      else s.update(StateUpdate{name, {}, {}, Term{}, value});
    }
    return s.apply(t);
  }

  Passive sequence(const gcl::Block& block, Names& current) {
    std::vector<Passive> parts;
    parts.reserve(block.size());
    for (const auto& c : block) parts.push_back(command(c, current));
    // N(S1; ...; Sn) = N1 ∧ (W1 ⇒ N2 ∧ (W2 ⇒ ...)), built from the back with the conjunctions
    // flat, so only a statement that can fail to end (an `if`, an `abort`) adds a level.
    std::vector<Term> reversed;
    std::vector<Term> ends;
    for (auto it = parts.rbegin(); it != parts.rend(); ++it) {
      if (!it->w.isTrue()) {
        ends.push_back(it->w);
        if (!reversed.empty()) {
          Term rest = mkAnd(std::vector<Term>(reversed.rbegin(), reversed.rend()));
          reversed = {implies(it->w, std::move(rest))};
        }
      }
      if (!it->n.isTrue()) reversed.push_back(it->n);
    }
    std::reverse(ends.begin(), ends.end());
    return {mkAnd(std::vector<Term>(reversed.rbegin(), reversed.rend())), mkAnd(std::move(ends))};
  }

  Passive command(const gcl::Command& c, Names& current) {
    return std::visit([&](const auto& node) { return rule(node, current); }, c.node);
  }

  Passive rule(const gcl::Skip&, Names&) { return {trueTerm(), trueTerm()}; }
  Passive rule(const gcl::HoleIntro&, Names&) { return {trueTerm(), trueTerm()}; }
  Passive rule(const gcl::Abort&, Names&) { return {falseTerm(), falseTerm()}; }
  Passive rule(const gcl::Assert& a, Names& current) {
    // A teaching program's `assert` is an obligation of its own, which only the expanded form makes.
    if (a.kind == gcl::AssertKind::Check) throw PassiveUnsupported("an `assert` or a procedure call");
    return {read(a.condition, current), trueTerm()};
  }
  Passive rule(const gcl::Cut&, Names&) { throw PassiveUnsupported("an intermediate assertion"); }
  Passive rule(const gcl::Havoc&, Names&) { throw PassiveUnsupported("a procedure call"); }
  Passive rule(const gcl::Call& call, Names& current) { return sequence(call.body, current); }
  Passive rule(const gcl::ForallUpdate&, Names&) { throw PassiveUnsupported("a `forall` update"); }
  Passive rule(const gcl::Do&, Names&) { throw PassiveUnsupported("a loop inside a statement"); }

  Passive rule(const gcl::Assign& a, Names& current) {
    std::vector<Term> values;
    for (const auto& v : a.values) values.push_back(read(v, current));  // all in the state before
    for (std::size_t i = 0; i < a.targets.size(); ++i) {
      const Term& target = a.targets[i];
      if (target.kind() != Kind::Var && !(target.kind() == Kind::App && target.arity() == 0))
        throw PassiveUnsupported("a function update");
      targets_.emplace(target.name(), target);
      // A leaf is its own name; anything larger gets one, so no term grows along the sequence.
      if (values[i].arity() == 0 && values[i].kind() != Kind::Forall && values[i].kind() != Kind::Exists) {
        current[target.name()] = values[i];
        continue;
      }
      Term name = names_.fresh(target.name(), target.sort());
      // A value that may have none (`x mod y` at y = 0) defines nothing there: `v == v` is false
      // exactly where v is ⊥ (defined.h), and a definition that were false would make every
      // claim after it hold vacuously, hiding the `divisor not 0` assert before it.
      Term def = eq(name, values[i]);
      defs_.push_back(mayLackValue(values[i]) ? implies(eq(values[i], values[i]), def) : def);
      current[target.name()] = name;
    }
    return {trueTerm(), trueTerm()};
  }

  Passive rule(const gcl::If& i, Names& current) {
    std::vector<Term> guards, ns, ws;
    std::vector<Names> after;
    for (const auto& branch : i.branches) {
      Term guard = read(branch.guard, current);
      Names mine = current;
      Passive p = sequence(branch.body, mine);
      if (!p.n.isTrue()) ns.push_back(implies(guard, p.n));
      guards.push_back(guard);
      ws.push_back(p.w.isTrue() ? guard : mkAnd(guard, p.w));
      after.push_back(std::move(mine));
    }
    // The join: a name some branch changed gets one new name, equal to each branch's.
    std::vector<std::string> changed;
    for (const auto& names : after)
      for (const auto& [name, value] : names) {
        auto before = current.find(name);
        if ((before == current.end() || before->second != value) &&
            std::find(changed.begin(), changed.end(), name) == changed.end())
          changed.push_back(name);
      }
    for (const auto& name : changed) {
      auto valueIn = [&](const Names& names) {
        auto it = names.find(name);
        return it != names.end() ? it->second : targets_.at(name);
      };
      bool same = std::all_of(after.begin(), after.end(), [&](const Names& n) { return valueIn(n) == valueIn(after.front()); });
      if (same) {
        current[name] = valueIn(after.front());
        continue;
      }
      Term joined = names_.fresh(name, targets_.at(name).sort());
      for (std::size_t j = 0; j < after.size(); ++j) ws[j] = mkAnd(ws[j], eq(joined, valueIn(after[j])));
      current[name] = joined;
    }
    ns.insert(ns.begin(), mkOr(std::move(guards)));
    return {mkAnd(std::move(ns)), mkOr(std::move(ws))};
  }

  PassiveNames& names_;
  std::vector<Term> defs_;
  std::unordered_map<std::string, Term> targets_;  // each assigned name's own term (Var or state)
};

}  // namespace

Term passiveWp(const gcl::Block& block, const Term& post, PassiveNames& names) {
  Term result = Passifier(names).run(block, post);
  if (result.depth() > kMaxTermDepth)
    throw TermTooDeep(block.empty() ? frontend::Span{} : block.front().span, result.depth());
  return result;
}

}  // namespace tampc::wp
