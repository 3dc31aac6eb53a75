// Asserts, intermediate assertions and procedure calls in teaching programs (wp.h,
// obligations.h), decided by Z3: the wp of each, the obligations they make, and the property
// that for a loop-free program the asserts' own claims together with the assuming main claim
// say exactly what the plain wp says (wp(assert P, R) = P && R), on random programs.
#include <doctest/doctest.h>

#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "frontend/frontend.h"
#include "smt/validity.h"
#include "wp_builders.h"
#include "wp/lower.h"
#include "wp/obligations.h"
#include "wp/print.h"
#include "wp/wp.h"

using namespace tampc::wp;
using tampc::smt::ValidityChecker;
using tampc::smt::Verdict;
namespace frontend = tampc::frontend;

namespace {

using namespace tampc::test;

gcl::Command check(Term condition, std::string name) {
  return cmd(gcl::Assert{gcl::AssertKind::Check, std::move(condition), "the assertion holds where it stands", std::move(name)});
}

bool valid(const Term& t) {
  ValidityChecker checker;
  return checker.check(t).verdict == Verdict::Valid;
}

std::vector<std::string> names(const std::vector<Obligation>& obligations) {
  std::vector<std::string> out;
  for (const auto& o : obligations) out.push_back(o.name);
  return out;
}

const Obligation& named(const std::vector<Obligation>& obligations, const std::string& name) {
  for (const auto& o : obligations)
    if (o.name == name) return o;
  FAIL("no obligation " << name);
  return obligations.front();
}

Term conjunction(const std::vector<Obligation>& obligations) {
  std::vector<Term> all;
  for (const auto& o : obligations) all.push_back(o.formula);
  return mkAnd(std::move(all));
}

struct Loaded {
  frontend::SourceManager sources;
  std::ostringstream messages;
  frontend::Diagnostics diags{sources, messages};
  LoweredUnit unit;
};

void load(Loaded& l, const std::string& relative) {
  frontend::LoadOptions options{{}, TAMPC_SOURCE_ROOT};
  auto unit = frontend::loadUnit(std::string(TAMPC_SOURCE_ROOT) + "/" + relative, l.sources, l.diags, options);
  REQUIRE(unit);
  REQUIRE_MESSAGE(!l.diags.hasErrors(), l.messages.str());
  l.unit = lowerUnit(*unit, l.diags);
  REQUIRE_MESSAGE(!l.diags.hasErrors(), l.messages.str());
}

const LoweredProgram& program(const Loaded& l, const std::string& name) {
  for (const auto& p : l.unit.programs)
    if (p.name == name) return p;
  FAIL("no program " << name);
  return l.unit.programs.front();
}

}  // namespace

TEST_CASE("assert: P && R as a wp; in a program's obligations a claim of its own, assumed by the rest") {
  Term x = iv("x"), y = iv("y"), X = iv("X");
  gcl::Block body{assign(x, X), check(gt(x, intConst(0)), "assert1"), assign(y, x)};
  Term post = gt(y, intConst(0));
  CHECK(equivalent(wpOf(body, post), mkAnd(gt(X, intConst(0)), gt(X, intConst(0)))));

  ProgramSpec spec{ge(X, intConst(0)), post, body, {}, {}, {}};
  auto obligations = programObligations(spec, false);
  CHECK(names(obligations) == std::vector<std::string>{"post", "assert1"});
  // The postcondition follows once the assert holds, so `post` is valid; the assert is not.
  CHECK(valid(named(obligations, "post").formula));
  CHECK(equivalent(named(obligations, "assert1").formula, implies(ge(X, intConst(0)), gt(X, intConst(0)))));
  CHECK_FALSE(valid(named(obligations, "assert1").formula));
}

