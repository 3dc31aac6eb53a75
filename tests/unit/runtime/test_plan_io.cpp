// Plan writers and the JSON reader: exact text and JSON forms, round trips, and a located E0504
// for every kind of malformed input.
#include <doctest/doctest.h>

#include <sstream>

#include "frontend/diagnostics.h"
#include "runtime/plan_reader.h"
#include "runtime/plan_writer.h"
#include "test_checker_world.h"

namespace tampc::runtime {
namespace {

using test::checkerWorld;
using test::Steps;
using test::validPlan;
using frontend::Span;

struct Read {
  frontend::SourceManager sources;
  std::ostringstream err;
  std::optional<StoredPlan> stored;
  std::vector<std::string> messages;  // rendered first lines: "plan.json:L:C: error: ... [E0504]"
};

std::unique_ptr<Read> read(const std::string& text, const world::World& world,
                           const ActionSignatures* actions = nullptr) {
  auto result = std::make_unique<Read>();
  frontend::FileId file = result->sources.add("plan.json", text);
  frontend::Diagnostics diags(result->sources, result->err);
  result->stored = readPlanJson(file, result->sources, world, diags, actions);
  for (const auto& d : diags.reported()) {
    std::string rendered = diags.render(d);
    result->messages.push_back(rendered.substr(0, rendered.find('\n')));
  }
  return result;
}

// The first diagnostic for `text`, which must fail to read.
std::string firstError(const std::string& text, const world::World& world, const ActionSignatures* actions = nullptr) {
  auto result = read(text, world, actions);
  CHECK(!result->stored);
  REQUIRE(!result->messages.empty());
  return result->messages.front();
}

TEST_CASE("the JSON form is exactly docs/plan-format.md's, version 2 first") {
  auto world = checkerWorld();
  Steps s(world);
  Plan plan;
  plan.outline = "demo";
  plan.steps = {s.move({"b0", "b1", "b2"}, 7), s.pickup("o1", "s5"), s.move({"b2", "b1"}, 4), s.place("o1", "s2"),
                s.run("masina_za_obradu")};
  CHECK(writePlanJson(plan, world) ==
        "{\n"
        "  \"version\": 2,\n"
        "  \"status\": \"sat\",\n"
        "  \"outline\": \"demo\",\n"
        "  \"total_length\": 11,\n"
        "  \"steps\": [\n"
        "    {\"action\": \"move\", \"route\": [\"b0\", \"b1\", \"b2\"], \"length\": 7},\n"
        "    {\"action\": \"pickup\", \"object\": \"o1\", \"slot\": \"s5\"},\n"
        "    {\"action\": \"move\", \"route\": [\"b2\", \"b1\"], \"length\": 4},\n"
        "    {\"action\": \"place\", \"object\": \"o1\", \"slot\": \"s2\"},\n"
        "    {\"action\": \"run\", \"region\": \"masina_za_obradu\"}\n"
        "  ]\n"
        "}\n");
  plan.steps.clear();
  CHECK(writePlanJson(plan, world) ==
        "{\n  \"version\": 2,\n  \"status\": \"sat\",\n  \"outline\": \"demo\",\n  \"total_length\": 0,\n  \"steps\": []\n}\n");
}

TEST_CASE("the text form numbers steps and keeps a running total") {
  auto world = checkerWorld();
  Plan plan = validPlan(world);
  std::string text = writePlanText(plan, world);
  CHECK(text.rfind("plan for outline pack_process_store on domain little, scene three (incremental strategy)\n", 0) == 0);
  CHECK(text.find("\n   1. pickup  o0 from s1\n   2. move    b0 -> b1  length 3, total 3\n   3. place   o0 on s2\n") !=
        std::string::npos);
  CHECK(text.find("\n   8. run     masina_za_obradu\n") != std::string::npos);
  CHECK(text.find("\n  14. move    b1 -> b2  length 4, total 21\n  15. place   o0 on s6\n") != std::string::npos);
  CHECK(text.substr(text.rfind('\n', text.size() - 2) + 1) ==
        "15 steps (6 moves, 4 pickups, 4 places, 1 run), total length 21\n");
  Plan empty;
  empty.outline = "nothing";
  world.scene.reset();
  CHECK(writePlanText(empty, world) ==
        "plan for outline nothing on domain little\n0 steps (0 moves, 0 pickups, 0 places, 0 runs), total length 0\n");
}

TEST_CASE("write, read, write gives the same plan and the same bytes") {
  auto world = checkerWorld();
  Plan plan = validPlan(world);
  std::string json = writePlanJson(plan, world);
  auto result = read(json, world);
  INFO(result->err.str());
  REQUIRE(result->stored);
  const Plan& back = result->stored->plan;
  CHECK(back.outline == plan.outline);
  CHECK(back.strategy.empty());
  REQUIRE(back.steps.size() == plan.steps.size());
  for (std::size_t i = 0; i < plan.steps.size(); ++i) {
    CHECK(back.steps[i].action.index() == plan.steps[i].action.index());
    if (const auto* move = std::get_if<MoveStep>(&plan.steps[i].action)) {
      CHECK(std::get<MoveStep>(back.steps[i].action).route == move->route);
      CHECK(std::get<MoveStep>(back.steps[i].action).length == move->length);
    }
  }
  CHECK(writePlanJson(back, world) == json);
  REQUIRE(result->stored->stepSpans.size() == plan.steps.size());
  // Each step's span is its object on its own line.
  const auto& file = result->sources.file(result->stored->stepSpans[1].file);
  CHECK(file.lineCol(result->stored->stepSpans[1].begin).line == 8);
  CHECK(file.lineCol(result->stored->stepSpans[1].begin).column == 5);
  CHECK(json.substr(result->stored->stepSpans[1].begin,
                    result->stored->stepSpans[1].end - result->stored->stepSpans[1].begin) ==
        R"({"action": "move", "route": ["b0", "b1"], "length": 3})");
  CHECK(json[result->stored->steps.begin] == '[');
}

TEST_CASE("the reader accepts any layout and key order") {
  auto world = checkerWorld();
  auto result = read(R"({"steps":[{"slot":"s1","object":"o0","action":"pickup"},{"length":3,"action":"move","route":["b0","b1"]}],
                         "total_length":3,"outline":"x","status":"sat"})",
                     world);
  INFO(result->err.str());
  REQUIRE(result->stored);
  CHECK(result->stored->plan.steps.size() == 2);
}

