#include <doctest/doctest.h>

#include <regex>
#include <set>

#include "world/names.h"
#include "world_test_util.h"

namespace tampc::world {
namespace {

// Every keyword of the grammar is either admitted by its `name` rule or listed as reserved, so
// `--emit tp` never writes a name that does not parse back.
TEST_CASE("the reserved words are exactly the grammar's keywords outside the `name` rule") {
  std::string grammar = test::readFile(std::string(TAMPC_SOURCE_ROOT) + "/grammar/Tamp.g4");
  REQUIRE(!grammar.empty());
  std::set<std::string> keywords;
  std::regex quoted("'([a-z_]+)'");
  for (auto it = std::sregex_iterator(grammar.begin(), grammar.end(), quoted); it != std::sregex_iterator(); ++it)
    keywords.insert((*it)[1]);
  auto nameRule = grammar.substr(grammar.find("\nname\n"));
  nameRule = nameRule.substr(0, nameRule.find(";"));
  std::set<std::string> admitted;
  for (auto it = std::sregex_iterator(nameRule.begin(), nameRule.end(), quoted); it != std::sregex_iterator(); ++it)
    admitted.insert((*it)[1]);
  REQUIRE(admitted.count("region"));
  for (const auto& word : keywords) {
    CAPTURE(word);
    CHECK(isReservedWord(word) == (admitted.count(word) == 0));
  }
  for (auto word : reservedWords()) CHECK(keywords.count(std::string(word)));
}

TEST_CASE("usable names and names made from paths") {
  CHECK(isUsableName("povrsina_1"));
  CHECK(isUsableName("region"));  // a keyword only inside domains, and admitted by `name`
  CHECK(!isUsableName("1abc"));
  CHECK(!isUsableName("a-b"));
  CHECK(!isUsableName("true"));
  CHECK(!isUsableName(""));
  CHECK(nameFromPath("examples/thesis/Domen_SAT_2blokiranja.txt") == "Domen_SAT_2blokiranja");
  CHECK(nameFromPath("x/2-rooms.v1.txt") == "_2_rooms_v1");
  CHECK(nameFromPath("domain.txt") == "_domain");
  CHECK(nameFromPath(".txt") == "_txt");
}

}  // namespace
}  // namespace tampc::world
