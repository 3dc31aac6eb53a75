#include "wp/evaluate.h"

#include "wp/arith.h"
#include "wp/obligations.h"
#include "wp/range.h"
#include "wp/subst.h"

#include <algorithm>
#include <cstdlib>

namespace tampc::wp {

namespace {

Value overflowed() { return Value::unknown(); }

Value arithmetic(Kind kind, const std::vector<Value>& vs) {
  for (const auto& v : vs)
    if (v.kind != Value::Kind::Int) return Value::unknown();
  std::int64_t acc = vs.front().number;
  for (std::size_t i = 1; i < vs.size(); ++i) {
    auto next = checkedArith(kind, acc, vs[i].number);
    if (!next) return overflowed();  // or a zero divisor: no value either way
    acc = *next;
  }
  return Value::ofInt(acc);
}

Value comparison(Kind kind, const Value& a, const Value& b) {
  if (!a.known() || !b.known()) return Value::unknown();
  if (kind == Kind::Eq) return Value::ofBool(a == b);
  if (kind == Kind::Ne) return Value::ofBool(!(a == b));
  if (a.kind != Value::Kind::Int || b.kind != Value::Kind::Int) return Value::unknown();
  switch (kind) {
    case Kind::Lt: return Value::ofBool(a.number < b.number);
    case Kind::Le: return Value::ofBool(a.number <= b.number);
    case Kind::Gt: return Value::ofBool(a.number > b.number);
    default: return Value::ofBool(a.number >= b.number);
  }
}

bool mentions(const Term& t, const std::vector<Binder>& binders, std::size_t from) {
  for (std::size_t k = from; k < binders.size(); ++k)
    if (occursFree(binders[k].name, t)) return true;
  return false;
}

void conjunctsOf(const Term& t, std::vector<Term>& out) {
  if (t.kind() == Kind::And) {
    for (const auto& a : t.args()) conjunctsOf(a, out);
    return;
  }
  out.push_back(t);
}

}  // namespace

Value Value::parse(const std::string& text) {
  if (text == "true") return ofBool(true);
  if (text == "false") return ofBool(false);
  if (!text.empty()) {
    char* end = nullptr;
    errno = 0;
    long long n = std::strtoll(text.c_str(), &end, 10);
    if (*end == '\0' && errno == 0) return ofInt(n);
  }
  return ofOther(text);
}

std::string Value::text() const {
  switch (kind) {
    case Kind::Int: return std::to_string(number);
    case Kind::Bool: return number != 0 ? "true" : "false";
    case Kind::Other: return other;
    default: return "?";
  }
}

Value Evaluator::eval(const Term& t) {
  if (budget_ == 0) return Value::unknown();
  --budget_;
  return evalNode(t);
}

Value Evaluator::evalNode(const Term& t) {
  switch (t.kind()) {
    case Kind::IntConst: return Value::ofInt(t.intValue());
    case Kind::BoolConst: return Value::ofBool(t.boolValue());
    case Kind::NoneConst: return Value::ofOther("none");
    case Kind::Var: {
      auto it = bound_.find(t.name());
      if (it != bound_.end() && !it->second.empty()) return it->second.back();
      return in_.name(t);
    }
    case Kind::Hole: return in_.name(t);
    case Kind::App: {
      if (t.arity() == 0) return in_.name(t);
      std::vector<Value> args;
      for (const auto& a : t.args()) {
        Value v = eval(a);
        if (!v.known()) return Value::unknown();
        args.push_back(std::move(v));
      }
      Value v = in_.apply(t, args);
      if (v.known()) {
        Lookup l{t.name(), std::move(args), v};
        if (std::find(lookups_.begin(), lookups_.end(), l) == lookups_.end()) lookups_.push_back(std::move(l));
      }
      return v;
    }
    case Kind::Ite: {
      Value c = eval(t.arg(0));
      if (!c.known()) return Value::unknown();
      return eval(t.arg(c.isTrue() ? 1 : 2));
    }
    case Kind::Not: {
      Value a = eval(t.arg(0));
      return a.known() ? Value::ofBool(!a.isTrue()) : a;
    }
    case Kind::And:
    case Kind::Or: {
      // Kleene: a decisive argument decides, whatever the unknown ones would be.
      bool decisive = t.kind() == Kind::Or;
      bool unknown = false;
      for (const auto& a : t.args()) {
        Value v = eval(a);
        if (!v.known()) unknown = true;
        else if (v.isTrue() == decisive) return Value::ofBool(decisive);
      }
      return unknown ? Value::unknown() : Value::ofBool(!decisive);
    }
    case Kind::Implies: {
      Value a = eval(t.arg(0));
      if (a.isFalse()) return Value::ofBool(true);
      Value b = eval(t.arg(1));
      if (b.isTrue()) return b;
      if (a.isTrue()) return b;
      return Value::unknown();
    }
    case Kind::Iff: {
      Value a = eval(t.arg(0));
      Value b = eval(t.arg(1));
      if (!a.known() || !b.known()) return Value::unknown();
      return Value::ofBool(a == b);
    }
    case Kind::Eq: case Kind::Ne: case Kind::Lt: case Kind::Le: case Kind::Gt: case Kind::Ge:
    {
      // In order: the lookups a counterexample shows are listed as they were made, and the
      // order of a call's arguments is the compiler's (GCC and clang differ).
      Value a = eval(t.arg(0));
      Value b = eval(t.arg(1));
      return comparison(t.kind(), a, b);
    }
    case Kind::Add: case Kind::Sub: case Kind::Mul: case Kind::Div: case Kind::Mod: {
      std::vector<Value> vs;
      for (const auto& a : t.args()) vs.push_back(eval(a));
      return arithmetic(t.kind(), vs);
    }
    case Kind::Neg: {
      Value a = eval(t.arg(0));
      if (a.kind != Value::Kind::Int) return Value::unknown();
      std::int64_t r = 0;
      if (__builtin_sub_overflow(std::int64_t{0}, a.number, &r)) return overflowed();
      return Value::ofInt(r);
    }
    case Kind::Forall:
    case Kind::Exists: return quantifier(t);
    case Kind::Sum: case Kind::Prod: case Kind::Count: case Kind::Min: case Kind::Max: return rangeQuantifier(t);
    case Kind::Lambda: return Value::unknown();  // only as a range quantifier's argument
  }
  return Value::unknown();
}

// The range of an Int binder from the guard of the body (the antecedent of a `forall`'s
// implication, the conjuncts of an `exists`): bounds on it by terms of the binders before it
// and the free names, or by a later binder and that one's bounds (`0 <= j && j <= k && k < n`
// gives j < n). Only bounds whose failure makes the guard false are taken, so the instances
// outside the range cannot change the answer.
std::optional<std::pair<std::int64_t, std::int64_t>> Evaluator::range(const Term& t, std::size_t binder) {
  std::vector<Term> guard;
  if (t.kind() == Kind::Forall && t.body().kind() == Kind::Implies) conjunctsOf(t.body().arg(0), guard);
  if (t.kind() == Kind::Exists) conjunctsOf(t.body(), guard);
  auto lo = limit(t, guard, binder, binder, false, 0);
  auto hi = limit(t, guard, binder, binder, true, 0);
  if (!lo || !hi) return std::nullopt;
  return std::make_pair(*lo, *hi);
}

std::optional<std::int64_t> Evaluator::limit(const Term& t, const std::vector<Term>& guard, std::size_t binder,
                                             std::size_t unbound, bool upper, std::size_t depth) {
  const auto& binders = t.binders();
  const std::string& x = binders[binder].name;
  std::optional<std::int64_t> out;
  for (const auto& g : guard) {
    // x == e bounds x on both sides; other comparisons on one.
    if (g.kind() != Kind::Eq && (g.kind() < Kind::Lt || g.kind() > Kind::Ge)) continue;
    bool left = g.arg(0).kind() == Kind::Var && g.arg(0).name() == x;
    bool right = g.arg(1).kind() == Kind::Var && g.arg(1).name() == x;
    if (left == right) continue;
    const Term& other = left ? g.arg(1) : g.arg(0);
    // x op other, with op turned round when x is on the right.
    Kind op = g.kind();
    if (right && op != Kind::Eq) op = op == Kind::Lt ? Kind::Gt : op == Kind::Le ? Kind::Ge : op == Kind::Gt ? Kind::Lt : Kind::Le;
    if (op != Kind::Eq && (op == Kind::Lt || op == Kind::Le) != upper) continue;
    std::optional<std::int64_t> n;
    if (!mentions(other, binders, unbound)) {
      Value v = eval(other);
      if (v.kind == Value::Kind::Int) n = v.number;
    } else if (other.kind() == Kind::Var && depth < binders.size()) {
      for (std::size_t k = unbound; k < binders.size(); ++k)
        if (k != binder && binders[k].name == other.name()) n = limit(t, guard, k, unbound, upper, depth + 1);
    }
    if (!n) continue;
    std::int64_t m = *n;
    if (op == Kind::Lt && __builtin_sub_overflow(m, 1, &m)) continue;
    if (op == Kind::Gt && __builtin_add_overflow(m, 1, &m)) continue;
    out = !out ? m : upper ? std::min(*out, m) : std::max(*out, m);
  }
  return out;
}

Value Evaluator::quantifier(const Term& t) { return instances(t, 0); }

// Σ, Π, #, min and max over lo <= i < hi (range.h), one instance at a time; unknown where an
// instance is, or the range is longer than an evaluation may enumerate; min and max of an empty
// range have no value.
Value Evaluator::rangeQuantifier(const Term& t) {
  Value lo = eval(t.arg(0)), hi = eval(t.arg(1));
  if (lo.kind != Value::Kind::Int || hi.kind != Value::Kind::Int) return Value::unknown();
  if (hi.number > lo.number && hi.number - lo.number > kMaxRange) return Value::unknown();
  const Kind k = t.kind();
  std::optional<std::int64_t> acc;
  if (k == Kind::Sum || k == Kind::Count) acc = 0;
  if (k == Kind::Prod) acc = 1;
  auto& slot = bound_[rangeBinder(t).name];
  for (std::int64_t i = lo.number; i < hi.number; ++i) {
    slot.push_back(Value::ofInt(i));
    Value e = eval(rangeBody(t));
    bound_[rangeBinder(t).name].pop_back();
    if (!e.known()) return Value::unknown();
    std::int64_t x = k == Kind::Count ? (e.isTrue() ? 1 : 0) : e.number;
    if (k == Kind::Min || k == Kind::Max) {
      acc = !acc ? x : k == Kind::Min ? std::min(*acc, x) : std::max(*acc, x);
      continue;
    }
    acc = checkedArith(k == Kind::Prod ? Kind::Mul : Kind::Add, *acc, x);
    if (!acc) return overflowed();
  }
  return acc ? Value::ofInt(*acc) : Value::unknown();
}

std::optional<std::vector<Value>> Evaluator::binderValues(const Term& t, std::size_t binder) {
  const Binder& b = t.binders()[binder];
  std::vector<Value> values;
  if (b.sort.base == BaseSort::Bool) return std::vector<Value>{Value::ofBool(false), Value::ofBool(true)};
  if (b.sort.base != BaseSort::Int) return std::nullopt;  // world sorts: the entities are not known here
  auto r = range(t, binder);
  if (!r) return std::nullopt;
  if (r->first <= r->second && r->second - r->first >= kMaxRange) return std::nullopt;
  for (std::int64_t k = r->first; k <= r->second; ++k) values.push_back(Value::ofInt(k));
  return values;
}

std::optional<std::vector<std::vector<Value>>> Evaluator::solutions(const Term& exists, std::size_t max) {
  std::vector<std::vector<Value>> out;
  std::vector<Value> current;
  if (!collect(exists, 0, current, out, max)) return std::nullopt;
  return out;
}

bool Evaluator::collect(const Term& t, std::size_t binder, std::vector<Value>& current,
                        std::vector<std::vector<Value>>& out, std::size_t max) {
  if (out.size() >= max) return true;
  if (binder == t.binders().size()) {
    Value r = eval(t.body());
    if (r.isTrue()) out.push_back(current);
    return r.known();
  }
  auto values = binderValues(t, binder);
  if (!values) return false;
  const Binder& b = t.binders()[binder];
  for (const auto& v : *values) {
    bound_[b.name].push_back(v);
    current.push_back(v);
    bool ok = collect(t, binder + 1, current, out, max);
    current.pop_back();
    bound_[b.name].pop_back();
    if (!ok) return false;
  }
  return true;
}

Value Evaluator::instances(const Term& t, std::size_t binder) {
  if (binder == t.binders().size()) return eval(t.body());
  const Binder& b = t.binders()[binder];
  auto values = binderValues(t, binder);
  if (!values) return Value::unknown();
  bool isForall = t.kind() == Kind::Forall;
  bool unknown = false;
  auto& slot = bound_[b.name];
  for (const auto& v : *values) {
    slot.push_back(v);
    Value r = instances(t, binder + 1);
    bound_[b.name].pop_back();
    if (!r.known()) unknown = true;
    else if (r.isTrue() != isForall) return Value::ofBool(!isForall);
  }
  return unknown ? Value::unknown() : Value::ofBool(isForall);
}

Value Overlay::name(const Term& t) {
  auto it = names_.find(t.name());
  if (it != names_.end()) return it->second;
  return base_ != nullptr ? base_->name(t) : Value::unknown();
}

Value Overlay::apply(const Term& application, const std::vector<Value>& args) {
  auto it = points_.find({application.name(), args});
  if (it != points_.end()) return it->second;
  return base_ != nullptr ? base_->apply(application, args) : Value::unknown();
}

namespace {

std::optional<std::vector<Overlay>> loopExits(const gcl::Do& d, const Overlay& s);

// Runs the commands from `at` on, from `state`, appending each way the run ends to `ends`.
class Runner {
 public:
  Runner(std::vector<RunEnd>& ends, std::size_t maxRuns, bool frameLoops)
      : ends_(ends), maxRuns_(maxRuns), frameLoops_(frameLoops) {}

