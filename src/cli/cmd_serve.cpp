// `tampc serve`: loads the module tampc_serve (serve_module.cpp) and runs it. The server needs
// cpp-httplib, and Debian's cpp-httplib is a shared library built with OpenSSL, zlib and Brotli:
// linked into tampc, those six libraries were mapped and relocated, and OpenSSL initialised, at
// every process start (2.4 M of the 14.8 M instructions of `tampc --version`, and about 1,600 of
// its 6,700 symbol relocations; bench/README.md, session 6), for a command that plans never use.
//
// Like the Z3 module (src/smt/z3_backend.cpp, which says why), the module is opened by its full
// path: `TAMPC_SERVE_MODULE` when set, else its place in the build tree.
#include <dlfcn.h>

#include <cstdlib>
#include <iostream>

#include "cli/commands.h"

extern "C" int tampc_serve_main(const tampc::cli::Args& args);

namespace tampc::cli {

int runServe(const Args& args) {
  const char* configured = std::getenv("TAMPC_SERVE_MODULE");
  const char* path = configured != nullptr && *configured != '\0' ? configured : TAMPC_SERVE_MODULE;
  void* module = dlopen(path, RTLD_NOW | RTLD_LOCAL);
  if (module == nullptr) {
    // Like a missing Z3 module: the build or installation is incomplete, not the input.
    std::cerr << "tampc: internal error: cannot load the server module: " << dlerror() << "\n";
    return kExitInternal;
  }
  auto entry = reinterpret_cast<decltype(&tampc_serve_main)>(dlsym(module, "tampc_serve_main"));
  if (entry == nullptr) {
    std::cerr << "tampc: internal error: the server module " << path << " has no entry point\n";
    return kExitInternal;
  }
  return entry(args);  // never closed: the server's threads are joined before it returns
}

}  // namespace tampc::cli
