// Name resolution and sort checking (checker.cpp), on text in memory and on the shipped sources.
#include <doctest/doctest.h>

#include <sstream>

#include "frontend/builtins.h"
#include "frontend/frontend.h"

using namespace tampc::frontend;

namespace {

const std::string kRoot = TAMPC_SOURCE_ROOT;

// Parses `text` (after the real stdlib when `withStdlib`) and checks the unit.
struct Checked {
  SourceManager sources;
  std::ostringstream errors;
  Diagnostics diags{sources, errors};
  ast::Unit unit;

  explicit Checked(const std::string& text, bool withStdlib = true) {
    if (withStdlib) {
      auto stdlib = readSource(kRoot + "/stdlib/tamp.tp", sources, diags);
      REQUIRE(stdlib);
      unit.modules.push_back(parseModule(*stdlib, sources, diags));
    }
    FileId file = sources.add("test.tp", text);
    unit.modules.push_back(parseModule(file, sources, diags));
    REQUIRE_MESSAGE(!diags.hasErrors(), errors.str());
    checkUnit(unit, diags);
    diags.flush();
  }
  std::vector<std::string> codes() const {
    std::vector<std::string> result;
    for (const auto& d : diags.reported()) result.emplace_back(diagInfo(d.kind).code);
    return result;
  }
  const ast::Decl& decl(const std::string& name) const {
    for (const auto& module : unit.modules)
      for (const auto& d : module.decls)
        if (d->name == name) return *d;
    FAIL("no declaration " << name);
    throw;  // unreachable: FAIL throws
  }
};

// The one diagnostic a snippet must produce (one mistake, one message).
void expectOnly(const std::string& text, const std::string& code, bool withStdlib = true) {
  Checked c(text, withStdlib);
  CHECK_MESSAGE(c.codes() == std::vector<std::string>{code}, c.errors.str());
}

const ast::Stmt& stmt(const ast::Block& block, std::size_t i) { return *block.at(i); }

}  // namespace

TEST_CASE("the shipped sources load and check clean") {
  for (const char* path : {"stdlib/tamp.tp", "outlines/thesis.tp", "outlines/pack_process_store.tp",
                           "outlines/kitchen.tp", "outlines/teaching/double.tp", "outlines/teaching/gcd.tp"}) {
    SourceManager sources;
    std::ostringstream errors;
    Diagnostics diags(sources, errors);
    auto unit = loadUnit(kRoot + "/" + path, sources, diags, LoadOptions{{}, kRoot});
    diags.flush();
    REQUIRE(unit);
    CHECK_MESSAGE(errors.str().empty(), path, "\n", errors.str());
  }
}

TEST_CASE("names resolve to what they mean and expressions get sorts") {
  Checked c("outline o(m: Region) { foreach x in Object where waiting0(x) { findPlace(?s, m); pickup(x, ?p); } }");
  REQUIRE(c.codes().empty());

  // stdlib: pickup's effects and requires.
  const auto& pickup = std::get<ast::ActionDecl>(c.decl("pickup").node);
  const auto& assign = std::get<ast::Assign>(stmt(pickup.effects, 3).node);  // loc(o) := none
  CHECK(assign.targets[0].decl == &c.decl("loc"));
  CHECK(assign.values[0]->sort == ast::Sort{ast::BaseSort::None, false});
  const auto& routeEq = std::get<ast::Binary>(pickup.preconditions[1].condition->node);  // ?p == route(...)
  CHECK(routeEq.lhs->sort == ast::Sort{ast::BaseSort::Path, false});
  const auto& route = std::get<ast::Apply>(routeEq.rhs->node);
  CHECK(route.ref == ast::RefKind::Builtin);
  CHECK(route.builtin == static_cast<int>(Builtin::Route));
  const auto& robot = std::get<ast::NameRef>(route.args[0]->node);
  CHECK(robot.ref == ast::RefKind::State);
  CHECK(robot.decl == &c.decl("robot"));
  const auto& base = std::get<ast::Apply>(route.args[1]->node);
  CHECK(base.args[0]->sort == ast::Sort{ast::BaseSort::Slot, true});  // loc(o): Slot? fits base's Slot

  // stdlib: predicates refer to their parameters as locals.
  const auto& free = std::get<ast::PredicateDecl>(c.decl("free").node);
  const auto& forall = std::get<ast::Quantified>(free.body->node);
  const auto& ne = std::get<ast::Binary>(forall.body->node);
  CHECK(std::get<ast::NameRef>(ne.rhs->node).ref == ast::RefKind::Local);

  // The outline: calls know their action, holes their sort.
  const auto& outline = std::get<ast::OutlineDecl>(c.decl("o").node);
  const auto& loop = std::get<ast::Foreach>(stmt(outline.body, 0).node);
  const auto& find = std::get<ast::Call>(stmt(loop.body, 0).node);
  CHECK(find.decl == &c.decl("findPlace"));
  CHECK(find.args[0]->sort == ast::Sort{ast::BaseSort::Slot, false});
  CHECK(find.args[1]->sort == ast::Sort{ast::BaseSort::Region, false});
  const auto& take = std::get<ast::Call>(stmt(loop.body, 1).node);
  CHECK(take.args[1]->sort == ast::Sort{ast::BaseSort::Path, false});
}

