// Property test of the incremental planner over a few hundred small random worlds, with
// outlines/pack_process_store.tp and outlines/thesis.tp: every plan it finds passes the checker,
// and whether a plan exists agrees with an independent brute-force search over the same
// outline's semantics.
//
// The worlds and the brute force are in random_worlds.h. The size rule applies a world function to the loop's element, which the planner's nogoods
// must respect (they may not treat the objects alike); pack_process_store has no such rule.
// The worlds are generated deterministically (a fixed seed, our own generator rather than
// <random>'s distributions, whose output differs between standard libraries), so a failure
// reproduces exactly; its message prints the world.
#include <doctest/doctest.h>

#include "random_plan.h"
#include "random_worlds.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <fstream>
#include <map>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "frontend/frontend.h"
#include "runtime/checker.h"
#include "runtime/planner_setup.h"
#include "world/loader.h"

using namespace tampc;

namespace {

using testing::Rng;
using testing::RandomWorld;
using testing::BruteForce;
using testing::Outline;
using testing::generate;


using testing::PlannerAnswer;

PlannerAnswer runPlanner(const RandomWorld& w, Outline which, runtime::PlanOptions options = {}) {
  testing::RandomPlanRequest r;
  r.outlinePath = which == Outline::Thesis ? "outlines/thesis.tp" : "outlines/pack_process_store.tp";
  r.options = options;
  return testing::planRandomWorld(w, r);
}

// Every plan passes the checker and within the bound; "no plan" exactly where the brute force
// finds none.
void checkOnRandomWorlds(Outline outline, std::uint64_t seed) {
  const int kWorlds = testing::scaledCount(300);
  Rng rng(seed);
  int found = 0;
  for (int i = 0; i < kWorlds; ++i) {
    RandomWorld w = generate(rng);
    bool exists = BruteForce(w, outline).planExists();
    PlannerAnswer answer = runPlanner(w, outline);
    CAPTURE(i);
    CAPTURE(w.maxLength);
    CAPTURE(w.text);
    CAPTURE(answer.problems);
    REQUIRE(answer.kind != runtime::PlanOutcome::Kind::Unknown);
    bool planned = answer.kind == runtime::PlanOutcome::Kind::Found;
    CHECK(planned == exists);
    if (planned) {
      ++found;
      CHECK(answer.checkerAccepts);
      CHECK(answer.total <= w.maxLength);
    }
  }
  // The generator must give both verdicts often, or the agreement above says little.
  CHECK(found > kWorlds / 5);
  CHECK(found < kWorlds * 4 / 5);
}

// Each kind of nogood on its own, with the least travel off so that the search leans on its
// nogoods: "no plan" still exactly where the brute force finds none, so learning that kind loses
// no plan the brute force finds, and the kind is made at least once (else the check says
// nothing about it). Every nogood is also checked, as it is made, to hold on the state of its
// conflict (ConflictAnalysis::analyze).
void checkEachNogoodKind(Outline outline, std::uint64_t seed, std::vector<runtime::NogoodKind> expected) {
  const int kWorlds = testing::scaledCount(60);
  for (std::size_t kind = 0; kind < runtime::kNogoodKinds; ++kind) {
    Rng rng(seed);
    runtime::PlanOptions options;
    options.boundTravel = false;
    options.nogoods.fill(false);
    options.nogoods[kind] = true;
    std::size_t made = 0;
    for (int i = 0; i < kWorlds; ++i) {
      RandomWorld w = generate(rng);
      bool exists = BruteForce(w, outline).planExists();
      PlannerAnswer answer = runPlanner(w, outline, options);
      CAPTURE(kind);
      CAPTURE(i);
      CAPTURE(w.text);
      CAPTURE(answer.problems);
      REQUIRE(answer.kind != runtime::PlanOutcome::Kind::Unknown);
      CHECK((answer.kind == runtime::PlanOutcome::Kind::Found) == exists);
      if (answer.kind == runtime::PlanOutcome::Kind::Found) CHECK(answer.checkerAccepts);
      made += answer.nogoods[kind];
      for (std::size_t other = 0; other < runtime::kNogoodKinds; ++other)
        if (other != kind) CHECK(answer.nogoods[other] == 0);
    }
    CAPTURE(kind);
    if (!testing::kScaledDown &&
        std::find(expected.begin(), expected.end(), static_cast<runtime::NogoodKind>(kind)) != expected.end())
      CHECK(made > 0);
  }
}

}  // namespace

