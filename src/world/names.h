#pragma once
// Which strings can name a world entity. A name must survive `--emit tp` and be usable in
// outlines and `--bind`, so it must be an identifier of our grammar and not one of its reserved
// words (the keywords that grammar/Tamp.g4's `name` rule does not admit).
#include <string>
#include <string_view>
#include <vector>

namespace tampc::world {

bool isIdentifier(std::string_view text);  // [A-Za-z_][A-Za-z0-9_]*
const std::vector<std::string_view>& reservedWords();
bool isReservedWord(std::string_view text);
bool isUsableName(std::string_view text);

// A usable name made from a file path's stem (`Domen_SAT_2blokiranja.txt` stays
// `Domen_SAT_2blokiranja`): thesis files carry no domain or scene name of their own.
std::string nameFromPath(std::string_view path);

}  // namespace tampc::world
