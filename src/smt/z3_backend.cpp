#include "smt/z3_backend.h"

#include <dlfcn.h>

#include <cstdlib>
#include <stdexcept>

#include <fmt/format.h>

namespace tampc::smt {

namespace {

// The module is opened by its full path: `TAMPC_Z3_MODULE` when set (like `TAMPC_HOME` for the
// stdlib, for a tampc run away from its build tree), else its place in the build tree. Not by
// file name through the executable's RUNPATH: under AddressSanitizer, dlopen is intercepted, the
// dynamic loader takes the sanitizer's runtime for the caller and searches its RUNPATH instead
// (google/sanitizers#1219). RTLD_NOW: a reference to our code that the executable does not
// export fails here, naming the symbol, rather than in the middle of a search.
const Z3Backend& loadBackend() {
  const char* configured = std::getenv("TAMPC_Z3_MODULE");
  const char* path = configured != nullptr && *configured != '\0' ? configured : TAMPC_Z3_MODULE;
  void* module = dlopen(path, RTLD_NOW | RTLD_LOCAL);
  if (module == nullptr) throw std::runtime_error(fmt::format("cannot load the Z3 module: {}", dlerror()));
  using EntryPoint = decltype(&tampc_z3_backend);
  auto entry = reinterpret_cast<EntryPoint>(dlsym(module, "tampc_z3_backend"));
  if (entry == nullptr)
    throw std::runtime_error(fmt::format("the Z3 module {} has no entry point: {}", path, dlerror()));
  // Never closed: what it made may be destroyed as late as the process's exit.
  return *entry();
}

}  // namespace

const Z3Backend& z3Backend() {
  static const Z3Backend& backend = loadBackend();
  return backend;
}

}  // namespace tampc::smt