TEST_CASE("each nogood kind alone on random worlds (pack_process_store): no plan is lost") {
  using K = runtime::NogoodKind;
  checkEachNogoodKind(Outline::PackProcessStore, 20261217, {K::WholeSegment, K::StuckElement, K::Symmetric, K::CellByCell});
}

TEST_CASE("each nogood kind alone on random worlds (thesis.tp): no plan is lost") {
  // No symmetric nogoods here: the size rule applies a world function to the loop's element, so
  // the objects are not alike and that kind is not tried.
  using K = runtime::NogoodKind;
  checkEachNogoodKind(Outline::Thesis, 20261218, {K::WholeSegment, K::StuckElement, K::CellByCell});
}

TEST_CASE("pack_process_store on random worlds: plans pass the checker, verdicts agree with brute force") {
  checkOnRandomWorlds(Outline::PackProcessStore, 20261212);
}

TEST_CASE("thesis.tp on random worlds: plans pass the checker, verdicts agree with brute force") {
  checkOnRandomWorlds(Outline::Thesis, 20261213);
}

namespace {

using testing::ProgressBruteForce;
using testing::Rule;

std::string readSource(const std::string& relative) {
  std::ifstream in(std::string(TAMPC_SOURCE_ROOT) + "/" + relative);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The 1-based line of the first line of `text` that contains `needle` after `after` lines.
int lineOf(const std::string& text, const std::string& needle, int after = 0) {
  std::istringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n)
    if (n > after && line.find(needle) != std::string::npos) return n;
  return -1;
}

// Where thesis.tp and the stdlib write each rule, and the lines of the two loops.
struct ThesisLines {
  std::map<std::pair<std::string, int>, Rule> rules;  // (file, line) -> rule
  int packing = 0, storing = 0;

