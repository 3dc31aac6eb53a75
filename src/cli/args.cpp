#include "cli/args.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>

namespace tampc::cli {

std::optional<std::string> Args::value(const std::string& name) const {
  auto it = options.find(name);
  if (it == options.end() || it->second.empty()) return std::nullopt;
  return it->second.back();
}

std::vector<std::string> Args::values(const std::string& name) const {
  auto it = options.find(name);
  return it == options.end() ? std::vector<std::string>{} : it->second;
}

std::optional<Args> parseArgs(const std::vector<std::string>& argv, std::size_t first,
                              const std::vector<OptionSpec>& specs, std::string& error) {
  Args args;
  auto findSpec = [&](const std::string& name, bool isShort) -> const OptionSpec* {
    for (const auto& spec : specs)
      if ((isShort ? spec.shortName : spec.name) == name && !name.empty()) return &spec;
    return nullptr;
  };
  bool onlyPositional = false;
  for (std::size_t i = first; i < argv.size(); ++i) {
    const std::string& word = argv[i];
    if (onlyPositional || word.size() < 2 || word[0] != '-') {
      args.positional.push_back(word);
      continue;
    }
    if (word == "--") {
      onlyPositional = true;
      continue;
    }
    bool isShort = word[1] != '-';
    std::string name = word.substr(isShort ? 1 : 2);
    std::optional<std::string> inlineValue;
    if (auto eq = name.find('='); !isShort && eq != std::string::npos) {
      inlineValue = name.substr(eq + 1);
      name = name.substr(0, eq);
    } else if (isShort && name.size() > 1) {  // -Ipath
      inlineValue = name.substr(1);
      name = name.substr(0, 1);
    }
    const OptionSpec* spec = findSpec(name, isShort);
    if (spec == nullptr) {
      error = "unknown option `" + word + "`";
      return std::nullopt;
    }
    std::string value;
    if (spec->takesValue) {
      if (inlineValue) {
        value = *inlineValue;
      } else if (i + 1 < argv.size()) {
        value = argv[++i];
      } else {
        error = "option `--" + spec->name + "` needs a value";
        return std::nullopt;
      }
    } else if (inlineValue) {
      error = "option `--" + spec->name + "` takes no value";
      return std::nullopt;
    }
    auto& slot = args.options[spec->name];
    if (!slot.empty() && !spec->repeatable && spec->takesValue) {
      error = "option `--" + spec->name + "` given twice";
      return std::nullopt;
    }
    slot.push_back(value);
  }
  return args;
}

bool secondsOption(const Args& args, const std::string& name, std::optional<double>& seconds, std::string& error) {
  seconds.reset();
  auto text = args.value(name);
  if (!text) return true;
  double value = 0;
  auto [end, failure] = std::from_chars(text->data(), text->data() + text->size(), value);
  if (failure != std::errc() || end != text->data() + text->size() || !std::isfinite(value) || value <= 0) {
    error = fmt::format("`--{} {}` is not a time limit: give a positive number of seconds (`30`, `0.5`); "
                        "{:.0f} or more means no limit",
                        name, *text, kNoTimeLimit);
    return false;
  }
  if (value < kNoTimeLimit) seconds = value;
  return true;
}

}  // namespace tampc::cli
