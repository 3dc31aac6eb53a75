// The `--format smt2` script is read by the z3 binary as it is, and answers as --check does.
#include <doctest/doctest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "frontend/frontend.h"
#include "wp/lower.h"
#include "wp/smt2.h"

using namespace tampc;

namespace {

std::string run(const std::string& command) {
  std::string out;
  if (FILE* pipe = popen(command.c_str(), "r")) {
    char buffer[256];
    while (fgets(buffer, sizeof buffer, pipe) != nullptr) out += buffer;
    pclose(pipe);
  }
  return out;
}

}  // namespace

TEST_CASE("z3 reads the SMT-LIB script of Euclid's obligations and finds them all valid") {
  if (run("z3 --version 2>/dev/null").find("Z3") == std::string::npos) {
    MESSAGE("the z3 binary is not installed; skipped");
    return;
  }
  frontend::SourceManager sources;
  std::ostringstream messages;
  frontend::Diagnostics diags(sources, messages);
  auto unit = frontend::loadUnit(std::string(TAMPC_SOURCE_ROOT) + "/outlines/teaching/gcd.tp", sources, diags,
                                 frontend::LoadOptions{{}, TAMPC_SOURCE_ROOT});
  REQUIRE(unit);
  wp::LoweredUnit lowered = wp::lowerUnit(*unit, diags);
  REQUIRE_MESSAGE(!diags.hasErrors(), messages.str());
  std::vector<wp::NamedFormula> formulas;
  for (const auto& o : wp::programObligations(lowered.programs.front().spec, false))
    formulas.push_back({o.name, o.formula, wp::Smt2Mode::Valid});
  std::string path = "/tmp/tampc_wp_smt2_test_" + std::to_string(getpid()) + ".smt2";
  std::ofstream(path) << wp::smt2Script(lowered.axioms, formulas, "test");
  std::string answer = run("z3 -smt2 " + path + " 2>&1");
  std::remove(path.c_str());
  std::string expected;
  for (const auto& f : formulas) expected += f.name + "\nunsat\n";
  CHECK(answer == expected);
}