TEST_CASE("malformed JSON points at the offending byte") {
  auto world = checkerWorld();
  CHECK(firstError("{\n  \"status\": \"sat\",\n  \"outline\" \"x\"\n}", world).rfind("plan.json:3:13: error: invalid JSON: syntax error while parsing object separator", 0) == 0);
  CHECK(firstError("", world) ==
        "plan.json:1:1: error: invalid JSON: syntax error while parsing value - unexpected end of input; "
        "expected '[', '{', or a literal [E0504]");
  CHECK(firstError("{} x", world) ==
        "plan.json:1:4: error: invalid JSON: syntax error while parsing value - invalid literal; "
        "expected end of input [E0504]");
  CHECK(firstError("{\"a\": \"\xff\"}", world).rfind("plan.json:1:7: error: invalid JSON: syntax error while parsing value - invalid string: ill-formed UTF-8 byte", 0) == 0);
  std::string deep(100000, '[');
  CHECK(firstError(deep, world) ==
        "plan.json:1:33: error: the JSON nests deeper than 32 levels, which no plan does [E0504]");
  CHECK(firstError(R"({"status": "sat", "status": "sat"})", world) ==
        "plan.json:1:19: error: the field `status` is given twice [E0504]");
}

TEST_CASE("missing fields, unknown fields and wrong types") {
  auto world = checkerWorld();
  CHECK(firstError("[]", world) == "plan.json:1:1: error: a plan is a JSON object, not an array [E0504]");
  auto result = read(R"({"status": "sat", "outline": 7, "steps": {}, "extra": 1})", world);
  CHECK(!result->stored);
  REQUIRE(result->messages.size() == 4);
  CHECK(result->messages[0] ==
        "plan.json:1:46: error: unknown field `extra` in the plan; expected `version`, `status`, `outline`, `total_length`, `optimal`, `lower_bound`, `steps` [E0504]");
  CHECK(result->messages[1] == "plan.json:1:30: error: `outline` must be a string, not an integer [E0504]");
  CHECK(result->messages[2] == "plan.json:1:1: error: the plan has no `total_length` field [E0504]");
  CHECK(result->messages[3] == "plan.json:1:42: error: `steps` must be an array, not an object [E0504]");

  // `--optimize`'s claims are read when of their kinds, and refused otherwise.
  CHECK(read(R"({"status": "sat", "outline": "x", "total_length": 0, "optimal": true, "lower_bound": 0, "steps": []})", world)
            ->stored);
  CHECK(firstError(R"({"status": "sat", "outline": "x", "total_length": 0, "optimal": "yes", "steps": []})", world) ==
        "plan.json:1:65: error: `optimal` must be a boolean, not a string [E0504]");

  std::string head = R"({"status": "sat", "outline": "x", "total_length": 0, "steps": [)";
  CHECK(firstError(head + R"({"action": "fly"}]})", world) ==
        "plan.json:1:75: error: unknown action `fly`; expected `move`, `pickup`, `place` or `run` [E0504]");
  CHECK(firstError(head + R"({"action": "move", "route": ["b0", "b1"]}]})", world) ==
        "plan.json:1:64: error: step 1 has no `length` field [E0504]");
  CHECK(firstError(head + R"({"action": "move", "route": ["b0"], "length": 1.5}]})", world) ==
        "plan.json:1:110: error: `length` must be an integer, not a number with a fraction or exponent [E0504]");
  CHECK(firstError(head + R"({"action": "move", "route": ["b0"], "length": 99999999999999999999}]})", world) ==
        "plan.json:1:110: error: `length` does not fit in a 64-bit integer [E0504]");
  CHECK(firstError(head + R"({"action": "move", "route": [3], "length": 0}]})", world) ==
        "plan.json:1:93: error: a route lists base names, not an integer [E0504]");
  CHECK(firstError(head + R"({"action": "run", "region": "r", "slot": "s0"}]})", world) ==
        "plan.json:1:97: error: unknown field `slot` in step 1 (a run); expected `action`, `region` [E0504]");
  CHECK(firstError(head + R"(7]})", world) == "plan.json:1:64: error: step 1 must be an object, not an integer [E0504]");
  CHECK(firstError(R"({"status": "unsat", "outline": "x", "total_length": 0, "steps": []})", world) ==
        "plan.json:1:12: error: the file records that no plan was found (`status` is `unsat`), so there is no plan to read [E0504]");
  CHECK(firstError(R"({"status": "maybe", "outline": "x", "total_length": 0, "steps": []})", world) ==
        "plan.json:1:12: error: `status` must be `sat`, not `maybe` [E0504]");
}

