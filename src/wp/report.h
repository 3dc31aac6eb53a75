#pragma once
// The readable output of `tampc wp` (text, unicode, latex; smt2 is smt2.h): headings for
// actions, outlines and programs, each wp with its holes, each obligation with its name,
// thesis equation, place, formula and (after `--check`) verdict, and `--steps` derivations.
// docs/wp.md shows the layout.
#include <string>
#include <utility>
#include <vector>

#include "frontend/source.h"
#include "wp/print.h"
#include "wp/wp.h"

namespace tampc::wp {

// What `--check` found for one obligation, already in words (src/smt decides; wp only prints).
struct CheckOutcome {
  std::string verdict;                                       // "valid", "fails", "unknown"
  std::vector<std::pair<std::string, std::string>> values;   // counterexample: term, value
  std::string reason;                                        // why unknown
  // How a failure reads (explain.h): the false conjunct, the state before and after; and for an
  // unknown, why and what to try. Each a line of its own under the verdict.
  std::string failing{};
  std::vector<std::pair<std::string, std::string>> before{}, after{};
  std::string beforeLabel{}, afterLabel{};
  std::vector<std::string> notes{};
};

class Report {
 public:
  // `standalone` (LaTeX only): headings are sections, and document() wraps the report.
  Report(Format format, bool steps, const frontend::SourceManager& sources, bool standalone = false);

  void heading(const std::string& kind, const std::string& signature);
  void formula(const std::string& title, const Term& wp, const std::vector<Step>& steps);
  void obligation(const Obligation& o, const CheckOutcome* outcome);
  void summary(const std::string& line);
  // `--stmt`: the formula alone on its line, and its derivation before it.
  void bare(const Term& wp, const std::vector<Step>& steps);

  const std::string& text() const { return out_; }
  std::string place(Span span) const;  // "line 12", or empty
  // The report as a whole LaTeX document that pdflatex compiles (texlive-latex-base suffices).
  std::string document(const std::string& title) const;

 private:
  std::string math(const Term& t) const;
  std::string display(const std::string& prefix, const Term& t) const;
  std::string latexRows(const Term& t, int base, const std::string& prefix, const std::string& suffix) const;
  std::string lines(const Term& t, std::size_t indent) const;  // broken over lines (text, unicode)
  // Plain text, escaped for LaTeX; `inTexttt` when the caller sets it in \texttt already.
  std::string words(const std::string& s, bool inTexttt = false) const;
  std::vector<std::string> detailLines(const CheckOutcome& c) const;
  void derivation(const std::vector<Step>& steps, const std::string& indent);

  Format format_;
  bool steps_;
  bool standalone_;
  const frontend::SourceManager& sources_;
  std::string out_;
  bool first_ = true;
};

}  // namespace tampc::wp
