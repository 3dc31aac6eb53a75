#pragma once
// Evaluating formulas and running statements in one concrete state, for the counterexamples of
// `tampc wp --check` (explain.h reads a failed obligation in Z3's model; search.h looks for small
// failing states itself). No solver here: what the names and functions mean comes from an
// Interpretation (Z3's model, behind src/smt; or a search's chosen values and the functions that
// recursive axioms define).
//
// The evaluation is three-valued and exact where it answers: `Unknown` when a name has no value,
// a function no value at the arguments, an Int quantifier no finite range that its guard gives
// (`forall j: Int. 0 <= j && j < i ==> ...` ranges over 0 ≤ j < i: outside it the implication
// holds whatever the body says), arithmetic leaves 64 bits, or the work budget is spent. The
// connectives are Kleene's (false && unknown is false), so a known answer never depends on an
// unknown part. Ints are those of ℤ, as `--check` reads them.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "wp/gcl.h"

namespace tampc::wp {

using frontend::Span;

struct Value {
  enum class Kind : std::uint8_t { Unknown, Int, Bool, Other };  // Other: a world value, by name
  Kind kind = Kind::Unknown;
  std::int64_t number = 0;  // Int; Bool as 0/1
  std::string other;

  static Value unknown() { return {}; }
  static Value ofInt(std::int64_t n) { return {Kind::Int, n, {}}; }
  static Value ofBool(bool b) { return {Kind::Bool, b ? 1 : 0, {}}; }
  static Value ofOther(std::string name) { return {Kind::Other, 0, std::move(name)}; }
  // `3`, `true`: what a counterexample prints; Z3's `Object!val!0` stays as Z3 wrote it.
  static Value parse(const std::string& text);

  bool known() const { return kind != Kind::Unknown; }
  bool isTrue() const { return kind == Kind::Bool && number != 0; }
  bool isFalse() const { return kind == Kind::Bool && number == 0; }
  std::string text() const;
  bool operator==(const Value&) const = default;
  bool operator<(const Value& o) const { return kind != o.kind ? kind < o.kind : number != o.number ? number < o.number : other < o.other; }
};

// What the free names and the functions of a formula mean in one state.
class Interpretation {
 public:
  virtual ~Interpretation() = default;
  // A free variable, hole or state variable (a Var, Hole, or App of arity 0).
  virtual Value name(const Term& t) = 0;
  // The function of `application` (an App with arguments: its name and sorts) at `args`.
  virtual Value apply(const Term& application, const std::vector<Value>& args) = 0;
};

// Every function value an evaluation looked up, in order: what a counterexample shows of the
// arrays (`a(3) = 5`), including those read inside quantifiers.
struct Lookup {
  std::string function;
  std::vector<Value> args;
  Value value;
  bool operator==(const Lookup&) const = default;
};

class Evaluator {
 public:
  // `budget`: the nodes it may visit in all (quantifier instances count again) before it answers
  // Unknown from then on.
  explicit Evaluator(Interpretation& in, std::uint64_t budget = 1'000'000) : in_(in), budget_(budget) {}

  Value eval(const Term& t);
  bool exhausted() const { return budget_ == 0; }
  std::uint64_t remaining() const { return budget_; }
  const std::vector<Lookup>& lookups() const { return lookups_; }

  // The instances of `exists x1, ..., xn. body` (its binders over the ranges its guard gives,
  // as for a quantifier) whose body is true, each a value per binder, at most `max` of them;
  // nothing when a binder has no finite range or an instance cannot be evaluated.
  std::optional<std::vector<std::vector<Value>>> solutions(const Term& exists, std::size_t max);

  // Quantifier instances are enumerated up to this many values of one binder.
  static constexpr std::int64_t kMaxRange = 256;

 private:
  Value evalNode(const Term& t);
  Value quantifier(const Term& t);
  Value rangeQuantifier(const Term& t);
  Value instances(const Term& t, std::size_t binder);
  std::optional<std::vector<Value>> binderValues(const Term& t, std::size_t binder);
  bool collect(const Term& t, std::size_t binder, std::vector<Value>& current, std::vector<std::vector<Value>>& out,
               std::size_t max);
  std::optional<std::pair<std::int64_t, std::int64_t>> range(const Term& t, std::size_t binder);
  std::optional<std::int64_t> limit(const Term& t, const std::vector<Term>& guard, std::size_t binder,
                                    std::size_t unbound, bool upper, std::size_t depth);

  Interpretation& in_;
  std::uint64_t budget_;
  std::map<std::string, std::vector<Value>> bound_;  // quantified variables, innermost last
  std::vector<Lookup> lookups_;
};

// An interpretation that answers from its own assignments first, then from `base` (which may be
// null): the state a run of statements leaves.
class Overlay : public Interpretation {
 public:
  explicit Overlay(Interpretation* base) : base_(base) {}
  Value name(const Term& t) override;
  Value apply(const Term& application, const std::vector<Value>& args) override;
  void setName(const std::string& name, Value v) { names_[name] = std::move(v); }
  void setPoint(const std::string& function, std::vector<Value> args, Value v) { points_[{function, std::move(args)}] = std::move(v); }
  const std::map<std::string, Value>& names() const { return names_; }
  const std::map<std::pair<std::string, std::vector<Value>>, Value>& points() const { return points_; }

 private:
  Interpretation* base_;
  std::map<std::string, Value> names_;
  std::map<std::pair<std::string, std::vector<Value>>, Value> points_;
};

// How a run of statements ended, as wp reads them: normally, at a loop (which stands for its
// invariant), or where it cannot go on (abort, no guard of an `if` holds, a false assertion), or
// where the evaluator cannot tell.
struct RunEnd {
  enum class Kind : std::uint8_t { Normal, AtLoop, Abort, NoGuard, AssertFails, Unknown };
  Kind kind = Kind::Normal;
  Span span;                     // the statement it ended at
  const gcl::Do* loop = nullptr; // AtLoop
  Term condition;                // AssertFails: the condition; NoGuard: the guards
  Overlay state{nullptr};        // the state it ended in (over the run's initial state)
};

// Every way `block` can run from `initial` (a demonic `if` whose guards both hold runs both), at
// most `maxRuns` of them. A loop met ends the run (AtLoop) or, with `frameLoops` (a `decrease`
// obligation, whose nested loops stand for their framed form) and its invariant true there, the
// run goes on from each state the loop may exit in (up to 8: its invariant and negated guard,
// solved over what it assigns where their ranges are finite).
std::vector<RunEnd> run(const gcl::Block& block, Interpretation& initial, bool frameLoops = false,
                        std::size_t maxRuns = 64);

}  // namespace tampc::wp
