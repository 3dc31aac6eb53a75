// Where a command's result goes: `-o FILE` or stdout. Shared by every subcommand.
//
// A file is written whole or not at all: the text goes to a temporary file in the same folder,
// which is renamed over FILE only once every byte is written and flushed. So a failed write (a
// full disk, a file-size limit) says so and leaves an earlier FILE as it was.
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>

#include "cli/commands.h"

namespace tampc::cli {

bool writeResult(const Args& args, const std::string& text) {
  auto path = args.value("output");
  if (!path) {
    std::cout << text;
    return true;
  }
  std::string temporary = *path + ".tmp" + std::to_string(::getpid());
  std::ofstream out(temporary, std::ios::binary);
  if (out) out << text;
  if (out) out.flush();
  if (out) out.close();
  int error = errno;
  if (!out || std::rename(temporary.c_str(), path->c_str()) != 0) {
    if (out) error = errno;
    std::remove(temporary.c_str());
    std::cerr << "tampc: error: cannot write `" << *path << "`: " << std::strerror(error) << " [E0601]\n";
    return false;
  }
  return true;
}

}  // namespace tampc::cli
