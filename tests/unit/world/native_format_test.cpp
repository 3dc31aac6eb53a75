// Our own `domain` / `scene` syntax, through the frontend parser.
#include <doctest/doctest.h>

#include <algorithm>

#include "world/routes.h"
#include "world_test_util.h"

namespace tampc::world {
namespace {

using test::Load;
using test::loadTexts;

const char* kKitchen =
    "// a kitchen with one forbidden area\n"
    "domain kitchen {\n"
    "  slot cup_spot at b0 (60, 210);   // before its base: order does not matter\n"
    "  base b0 in counter at (100, 150);\n"
    "  base b1 in dishwasher;\n"
    "  base b2 in dishwasher;\n"
    "  region counter at (0, 50);\n"
    "  region dishwasher;\n"
    "  area food_prep;\n"
    "  slot rack at b1;\n"
    "  slot rack2 at b2;\n"
    "  path b0 -- b1 length 1 crosses food_prep;\n"
    "  path b0 -- b2 length 2;\n"
    "  path b2 -- b1 length 2;\n"
    "  blocks rack -> rack2;\n"
    "}\n";

const char* kScene =
    "scene breakfast of kitchen {\n"
    "  robot at b0;\n"
    "  object cup at cup_spot size 6 waiting weight 3;\n"
    "  object spoon held;\n"
    "}\n";

TEST_CASE("a domain and scene in our syntax, in one file or two") {
  for (bool oneFile : {true, false}) {
    Load load;
    if (oneFile)
      loadTexts(load, "k.tp", std::string(kKitchen) + kScene);
    else
      loadTexts(load, "k.tp", kKitchen, "s.tp", kScene);
    INFO(load.text());
    REQUIRE(load.world);
    CHECK(load.diags.reported().empty());
    const Domain& d = load.world->domain;
    CHECK(d.name() == "kitchen");
    // Ids follow declaration order within each kind.
    CHECK(d.findBase("b1") == BaseId{1});
    CHECK(d.findSlot("cup_spot") == SlotId{0});
    CHECK(d.regionOf(*d.findSlot("rack")) == *d.findRegion("dishwasher"));
    CHECK(d.basesIn(*d.findRegion("dishwasher")).size() == 2);
    CHECK(d.slot(SlotId{0}).at == Point{60, 210});
    CHECK(!d.base(BaseId{1}).at);
    CHECK(d.paths()[0].crossesArea(*d.findArea("food_prep")));
    CHECK(d.blocks(*d.findSlot("rack"), *d.findSlot("rack2")));

    Routes clean = Routes::compute(d, avoidingAreas({*d.findArea("food_prep")}));
    CHECK(clean.distance(BaseId{0}, BaseId{1}) == 4);

    const Scene& s = *load.world->scene;
    CHECK(s.name() == "breakfast");
    CHECK(s.robot() == BaseId{0});
    const Object& cup = s.object(*s.findObject("cup"));
    CHECK(cup.size == 6);
    CHECK(cup.waiting);
    CHECK(cup.attribute("weight") == 3);
    const Object& spoon = s.object(*s.findObject("spoon"));
    CHECK(spoon.held());
    CHECK(spoon.size == kDefaultObjectSize);
    CHECK(!spoon.waiting);
    CHECK(s.held() == *s.findObject("spoon"));
  }
}

TEST_CASE("a domain file without a scene has no scene; a thesis scene works with a native domain") {
  Load alone;
  loadTexts(alone, "k.tp", kKitchen);
  REQUIRE(alone.world);
  CHECK(!alone.world->scene);

  Load mixed;
  loadTexts(mixed, "k.tp", kKitchen, "s.txt", "Pocetna pozicija robota\n2\nPredmeti\n1 4 true false\n");
  REQUIRE(mixed.world);
  CHECK(mixed.world->scene->robot() == BaseId{2});
  CHECK(mixed.world->scene->objects()[0].slot == *mixed.world->domain.findSlot("rack"));
}

struct Bad {
  const char* what;
  std::string domain;
  std::optional<std::string> scene;
  const char* code;
  const char* message;
};

TEST_CASE("native-format errors, with source locations") {
  const std::string d = kKitchen;
  auto swap = [](std::string text, const std::string& from, const std::string& to) {
    auto at = text.find(from);
    REQUIRE(at != std::string::npos);
    return text.replace(at, from.size(), to);
  };
  const std::vector<Bad> cases = {
      {"an unknown region", swap(d, "in counter at", "in countr at"), std::nullopt, "E0310",
       "k.tp:4:14: error: there is no region named `countr`"},
      {"a slot where a base is needed", swap(d, "path b0 -- b2", "path b0 -- rack"), std::nullopt, "E0310",
       "k.tp:13:14: error: `rack` is a slot, not a base"},
      {"an unknown area", swap(d, "crosses food_prep", "crosses food"), std::nullopt, "E0310",
       "k.tp:12:34: error: there is no area named `food`"},
      {"a duplicate name across kinds", swap(d, "slot rack at b1", "slot counter at b1"), std::nullopt, "E0311",
       "error: `counter` is already the name of a region"},
      {"a zero length", swap(d, "length 2;", "length 0;"), std::nullopt, "E0304",
       "k.tp:13:24: error: a path length must be a positive integer, not 0"},
      {"a negative length", swap(d, "length 2;", "length -3;"), std::nullopt, "E0304", "not -3"},
      {"a path to itself", swap(d, "b0 -- b2", "b2 -- b2"), std::nullopt, "E0320", "not `b2` with itself"},
      {"a self-blocking slot", swap(d, "rack -> rack2", "rack -> rack"), std::nullopt, "E0320", "cannot block itself"},
      {"a scene of another domain", d, std::string("scene s of pantry { robot at b0; }"), "E0312",
       "s.tp:1:12: error: scene `s` is written for domain `pantry`, but the domain is `kitchen`"},
      {"no robot", d, std::string("scene s of kitchen { object a at rack; }"), "E0305",
       "the scene does not say where the robot stands"},
      {"two robots", d, std::string("scene s of kitchen { robot at b0; robot at b1; }"), "E0311",
       "the robot's position is given twice"},
      {"two objects on one slot", d, std::string("scene s of kitchen { robot at b0; object a at rack; object b at rack; }"),
       "E0307", "s.tp:1:65: error: slot `rack` already holds object `a`"},
      {"two held objects", d, std::string("scene s of kitchen { robot at b0; object a held; object b held; }"), "E0308",
       "object `b` is held, but the robot already holds `a`"},
      {"an object named like a slot", d, std::string("scene s of kitchen { robot at b0; object rack at rack2; }"),
       "E0311", "`rack` is already the name of a slot"},
      {"a bad waiting value", d, std::string("scene s of kitchen { robot at b0; object a at rack waiting 2; }"),
       "E0309", "`waiting` takes no value, or 0 or 1"},
      {"an attribute twice", d, std::string("scene s of kitchen { robot at b0; object a at rack size 1 size 2; }"),
       "E0311", "attribute `size` is given twice"},
      {"`held` as an attribute", d, std::string("scene s of kitchen { robot at b0; object a at rack held 1; }"),
       "E0315", "`held` is not an attribute"},
      {"two domains in one file", d + "domain other { }\n", std::nullopt, "E0321",
       "a file given to tampc may declare one `domain`; `other` is the second"},
      {"a scene file as the domain", kScene, std::nullopt, "E0319", "declares no `domain`"},
      {"a domain file as the scene", d, d, "E0319", "declares no `scene`"},
      {"an unknown slot in the scene", d, std::string("scene s of kitchen { robot at b0; object a at nowhere; }"),
       "E0310", "there is no slot named `nowhere`"},
  };
  for (const auto& c : cases) {
    INFO(std::string(c.what));
    Load load;
    loadTexts(load, "k.tp", c.domain, c.scene ? std::optional<std::string>("s.tp") : std::nullopt, c.scene.value_or(""));
    std::string text = load.text();
    INFO(text);
    CHECK(!load.world);
    auto codes = load.codes();
    CHECK(std::find(codes.begin(), codes.end(), std::string(c.code)) != codes.end());
    CHECK(text.find(c.message) != std::string::npos);
  }
}

}  // namespace
}  // namespace tampc::world
