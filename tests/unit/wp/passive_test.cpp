// The term limits (wp/limits.h) and the passive form (wp/passive.h): depth and size are kept by
// every node, wp refuses a rule result beyond kMaxTermDepth with the statement's span, and the
// passive wp of a long sequence or of sequential `if`s stays small where the expanded one grows.
// (That both forms give the same verdicts is tests/differential/wp_forms_agreement.py, with Z3.)
#include <pthread.h>

#include <functional>
#include <optional>

#include <doctest/doctest.h>

#include "wp/limits.h"
#include "wp/passive.h"
#include "wp/wp.h"

namespace tampc::wp {
namespace {

Term x() { return var("x", intSort()); }
Term y() { return var("y", intSort()); }

gcl::Command at(std::uint32_t offset, decltype(gcl::Command{}.node) node) {
  return gcl::Command{frontend::Span{1, offset, offset + 1}, std::move(node)};
}

// `x := (...(x*y + 1)*y + 1 ...)*y + 1` with `levels` levels (each adds two to the depth), n times.
gcl::Block chain(std::size_t n, int levels = 1) {
  Term value = x();
  for (int l = 0; l < levels; ++l) value = add(mul(value, y()), intConst(1));
  gcl::Block b;
  for (std::size_t i = 0; i < n; ++i) b.push_back(at(i, gcl::Assign{{x()}, {value}}));
  return b;
}

// `if x > i -> x := x - 1 [] x <= i -> x := x + 2 fi`, n times.
gcl::Block ifs(int n) {
  gcl::Block b;
  for (int i = 0; i < n; ++i) {
    gcl::Guarded down{compare(Kind::Gt, x(), intConst(i)), {at(0, gcl::Assign{{x()}, {sub(x(), intConst(1))}})}, {}};
    gcl::Guarded up{compare(Kind::Le, x(), intConst(i)), {at(0, gcl::Assign{{x()}, {add(x(), intConst(2))}})}, {}};
    b.push_back(at(i, gcl::If{{down, up}}));
  }
  return b;
}

void onLargeStack(const std::function<void()>& work) {
  pthread_attr_t attr;
  pthread_t thread;
  REQUIRE(pthread_attr_init(&attr) == 0);
  REQUIRE(pthread_attr_setstacksize(&attr, kStackBytes) == 0);
  auto run = [](void* data) -> void* {
    (*static_cast<const std::function<void()>*>(data))();
    return nullptr;
  };
  REQUIRE(pthread_create(&thread, &attr, run, const_cast<std::function<void()>*>(&work)) == 0);
  pthread_join(thread, nullptr);
}

TEST_CASE("every term knows its depth and tree size") {
  Term t = add(mul(x(), y()), intConst(1));
  CHECK(x().depth() == 1);
  CHECK(t.depth() == 3);
  CHECK(t.treeSize() == 5);
  Term shared = mkAnd(t, t);  // shared subterms count again: the tree a printer writes
  CHECK(shared.treeSize() == 11);
  CHECK(shared.depth() == 4);
}

TEST_CASE("wp refuses a result deeper than the limit, naming the statement") {
  WpContext ctx;
  ctx.simplify = false;
  Term post = compare(Kind::Ge, x(), intConst(0));
  // The post is 2 levels deep and each statement (read from the back) adds 2L; the first
  // statement past the limit is the one named. Terms this deep need the stack tampc gives its
  // command (limits.h), more than a test's main thread has under AddressSanitizer. (L = 16, so
  // that the expanded wp, quadratic in the statements, takes 1/16 of the time of L = 1.)
  constexpr std::size_t kLevels = 16;
  std::size_t n = kMaxTermDepth / (2 * kLevels) + 5;
  std::size_t k = (kMaxTermDepth - 2) / (2 * kLevels) + 1;
  std::optional<TermTooDeep> caught;
  onLargeStack([&] {
    try {
      wp(chain(n, kLevels), post, ctx);
    } catch (const TermTooDeep& e) {
      caught = e;
    }
  });
  REQUIRE(caught.has_value());
  CHECK(caught->depth == 2 + 2 * kLevels * k);
  CHECK(caught->span.begin == n - k);
}

TEST_CASE("the passive wp of a long sequence is shallow and linear") {
  PassiveNames names({"x", "y"});
  Term post = compare(Kind::Ge, x(), intConst(0));
  Term p = passiveWp(chain(10000), post, names);
  CHECK(p.depth() < 10);
  CHECK(p.treeSize() < 10000 * 8);
  // The fresh names avoid the program's: x_1, x_2, ...
  CHECK(p.arg(0).arg(0).arg(0).name() == "x_1");
}

TEST_CASE("the passive wp of sequential ifs is linear where the expanded one doubles") {
  Term post = compare(Kind::Ge, x(), intConst(-16));
  PassiveNames names({"x"});
  Term p = passiveWp(ifs(16), post, names);
  PassiveNames more({"x"});
  Term twice = passiveWp(ifs(32), post, more);
  CHECK(p.treeSize() < 16 * 60);  // about 48 nodes per `if`
  CHECK(twice.treeSize() < 2 * p.treeSize() + 60);  // linear: twice the ifs, twice the size
  WpContext ctx;
  ctx.simplify = false;
  ctx.sizeBudget = 20000;
  CHECK_THROWS_AS(wp(ifs(16), post, ctx), ExpandedTooLarge);
}

TEST_CASE("the passive form refuses what it does not take") {
  PassiveNames names({});
  Term f = app(SymbolKind::State, "f", {x()}, intSort());
  gcl::Block update{at(0, gcl::Assign{{f}, {intConst(1)}})};
  CHECK_THROWS_AS(passiveWp(update, trueTerm(), names), PassiveUnsupported);
}

}  // namespace
}  // namespace tampc::wp
