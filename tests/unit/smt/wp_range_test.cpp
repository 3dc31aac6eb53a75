// Range quantifiers (wp/range.h): `sum`, `prod`, `count`, `min`, `max` parse, print and parse
// back; substitution renames their variable where it would capture; the simplifier folds
// literal ranges; and Z3, through the recursive definitions, proves the range splits that loop
// invariants need and refutes wrong ones, with the empty range's min and max undefined.
#include <doctest/doctest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "frontend/frontend.h"
#include "smt/validity.h"
#include "wp/lower.h"
#include "wp/print.h"
#include "wp/range.h"
#include "wp/simplify.h"
#include "wp/smt2.h"
#include "wp/subst.h"

using namespace tampc;
using namespace tampc::wp;
namespace fs = std::filesystem;

namespace {

// The formula `text` as the axiom of a file that declares `a`, lowered; null with the
// messages in `errors` when it does not load.
Term parse(const std::string& text, std::string* errors = nullptr) {
  fs::path file = fs::temp_directory_path() / ("tampc_range_" + std::to_string(::getpid()) + ".tp");
  {
    std::ofstream out(file);
    out << "function a(j: Int): Int;\nfunction b(i: Int, j: Int): Int;\naxiom " << text << ";\n";
  }
  frontend::SourceManager sources;
  std::ostringstream messages;
  frontend::Diagnostics diags{sources, messages};
  auto unit = frontend::loadUnit(file.string(), sources, diags, frontend::LoadOptions{{}, TAMPC_SOURCE_ROOT});
  fs::remove(file);
  diags.flush();
  if (errors) *errors = messages.str();
  if (!unit || diags.hasErrors()) return Term{};
  LoweredUnit lowered = lowerUnit(*unit, diags);
  if (diags.hasErrors() || lowered.axioms.empty()) return Term{};
  return lowered.axioms.back();
}

Term iv(const char* n) { return var(n, intSort()); }
Term aOf(Term i) { return app(SymbolKind::Function, "a", {std::move(i)}, intSort()); }
Term sumA(Term lo, Term hi) { return rangeQuantifier(Kind::Sum, std::move(lo), std::move(hi), {"j", intSort()}, aOf(iv("j"))); }

smt::Verdict verdict(const std::string& text) {
  Term f = parse(text);
  REQUIRE_MESSAGE(!f.isNull(), text);
  smt::ValidityChecker checker(20000);
  return checker.check(f).verdict;
}

}  // namespace

TEST_CASE("range quantifiers print in the language and parse back to the same term") {
  const char* texts[] = {
      "forall k: Int, s: Int. s == (sum j: Int | 0 <= j < k . a(j))",
      "forall k: Int. (sum j: Int | 0 <= j < k + 1 . a(j)) == (sum j: Int | 0 <= j < k . a(j)) + a(k)",
      "forall n: Int. (count j: Int | 0 <= j < n . a(j) > 0 && a(j) < 10) <= n",
      "forall n: Int, m: Int. m == (max j: Int | 0 <= j < n . a(j)) || m == (min j: Int | 0 <= j < n . -a(j))",
      "forall n: Int. (prod j: Int | 1 <= j < n + 1 . j) >= 1",
      "forall n: Int. 0 <= (sum i: Int | 0 <= i < n . sum j: Int | 0 <= j < i . b(i, j))",
      "forall n: Int. 2*(sum i: Int | 0 <= i < n . i) == n*(n - 1)",
  };
  for (const char* text : texts) {
    std::string errors;
    Term f = parse(text, &errors);
    REQUIRE_MESSAGE(!f.isNull(), text, errors);
    CHECK(print(f) == text);
    Term back = parse(print(f), &errors);
    REQUIRE_MESSAGE(!back.isNull(), errors);
    CHECK(back == f);
  }
}

TEST_CASE("range quantifiers in Gries's notation") {
  Term f = eq(iv("s"), sumA(intConst(0), iv("k")));
  CHECK(print(f, Format::Unicode) == "s = ⟨Σ j: 0 ≤ j < k: a(j)⟩");
  CHECK(print(f, Format::Latex) == "s = \\langle \\Sigma j\\colon 0 \\leq j < k\\colon a(j) \\rangle");
  Term c = rangeQuantifier(Kind::Count, intConst(0), iv("n"), {"j", intSort()}, compare(Kind::Gt, aOf(iv("j")), intConst(0)));
  CHECK(print(c, Format::Unicode) == "⟨# j: 0 ≤ j < n: a(j) > 0⟩");
  CHECK(print(c) == "count j: Int | 0 <= j < n . a(j) > 0");
}