TEST_CASE("names must denote entities of the expected kind") {
  auto world = checkerWorld();
  std::string head = R"({"status": "sat", "outline": "x", "total_length": 0, "steps": [)";
  CHECK(firstError(head + R"({"action": "pickup", "object": "o9", "slot": "s0"}]})", world) ==
        "plan.json:1:95: error: scene `three` has no object `o9` [E0504]");
  CHECK(firstError(head + R"({"action": "pickup", "object": "s0", "slot": "o0"}]})", world) ==
        "plan.json:1:95: error: `s0` is a slot, not an object [E0504]");
  CHECK(firstError(head + R"({"action": "place", "object": "o0", "slot": "o1"}]})", world) ==
        "plan.json:1:108: error: `o1` is an object, not a slot [E0504]");
  CHECK(firstError(head + R"({"action": "move", "route": ["b0", "food"], "length": 0}]})", world) ==
        "plan.json:1:99: error: `food` is an area, not a base [E0504]");
  CHECK(firstError(head + R"({"action": "run", "region": "kitchen"}]})", world) ==
        "plan.json:1:92: error: domain `little` has no region `kitchen` [E0504]");
  // Escapes inside a string do not confuse the located span.
  CHECK(firstError(head + R"({"action": "run", "region": "a\"\\"}]})", world) ==
        "plan.json:1:92: error: domain `little` has no region `a\"\\` [E0504]");
}

