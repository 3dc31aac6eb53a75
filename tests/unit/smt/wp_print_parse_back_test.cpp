// Every printed wp parses back (issue 17): for each shipped outline and program, the text form of
// each piece's weakest precondition (as computed and as simplified) and of each proof obligation
// is read back as the `requires` of a generated action that imports the file, whose parameters
// are the formula's free names and holes; Z3 (smt::ValidityChecker) then proves the formula read
// back equivalent to the internal one. Function updates print as `ite(c, a, b)`, so this test
// fails if the language lacks the conditional expression or the printer and parser disagree.
#include <doctest/doctest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "frontend/frontend.h"
#include "smt/validity.h"
#include "wp/lower.h"
#include "wp/print.h"
#include "wp/simplify.h"
#include "wp/wp.h"

using namespace tampc;
namespace fs = std::filesystem;

namespace {

struct Loaded {
  frontend::SourceManager sources;
  std::ostringstream messages;
  frontend::Diagnostics diags{sources, messages};
  wp::LoweredUnit unit;
  // A program's `var` clause as `state` declarations, by program: the file that reads a formula
  // back cannot see them (they belong to the program), so it declares them itself.
  std::map<std::string, std::string> variables;
  bool ok = false;
};

void load(Loaded& l, const std::string& path) {
  frontend::LoadOptions options{{}, TAMPC_SOURCE_ROOT};
  auto unit = frontend::loadUnit(path, l.sources, l.diags, options);
  if (!unit || l.diags.hasErrors()) return;
  for (const auto& decl : unit->modules.back().decls)
    if (const auto* p = std::get_if<frontend::ast::ProgramDecl>(&decl->node))
      for (const auto& v : p->variables) {
        const auto& state = std::get<frontend::ast::StateDecl>(v->node);
        std::string sort;
        for (const auto& s : state.argSorts) sort += frontend::ast::sortName(s.sort) + " -> ";
        l.variables[decl->name] += "state " + v->name + ": " + sort + frontend::ast::sortName(state.result.sort) + ";\n";
      }
  l.unit = wp::lowerUnit(*unit, l.diags);
  l.ok = !l.diags.hasErrors();
}

wp::Term wpOf(const wp::gcl::Block& body, const wp::Term& post) {
  wp::WpContext ctx;
  return wp::wp(body, post, ctx);
}

// `formula` printed, then read back as the requires of `action __wp_back(...)` in a file that
// imports `file`; nothing (with the messages) when it does not parse or check.
std::optional<wp::Term> readBack(const std::string& file, const wp::Term& formula, const fs::path& scratch,
                                 std::string& messages, const std::string& variables = "") {
  std::string params;
  auto param = [&](const std::string& text) { params += (params.empty() ? "" : ", ") + text; };
  for (const auto& v : wp::freeVars(formula)) param(v.name + ": " + frontend::ast::sortName(v.sort));
  for (const auto& h : wp::holes(formula)) param("out ?" + h.name + ": " + frontend::ast::sortName(h.sort));
  std::string text = "import \"" + file + "\";\n" + variables + "action __wp_back(" + params + ")\n  requires " + wp::print(formula) +
                     "\n{ }\n";
  {
    std::ofstream out(scratch);
    out << text;
  }
  Loaded back;
  load(back, scratch.string());
  messages = back.messages.str() + "\n" + text;
  if (!back.ok) return std::nullopt;
  for (const auto& a : back.unit.actions)
    if (a.name == "__wp_back") return wpOf(a.body, wp::trueTerm());
  return std::nullopt;
}

std::vector<std::string> shippedFiles() {
  std::vector<std::string> out;
  for (const char* dir : {"outlines", "outlines/teaching", "examples"}) {
    fs::path root = fs::path(TAMPC_SOURCE_ROOT) / dir;
    for (const auto& entry : fs::recursive_directory_iterator(root)) {
      if (entry.path().extension() != ".tp") continue;
      if (std::string(dir) != "examples" && entry.path().parent_path() != root) continue;  // teaching/ once
      out.push_back(entry.path().string());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST_CASE("the printed wp of every shipped outline and program parses back to an equivalent formula") {
  fs::path scratch = fs::temp_directory_path() / ("tampc_wp_back_" + std::to_string(::getpid()) + ".tp");
  smt::ValidityChecker checker(20000);
  int formulas = 0, withIte = 0;
  for (const auto& file : shippedFiles()) {
    Loaded l;
    load(l, file);
    REQUIRE_MESSAGE(l.ok, file, l.messages.str());
    std::vector<std::pair<wp::Term, std::string>> all;  // with the declarations it needs
    for (const auto& o : l.unit.outlines)
      for (const auto& piece : o.pieces) {
        wp::Term raw = wpOf(piece.body, piece.post);
        all.emplace_back(raw, "");
        all.emplace_back(wp::simplify(raw), "");
      }
    for (const auto& p : l.unit.programs)
      for (const auto& o : wp::programObligations(p.spec, false)) all.emplace_back(o.formula, l.variables[p.name]);
    for (const auto& entry : all) {
      // Not a structured binding: clang 14 cannot capture one in the INFO lambda.
      const wp::Term& formula = entry.first;
      const std::string& variables = entry.second;
      std::string messages;
      auto back = readBack(file, formula, scratch, messages, variables);
      INFO(file, ": ", wp::print(formula));
      REQUIRE_MESSAGE(back, messages);
      smt::ValidityResult r = checker.equivalent(formula, *back);
      CHECK_MESSAGE(r.verdict == smt::Verdict::Valid, "read back as ", wp::print(*back), " ", r.reason);
      ++formulas;
      bool ite = false;
      wp::walk(formula, [&](const wp::Term& t) { return !(ite = ite || t.kind() == wp::Kind::Ite); });
      withIte += ite ? 1 : 0;
    }
  }
  fs::remove(scratch);
  CHECK(formulas > 40);
  CHECK(withIte > 0);  // the conditional expression is exercised
}