TEST_CASE("a range that is not lo <= i < hi, or bounds that mention i, are E0240") {
  std::string errors;
  CHECK(parse("forall n: Int. (sum j: Int | j < n . a(j)) >= 0", &errors).isNull());
  CHECK(errors.find("[E0240]") != std::string::npos);
  CHECK(parse("forall n: Int. (sum j: Int | 0 <= j < j + n . a(j)) >= 0", &errors).isNull());
  CHECK(errors.find("cannot mention `j`") != std::string::npos);
  CHECK(parse("(sum o: Object | 0 <= o < 3 . 1) >= 0", &errors).isNull());
  CHECK(errors.find("[E0240]") != std::string::npos);
  // The words stay names elsewhere.
  CHECK(!parse("forall max: Int, count: Int. max >= count || count > max").isNull());
}

TEST_CASE("substitution renames a range's variable that would capture, and stops where it shadows") {
  Term x = iv("x");
  Term s = rangeQuantifier(Kind::Sum, intConst(0), iv("n"), {"j", intSort()}, add(aOf(iv("j")), x));
  // (sum j | 0 <= j < n . a(j) + x)[x := j]: the j substituted is the free one.
  Term g = substituteVar(s, "x", iv("j"));
  REQUIRE(g.kind() == Kind::Sum);
  std::string renamed = rangeBinder(g).name;
  CHECK(renamed != "j");
  CHECK(print(g) == "sum " + renamed + ": Int | 0 <= " + renamed + " < n . a(" + renamed + ") + j");
  // The bounds are outside the variable's scope: [n := j + 1] reaches them, and renames j.
  Term h = substituteVar(s, "n", add(iv("j"), intConst(1)));
  CHECK(h.arg(1) == add(iv("j"), intConst(1)));
  CHECK(rangeBinder(h).name != "j");
  CHECK(freeVars(h) == std::vector<NameSort>{{"j", intSort()}, {"x", intSort()}});
  // [j := 5] does not enter the body, where j is the bound one.
  CHECK(substituteVar(s, "j", intConst(5)) == s);
  CHECK(freeVars(s) == std::vector<NameSort>{{"n", intSort()}, {"x", intSort()}});
}

TEST_CASE("the simplifier folds empty and one-point ranges") {
  CHECK(simplify(sumA(intConst(0), intConst(0))) == intConst(0));
  CHECK(simplify(sumA(intConst(3), intConst(1))) == intConst(0));
  CHECK(simplify(rangeQuantifier(Kind::Prod, intConst(1), intConst(1), {"j", intSort()}, iv("j"))) == intConst(1));
  CHECK(simplify(sumA(intConst(2), intConst(3))) == aOf(intConst(2)));
  // The maximum of an empty range has no value: it stays.
  Term m = rangeQuantifier(Kind::Max, intConst(0), intConst(0), {"j", intSort()}, aOf(iv("j")));
  CHECK(simplify(m) == m);
  CHECK(simplify(sumA(intConst(0), iv("k"))) == sumA(intConst(0), iv("k")));
}

TEST_CASE("Z3 proves the splits at the top of a range and refutes wrong ones") {
  using smt::Verdict;
  // Valid: the definitions' own split, for every kind.
  CHECK(verdict("forall k: Int. 0 <= k ==> (sum j: Int | 0 <= j < k + 1 . a(j)) == (sum j: Int | 0 <= j < k . a(j)) + a(k)") ==
        Verdict::Valid);
  CHECK(verdict("forall k: Int, s: Int. 0 <= k && s == (sum j: Int | 0 <= j < k . a(j)) ==> "
                "s + a(k) == (sum j: Int | 0 <= j < k + 1 . a(j))") == Verdict::Valid);
  CHECK(verdict("forall k: Int, m: Int. 1 <= k && m == (max j: Int | 0 <= j < k . a(j)) && a(k) > m ==> "
                "a(k) == (max j: Int | 0 <= j < k + 1 . a(j))") == Verdict::Valid);
  CHECK(verdict("forall k: Int, m: Int. 1 <= k && m == (min j: Int | 0 <= j < k . a(j)) && a(k) >= m ==> "
                "m == (min j: Int | 0 <= j < k + 1 . a(j))") == Verdict::Valid);
  CHECK(verdict("(prod j: Int | 1 <= j < 5 . j) == 24") == Verdict::Valid);
  CHECK(verdict("forall k: Int. 0 <= k ==> (count j: Int | 0 <= j < k + 1 . a(j) > 0) == "
                "(count j: Int | 0 <= j < k . a(j) > 0) + 1 || a(k) <= 0") == Verdict::Valid);
  // The empty range: sum 0, and no maximum (a comparison with it is false).
  CHECK(verdict("forall k: Int. k <= 0 ==> (sum j: Int | 0 <= j < k . a(j)) == 0") == Verdict::Valid);
  CHECK(verdict("forall m: Int. !(m == (max j: Int | 0 <= j < 0 . a(j)))") == Verdict::Valid);

  // Fails: the element added at the wrong end, a wrong product, the maximum of an empty range.
  CHECK(verdict("forall k: Int. 0 <= k ==> (sum j: Int | 0 <= j < k + 1 . a(j)) == (sum j: Int | 0 <= j < k . a(j)) + a(k + 1)") ==
        Verdict::Fails);
  CHECK(verdict("(prod j: Int | 1 <= j < 5 . j) == 120") == Verdict::Fails);
  CHECK(verdict("forall k: Int. 0 <= k ==> (max j: Int | 0 <= j < k . a(j)) >= a(0)") == Verdict::Fails);
}

