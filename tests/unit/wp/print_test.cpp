// Printing guarded commands, line breaking, SMT-LIB output and the obligation names of loops.
#include <doctest/doctest.h>

#include "wp/obligations.h"
#include "wp/print.h"
#include "wp/smt2.h"

using namespace tampc::wp;

namespace {
Term iv(const char* n) { return var(n, intSort()); }
gcl::Command cmd(decltype(gcl::Command::node) node) { return gcl::Command{{}, std::move(node)}; }
}  // namespace

TEST_CASE("commands print in the language's syntax") {
  Term x = iv("x"), y = iv("y");
  gcl::If branch{{{compare(Kind::Gt, x, y), {cmd(gcl::Assign{{x}, {sub(x, y)}})}, {}},
                  {compare(Kind::Lt, x, y), {cmd(gcl::Skip{})}, {}}}};
  CHECK(print(cmd(branch)) == "if x > y -> x := x - y [] x < y -> skip fi");
  CHECK(print(cmd(branch), Format::Unicode) == "if x > y → x := x - y [] x < y → skip fi");
  CHECK(print(gcl::Block{cmd(gcl::Assign{{x, y}, {y, x}}), cmd(gcl::Abort{})}) == "x, y := y, x; abort");
  CHECK(print(gcl::Block{}) == "skip");
  CHECK(print(cmd(branch), Format::Latex).find("\\mathbf{if}\\ x > y") == 0);
}

TEST_CASE("long conjunctions and implications break into lines") {
  std::vector<Term> parts;
  for (int i = 0; i < 12; ++i) parts.push_back(compare(Kind::Lt, iv("x"), intConst(1000000 + i)));
  Term f = implies(mkAnd(parts), mkAnd(compare(Kind::Gt, iv("y"), intConst(0)), compare(Kind::Gt, iv("z"), intConst(0))));
  std::string text = printLines(f, Format::Text, 2, 60);
  CHECK(text.find("\n  && x < 1000001") != std::string::npos);
  CHECK(text.find("\n  ==> y > 0 && z > 0") != std::string::npos);
  CHECK(printLines(compare(Kind::Lt, iv("x"), iv("y")), Format::Text, 2, 60) == "x < y");
}

TEST_CASE("SMT-LIB terms and scripts") {
  CHECK(smt2Term(intConst(-5)) == "(- 5)");
  CHECK(smt2Term(intConst(INT64_MIN)) == "(- 9223372036854775808)");
  CHECK(smt2Term(compare(Kind::Ne, iv("x"), iv("and"))) == "(not (= x |and|))");
  CHECK(smt2Term(hole("p", intSort())) == "?p");
  Sort slotOpt{BaseSort::Slot, true};
  Term f = forall({{"o", Sort{BaseSort::Object, false}}},
                  compare(Kind::Ne, app(SymbolKind::State, "loc", {var("o", Sort{BaseSort::Object, false})}, slotOpt),
                          noneConst(slotOpt)));
  CHECK(smt2Term(f) == "(forall ((o Object)) (not (= (loc o) |none:Slot|)))");
  // The script states the question `tampc wp --check` decides (wp/defined.h): `o` ranges over
  // the objects, not over `none`.
  std::string script = smt2Script({}, {{"wp", f, Smt2Mode::Satisfiable}}, "test");
  CHECK(script ==
        "; test\n(declare-sort Object 0)\n(declare-sort Slot 0)\n(declare-fun |none:Object| () Object)\n"
        "(declare-fun loc (Object) Slot)\n(declare-fun |none:Slot| () Slot)\n"
        "(define-fun wp () Bool (forall ((o Object)) (=> (not (= o |none:Object|)) (not (= (loc o) |none:Slot|)))))\n"
        "(assert wp)\n(check-sat)\n");
  std::string two = smt2Script({}, {{"a", trueTerm(), Smt2Mode::Valid}, {"b", falseTerm(), Smt2Mode::Valid}}, "");
  CHECK(two.find("(push)\n(assert (not a))\n(check-sat)\n(pop)") != std::string::npos);
}

TEST_CASE("a do with several guards: one preserve obligation per guard, in order") {
  Term x = iv("x");
  gcl::Do loop{{{compare(Kind::Gt, x, intConst(0)), {cmd(gcl::Assign{{x}, {sub(x, intConst(1))}})}, {}},
                {compare(Kind::Lt, x, intConst(0)), {cmd(gcl::Assign{{x}, {add(x, intConst(1))}})}, {}}},
               trueTerm(), Term{}, {}, {}, 1};
  ProgramSpec p{trueTerm(), eq(x, intConst(0)), {cmd(loop)}, {}, {}, {}};
  std::vector<std::string> names;
  for (const auto& o : programObligations(p, false)) names.push_back(o.name);
  // No `decreases`: partial correctness only.
  CHECK(names == std::vector<std::string>{"init", "loop1.exit", "loop1.preserve.1", "loop1.preserve.2"});
}

TEST_CASE("the decrease obligation names its saved bound apart from the program's variables") {
  Term t0 = iv("t0");
  gcl::Do loop{{{compare(Kind::Gt, t0, intConst(0)), {cmd(gcl::Assign{{t0}, {sub(t0, intConst(1))}})}, {}}},
               trueTerm(), t0, {}, {}, 1};
  ProgramSpec p{trueTerm(), trueTerm(), {cmd(loop)}, {}, {}, {}};
  auto obligations = programObligations(p, false);
  REQUIRE(obligations.back().name == "loop1.decrease");
  CHECK(print(obligations.back().formula) == "t0 > 0 ==> t0 > 0 && t0 - 1 < t0");
}

TEST_CASE("blocks compare structurally, spans included, and hash consistently") {
  Term x = iv("x"), y = iv("y");
  auto block = [&](Term value, std::uint32_t begin) {
    return gcl::Block{gcl::Command{{0, begin, begin + 6}, gcl::Assign{{x}, {std::move(value)}}},
                      gcl::Command{{0, 20, 30}, gcl::Assert{gcl::AssertKind::Where, compare(Kind::Lt, x, y), "a"}}};
  };
  gcl::BlockHash hash;
  // Built twice from fresh terms: equal, with equal hashes.
  CHECK(block(add(y, intConst(1)), 0) == block(add(y, intConst(1)), 0));
  CHECK(hash(block(add(y, intConst(1)), 0)) == hash(block(add(y, intConst(1)), 0)));
  CHECK_FALSE(block(add(y, intConst(1)), 0) == block(add(y, intConst(2)), 0));
  // The same commands at another place in the source are another block (their messages differ).
  CHECK_FALSE(block(add(y, intConst(1)), 0) == block(add(y, intConst(1)), 7));
}