TEST_CASE("an assert in a branch is claimed under its guard; one after a loop from the loop's exit") {
  Term x = iv("x"), i = iv("i"), n = iv("n");
  gcl::If branch{{{gt(x, intConst(0)), {check(gt(x, intConst(0)), "assert1")}, {}},
                  {ge(intConst(0), x), {assign(x, neg(x))}, {}}}};
  ProgramSpec spec{trueTerm(), ge(x, intConst(0)), {cmd(branch)}, {}, {}, {}};
  auto obligations = programObligations(spec, false);
  CHECK(names(obligations) == std::vector<std::string>{"post", "assert1"});
  CHECK(equivalent(named(obligations, "assert1").formula, implies(gt(x, intConst(0)), gt(x, intConst(0)))));

  // i := 0; do i < n -> i := i + 1 od; assert i == n, with invariant i <= n: from exit, i == n.
  gcl::Do loop{{{compare(Kind::Lt, i, n), {assign(i, add(i, intConst(1)))}, {}}},
               compare(Kind::Le, i, n), Term{}, {}, {}, 1};
  ProgramSpec counting{ge(n, intConst(0)), trueTerm(),
                       {assign(i, intConst(0)), cmd(loop), check(eq(i, n), "assert1")}, {}, {}, {}};
  auto loopObligations = programObligations(counting, false);
  // (Without source spans, the loop's obligations come after those of no loop.)
  CHECK(names(loopObligations) ==
        std::vector<std::string>{"init", "assert1", "loop1.exit", "loop1.preserve"});
  Term exitClaim = implies(mkAnd(compare(Kind::Le, i, n), mkNot(compare(Kind::Lt, i, n))), eq(i, n));
  CHECK(equivalent(named(loopObligations, "assert1").formula, exitClaim));
  for (const auto& o : loopObligations) CHECK_MESSAGE(valid(o.formula), o.name);
}

TEST_CASE("an intermediate assertion is a cut: the part before establishes it, the rest starts from it") {
  Term x = iv("x"), y = iv("y"), X = iv("X");
  gcl::Block body{assign(x, X), cmd(gcl::Cut{gt(x, intConst(0)), "assertion1"}), assign(y, x)};
  ProgramSpec spec{gt(X, intConst(1)), eq(y, X), body, {}, {}, {}};
  auto obligations = programObligations(spec, false);
  CHECK(names(obligations) == std::vector<std::string>{"init", "assertion1"});
  CHECK(valid(named(obligations, "init").formula));  // X > 1 ==> X > 0
  // From x > 0 alone, y == X does not follow: the cut forgot that x == X.
  CHECK(equivalent(named(obligations, "assertion1").formula, implies(gt(x, intConst(0)), eq(x, X))));
  CHECK_FALSE(valid(named(obligations, "assertion1").formula));
  // As a wp the cut stands for its assertion, as a loop stands for its invariant.
  WpContext ctx;
  CHECK(equivalent(wp(body, eq(y, X), ctx), gt(X, intConst(0))));
}

TEST_CASE("a procedure call is its contract: the precondition as an assert, then what `ensures` says") {
  Loaded l;
  load(l, "outlines/teaching/swap_proc.tp");
  REQUIRE(l.unit.programs.size() == 2);
  CHECK(l.unit.programs[0].procedure);
  CHECK(l.unit.programs[0].signature == "swap(a: Int, b: Int) returns (x: Int, y: Int)");
  const LoweredProgram& rotate = program(l, "rotate");
  CHECK_FALSE(rotate.procedure);
  auto obligations = programObligations(rotate.spec, false);
  CHECK(names(obligations) == std::vector<std::string>{"post", "call1", "call2"});
  for (const auto& o : obligations) CHECK_MESSAGE(valid(o.formula), o.name);
  // `p, q := swap(p, q)` is the assignment `p, q := q, p`: its `ensures` names each result.
  const gcl::Block& body = rotate.spec.body;
  REQUIRE(body.size() == 5);
  gcl::Block call(body.begin() + 1, body.begin() + 3);
  Term p = iv("p"), q = iv("q");
  Term post = gt(p, q);
  CHECK(equivalent(wpOf(call, post), gt(q, p)));

  SUBCASE("a contract that says too little leaves the result unknown") {
    Loaded weak;
    load(weak, "outlines/teaching/swap_proc_wrong.tp");
    const gcl::Block& weakBody = program(weak, "rotate").spec.body;
    gcl::Block weakCall(weakBody.begin() + 1, weakBody.begin() + 3);
    // ensures x == b only: wp(p, q := swap(p, q), q == p) = forall q'. q' == q, which is false.
    CHECK(equivalent(wpOf(weakCall, eq(q, p)), falseTerm()));
    CHECK(equivalent(wpOf(weakCall, eq(p, iv("k"))), eq(q, iv("k"))));  // p gets the old q
  }
}

