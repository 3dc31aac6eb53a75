// thesis -> `--emit tp` -> model: loading the printed world gives the same world, for every
// thesis domain alone and every domain/scene pair the thesis uses.
#include <doctest/doctest.h>

#include "world/print.h"
#include "world_test_util.h"

namespace tampc::world {
namespace {

// Structural equality of two worlds, ignoring where things were declared.
void checkSameWorld(const World& a, const World& b) {
  const Domain& x = a.domain;
  const Domain& y = b.domain;
  CHECK(x.name() == y.name());
  REQUIRE(x.regions().size() == y.regions().size());
  for (std::size_t i = 0; i < x.regions().size(); ++i) {
    CHECK(x.regions()[i].name == y.regions()[i].name);
    CHECK(x.regions()[i].at == y.regions()[i].at);
  }
  REQUIRE(x.areas().size() == y.areas().size());
  for (std::size_t i = 0; i < x.areas().size(); ++i) CHECK(x.areas()[i].name == y.areas()[i].name);
  REQUIRE(x.bases().size() == y.bases().size());
  for (std::size_t i = 0; i < x.bases().size(); ++i) {
    CHECK(x.bases()[i].name == y.bases()[i].name);
    CHECK(x.bases()[i].region == y.bases()[i].region);
    CHECK(x.bases()[i].at == y.bases()[i].at);
  }
  REQUIRE(x.slots().size() == y.slots().size());
  for (std::size_t i = 0; i < x.slots().size(); ++i) {
    CHECK(x.slots()[i].name == y.slots()[i].name);
    CHECK(x.slots()[i].base == y.slots()[i].base);
    CHECK(x.slots()[i].at == y.slots()[i].at);
  }
  REQUIRE(x.paths().size() == y.paths().size());
  for (std::size_t i = 0; i < x.paths().size(); ++i) {
    CHECK(x.paths()[i].a == y.paths()[i].a);
    CHECK(x.paths()[i].b == y.paths()[i].b);
    CHECK(x.paths()[i].length == y.paths()[i].length);
    CHECK(x.paths()[i].crosses == y.paths()[i].crosses);
  }
  REQUIRE(x.blockings().size() == y.blockings().size());
  for (std::size_t i = 0; i < x.blockings().size(); ++i) {
    CHECK(x.blockings()[i].blocker == y.blockings()[i].blocker);
    CHECK(x.blockings()[i].blocked == y.blockings()[i].blocked);
  }
  REQUIRE(a.scene.has_value() == b.scene.has_value());
  if (!a.scene) return;
  const Scene& s = *a.scene;
  const Scene& t = *b.scene;
  CHECK(s.name() == t.name());
  CHECK(s.domainName() == t.domainName());
  CHECK(s.robot() == t.robot());
  REQUIRE(s.objects().size() == t.objects().size());
  for (std::size_t i = 0; i < s.objects().size(); ++i) {
    const Object& o = s.objects()[i];
    const Object& p = t.objects()[i];
    CHECK(o.name == p.name);
    CHECK(o.slot == p.slot);
    CHECK(o.size == p.size);
    CHECK(o.waiting == p.waiting);
    REQUIRE(o.attributes.size() == p.attributes.size());
    for (std::size_t k = 0; k < o.attributes.size(); ++k) {
      CHECK(o.attributes[k].name == p.attributes[k].name);
      CHECK(o.attributes[k].value == p.attributes[k].value);
    }
  }
}

void roundTrip(const std::string& domainFile, const std::optional<std::string>& sceneFile) {
  CAPTURE(domainFile);
  CAPTURE(sceneFile.value_or(""));
  test::Load original;
  std::optional<std::string> scenePath;
  if (sceneFile) scenePath = test::thesisPath(*sceneFile);
  original.world = loadWorld(WorldFiles{test::thesisPath(domainFile), scenePath}, original.sources, original.diags);
  REQUIRE(original.world);

  std::string tp = formatTp(*original.world);
  test::Load reloaded;
  test::loadTexts(reloaded, "printed.tp", tp);
  INFO(reloaded.text());
  REQUIRE(reloaded.world);
  CHECK(reloaded.diags.errorCount() == 0);
  // The same warnings, since the world is the same.
  CHECK(reloaded.codes() == original.codes());
  checkSameWorld(*original.world, *reloaded.world);
  CHECK(formatTp(*reloaded.world) == tp);
  Routes a = Routes::compute(original.world->domain);
  Routes b = Routes::compute(reloaded.world->domain);
  CHECK(formatJson(*reloaded.world, b) == formatJson(*original.world, a));
  CHECK(formatSummary(*reloaded.world, b) == formatSummary(*original.world, a));
}

TEST_CASE("every thesis domain survives the round trip") {
  for (const char* domain :
       {"Domen_SAT_2blokiranja.txt", "Domen_SAT_5blokiranja.txt", "Domen_SAT_10blokiranja.txt",
        "Domen_SAT_20blokiranja.txt", "Domen_SAT_30blokiranja.txt", "Domen_SAT_primer_iz_rada.txt",
        "Domen_UNSAT_19mesta.txt", "Domen_UNSAT_nema_putanje_do_skladista.txt",
        "Domen_UNSAT_zbog_blokiranja_u_masini.txt", "Domen_UNSAT_zbog_nepostojece_putanje.txt",
        "Domen_UNSAT_zbog_preduge_putanje.txt"})
    roundTrip(domain, std::nullopt);
}

TEST_CASE("every thesis domain and scene pair survives the round trip") {
  for (const char* domain : {"Domen_SAT_2blokiranja.txt", "Domen_SAT_5blokiranja.txt", "Domen_SAT_10blokiranja.txt",
                             "Domen_SAT_20blokiranja.txt", "Domen_SAT_30blokiranja.txt"})
    for (const char* scene : {"Scena_SAT_5predmeta.txt", "Scena_SAT_10predmeta.txt", "Scena_SAT_20predmeta.txt"})
      roundTrip(domain, std::string(scene));
  roundTrip("Domen_SAT_primer_iz_rada.txt", std::string("Scena_SAT_primer_iz_rada.txt"));
  roundTrip("Domen_UNSAT_19mesta.txt", std::string("Scena_SAT_20predmeta.txt"));
  roundTrip("Domen_UNSAT_nema_putanje_do_skladista.txt", std::string("Scena_SAT_20predmeta.txt"));
  roundTrip("Domen_UNSAT_zbog_blokiranja_u_masini.txt", std::string("Scena_UNSAT.txt"));
  roundTrip("Domen_UNSAT_zbog_nepostojece_putanje.txt", std::string("Scena_UNSAT.txt"));
  roundTrip("Domen_UNSAT_zbog_preduge_putanje.txt", std::string("Scena_UNSAT.txt"));
}

TEST_CASE("a world with areas, crossings, attributes and a held object survives the round trip") {
  test::Load original;
  test::loadTexts(original, "k.tp",
                  "domain kitchen {\n"
                  "  area food_prep; area wet;\n"
                  "  region counter at (0, -50); region sink;\n"
                  "  base b0 in counter at (1, 2); base b1 in sink;\n"
                  "  slot cup_place at b0 (3, 4); slot s1 at b1;\n"
                  "  path b0 -- b1 length 2 crosses wet, food_prep;\n"
                  "  path b1 -- b0 length 7;\n"
                  "  blocks s1 -> cup_place;\n"
                  "}\n"
                  "scene two of kitchen {\n"
                  "  robot at b1;\n"
                  "  object cup at cup_place size 3 waiting weight -2;\n"
                  "  object plate held colour 5;\n"
                  "}\n");
  INFO(original.text());
  REQUIRE(original.world);
  std::string tp = formatTp(*original.world);
  test::Load reloaded;
  test::loadTexts(reloaded, "printed.tp", tp);
  INFO(tp);
  REQUIRE(reloaded.world);
  checkSameWorld(*original.world, *reloaded.world);
  CHECK(formatTp(*reloaded.world) == tp);
}

}  // namespace
}  // namespace tampc::world