TEST_CASE("handlers bind the action's parameters") {
  Checked c(R"(outline o(m: Region) {
    before pickup(obj, ?path) { while exists ?x: Object. blocks(loc(?x), loc(obj)) && length(?path) > 0 {
      pickup(?x, ?q); place(?x, ?t, ?q2) where !in(?t, m); } }
    foreach x in Object { pickup(x, ?p); }
  })");
  REQUIRE_MESSAGE(c.codes().empty(), c.errors.str());
  const auto& outline = std::get<ast::OutlineDecl>(c.decl("o").node);
  REQUIRE(outline.handlers.size() == 1);
  CHECK(outline.handlers[0].decl == &c.decl("pickup"));
  const auto& loop = std::get<ast::WhileExists>(stmt(outline.handlers[0].body, 0).node);
  const auto& place = std::get<ast::Call>(stmt(loop.body, 1).node);
  CHECK(place.args[1]->sort == ast::Sort{ast::BaseSort::Slot, false});  // ?t from place's `s: Slot`
}

TEST_CASE("program variables are the assigned names, of sort Int") {
  Checked c(R"(
    state a: Int -> Int;
    program p(N: Int) requires N > 0 ensures x == N && a(0) == 1 {
      x := 0; a(0) := 1;
      do x < N invariant x <= N decreases N - x -> x := x + 1 od
    })");
  REQUIRE_MESSAGE(c.codes().empty(), c.errors.str());
  const auto& program = std::get<ast::ProgramDecl>(c.decl("p").node);
  const auto& first = std::get<ast::Assign>(stmt(program.body, 0).node);
  CHECK(first.targets[0].decl == nullptr);  // a program variable
  const auto& second = std::get<ast::Assign>(stmt(program.body, 1).node);
  CHECK(second.targets[0].decl == &c.decl("a"));  // state, updated like an array
  const auto& ensures = std::get<ast::Binary>(program.postconditions[0]->node);
  const auto& x = std::get<ast::NameRef>(std::get<ast::Binary>(ensures.lhs->node).lhs->node);
  CHECK(x.ref == ast::RefKind::Local);
}

TEST_CASE("optional sorts: S fits S?, none fits S?, S? fits S only as an argument") {
  Checked ok(R"(outline o(m: Region) { require final holding == none && forall cup: Object.
      loc(cup) != none && in(loc(cup), m) && holding != cup && loc(cup) == loc(cup) && none != loc(cup); })");
  CHECK_MESSAGE(ok.codes().empty(), ok.errors.str());

  expectOnly("predicate p(o: Object) = loc(o) == 3;", "E0204");
  expectOnly("predicate p(o: Object) = robot == none;", "E0204");
  expectOnly("action a(o: Object) { robot := loc(o); }", "E0204");
  Checked assignments("action a(o: Object) { robot := base(loc(o)); holding := o; loc(o) := none; }");
  CHECK(assignments.codes().empty());
}

TEST_CASE("holes: where they may stand and how they get their sorts") {
  // The same hole name in two loops names two unknowns, each of its own sort.
  Checked twoLoops(R"(outline o(m: Region) {
      foreach x in Object { findPlace(?h, m); }
      foreach x in Object { pickup(x, ?h); } })");
  CHECK(twoLoops.codes().empty());

  // One iteration: one unknown, one sort.
  Checked conflict("outline o(m: Region) { foreach x in Object { findPlace(?h, m); pickup(x, ?h); } }");
  REQUIRE(conflict.codes() == std::vector<std::string>{"E0214"});
  CHECK(conflict.diags.reported()[0].notes.size() == 1);  // where ?h became a Slot

  expectOnly("predicate p() = ?x == ?x;", "E0205");
  expectOnly("action a(o: Object) requires ?q == route(robot, robot) { }", "E0205");
  expectOnly("outline o(m: Region) { require final exists s: Slot. s == ?s; }", "E0205");
  expectOnly("outline o(m: Region) { foreach x in Object where loc(x) == ?s { findPlace(?s, m); } }", "E0205");
  expectOnly("outline o(m: Region) { foreach x in Object { findPlace(?s, m) where ?a == ?b; } }", "E0220");
  expectOnly("outline o(m: Region) { require path length(?p) < length(?q); }", "E0218");
  expectOnly("outline o(m: Region) { require path loc(?p) == none; }", "E0214");
  expectOnly("outline o(m: Region) { foreach x in Object { findPlace(?s, m); place(x, ?s, route(robot, robot)); } }",
             "E0206");
}