TEST_CASE("total_length must equal the sum of the move lengths") {
  auto world = checkerWorld();
  CHECK(firstError(R"({"status": "sat", "outline": "x", "total_length": 4,
  "steps": [{"action": "move", "route": ["b0", "b1"], "length": 3}]})",
                   world) == "plan.json:1:51: error: `total_length` is 4, but the move lengths add up to 3 [E0504]");
  CHECK(firstError(R"({"status": "sat", "outline": "x", "total_length": 4,
  "steps": [{"action": "move", "route": ["b0", "b1"], "length": 9223372036854775807},
            {"action": "move", "route": ["b0", "b1"], "length": 1}]})",
                   world) == "plan.json:1:51: error: the move lengths add up to more than a 64-bit integer holds [E0504]");
}

TEST_CASE("the unsat form") {
  frontend::SourceManager sources;
  frontend::FileId file = sources.add("outlines/x.tp", "outline x() {\n  require final free(s);\n}\n");
  NoPlan noPlan;
  noPlan.outline = "x";
  noPlan.reason = "no free slot of \"skladiste\" for o19";
  noPlan.iteration = 20;
  noPlan.requirement = "free(?slot)";
  noPlan.source = frontend::Span{file, 16, 36};
  CHECK(writeNoPlanJson(noPlan, sources) ==
        "{\n"
        "  \"version\": 2,\n"
        "  \"status\": \"unsat\",\n"
        "  \"reason\": \"no free slot of \\\"skladiste\\\" for o19\",\n"
        "  \"iteration\": 20,\n"
        "  \"requirement\": \"free(?slot)\",\n"
        "  \"source\": \"outlines/x.tp:2:3\"\n"
        "}\n");
  CHECK(writeNoPlanText(noPlan, sources) ==
        "no plan for outline x: no free slot of \"skladiste\" for o19\n"
        "  in iteration 20, requirement `free(?slot)`, at outlines/x.tp:2:3\n");
  NoPlan unknown;
  unknown.kind = NoPlan::Kind::Unknown;
  unknown.outline = "x";
  unknown.reason = "timeout";
  CHECK(writeNoPlanJson(unknown, sources) ==
        "{\n  \"version\": 2,\n  \"status\": \"unknown\",\n  \"reason\": \"timeout\",\n  \"iteration\": null,\n"
        "  \"requirement\": null,\n  \"source\": null\n}\n");
  CHECK(writeNoPlanText(unknown, sources) == "unknown: the search for a plan for outline x gave up: timeout\n");
}


// ---------------------------------------------------------------------------------------------
// Call steps (plan.h's CallStep) and the two format versions.

ArgValue entityArg(world::EntityKind kind, std::uint32_t index) {
  ArgValue v;
  v.kind = ArgValue::Kind::Entity;
  v.entity = kind;
  v.number = index;
  return v;
}
ArgValue scalarArg(ArgValue::Kind kind, std::int64_t number) {
  ArgValue v;
  v.kind = kind;
  v.number = number;
  return v;
}
ArgValue routeArg(const world::World& world, std::initializer_list<const char*> bases) {
  ArgValue v;
  v.kind = ArgValue::Kind::Route;
  for (const char* b : bases) v.route.push_back(*world.domain.findBase(b));
  return v;
}

using frontend::ast::BaseSort;
using frontend::ast::Sort;

// `visit(o: Object, s: Slot?, b: Base, r: Region, a: Area, n: Int, fast: Bool, out ?p: Path)`
ActionSignatures visitSignature() {
  ActionSignatures actions;
  actions["visit"] = ActionSignature{"visit",
                                     {{"o", {BaseSort::Object, false}, false},
                                      {"s", {BaseSort::Slot, true}, false},
                                      {"b", {BaseSort::Base, false}, false},
                                      {"r", {BaseSort::Region, false}, false},
                                      {"a", {BaseSort::Area, false}, false},
                                      {"n", {BaseSort::Int, false}, false},
                                      {"fast", {BaseSort::Bool, false}, false},
                                      {"p", {BaseSort::Path, false}, true}}};
  return actions;
}