  // The rest of the program after each command, innermost block first: a branch's block goes
  // on with what follows its `if`.
  using Continuation = std::vector<std::pair<const gcl::Block*, std::size_t>>;

  void go(Continuation k, Overlay state) {
    while (!k.empty() && k.back().second >= k.back().first->size()) k.pop_back();
    if (ends_.size() >= maxRuns_) return;
    if (k.empty()) return end(RunEnd::Kind::Normal, Span{}, std::move(state));
    const gcl::Command& c = (*k.back().first)[k.back().second++];
    std::visit([&](const auto& n) { step(n, c.span, k, state); }, c.node);
  }

 private:
  void end(RunEnd::Kind kind, Span span, Overlay state, const gcl::Do* loop = nullptr, Term condition = {}) {
    RunEnd e;
    e.kind = kind;
    e.span = span;
    e.loop = loop;
    e.condition = std::move(condition);
    e.state = std::move(state);
    ends_.push_back(std::move(e));
  }

  void step(const gcl::Skip&, Span, Continuation& k, Overlay& s) { go(k, s); }
  void step(const gcl::Abort&, Span span, Continuation&, Overlay& s) { end(RunEnd::Kind::Abort, span, s); }
  void step(const gcl::HoleIntro&, Span, Continuation& k, Overlay& s) { go(k, s); }
  void step(const gcl::ForallUpdate&, Span span, Continuation&, Overlay& s) { end(RunEnd::Kind::Unknown, span, s); }
  // A loop stands for its invariant; framed, for every state it may exit in (its invariant
  // and negated guard, over what it assigns), each a run of its own that goes on after it.
  void step(const gcl::Do& d, Span span, Continuation& k, Overlay& s) {
    if (!frameLoops_ || !Evaluator(s).eval(d.invariant).isTrue()) return end(RunEnd::Kind::AtLoop, span, s, &d);
    auto exits = loopExits(d, s);
    if (!exits) return end(RunEnd::Kind::Unknown, span, s);
    for (auto& e : *exits) go(k, std::move(e));
  }
  // A procedure call's results are known only through its contract: the run cannot go on.
  void step(const gcl::Havoc&, Span span, Continuation&, Overlay& s) { end(RunEnd::Kind::Unknown, span, s); }
  // An intermediate assertion ends what the obligation before it is about (obligations.cpp): a
  // false one is where that run fails, a true one leaves the rest to the assertion's own claim.
  void step(const gcl::Cut& c, Span span, Continuation&, Overlay& s) {
    Value v = Evaluator(s).eval(c.condition);
    end(v.isFalse() ? RunEnd::Kind::AssertFails : RunEnd::Kind::Unknown, span, s, nullptr, c.condition);
  }

