#pragma once
// `initial(f)`: the state symbol f as the scene starts it (docs/language.md, "The initial
// state"). It is a state symbol of its own, named by its source spelling `initial(f)`, which no
// command assigns: wp never substitutes into it, so it is a constant of the run, and every
// consumer that reads state by name (the planner's State, the grounder, the plan checker's goal
// evaluator) gives it f's initial table.
#include <optional>
#include <string>
#include <string_view>

namespace tampc::wp {

inline std::string initialSymbol(const std::string& state) { return "initial(" + state + ")"; }

// The state symbol an `initial(f)` symbol reads, or nothing for an ordinary symbol.
inline std::optional<std::string> initialOf(const std::string& symbol) {
  static constexpr std::string_view prefix = "initial(";
  if (symbol.size() <= prefix.size() + 1 || symbol.compare(0, prefix.size(), prefix) != 0 || symbol.back() != ')')
    return std::nullopt;
  return symbol.substr(prefix.size(), symbol.size() - prefix.size() - 1);
}

}  // namespace tampc::wp