// A plan with every kind of step and every kind of argument value.
Plan everyStepKind(const world::World& world) {
  Steps s(world);
  Plan plan;
  plan.outline = "every";
  CallStep visit{"visit",
                 {{"o", entityArg(world::EntityKind::Object, 2)},
                  {"s", ArgValue{}},
                  {"b", entityArg(world::EntityKind::Base, 1)},
                  {"r", entityArg(world::EntityKind::Region, 2)},
                  {"a", entityArg(world::EntityKind::Area, 0)},
                  {"n", scalarArg(ArgValue::Kind::Int, -7)},
                  {"fast", scalarArg(ArgValue::Kind::Bool, 1)},
                  {"?p", routeArg(world, {"b0", "b1", "b2"})}}};
  CallStep stay{"visit",
                {{"o", entityArg(world::EntityKind::Object, 0)},
                 {"s", entityArg(world::EntityKind::Slot, 4)},
                 {"b", entityArg(world::EntityKind::Base, 3)},
                 {"r", entityArg(world::EntityKind::Region, 0)},
                 {"a", entityArg(world::EntityKind::Area, 0)},
                 {"n", scalarArg(ArgValue::Kind::Int, INT64_MAX)},
                 {"fast", scalarArg(ArgValue::Kind::Bool, 0)},
                 {"?p", routeArg(world, {"b2"})}}};
  plan.steps = {s.move({"b0", "b1", "b2"}, 7), Step{visit}, s.pickup("o1", "s5"), s.place("o1", "s2"),
                s.run("masina_za_obradu"), Step{stay}, Step{CallStep{"tick", {}}}};
  return plan;
}

TEST_CASE("a call step in the JSON and text forms") {
  auto world = checkerWorld();
  Plan plan = everyStepKind(world);
  std::string json = writePlanJson(plan, world);
  CHECK(json.find(
            "    {\"action\": \"visit\", \"args\": {\"o\": \"o2\", \"s\": null, \"b\": \"b1\", \"r\": \"skladiste\", "
            "\"a\": \"food\", \"n\": -7, \"fast\": true, \"?p\": [\"b0\", \"b1\", \"b2\"]}},\n") != std::string::npos);
  CHECK(json.find("\"n\": 9223372036854775807, \"fast\": false, \"?p\": [\"b2\"]}},\n") != std::string::npos);
  CHECK(json.find("    {\"action\": \"tick\", \"args\": {}}\n") != std::string::npos);
  CHECK(json.rfind("{\n  \"version\": 2,\n  \"status\": \"sat\",\n", 0) == 0);
  CHECK(writePlanText(plan, world) ==
        "plan for outline every on domain little, scene three\n"
        "  1. move    b0 -> b1 -> b2  length 7, total 7\n"
        "  2. visit   o = o2, s = none, b = b1, r = skladiste, a = food, n = -7, fast = true, ?p = b0 -> b1 -> b2\n"
        "  3. pickup  o1 from s5\n"
        "  4. place   o1 on s2\n"
        "  5. run     masina_za_obradu\n"
        "  6. visit   o = o0, s = s4, b = b3, r = table, a = food, n = 9223372036854775807, fast = false, ?p = b2\n"
        "  7. tick\n"
        "7 steps (1 move, 1 pickup, 1 place, 1 run, 3 calls), total length 7\n");
}

