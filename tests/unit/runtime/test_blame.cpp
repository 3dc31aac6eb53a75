// Blame in a no-plan: among several requirements of one kind, the answer names the one the
// conflict needs. Class of bug caught: requirements asserted under one label (all `require
// final` clauses were one assert whose text was the first clause's), so a conflict that only
// the second clause causes was blamed on the first, which alone has a plan; and, in the global
// strategy, an Int hole that no conjunct of a subset reads taken for an empty sort, so every
// minimised core came out empty and the answer named nothing.
#include <doctest/doctest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "runtime/global.h"
#include "runtime/planner.h"
#include "planner_parts_fixture.h"

using namespace tampc;
using testing::Prepared;

namespace {

// One object in a basket, two shelf slots and a path each way: every route is driven once.
const char* kWorld = R"(
domain island {
  region basket at (0, 0);
  region shelves at (200, 250);
  base basket_b in basket at (50, 100);
  base shelves_b in shelves at (200, 200);
  slot bk1 at basket_b (20, 40);
  slot sh1 at shelves_b (160, 240);
  slot sh2 at shelves_b (200, 240);
  path basket_b -- shelves_b length 3;
}
scene shirt of island {
  robot at shelves_b;
  object shirt at bk1 size 1 waiting;
}
)";

// Each holds in the one plan the loop allows.
const std::vector<std::string> kHolding = {
    "forall o: Object. waiting0(o) ==> in(loc(o), shelves)",
    "exists p: Path. driven(p) == 1",
    "forall o: Object. !in(loc(o), basket)",
    "traveled >= 6",
};
// Each fails in it, alone.
const std::vector<std::string> kFailing = {
    "exists p: Path. driven(p) == 2",
    "forall o: Object. in(loc(o), basket)",
    "traveled < 6",
};

std::string outline(const std::vector<std::string>& finals) {
  std::string text = "state driven: Path -> Int;\n"
                     "action note(p: Path) { driven(p) := driven(p) + 1; }\n"
                     "outline drive(shelves: Region, basket: Region, max_length: Int) {\n";
  for (const auto& f : finals) text += "  require final " + f + ";\n";
  text += "  require always traveled <= max_length;\n"
          "  foreach o in Object where waiting0(o) {\n"
          "    findPlace(?slot, shelves);\n"
          "    pickup(o, ?p1);\n"
          "    note(?p1);\n"
          "    place(o, ?slot, ?p2);\n"
          "    note(?p2);\n"
          "  }\n"
          "}\n";
  return text;
}

}  // namespace

TEST_CASE("a no-plan names the failing `require final` wherever it stands among holding ones") {
  for (const auto& failing : kFailing)
    for (std::size_t at = 0; at <= kHolding.size(); ++at) {
      std::vector<std::string> finals = kHolding;
      finals.insert(finals.begin() + static_cast<std::ptrdiff_t>(at), failing);
      CAPTURE(failing);
      CAPTURE(at);
      Prepared p(outline(finals), kWorld, 100);
      const auto& prepared = *p.prepared;
      runtime::PlanOptions options;
      auto incremental = runtime::planIncremental(prepared.program, *prepared.view, prepared.initial,
                                                  prepared.bindings, options, p.sources);
      REQUIRE(incremental.kind == runtime::PlanOutcome::Kind::NoPlan);
      CHECK(incremental.noPlan.requirement == failing);
      auto global = runtime::planGlobal(prepared.program, *prepared.view, prepared.initial, prepared.bindings,
                                        options, p.sources);
      REQUIRE(global.kind == runtime::PlanOutcome::Kind::NoPlan);
      CHECK(global.noPlan.requirement == failing);
    }
}

TEST_CASE("the holding `require final` clauses alone have a plan") {
  Prepared p(outline(kHolding), kWorld, 100);
  const auto& prepared = *p.prepared;
  auto outcome = runtime::planIncremental(prepared.program, *prepared.view, prepared.initial, prepared.bindings, {},
                                          p.sources);
  CHECK(outcome.kind == runtime::PlanOutcome::Kind::Found);
}
