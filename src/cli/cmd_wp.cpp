// `tampc wp FILE.tp [--check] [--steps] [--format text|unicode|latex|smt2]` and
// `tampc wp --stmt STMTS --post EXPR [--decl 'x: Int, ...']`: weakest preconditions and proof
// obligations (docs/wp.md).
#include <algorithm>
#include <iostream>
#include <limits>
#include <optional>

#include "cli/commands.h"
#include "frontend/frontend.h"
#include "smt/validity.h"
#include "wp/limits.h"
#include "wp/explain.h"
#include "wp/lower.h"
#include "wp/obligations.h"
#include "wp/report.h"
#include "wp/search.h"
#include "wp/smt2.h"

namespace tampc::cli {

namespace {

namespace ast = frontend::ast;

int usage(const std::string& message) {
  std::cerr << "tampc: error: " << message << "; usage: tampc wp FILE.tp | tampc wp --stmt S --post R [E0601]\n";
  return kExitBadInput;
}

// `--stmt S --post R --decl D` is the program `program stmt() ensures R { S }` in a unit whose
// only other declarations are `state x: T;` (or `state a: Int -> T;`) for each name of D (so they may be assigned; names
// the statements assign without declaring them are Int program variables, as in any program).
std::optional<ast::Unit> statementUnit(const Args& args, frontend::SourceManager& sources,
                                       frontend::Diagnostics& diags) {
  auto body = frontend::parseStatements("--stmt", *args.value("stmt"), sources, diags);
  ast::ExprPtr post = frontend::parseExpression("--post", *args.value("post"), sources, diags);
  std::optional<std::vector<ast::DeclPtr>> decls;
  if (auto text = args.value("decl")) decls = frontend::parseVariables("--decl", *text, sources, diags);
  else decls.emplace();
  if (!body || !post || !decls || diags.hasErrors()) return std::nullopt;

  // `--decl` declares state names; a hole is chosen by a planner, never declared.
  for (const auto& d : *decls)
    if (d->name.front() == '?')
      diags.error(frontend::DiagKind::HoleNotAllowed, d->span, "`--decl` declares names, not holes; write `{}: ...`",
                  d->name.substr(1));
  if (diags.hasErrors()) return std::nullopt;

  ast::Module module;
  for (auto& d : *decls) module.decls.push_back(std::move(d));
  auto program = std::make_unique<ast::Decl>();
  program->name = "stmt";
  ast::ProgramDecl p;
  p.postconditions.push_back(std::move(post));
  p.body = std::move(*body);
  program->node = std::move(p);
  module.decls.push_back(std::move(program));
  ast::Unit unit;
  unit.modules.push_back(std::move(module));
  frontend::checkUnit(unit, diags);
  if (diags.hasErrors()) return std::nullopt;
  return unit;
}

struct Tally {
  int valid = 0, fails = 0, unknown = 0;
  void add(smt::Verdict v) { (v == smt::Verdict::Valid ? valid : v == smt::Verdict::Fails ? fails : unknown)++; }
  int total() const { return valid + fails + unknown; }
  int exitCode() const { return fails > 0 ? kExitNo : unknown > 0 ? kExitUnknown : kExitOk; }
  std::string line() const {
    return std::to_string(total()) + (total() == 1 ? " obligation: " : " obligations: ") + std::to_string(valid) + " valid, " + std::to_string(fails) +
           " fail, " + std::to_string(unknown) + " unknown";
  }
};

// Walks a lowered unit once, feeding the readable report and the SMT-LIB formulas together.
class Driver {
 public:
  Driver(wp::Format format, bool steps, std::optional<unsigned> timeoutMs, const frontend::SourceManager& sources,
         const std::vector<wp::Term>& axioms, wp::WpForm form, bool smt2, bool standalone, frontend::Diagnostics& diags)
      : format_(format), steps_(steps), report_(format, steps, sources, standalone), axioms_(axioms), form_(form), smt2_(smt2),
        diags_(diags) {
    if (timeoutMs) {
      timeoutSeconds_ = *timeoutMs / 1000;
      checker_.emplace(*timeoutMs);
      for (const auto& a : axioms) checker_->addAxiom(a);
    }
  }

  void file(const wp::LoweredUnit& unit) {
    for (const auto& a : unit.actions) {
      report_.heading("action", a.signature);
      plain("", "wp." + a.name, a.body, wp::trueTerm());
    }
    for (const auto& o : unit.outlines) {
      report_.heading("outline", o.signature);
      for (std::size_t i = 0; i < o.pieces.size(); ++i)
        plain(o.pieces[i].title, "wp." + o.name + "." + std::to_string(i + 1), o.pieces[i].body, o.pieces[i].post);
    }
    for (const auto& p : unit.programs) {
      report_.heading(p.procedure ? "procedure" : "program", p.signature);
      std::string prefix = unit.programs.size() > 1 ? p.name + "." : "";
      auto obligations = wp::programObligations(p.spec, steps_, format_, form_);
      if (!printable(p, obligations)) continue;
      for (const auto& o : obligations) obligation(prefix, o);
    }
    finish();
  }