TEST_CASE("write, read, equal: every step kind, with and without the signatures") {
  auto world = checkerWorld();
  Plan plan = everyStepKind(world);
  std::string json = writePlanJson(plan, world);
  const ActionSignatures actions = visitSignature();
  for (const ActionSignatures* given : {static_cast<const ActionSignatures*>(nullptr), &actions}) {
    auto result = read(json, world, given);
    INFO(result->err.str());
    REQUIRE(result->stored);
    CHECK(result->stored->version == 2);
    CHECK(result->stored->plan.steps == plan.steps);
    CHECK(writePlanJson(result->stored->plan, world) == json);
    // One span per argument of a call, none for the other steps.
    REQUIRE(result->stored->argSpans.size() == plan.steps.size());
    CHECK(result->stored->argSpans[0].empty());
    REQUIRE(result->stored->argSpans[1].size() == 8);
    const Span& n = result->stored->argSpans[1][5];
    CHECK(json.substr(n.begin, n.end - n.begin) == "-7");
  }
  // The stdlib's plans read back equal too (version 1 files: no `version` field).
  Plan valid = validPlan(world);
  std::string v2 = writePlanJson(valid, world);
  std::string v1 = v2;
  v1.erase(v1.find("  \"version\": 2,\n"), std::string("  \"version\": 2,\n").size());
  for (const auto& text : {v1, v2}) {
    auto result = read(text, world);
    REQUIRE(result->stored);
    CHECK(result->stored->plan.steps == valid.steps);
  }
  CHECK(read(v1, world)->stored->version == 1);
}

TEST_CASE("with the signatures, a call's arguments resolve by sort and come out in parameter order") {
  auto world = checkerWorld();
  ActionSignatures actions = visitSignature();
  std::string head = R"({"version": 2, "status": "sat", "outline": "x", "total_length": 0, "steps": [)";
  auto result = read(head + R"({"action": "visit", "args": {"?p": ["b0"], "fast": false, "n": 1, "a": "food",
      "r": "table", "b": "b0", "s": "s0", "o": "o0"}}]})",
                     world, &actions);
  INFO(result->err.str());
  REQUIRE(result->stored);
  const auto& call = std::get<CallStep>(result->stored->plan.steps[0].action);
  std::vector<std::string> keys;
  for (const auto& a : call.args) keys.push_back(a.param);
  CHECK(keys == std::vector<std::string>{"o", "s", "b", "r", "a", "n", "fast", "?p"});
  // Spans follow the arguments into their new order.
  const Span& o = result->stored->argSpans[0][0];
  CHECK(result->sources.file(o.file).text().substr(o.begin, o.end - o.begin) == "\"o0\"");

  // A name of another kind than the parameter's sort, and JSON values of the wrong type.
  CHECK(firstError(head + R"({"action": "visit", "args": {"r": "o0"}}]})", world, &actions) ==
        "plan.json:1:112: error: `o0` is an object, not a region [E0504]");
  CHECK(firstError(head + R"({"action": "visit", "args": {"o": null}}]})", world, &actions) ==
        "plan.json:1:112: error: the argument `o` of `visit` must be the name of an object, not `null` [E0504]");
  CHECK(firstError(head + R"({"action": "visit", "args": {"s": 3}}]})", world, &actions) ==
        "plan.json:1:112: error: the argument `s` of `visit` must be the name of a slot or `null`, not an integer [E0504]");
  CHECK(firstError(head + R"({"action": "visit", "args": {"?p": "b0"}}]})", world, &actions) ==
        "plan.json:1:113: error: the argument `?p` of `visit` must be a route (an array of base names), not a string [E0504]");
  CHECK(firstError(head + R"({"action": "visit", "args": {"?p": []}}]})", world, &actions) ==
        "plan.json:1:113: error: a route names at least one base (one base: the empty route) [E0504]");
  CHECK(firstError(head + R"({"action": "visit", "args": {"n": true}}]})", world, &actions) ==
        "plan.json:1:112: error: the argument `n` of `visit` must be an integer, not a boolean [E0504]");
  CHECK(firstError(head + R"({"action": "visit", "args": {"fast": 1}}]})", world, &actions) ==
        "plan.json:1:115: error: the argument `fast` of `visit` must be `true` or `false`, not an integer [E0504]");
  // An action or a parameter the signatures lack resolves as without them; the checker judges it.
  auto other = read(head + R"({"action": "wash", "args": {"m": "table", "o": "o1"}}]})", world, &actions);
  REQUIRE(other->stored);
  const auto& wash = std::get<CallStep>(other->stored->plan.steps[0].action);
  CHECK(wash.args[0] == CallArg{"m", entityArg(world::EntityKind::Region, 0)});
  CHECK(wash.args[1] == CallArg{"o", entityArg(world::EntityKind::Object, 1)});
}