  void step(const gcl::Assert& a, Span span, Continuation& k, Overlay& s) {
    Evaluator ev(s);
    Value v = ev.eval(a.condition);
    if (v.isTrue()) return go(k, s);
    end(v.known() ? RunEnd::Kind::AssertFails : RunEnd::Kind::Unknown, span, s, nullptr, a.condition);
  }

  void step(const gcl::Assign& a, Span span, Continuation& k, Overlay& s) {
    // Simultaneous: every right side and target argument in the state before.
    Evaluator ev(s);
    Overlay next = s;
    for (std::size_t i = 0; i < a.targets.size(); ++i) {
      Value v = ev.eval(a.values[i]);
      const Term& target = a.targets[i];
      if (!v.known()) return end(RunEnd::Kind::Unknown, span, s);
      if (target.kind() != Kind::App || target.arity() == 0) {
        next.setName(target.name(), v);
        continue;
      }
      std::vector<Value> args;
      for (const auto& x : target.args()) args.push_back(ev.eval(x));
      if (std::any_of(args.begin(), args.end(), [](const Value& x) { return !x.known(); }))
        return end(RunEnd::Kind::Unknown, span, s);
      next.setPoint(target.name(), std::move(args), v);
    }
    go(k, std::move(next));
  }

  void step(const gcl::Call& c, Span, Continuation& k, Overlay& s) {
    k.push_back({&c.body, 0});
    go(k, s);
  }

