#pragma once
// Command-line arguments after the subcommand has been split off. main.cpp owns the table of
// which options each subcommand accepts; commands only read the parsed values.
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace tampc::cli {

struct OptionSpec {
  std::string name;        // without dashes: "domain" for --domain
  bool takesValue = true;  // --domain D vs --check
  bool repeatable = false; // --bind a=b --bind c=d
  std::string help;
  std::string shortName;   // "o" for -o, "I" for -I
  std::string valueName = "VALUE";  // how --help shows the value: FILE, N, NAME=ENTITY
};

struct Args {
  std::string command;                 // "parse", "world", ...; "plan" for `tampc OUTLINE.tp`
  std::vector<std::string> positional;
  std::map<std::string, std::vector<std::string>> options;  // flags map to {""}

  bool has(const std::string& name) const { return options.count(name) > 0; }
  std::optional<std::string> value(const std::string& name) const;  // the last one given
  std::vector<std::string> values(const std::string& name) const;
};

// A time limit such as `--timeout SEC`: a finite, positive number of seconds (`30`, `0.5`,
// `1e3`). From kNoTimeLimit on (a million seconds, about eleven days) it means no limit, and
// `seconds` stays empty, as it does when the option is absent; so the milliseconds of a limit
// always fit an `unsigned`. On anything else (`0`, `-1`, `inf`, `nan`, `10s`) returns false and
// sets `error`.
inline constexpr double kNoTimeLimit = 1e6;
bool secondsOption(const Args& args, const std::string& name, std::optional<double>& seconds, std::string& error);

// Parses argv[first..]; on a malformed command line returns nothing and sets `error`.
std::optional<Args> parseArgs(const std::vector<std::string>& argv, std::size_t first,
                              const std::vector<OptionSpec>& specs, std::string& error);

}  // namespace tampc::cli