TEST_CASE("without the signatures, names are searched among every kind; an ambiguous one is refused") {
  auto world = checkerWorld();
  std::string head = R"({"version": 2, "status": "sat", "outline": "x", "total_length": 0, "steps": [)";
  CHECK(firstError(head + R"({"action": "wash", "args": {"m": "nowhere"}}]})", world) ==
        "plan.json:1:111: error: `nowhere` names no entity of domain `little` or scene `three` [E0504]");
  CHECK(firstError(head + R"({"action": "wash", "args": {"m": 1.5}}]})", world) ==
        "plan.json:1:111: error: the argument `m` of `wash` must be a name, a route, an integer, a boolean or "
        "`null`, not a number with a fraction or exponent [E0504]");
  CHECK(firstError(head + R"({"action": "wash", "args": {"m": 18446744073709551616}}]})", world) ==
        "plan.json:1:111: error: the argument `m` of `wash` does not fit in a 64-bit integer [E0504]");
  CHECK(firstError(head + R"({"action": "wash", "args": ["washer"]}]})", world) ==
        "plan.json:1:105: error: `args` must be an object, not an array [E0504]");
  CHECK(firstError(head + R"({"action": "wash", "args": {}, "m": 1}]})", world) ==
        "plan.json:1:109: error: unknown field `m` in step 1 (a call); expected `action`, `args` [E0504]");
  // A world built by hand may give an object a slot's name; the loaders never do.
  world::World clash = checkerWorld();
  clash.scene->addObject({"s4", std::nullopt, 1, false, {}, {}});
  CHECK(firstError(head + R"({"action": "wash", "args": {"m": "s4"}}]})", clash) ==
        "plan.json:1:111: error: `s4` is both a slot and an object; the plan cannot say which the argument `m` of "
        "`wash` is [E0504]");
}

TEST_CASE("versions: 1 has no calls, 2 needs `args` for any other action, others are unknown") {
  auto world = checkerWorld();
  std::string v1 = R"({"status": "sat", "outline": "x", "total_length": 0, "steps": [)";
  CHECK(firstError(v1 + R"({"action": "wash", "args": {"m": "table"}}]})", world) ==
        "plan.json:1:91: error: step 1 is a call of `wash` with `args`, which needs a plan of version 2 "
        "(`\"version\": 2`) [E0504]");
  std::string v2 = R"({"version": 2, "status": "sat", "outline": "x", "total_length": 0, "steps": [)";
  CHECK(firstError(v2 + R"({"action": "fly"}]})", world) ==
        "plan.json:1:89: error: step 1 has no `args`, which only `move`, `pickup`, `place` and `run` may omit; a "
        "call of `fly` lists its arguments in `args` [E0504]");
  // A user action may be called `move`: with `args` it is a call.
  auto move = read(v2 + R"({"action": "move", "args": {"to": "b1"}}]})", world);
  REQUIRE(move->stored);
  CHECK(std::holds_alternative<CallStep>(move->stored->plan.steps[0].action));
  // `"version": 1` is version 1 written out.
  auto one = read(R"({"version": 1, "status": "sat", "outline": "x", "total_length": 0, "steps": []})", world);
  REQUIRE(one->stored);
  CHECK(one->stored->version == 1);
  auto three = read(R"({"version": 3, "status": "sat", "outline": "x", "total_length": 0, "steps": [], "new": 1})",
                    world);
  CHECK(!three->stored);
  REQUIRE(three->messages.size() == 1);  // the rest of an unknown version is not judged
  CHECK(three->messages[0] ==
        "plan.json:1:13: error: unknown plan format version 3; this tampc reads version 2 and version 1 (written "
        "without a `version` field) [E0504]");
  CHECK(firstError(R"({"version": "2", "status": "sat", "outline": "x", "total_length": 0, "steps": []})", world) ==
        "plan.json:1:13: error: `version` must be an integer, not a string [E0504]");
}

}  // namespace
}  // namespace tampc::runtime
