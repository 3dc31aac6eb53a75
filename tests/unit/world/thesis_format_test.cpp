// The thesis `.txt` loader: every shipped file loads unchanged, and the details of the format
// (BOM, CRLF, blank lines of spaces, trailing fields, `+5`, parallel paths, held objects) and each
// error it reports instead of misreading.
#include <doctest/doctest.h>

#include <algorithm>

#include "world/routes.h"
#include "world_test_util.h"

namespace tampc::world {
namespace {

using test::Load;
using test::loadTexts;

struct DomainCounts {
  const char* file;
  std::size_t slots, paths, blockings;
};

const DomainCounts kDomains[] = {
    {"Domen_SAT_2blokiranja.txt", 62, 6, 2},
    {"Domen_SAT_5blokiranja.txt", 62, 6, 5},
    {"Domen_SAT_10blokiranja.txt", 62, 6, 10},
    {"Domen_SAT_20blokiranja.txt", 62, 6, 20},
    {"Domen_SAT_30blokiranja.txt", 62, 6, 30},
    {"Domen_SAT_primer_iz_rada.txt", 17, 6, 2},
    {"Domen_UNSAT_19mesta.txt", 61, 6, 30},
    {"Domen_UNSAT_nema_putanje_do_skladista.txt", 62, 4, 30},
    {"Domen_UNSAT_zbog_blokiranja_u_masini.txt", 17, 6, 3},
    {"Domen_UNSAT_zbog_nepostojece_putanje.txt", 17, 4, 2},
    {"Domen_UNSAT_zbog_preduge_putanje.txt", 17, 6, 2},
};

TEST_CASE("every thesis domain file loads unchanged, without diagnostics") {
  for (const auto& expected : kDomains) {
    CAPTURE(expected.file);
    Load load;
    load.world = loadWorld(WorldFiles{test::thesisPath(expected.file), std::nullopt}, load.sources, load.diags);
    REQUIRE(load.world);
    CHECK(load.diags.reported().empty());
    const Domain& d = load.world->domain;
    CHECK(d.regions().size() == 4);
    CHECK(d.bases().size() == 5);
    CHECK(d.slots().size() == expected.slots);
    CHECK(d.paths().size() == expected.paths);
    CHECK(d.blockings().size() == expected.blockings);
    CHECK(d.findRegion("masina_za_obradu"));
    CHECK(d.findRegion("skladiste"));
    CHECK(d.name() == std::string(expected.file).substr(0, std::string(expected.file).size() - 4));
  }
}

TEST_CASE("the worked example: names, regions, positions, blocking and objects") {
  Load load;
  load.world = loadWorld(WorldFiles{test::thesisPath("Domen_SAT_primer_iz_rada.txt"),
                                    test::thesisPath("Scena_SAT_primer_iz_rada.txt")},
                         load.sources, load.diags);
  REQUIRE(load.world);
  const Domain& d = load.world->domain;
  RegionId machine = *d.findRegion("masina_za_obradu");
  RegionId storage = *d.findRegion("skladiste");
  CHECK(d.basesIn(machine) == std::vector<BaseId>{BaseId{4}});
  CHECK(d.basesIn(storage) == std::vector<BaseId>{BaseId{1}});
  CHECK(d.slotsIn(machine).size() == 5);
  CHECK(d.slotsIn(machine).front() == *d.findSlot("s12"));
  CHECK(d.slotsIn(storage).front() == *d.findSlot("s7"));
  CHECK(d.base(BaseId{2}).at == Point{550, 370});
  CHECK(d.blocks(*d.findSlot("s12"), *d.findSlot("s15")));
  CHECK(!d.blocks(*d.findSlot("s15"), *d.findSlot("s12")));
  CHECK(d.blockersOf(*d.findSlot("s16")) == std::vector<SlotId>{*d.findSlot("s13")});

  const Scene& scene = *load.world->scene;
  CHECK(scene.name() == "Scena_SAT_primer_iz_rada");
  CHECK(scene.domainName() == "Domen_SAT_primer_iz_rada");
  CHECK(scene.robot() == BaseId{0});
  REQUIRE(scene.objects().size() == 5);
  CHECK(scene.objects()[0].name == "o0");
  CHECK(scene.objects()[0].slot == *d.findSlot("s6"));
  CHECK(scene.objects()[0].size == 6);
  CHECK(scene.objects()[0].waiting);
  CHECK(scene.objectAt(*d.findSlot("s2")) == ObjectId{3});
  CHECK(!scene.held());

  // The thesis's Fig. 6.4 distances.
  Routes routes = Routes::compute(d);
  CHECK(routes.distance(BaseId{0}, BaseId{2}) == 7);
  CHECK(routes.route(BaseId{0}, BaseId{2})->bases ==
        std::vector<BaseId>{BaseId{0}, BaseId{1}, BaseId{3}, BaseId{4}, BaseId{2}});
}

const char* kSmallDomain =
    "Povrsine\n"
    "kitchen 0 0\n"
    "masina_za_obradu 1 1\n"
    "B tacke\n"
    "0 0 0\n"
    "1 5 5\n"
    "S tacke\n"
    "0 1 1\n"
    "1 2 2\n"
    "1 3 3\n"
    "Putanje\n"
    "0 1 4\n"
    "Medjusobna blokiranja S tacaka\n"
    "1 2\n";

TEST_CASE("format details: BOM, CRLF, lines of spaces, `+` signs, tabs") {
  std::string text = kSmallDomain;
  std::string crlf;
  for (char c : text) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  for (const std::string& variant : {"\xEF\xBB\xBF" + text, crlf, std::string("   \n\t\n") + text}) {
    Load load;
    loadTexts(load, "d.txt", variant);
    REQUIRE(load.world);
    CHECK(load.diags.reported().empty());
    CHECK(load.world->domain.slots().size() == 3);
    CHECK(load.world->domain.paths().size() == 1);
  }
  // A line of spaces between records is blank: it must not repeat the previous record.
  Load spaces;
  std::string withSpaces = text;
  withSpaces.insert(withSpaces.find("1 2 2\n"), "   \n");
  loadTexts(spaces, "d.txt", withSpaces);
  REQUIRE(spaces.world);
  CHECK(spaces.world->domain.slots().size() == 3);

  Load plus;
  std::string withPlus = text;
  withPlus.replace(withPlus.find("0 1 4"), 5, "0\t+1  +4");
  loadTexts(plus, "d.txt", withPlus);
  REQUIRE(plus.world);
  CHECK(plus.world->domain.paths()[0].length == 4);
}

TEST_CASE("trailing fields are ignored with a warning") {
  std::string text = kSmallDomain;
  text.replace(text.find("0 1 4"), 5, "0 1 4 extra 7");
  Load load;
  loadTexts(load, "d.txt", text);
  REQUIRE(load.world);
  CHECK(load.codes() == std::vector<std::string>{"W0303"});
  CHECK(load.text().find("d.txt:12:7: warning: fields after `<base-index> <base-index> <length>` are ignored") !=
        std::string::npos);
}

TEST_CASE("parallel paths are all kept; routes use the shorter") {
  std::string text = kSmallDomain;
  text.replace(text.find("0 1 4\n"), 6, "0 1 4\n1 0 2\n0 1 3\n");
  Load load;
  loadTexts(load, "d.txt", text);
  REQUIRE(load.world);
  CHECK(load.world->domain.paths().size() == 3);
  Routes routes = Routes::compute(load.world->domain);
  CHECK(routes.distance(BaseId{0}, BaseId{1}) == 2);
  CHECK(routes.route(BaseId{0}, BaseId{1})->paths == std::vector<PathId>{PathId{1}});
}

TEST_CASE("several bases on one region are all kept") {
  std::string text = kSmallDomain;
  text.replace(text.find("1 5 5\n"), 6, "1 5 5\n1 6 6\n");
  Load load;
  loadTexts(load, "d.txt", text);
  REQUIRE(load.world);
  CHECK(load.world->domain.basesIn(*load.world->domain.findRegion("masina_za_obradu")).size() == 2);
}

TEST_CASE("a held object has no slot; its slot field is only range-checked") {
  Load load;
  loadTexts(load, "d.txt", kSmallDomain, "s.txt",
            "Pocetna pozicija robota\n1\nPredmeti\n0 3 true true\n0 2 false false\n");
  REQUIRE(load.world);
  const Scene& scene = *load.world->scene;
  CHECK(scene.objects()[0].held());
  CHECK(scene.held() == ObjectId{0});
  CHECK(scene.objectAt(SlotId{0}) == ObjectId{1});
  CHECK(!scene.objects()[1].waiting);
  CHECK(scene.robot() == BaseId{1});
}

struct Bad {
  const char* what;
  std::string domain;
  std::optional<std::string> scene;
  const char* code;
};

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

TEST_CASE("each malformed construct gives its own error code") {
  const std::string d = kSmallDomain;
  const std::string s = "Pocetna pozicija robota\n0\nPredmeti\n0 3 true false\n";
  const std::vector<Bad> cases = {
      {"trailing spaces in a header", replaced(d, "B tacke\n", "B tacke \n"), std::nullopt, "E0301"},
      {"a header in the wrong case", replaced(d, "S tacke\n", "S Tacke\n"), std::nullopt, "E0301"},
      {"a header with a diacritic", replaced(d, "S tacke\n", "S ta\xC4\x8D" "ke\n"), std::nullopt, "E0301"},
      {"a non-numeric field", replaced(d, "1 5 5", "1 5 x"), std::nullopt, "E0302"},
      {"a decimal", replaced(d, "1 5 5", "1 5.5 5"), std::nullopt, "E0302"},
      {"a number beyond 64 bits", replaced(d, "1 5 5", "1 99999999999999999999 5"), std::nullopt, "E0302"},
      {"an index out of range", replaced(d, "1 5 5", "2 5 5"), std::nullopt, "E0303"},
      {"a negative index", replaced(d, "0 1 4", "-1 1 4"), std::nullopt, "E0303"},
      {"a zero length", replaced(d, "0 1 4", "0 1 0"), std::nullopt, "E0304"},
      {"a negative length", replaced(d, "0 1 4", "0 1 -4"), std::nullopt, "E0304"},
      {"a missing section", replaced(d, "Medjusobna blokiranja S tacaka\n1 2\n", ""), std::nullopt, "E0305"},
      {"blocking before the slots",
       "Povrsine\nk 0 0\nB tacke\n0 0 0\nMedjusobna blokiranja S tacaka\nS tacke\n0 1 1\nPutanje\n",
       std::nullopt, "E0306"},
      {"two objects on one slot", d, s + "0 4 true false\n", "E0307"},
      {"two held objects", d, s + "1 4 true true\n2 4 true true\n", "E0308"},
      {"capitalised True", d, replaced(s, "true", "True"), "E0309"},
      {"a number as truth value", d, replaced(s, "true", "1"), "E0309"},
      {"a short record", replaced(d, "1 5 5", "1 5"), std::nullopt, "E0314"},
      {"a short object", d, replaced(s, "0 3 true false", "0 3 true"), "E0314"},
      {"a region name that is no identifier", replaced(d, "kitchen", "kuh-inja"), std::nullopt, "E0315"},
      {"a reserved region name", replaced(d, "kitchen", "true"), std::nullopt, "E0315"},
      {"a region named like a generated base", replaced(d, "kitchen", "b1"), std::nullopt, "E0315"},
      {"two regions with one name", replaced(d, "kitchen", "masina_za_obradu"), std::nullopt, "E0311"},
      {"a section given twice", d + "Putanje\n", std::nullopt, "E0316"},
      {"a record before any header", "0 0 0\n" + d, std::nullopt, "E0318"},
      {"a scene file as the domain", s, std::nullopt, "E0319"},
      {"a domain file as the scene", d, d, "E0319"},
      {"a scene header in a domain file", d + "Predmeti\n", std::nullopt, "E0319"},
      {"a path from a base to itself", replaced(d, "0 1 4", "1 1 4"), std::nullopt, "E0320"},
      {"a slot that blocks itself", replaced(d, "\n1 2\n", "\n2 2\n"), std::nullopt, "E0320"},
      {"an empty robot section", d, "Pocetna pozicija robota\nPredmeti\n", "E0305"},
      {"two robot positions", d, replaced(s, "\n0\n", "\n0\n1\n"), "E0311"},
      {"a robot on no base", d, replaced(s, "\n0\n", "\n5\n"), "E0303"},
      {"neither format", "hello world\n", std::nullopt, "E0313"},
      {"the lengths overflow together",
       replaced(d, "0 1 4", "0 1 9000000000000000000\n1 0 9000000000000000000"), std::nullopt, "E0317"},
  };
  for (const auto& c : cases) {
    INFO(std::string(c.what));
    Load load;
    loadTexts(load, "d.txt", c.domain, c.scene ? std::optional<std::string>("s.txt") : std::nullopt,
              c.scene.value_or(""));
    CHECK(!load.world);
    auto codes = load.codes();
    CHECK(std::find(codes.begin(), codes.end(), std::string(c.code)) != codes.end());
    INFO(load.text());
    CHECK(load.diags.errorCount() == 1);
  }
}

TEST_CASE("a duplicated blocking pair is kept once, with a warning") {
  Load load;
  loadTexts(load, "d.txt", std::string(kSmallDomain) + "1 2\n");
  REQUIRE(load.world);
  CHECK(load.world->domain.blockings().size() == 1);
  CHECK(load.codes() == std::vector<std::string>{"W0304"});
}

TEST_CASE("warnings: an unreachable base and a region without slots") {
  std::string text = replaced(kSmallDomain, "masina_za_obradu 1 1\n", "masina_za_obradu 1 1\nempty 2 2\n");
  text = replaced(text, "1 5 5\n", "1 5 5\n1 7 7\n");
  Load load;
  loadTexts(load, "d.txt", text, "s.txt", "Pocetna pozicija robota\n0\nPredmeti\n");
  REQUIRE(load.world);
  CHECK(load.codes() == std::vector<std::string>{"W0302", "W0301"});
  std::string out = load.text();
  CHECK(out.find("d.txt:4:1: warning: region `empty` has no slot") != std::string::npos);
  CHECK(out.find("d.txt:8:1: warning: base `b2` cannot be reached from the robot's base `b0`") != std::string::npos);
}

TEST_CASE("diagnostics point at the field, after a BOM too") {
  Load load;
  loadTexts(load, "d.txt", "\xEF\xBB\xBF" + replaced(kSmallDomain, "1 5 5", "1 5 x"));
  CHECK(!load.world);
  CHECK(load.text().find("d.txt:6:5: error: `x` is not an integer") != std::string::npos);
}

}  // namespace
}  // namespace tampc::world
