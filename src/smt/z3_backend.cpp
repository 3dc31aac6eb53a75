#include "smt/z3_backend.h"

#include <dlfcn.h>

#include <stdexcept>

#include <fmt/format.h>

namespace tampc::smt {

namespace {

// The module is opened by its full path in the build tree, which is where tampc runs from. Not
// by file name through the executable's RUNPATH: under AddressSanitizer, dlopen is intercepted,
// the dynamic loader takes the sanitizer's runtime for the caller and searches its RUNPATH
// instead (google/sanitizers#1219). RTLD_NOW: a reference to our code that the executable does
// not export fails here, naming the symbol, rather than in the middle of a search.
const Z3Backend& loadBackend() {
  void* module = dlopen(TAMPC_Z3_MODULE, RTLD_NOW | RTLD_LOCAL);
  if (module == nullptr) throw std::runtime_error(fmt::format("cannot load the Z3 module: {}", dlerror()));
  using EntryPoint = decltype(&tampc_z3_backend);
  auto entry = reinterpret_cast<EntryPoint>(dlsym(module, "tampc_z3_backend"));
  if (entry == nullptr)
    throw std::runtime_error(fmt::format("the Z3 module {} has no entry point: {}", TAMPC_Z3_MODULE, dlerror()));
  // Never closed: what it made may be destroyed as late as the process's exit.
  return *entry();
}

}  // namespace

const Z3Backend& z3Backend() {
  static const Z3Backend& backend = loadBackend();
  return backend;
}

}  // namespace tampc::smt
