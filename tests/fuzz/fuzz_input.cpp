// See fuzz_input.h.
#include "fuzz_input.h"

#include <iostream>

namespace tampc::fuzz {

std::ostream& diagnosticStream() {
  static NullBuffer buffer;
  static std::ostream nowhere(&buffer);
  return verbose() ? std::cerr : nowhere;
}

}  // namespace tampc::fuzz
