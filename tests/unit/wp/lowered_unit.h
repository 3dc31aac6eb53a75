#pragma once
// A shipped program loaded, checked and lowered to guarded commands, for the wp unit tests that
// start from source. Expects a path relative to the source tree; fails the test (REQUIRE) on
// any diagnostic, printing it.
#include <doctest/doctest.h>

#include <sstream>
#include <string>

#include "frontend/frontend.h"
#include "wp/lower.h"

namespace tampc::test {

struct Loaded {
  frontend::SourceManager sources;
  std::ostringstream messages;
  frontend::Diagnostics diags{sources, messages};
  wp::LoweredUnit unit;
};

inline void load(Loaded& l, const std::string& relative) {
  frontend::LoadOptions options{{}, TAMPC_SOURCE_ROOT};
  auto unit = frontend::loadUnit(std::string(TAMPC_SOURCE_ROOT) + "/" + relative, l.sources, l.diags, options);
  REQUIRE(unit);
  REQUIRE_MESSAGE(!l.diags.hasErrors(), l.messages.str());
  l.unit = wp::lowerUnit(*unit, l.diags);
  REQUIRE_MESSAGE(!l.diags.hasErrors(), l.messages.str());
}

}  // namespace tampc::test
