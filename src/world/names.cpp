#include "world/names.h"

#include <algorithm>

namespace tampc::world {

namespace {
bool isIdentStart(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
bool isIdentChar(char c) { return isIdentStart(c) || (c >= '0' && c <= '9'); }
}  // namespace

bool isIdentifier(std::string_view text) {
  return !text.empty() && isIdentStart(text[0]) && std::all_of(text.begin(), text.end(), isIdentChar);
}

const std::vector<std::string_view>& reservedWords() {
  // tests/unit/world/names_test.cpp checks this list against grammar/Tamp.g4.
  static const std::vector<std::string_view> words = {
      "abort",  "action",   "after",   "axiom",     "before",  "decreases", "do",      "domain",
      "ensures", "exists",  "false",   "fi",        "forall",  "foreach",   "function", "if",
      "import", "initial", "invariant", "none",   "od",        "out",     "outline",   "predicate", "program",
      "require", "requires", "scene",  "skip",      "state",   "true",      "where",   "while",
      "div",    "mod",      "var",     "assert",    "procedure", "returns"};
  return words;
}

bool isReservedWord(std::string_view text) {
  const auto& words = reservedWords();
  return std::find(words.begin(), words.end(), text) != words.end();
}

bool isUsableName(std::string_view text) { return isIdentifier(text) && !isReservedWord(text); }

std::string nameFromPath(std::string_view path) {
  std::size_t slash = path.find_last_of('/');
  std::string_view stem = slash == std::string_view::npos ? path : path.substr(slash + 1);
  if (std::size_t dot = stem.find_last_of('.'); dot != std::string_view::npos && dot > 0)
    stem = stem.substr(0, dot);
  std::string name;
  for (char c : stem) name.push_back(isIdentChar(c) ? c : '_');
  if (name.empty() || !isIdentStart(name[0]) || isReservedWord(name)) name = "_" + name;
  return name;
}

}  // namespace tampc::world