TEST_CASE("each kind of block allows its own statements") {
  expectOnly("action a() { skip; }", "E0211");
  expectOnly("outline o() { do true -> skip od }", "E0211");
  // An outline's `if` (the solver's choice): no loop in a branch, no call that has a handler.
  expectOnly("outline o(m: Region) { if true -> foreach x in Object { run(m); } fi }", "E0230");
  expectOnly("outline o(m: Region) { if true -> while exists ?x: Object. true { run(m); } fi }", "E0230");
  expectOnly("outline o(m: Region) { before run(_) { } if true -> run(m) [] true -> skip fi }", "E0231");
  expectOnly("outline o(m: Region) { run(m); traveled := 0; }", "E0211");
  expectOnly("program p() { run(m); }", "E0211");
  expectOnly("action a(m: Region) { foreach x in Object { run(m); } }", "E0211");
}

TEST_CASE("initial(f) reads state only, and only where a scene exists") {
  expectOnly("predicate p(s: Slot) = initial(base)(s) == base(s);", "E0232");
  expectOnly("predicate p() = initial(free)(robot);", "E0232");
  expectOnly("predicate p() = initial(loc) == none;", "E0203");
  expectOnly("axiom initial(traveled) == 0;", "E0233");
  expectOnly("program p() { x := initial(traveled) }", "E0233");
}

TEST_CASE("declarations: duplicates, order, sorts") {
  expectOnly("state traveled: Int;", "E0202");
  expectOnly("predicate in(s: Slot) = true;", "E0202");
  expectOnly("predicate p(a: Int, a: Int) = true;", "E0202");
  expectOnly("predicate p() = q(); predicate q() = true;", "E0221");
  expectOnly("predicate p(x: Int) = p(x);", "E0221");
  expectOnly("state s: Thing;", "E0210");
  expectOnly("state s: Int?;", "E0219");
  expectOnly("state s: Object? -> Int;", "E0219");
  expectOnly("predicate p() = forall x: Slot?. true;", "E0219");
  expectOnly("outline o() { foreach i in Int { } }", "E0215");
  expectOnly("outline o(out ?x: Slot) { }", "E0217");
  expectOnly("action a(out x: Slot) { }", "E0216");
  expectOnly("action a(?x: Slot) { }", "E0205");
  expectOnly("outline o() { while exists x: Object. true { } }", "E0216");
}

TEST_CASE("calls, applications and assignments") {
  expectOnly("predicate p() = unknown(1);", "E0201");
  expectOnly("predicate p(o: Object) = size(o, o) > 0;", "E0203");
  expectOnly("predicate p() = loc == none;", "E0203");
  expectOnly("predicate p(o: Object) = o(1);", "E0212");
  expectOnly("predicate p(m: Region) = run(m);", "E0212");
  expectOnly("outline o() { free(robot); }", "E0212");
  expectOnly("outline o() { after carry(x) { } }", "E0213");
  expectOnly("outline o() { before free(s) { } }", "E0213");
  expectOnly("outline o() { before pickup(o) { } }", "E0203");
  expectOnly("outline o() { before pickup(o, p) { } }", "E0206");
  expectOnly("outline o() { before pickup(?o, ?p) { } }", "E0205");
  expectOnly("outline o(m: Region) { run(m, m); }", "E0203");
  expectOnly("action a(o: Object) { o := o; }", "E0207");
  expectOnly("action a(o: Object) { size(o) := 3; }", "E0207");
  expectOnly("action a() { free := true; }", "E0207");
  expectOnly("program p(X: Int) { X := 1; }", "E0207");
  expectOnly("program p() { x, x := 1, 2; }", "E0222");
  expectOnly("program p() { x := true; }", "E0204");
  expectOnly("program p() requires y > 0 { x := 1; }", "E0201");
}

TEST_CASE("one mistake gives one message") {
  // An unknown name poisons the expressions around it instead of producing mismatches.
  expectOnly("predicate p(o: Object) = size(nothing) + 1 > 0 && loc(nothing) == none;", "E0201");
  // So does an unknown sort, for every use of the parameter.
  Checked c("predicate p(x: Thing) = size(x) > 0 && in(x, x);");
  CHECK(c.codes() == std::vector<std::string>{"E0210"});
  // An unknown action's arguments are still resolved, but quietly.
  expectOnly("outline o() { carry(?x, 3); }", "E0201");
}

TEST_CASE("a handler with a wrong action or patterns still binds its names quietly") {
  expectOnly("outline o() { before carry(x, ?h) { pickup(x, ?h); } }", "E0213");
  expectOnly("outline o() { before pickup(x) { place(x, loc(x), ?p); } }", "E0203");
  expectOnly("outline o() { before pickup(x, p) { findPlace(?s, region(base(loc(x)))) where length(p) > 0; } }", "E0206");
}

TEST_CASE("a name used early is reported once, however often it is used") {
  expectOnly("predicate p() = q() && q() || !q(); predicate q() = true;", "E0221");
}