  ThesisLines() {
    std::string stdlib = readSource("stdlib/tamp.tp"), thesis = readSource("outlines/thesis.tp");
    auto at = [&](const char* file, const std::string& text, const char* needle, Rule r, int after = 0) {
      int line = lineOf(text, needle, after);
      REQUIRE(line > 0);
      rules[{file, line}] = r;
      return line;
    };
    at("tamp.tp", stdlib, "requires in(?slot, r) && free(?slot) && clear(?slot)", Rule::FindPlace);
    at("tamp.tp", stdlib, "requires holding == none && loc(o) != none && clear(loc(o))", Rule::PickupHand);
    at("tamp.tp", stdlib, "requires ?p == route(robot, base(loc(o)))", Rule::PickupRoute);
    at("tamp.tp", stdlib, "requires holding == o && free(s) && clear(s)", Rule::PlaceSlot);
    at("tamp.tp", stdlib, "requires ?p == route(robot, base(s))", Rule::PlaceRoute);
    at("thesis.tp", thesis, "require final", Rule::Final);
    at("thesis.tp", thesis, "require always", Rule::Always);
    packing = lineOf(thesis, "foreach o in Object");
    storing = lineOf(thesis, "foreach o in Object", packing);
    at("thesis.tp", thesis, "where forall s: Slot. in(s, machine)", Rule::SlotRulePacking);
    at("thesis.tp", thesis, "where forall o2: Object.", Rule::SizeRule);
    at("thesis.tp", thesis, "where forall s: Slot. in(s, storage)", Rule::SlotRuleStoring);
  }
};

struct Blame {
  runtime::PlanOutcome::Kind kind = runtime::PlanOutcome::Kind::Unknown;
  std::optional<Rule> rule;
  int region = -1;                    // the loop named: kMachine (packing) or kStorage
  std::optional<std::uint64_t> iteration;
  std::optional<int> element;         // "the iteration ... that takes oK"
  std::string reason;
};

// A requirement with the ones that restate it for the same choice: `findPlace`'s `free(?slot) &&
// clear(?slot)` is `place`'s `free(s) && clear(s)` on the slot it picked, so dropping either
// alone leaves the other to stop the same iteration for the same reason (seed 1, world 28: the
// machine has room for one object; seed 7, world 73: the storage has one slot). "Dropping the
// named requirement" drops it as a condition, wherever the outline states it.
std::vector<Rule> withRestatements(Rule r) {
  if (r == Rule::FindPlace || r == Rule::PlaceSlot) return {Rule::FindPlace, Rule::FindPlaceRegion, Rule::PlaceSlot};
  return {r};
}

Blame blameOf(const RandomWorld& w, const ThesisLines& lines) {
  Blame blame;
  frontend::SourceManager sources;
  std::ostringstream err;
  frontend::Diagnostics diags(sources, err);
  std::string root = TAMPC_SOURCE_ROOT;
  auto unit = frontend::loadUnit(root + "/outlines/thesis.tp", sources, diags, {{}, root});
  frontend::FileId file = sources.add("random.tp", w.text);
  auto world = world::loadWorld(file, file, sources, diags);
  frontend::ast::Decl* outline = unit ? runtime::findOutline(*unit, diags) : nullptr;
  REQUIRE(outline);
  REQUIRE(world);
  runtime::PlanRequest request;
  request.maxLength = w.maxLength;
  auto prepared = runtime::prepareOutline(*unit, *outline, *world, request, diags);
  REQUIRE(prepared);
  runtime::PlanOptions options;
  options.timeoutSeconds = 20;
  auto outcome = runtime::planIncremental(prepared->program, *prepared->view, prepared->initial, prepared->bindings,
                                          options, sources);
  blame.kind = outcome.kind;
  const auto& noPlan = outcome.noPlan;
  blame.reason = noPlan.reason;
  blame.iteration = noPlan.iteration;
  if (noPlan.source.valid()) {
    std::string path = sources.file(noPlan.source.file).path();
    std::string name = path.substr(path.find_last_of('/') + 1);
    int line = static_cast<int>(sources.file(noPlan.source.file).lineCol(noPlan.source.begin).line);
    if (auto it = lines.rules.find({name, line}); it != lines.rules.end()) blame.rule = it->second;
  }
  if (noPlan.reason.find(fmt::format("(line {})", lines.packing)) != std::string::npos) blame.region = testing::kMachine;
  if (noPlan.reason.find(fmt::format("(line {})", lines.storing)) != std::string::npos) blame.region = testing::kStorage;
  if (auto takes = noPlan.reason.find("that takes o"); takes != std::string::npos)
    blame.element = std::stoi(noPlan.reason.substr(takes + 12));
  return blame;
}

}  // namespace