TEST_CASE("a call's precondition is its own obligation, at the arguments") {
  Loaded l;
  load(l, "outlines/teaching/divide_proc_wrong.tp");
  auto obligations = programObligations(program(l, "minutes").spec, false);
  CHECK(names(obligations) == std::vector<std::string>{"post", "call1"});
  CHECK(valid(named(obligations, "post").formula));
  Term s = iv("s");
  CHECK(equivalent(named(obligations, "call1").formula, implies(ge(s, intConst(-59)), ge(s, intConst(0)))));
  auto procedure = programObligations(program(l, "divide").spec, false);
  CHECK(names(procedure).front() == "init");
  for (const auto& o : procedure) CHECK_MESSAGE(valid(o.formula), o.name);
}

namespace {

// Random loop-free statements over x and y: assignments, asserts, `if`s (which may abort when no
// guard holds), `abort` itself.
class RandomProgram {
 public:
  explicit RandomProgram(unsigned seed) : rng_(seed) {}

  gcl::Block block(int depth) {
    gcl::Block out;
    int n = 1 + pick(3);
    for (int i = 0; i < n; ++i) out.push_back(statement(depth));
    return out;
  }
  Term condition() {
    Term a = value(), b = value();
    switch (pick(3)) {
      case 0: return gt(a, b);
      case 1: return ge(a, b);
      default: return eq(a, b);
    }
  }

 private:
  int pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng_); }
  Term variable() { return pick(2) == 0 ? iv("x") : iv("y"); }
  Term value() {
    switch (pick(3)) {
      case 0: return variable();
      case 1: return intConst(pick(5) - 2);
      default: return add(variable(), intConst(pick(3) - 1));
    }
  }
  gcl::Command statement(int depth) {
    int kind = pick(depth > 0 ? 10 : 7);
    if (kind < 3) return assign(variable(), value());
    if (kind < 6) return check(condition(), "assert" + std::to_string(++asserts_));
    if (kind == 6) return cmd(gcl::Abort{});
    std::vector<gcl::Guarded> branches;
    int n = 1 + pick(2);
    for (int i = 0; i < n; ++i) branches.push_back({condition(), block(depth - 1), {}});
    return cmd(gcl::If{std::move(branches)});
  }

  std::mt19937 rng_;
  int asserts_ = 0;
};

}  // namespace

TEST_CASE("property: the asserts' claims and the main claim together are the plain wp") {
  int withAsserts = 0, failing = 0;
  for (unsigned seed = 1; seed <= 120; ++seed) {
    RandomProgram random(seed);
    ProgramSpec spec{random.condition(), random.condition(), random.block(2), {}, {}, {}};
    auto obligations = programObligations(spec, false);
    withAsserts += obligations.size() > 1 ? 1 : 0;
    Term plain = implies(spec.pre, wpOf(spec.body, spec.post));
    INFO("seed ", seed, ": ", print(spec.body), " for ", print(spec.post));
    CHECK(equivalent(conjunction(obligations), plain));
    failing += valid(plain) ? 0 : 1;
  }
  CHECK(withAsserts > 60);
  CHECK(failing > 10);  // the claims are compared where they fail, not only where all hold
}
