#pragma once
// Small builders for the wp tests that write guarded commands and formulas directly as IR, and
// the two questions they ask of them: the wp of a block, and whether Z3 proves two formulas
// equivalent. Unused ones are fine: each test file takes what it needs.
#include <utility>

#include "smt/validity.h"
#include "wp/wp.h"

namespace tampc::test {

inline wp::Term iv(const char* name) { return wp::var(name, wp::intSort()); }
inline wp::Term lt(wp::Term a, wp::Term b) { return wp::compare(wp::Kind::Lt, std::move(a), std::move(b)); }
inline wp::Term le(wp::Term a, wp::Term b) { return wp::compare(wp::Kind::Le, std::move(a), std::move(b)); }
inline wp::Term gt(wp::Term a, wp::Term b) { return wp::compare(wp::Kind::Gt, std::move(a), std::move(b)); }
inline wp::Term ge(wp::Term a, wp::Term b) { return wp::compare(wp::Kind::Ge, std::move(a), std::move(b)); }
inline wp::Term ne(wp::Term a, wp::Term b) { return wp::compare(wp::Kind::Ne, std::move(a), std::move(b)); }

inline wp::gcl::Command cmd(decltype(wp::gcl::Command::node) node) { return wp::gcl::Command{{}, std::move(node)}; }
inline wp::gcl::Command assign(wp::Term target, wp::Term value) {
  return cmd(wp::gcl::Assign{{std::move(target)}, {std::move(value)}});
}

inline wp::Term wpOf(const wp::gcl::Block& block, const wp::Term& post) {
  wp::WpContext ctx;
  return wp::wp(block, post, ctx);
}

inline bool equivalent(const wp::Term& a, const wp::Term& b) {
  smt::ValidityChecker checker;
  return checker.equivalent(a, b).verdict == smt::Verdict::Valid;
}

}  // namespace tampc::test