  void step(const gcl::If& f, Span span, Continuation& k, Overlay& s) {
    Evaluator ev(s);
    bool any = false;
    for (const auto& b : f.branches) {
      Value g = ev.eval(b.guard);
      if (!g.known()) return end(RunEnd::Kind::Unknown, span, s);
      if (!g.isTrue()) continue;
      any = true;
      Continuation branch = k;
      branch.push_back({&b.body, 0});
      go(std::move(branch), s);
      if (f.angelic) return;  // an outline's `if` takes one branch
    }
    if (!any) end(RunEnd::Kind::NoGuard, span, s, nullptr, gcl::guardsDisjunction(f.branches));
  }

  std::vector<RunEnd>& ends_;
  std::size_t maxRuns_;
  bool frameLoops_;
};

// The states a loop may exit in from `s`: `exists w. P && !BB` solved over the names w it assigns
// (a name fixed by an equation, `c == i*m + j`, after those it is computed from). Nothing when it
// assigns an array or the exits cannot be enumerated.
std::optional<std::vector<Overlay>> loopExits(const gcl::Do& d, const Overlay& s) {
  constexpr std::size_t kMaxExits = 8;
  std::vector<Term> targets;
  for (const auto& b : d.branches) assignedTargets(b.body, targets);
  Term exit = mkAnd(d.invariant, mkNot(gcl::guardsDisjunction(d.branches)));
  std::vector<Term> parts;
  conjunctsOf(exit, parts);
  auto equated = [&](const Term& t) {
    return std::any_of(parts.begin(), parts.end(), [&](const Term& p) {
      return p.kind() == Kind::Eq && (p.arg(0).name() == t.name() || p.arg(1).name() == t.name());
    });
  };
  std::stable_partition(targets.begin(), targets.end(), [&](const Term& t) { return !equated(t); });
  std::vector<Binder> binders;
  Substitution asVars;  // a state variable is solved for as a bound name of its own name
  for (const auto& t : targets) {
    if (t.arity() > 0) return std::nullopt;
    binders.push_back(Binder{t.name(), t.sort()});
    if (t.kind() != Kind::Var) asVars.update(StateUpdate{t.name(), {}, {}, Term{}, var(t.name(), t.sort())});
  }
  if (binders.empty()) return std::vector<Overlay>{s};
  Overlay at = s;
  auto found = Evaluator(at).solutions(exists(binders, asVars.empty() ? exit : asVars.apply(exit)), kMaxExits);
  if (!found) return std::nullopt;
  std::vector<Overlay> out;
  for (const auto& values : *found) {
    Overlay next = s;
    for (std::size_t i = 0; i < binders.size(); ++i) next.setName(binders[i].name, values[i]);
    out.push_back(std::move(next));
  }
  return out;
}

}  // namespace

std::vector<RunEnd> run(const gcl::Block& block, Interpretation& initial, bool frameLoops, std::size_t maxRuns) {
  std::vector<RunEnd> ends;
  Runner runner(ends, maxRuns, frameLoops);
  runner.go({{&block, 0}}, Overlay(&initial));
  return ends;
}

}  // namespace tampc::wp