TEST_CASE("a counterexample shows the value of a range quantifier") {
  Term f = parse("forall n: Int. n >= 1 ==> (sum j: Int | 0 <= j < n . a(j)) >= a(0)");
  REQUIRE(!f.isNull());
  smt::ValidityChecker checker(20000);
  // The body of the forall is the claim with n free.
  smt::ValidityResult r = checker.check(f.body());
  REQUIRE(r.verdict == smt::Verdict::Fails);
  bool shown = false;
  for (const auto& [term, value] : r.counterexample) shown = shown || term == "(sum j: Int | 0 <= j < n . a(j))";
  CHECK(shown);
}

TEST_CASE("the SMT-LIB script defines each shape once as a recursive function") {
  Term f = compare(Kind::Le, sumA(intConst(0), iv("k")), sumA(intConst(0), add(iv("k"), intConst(1))));
  std::string script = smt2Script({}, {{"claim", f, Smt2Mode::Valid}}, "");
  CHECK(script.find("(define-fun-rec sum.1 ((lo Int) (hi Int)) Int (ite (<= hi lo) 0 (+ (sum.1 lo (- hi 1)) (a (- hi 1)))))") !=
        std::string::npos);
  CHECK(script.find("sum.2") == std::string::npos);
  CHECK(script.find("(<= (sum.1 0 k) (sum.1 0 (+ k 1)))") != std::string::npos);
  CHECK(script.find("(declare-fun a (Int) Int)") < script.find("define-fun-rec"));
}

TEST_CASE("the simplifier keeps the meaning of range quantifiers (random terms, both arithmetics)") {
  std::mt19937 rng(20261218);
  auto pick = [&](int n) { return static_cast<int>(rng() % static_cast<unsigned>(n)); };
  auto bound = [&]() -> Term {
    switch (pick(5)) {
      case 0: return intConst(pick(4) - 1);
      case 1: return iv("x");
      case 2: return add(iv("x"), intConst(1));
      case 3: return add(intConst(1), intConst(pick(2)));
      default: return sub(intConst(2), intConst(1));
    }
  };
  const Kind kinds[] = {Kind::Sum, Kind::Prod, Kind::Count, Kind::Min, Kind::Max};
  int changed = 0, decided = 0;
  for (auto arithmetic : {Arithmetic::Mathematical, Arithmetic::Machine}) {
    smt::ValidityChecker checker(5000, arithmetic);
    for (int i = 0; i < 40; ++i) {
      Kind k = kinds[pick(5)];
      Term j = iv("j");
      Term body = k == Kind::Count ? compare(Kind::Gt, aOf(j), iv("y"))
                  : pick(2)        ? add(aOf(j), intConst(pick(3)))
                                   : mul(j, iv("y"));
      Term lo = bound();  // one at a time: the order of a call's arguments is the compiler's
      Term hi = bound();
      Term r = rangeQuantifier(k, lo, hi, {"j", intSort()}, body);
      Term f = compare(pick(2) ? Kind::Eq : Kind::Le, r, iv("z"));
      Term s = simplify(f);
      changed += s != f;
      INFO("formula: " << print(f) << "  simplified: " << print(s));
      auto result = checker.equivalent(f, s);
      CHECK(result.verdict != smt::Verdict::Fails);
      decided += result.verdict == smt::Verdict::Valid;
    }
  }
  CHECK(changed > 20);
  // Z3 may not decide one in its 5 s (the Machine reading quantifies over partial sums); that
  // is no counterexample, but most must be decided, or the test says little.
  CHECK(decided > 40);
}