// The blame of "no plan" (issue 17): the requirement named is one without which the brute force
// finds a plan or gets elsewhere (a different iteration is the first it cannot complete), and the
// iteration named (or the element still to come) is one no run completes.
TEST_CASE("thesis.tp on random worlds: a no-plan blames a requirement and an iteration that really fail") {
  const int kWorlds = testing::scaledCount(160);
  ThesisLines lines;
  int named = 0, iterations = 0, frontier = 0, minimal = 0;
  // Seed 10, world 127 is the class of a root conflict that joins branches: o1 first stops at
  // packing iteration 2, o0 first completes it and stops at 3; the blame named iteration 2.
  for (std::uint64_t seed : {20261219, 1, 2, 3, 4, 5, 6, 7, 8, 10}) {
    Rng rng(seed);
    for (int i = 0; i < kWorlds; ++i) {
      RandomWorld w = generate(rng);
      CAPTURE(seed);
      if (std::any_of(w.objects.begin(), w.objects.end(), [](const auto& o) { return !o.slot; })) continue;
      ProgressBruteForce full(w, std::nullopt);
      if (full.planExists()) continue;
      Blame blame = blameOf(w, lines);
      CAPTURE(i);
      CAPTURE(w.maxLength);
      CAPTURE(w.text);
      CAPTURE(blame.reason);
      REQUIRE(blame.kind == runtime::PlanOutcome::Kind::NoPlan);
      if (!blame.rule) continue;  // a reason in general terms names no requirement
      ++named;
      // The iteration (or element) named is one no run completes.
      bool first = false;  // and the first such: every run stops there or earlier
      if (blame.region >= 0 && blame.iteration) {
        ++iterations;
        CHECK_FALSE(full.completes(blame.region, *blame.iteration));
        std::size_t k = *blame.iteration;
        first = k > 1 ? full.completes(blame.region, k - 1)
                      : blame.region == testing::kMachine ||
                            full.completes(testing::kMachine, static_cast<std::size_t>(std::count_if(
                                                                  w.objects.begin(), w.objects.end(),
                                                                  [](const auto& o) { return o.waiting; })));
      } else if (blame.region >= 0 && blame.element) {
        ++iterations;
        CHECK_FALSE(full.completesElement(blame.region, *blame.element));
      }
      // Where the iteration named is the first that cannot be completed, the requirement named is
      // its cause: without it the brute force finds a plan or gets further (or elsewhere). A later
      // iteration that fails on every state (found by the preflight before the search reaches an
      // earlier failure) is a true blame too, but dropping its requirement does not move the first.
      // When two causes each stop that iteration alone (the bound is 0 and the machine has no
      // slot), no single requirement moves it, and none is a wrong blame. Then the requirement
      // named must belong to a minimal cause: a set of rules that stops the iteration named with
      // every other rule dropped (those runs include every run of the outline), and no longer
      // does without it. This is the issue's own definition, "one of a minimal conflict proved
      // in the iteration named". In seed 1, world 116 the machine has one usable slot for two
      // objects, and the object on the other cannot be lifted: `findPlace` and `pickup` each
      // stop iteration 2, and dropping `pickup`'s rule only changes which object is stuck. In
      // seed 9, world 126 the machine's one slot is taken and its base has no path: `findPlace`
      // alone stops iteration 1, and so do `place`'s route with `findPlace`'s region.
      if (!first) continue;
      // Whether the rules of `kept` alone (every other one dropped) stop the iteration named.
      auto stops = [&](const std::vector<Rule>& kept) {
        std::vector<Rule> others;
        for (int o = 0; o < testing::kRules; ++o)
          if (std::find(kept.begin(), kept.end(), static_cast<Rule>(o)) == kept.end()) others.push_back(static_cast<Rule>(o));
        ProgressBruteForce only(w, others);
        if (only.planExists()) return false;
        return blame.iteration ? !only.completes(blame.region, *blame.iteration)
                               : !only.completesElement(blame.region, *blame.element);
      };
      auto inMinimalCause = [&](Rule r) {
        std::vector<Rule> parts{r}, rest;
        if (r == Rule::FindPlace) parts.push_back(Rule::FindPlaceRegion);
        for (int o = 0; o < testing::kRules; ++o)
          if (std::find(parts.begin(), parts.end(), static_cast<Rule>(o)) == parts.end()) rest.push_back(static_cast<Rule>(o));
        for (unsigned mask = 0; mask < (1u << rest.size()); ++mask) {
          std::vector<Rule> without;
          for (std::size_t b = 0; b < rest.size(); ++b)
            if (mask & (1u << b)) without.push_back(rest[b]);
          if (stops(without)) continue;
          for (const Rule part : parts) {
            std::vector<Rule> with = without;
            with.push_back(part);
            if (stops(with)) return true;
          }
        }
        return false;
      };
      auto moves = [&](Rule r) {
        ProgressBruteForce dropped(w, withRestatements(r));
        return dropped.planExists() || dropped.furthest() != full.furthest() || dropped.doneElements() != full.doneElements();
      };
      bool someMoves = false;
      for (int r = 0; r <= static_cast<int>(Rule::Final) && !someMoves; ++r) someMoves = moves(static_cast<Rule>(r));
      if (!someMoves) continue;
      ++frontier;
      bool moved = moves(*blame.rule);
      minimal += !moved;
      CHECK((moved || inMinimalCause(*blame.rule)));
    }
  }
  // Enough no-plan worlds with a named requirement and iteration that the checks say something.
  CHECK(named > testing::scaledCount(50));
  CHECK(iterations > testing::scaledCount(25));
  CHECK(frontier > testing::scaledCount(25));
  // A minimal cause that no single drop moves is the exception (2 of 320 on these seeds).
  CHECK(minimal * 20 < frontier);
}
