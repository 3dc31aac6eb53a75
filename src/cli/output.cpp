// Where a command's result goes: `-o FILE` or stdout. Shared by every subcommand.
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iostream>

#include "cli/commands.h"

namespace tampc::cli {

bool writeResult(const Args& args, const std::string& text) {
  auto path = args.value("output");
  if (!path) {
    std::cout << text;
    return true;
  }
  std::ofstream out(*path, std::ios::binary);
  if (out) out << text;
  if (!out) {
    std::cerr << "tampc: error: cannot write `" << *path << "`: " << std::strerror(errno) << " [E0601]\n";
    return false;
  }
  return true;
}

}  // namespace tampc::cli