  // `--stmt`: the wp itself, then the obligations of its loops if it has any.
  void statement(const wp::LoweredProgram& p) {
    std::vector<wp::Step> steps;
    std::vector<wp::Obligation> loops;
    wp::WpContext ctx{steps_ ? &steps : nullptr, &loops, true, format_};
    ctx.sizeBudget = wp::kMaxPrintedNodes;
    wp::Term result;
    try {
      result = wp::wp(p.spec.body, p.spec.post, ctx);
    } catch (const wp::ExpandedTooLarge&) {
      diags_.error(frontend::DiagKind::WpTooLargeToPrint, p.spec.span,
                   "the weakest precondition of these statements has more than {} nodes; it is not printed",
                   wp::kMaxPrintedNodes);
      return;
    }
    report_.bare(result, steps);
    formulas_.push_back({"wp", result, wp::Smt2Mode::Satisfiable});
    for (const auto& o : loops) obligation("", o);
    finish();
  }

  std::string report() const { return report_.text(); }
  std::string document(const std::string& title) const { return report_.document(title); }
  std::string smt2(const std::string& comment) const { return wp::smt2Script(axioms_, formulas_, comment); }
  int exitCode() const { return diags_.hasErrors() ? kExitBadInput : tally_.exitCode(); }

 private:
  // Obligations in passive form because the expanded one is too large are for checking: the
  // readable report without `--check` refuses them (E0404) rather than print fresh names.
  bool printable(const wp::LoweredProgram& p, const std::vector<wp::Obligation>& obligations) {
    if (checker_ || smt2_ || form_ != wp::WpForm::Auto) return true;
    if (std::none_of(obligations.begin(), obligations.end(), [](const wp::Obligation& o) { return o.passive; }))
      return true;
    diags_.error(frontend::DiagKind::WpTooLargeToPrint, p.spec.span,
                 "the expanded proof obligations of `{}` have more than {} nodes; `tampc wp --check` decides them in "
                 "passive form, `--format smt2` prints that form",
                 p.name, wp::kMaxExpandedNodes);
    return false;
  }

  void plain(const std::string& title, const std::string& name, const wp::gcl::Block& body, const wp::Term& post) {
    std::vector<wp::Step> steps;
    wp::WpContext ctx{steps_ ? &steps : nullptr, nullptr, true, format_};
    wp::Term result = wp::wp(body, post, ctx);
    report_.formula(title, result, steps);
    formulas_.push_back({name, result, wp::Smt2Mode::Satisfiable});
  }

  void obligation(const std::string& prefix, wp::Obligation o) {
    o.name = prefix + o.name;
    formulas_.push_back({o.name, o.formula, wp::Smt2Mode::Valid});
    if (!checker_) {
      report_.obligation(o, nullptr);
      return;
    }
    // Z3 builds no model of a recursive definition, so where the claim's axioms have one, small
    // states are tried first (wp/search.h); a state found there is exact, and Z3 is not asked.
    std::vector<wp::Term> relevant = checker_->axiomsFor(o.formula);
    bool searched = wp::searchHelps(o.formula, relevant);
    if (searched) {
      if (auto small = wp::searchSmallCounterexample(o.formula, relevant)) {
        tally_.add(smt::Verdict::Fails);
        wp::CheckOutcome outcome{"fails", {}, ""};
        for (const auto& [name, value] : small->names) outcome.values.emplace_back(wp::print(name), value.text());
        wp::SmallStateInterpretation state(*small, relevant);
        explainFailure(o, state, outcome);
        outcome.notes.push_back("found by evaluating small states with the functions the axioms define");
        report_.obligation(o, &outcome);
        return;
      }
    }
    smt::ValidityResult r = checker_->check(o.formula);
    tally_.add(r.verdict);
    wp::CheckOutcome outcome{smt::verdictName(r.verdict), {}, r.reason};
    for (const auto& v : r.counterexample) outcome.values.emplace_back(v.term, v.value);
    if (wp::Interpretation* model = checker_->counterexample()) explainFailure(o, *model, outcome);
    if (r.verdict == smt::Verdict::Unknown)
      outcome.notes = wp::unknownAdvice(r.reason, o.formula, relevant, searched, timeoutSeconds_);
    report_.obligation(o, &outcome);
  }

  void explainFailure(const wp::Obligation& o, wp::Interpretation& counterexample, wp::CheckOutcome& outcome) {
    wp::Explanation e = wp::explain(o, counterexample, format_, [this](wp::Span s) { return report_.place(s); });
    outcome.failing = std::move(e.failing);
    outcome.before = std::move(e.before);
    outcome.after = std::move(e.after);
    outcome.beforeLabel = std::move(e.beforeLabel);
    outcome.afterLabel = std::move(e.afterLabel);
  }

  void finish() {
    if (checker_ && tally_.total() > 0) report_.summary(tally_.line());
  }

  wp::Format format_;
  bool steps_;
  wp::Report report_;
  std::vector<wp::Term> axioms_;
  std::optional<smt::ValidityChecker> checker_;
  unsigned timeoutSeconds_ = 0;
  std::vector<wp::NamedFormula> formulas_;
  Tally tally_;
  wp::WpForm form_;
  bool smt2_;
  frontend::Diagnostics& diags_;
};

}  // namespace

int runWp(const Args& args) {
  std::string formatName = args.value("format").value_or("text");
  bool smt2 = formatName == "smt2";
  wp::Format format = wp::Format::Text;
  if (formatName == "unicode") format = wp::Format::Unicode;
  else if (formatName == "latex") format = wp::Format::Latex;
  else if (formatName != "text" && !smt2) return usage("`--format " + formatName + "` is not known; use text, unicode, latex or smt2");
  bool statementMode = args.has("stmt");
  if (statementMode && !args.positional.empty()) return usage("give either a file or `--stmt`, not both");
  if (statementMode != args.has("post")) return usage("`--stmt` and `--post` go together");
  if (args.has("decl") && !statementMode) return usage("`--decl` declares names for `--stmt`");
  if (!statementMode && args.positional.size() != 1) return usage("`wp` takes exactly one file");
  if (smt2 && args.has("check")) return usage("`--check` prints verdicts; run the `--format smt2` script with `z3 -in` instead");
  if (smt2 && args.has("steps")) return usage("`--steps` shows a derivation, which `--format smt2` cannot");
  bool standalone = args.has("standalone");
  if (standalone && format != wp::Format::Latex) return usage("`--standalone` writes a LaTeX document; add `--format latex`");
  std::optional<unsigned> timeoutMs;
  if (args.has("check")) {
    timeoutMs = 10000;
    if (args.has("timeout")) {
      std::optional<double> seconds;
      std::string error;
      if (!secondsOption(args, "timeout", seconds, error)) return usage(error);
      // Z3's own default is no limit: the largest timeout it takes.
      timeoutMs = seconds ? std::max(1u, static_cast<unsigned>(*seconds * 1000)) : std::numeric_limits<unsigned>::max();
    }
  }

  frontend::SourceManager sources;
  frontend::Diagnostics diags(sources, std::cerr);
  std::optional<ast::Unit> unit;
  std::string origin;
  if (statementMode) {
    unit = statementUnit(args, sources, diags);
    origin = "--stmt '" + *args.value("stmt") + "' --post '" + *args.value("post") + "'";
  } else {
    origin = args.positional.front();
    unit = frontend::loadUnit(origin, sources, diags, frontend::LoadOptions{args.values("include"), bundledRoot()});
  }
  diags.flush();
  if (!unit || diags.hasErrors()) return kExitBadInput;
  wp::LoweredUnit lowered = wp::lowerUnit(*unit, diags);
  diags.flush();
  if (diags.hasErrors()) return kExitBadInput;

  std::string formName = args.value("form").value_or("auto");
  wp::WpForm form = wp::WpForm::Auto;
  if (formName == "expanded") form = wp::WpForm::Expanded;
  else if (formName == "passive") form = wp::WpForm::Passive;
  else if (formName != "auto") return usage("`--form " + formName + "` is not known; use auto, expanded or passive");
  Driver driver(format, args.has("steps"), timeoutMs, sources, lowered.axioms, form, smt2, standalone, diags);
  try {
    if (statementMode) driver.statement(lowered.programs.front());
    else driver.file(lowered);
  } catch (const wp::TermTooDeep& e) {
    wp::reportTooDeep(e, diags);
  }
  diags.flush();
  if (diags.hasErrors()) return kExitBadInput;
  std::string text = smt2         ? driver.smt2("tampc wp " + origin)
                     : standalone ? driver.document("tampc wp " + origin)
                                  : driver.report();

  if (!writeResult(args, text)) return kExitBadInput;
  return driver.exitCode();
}

}  // namespace tampc::cli
