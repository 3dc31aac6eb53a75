#include "wp/report.h"

#include <algorithm>

#include "wp/limits.h"

namespace tampc::wp {

Report::Report(Format format, bool steps, const frontend::SourceManager& sources)
    : format_(format), steps_(steps), sources_(sources) {}

std::string Report::place(Span span) const {
  if (!span.valid()) return "";
  return "line " + std::to_string(sources_.file(span.file).lineCol(span.begin).line);
}

std::string Report::math(const Term& t) const { return print(t, format_); }

// A displayed LaTeX formula: `\[ ... \]` never breaks a line, so a long claim ran off the page;
// it is broken where the text printer breaks it (before the top-level `&&` and `==>`) and set as
// a one-column array, which needs no package.
std::string Report::display(const std::string& prefix, const Term& t) const {
  std::string broken = printLines(t, Format::Latex, 0, 70);
  std::string rows;
  std::size_t start = 0;
  while (start <= broken.size()) {
    std::size_t end = broken.find('\n', start);
    if (end == std::string::npos) end = broken.size();
    std::string row = broken.substr(start, end - start);
    row.erase(0, row.find_first_not_of(' '));
    rows += rows.empty() ? prefix + row : " \\\\\n  \\quad {} " + row;  // `{}` gives the leading operator its spacing
    start = end + 1;
  }
  return "\\[ \\begin{array}{l} " + rows + " \\end{array} \\]\n";
}

std::string Report::lines(const Term& t, std::size_t indent) const { return printLines(t, format_, indent); }

std::string Report::words(const std::string& s) const {
  if (format_ != Format::Latex) return s;
  std::string out;
  for (char c : s) {
    switch (c) {
      case '\\': out += "\\textbackslash{}"; break;
      case '{': case '}': case '_': case '#': case '&': case '%': case '$': out += std::string("\\") + c; break;
      case '^': out += "\\^{}"; break;
      case '~': out += "\\~{}"; break;
      case '<': out += "\\textless{}"; break;
      case '>': out += "\\textgreater{}"; break;
      case '|': out += "\\textbar{}"; break;
      default: out += c;
    }
  }
  return out;
}

void Report::heading(const std::string& kind, const std::string& signature) {
  if (format_ == Format::Latex) {
    out_ += "\\paragraph{" + kind + " \\texttt{" + words(signature) + "}}\n";
  } else {
    if (!first_) out_ += "\n";
    out_ += kind + " " + signature + "\n";
  }
  first_ = false;
}

void Report::formula(const std::string& title, const Term& wp, const std::vector<Step>& steps) {
  std::string holeList;
  for (const auto& h : holes(wp)) holeList += (holeList.empty() ? "" : ", ") + ("?" + h.name + ": " + printSort(h.sort));
  if (format_ == Format::Latex) {
    if (!title.empty()) out_ += "\\noindent " + words(title) + "\\par\n";
    out_ += display("\\mathrm{wp} = ", wp);
    if (!holeList.empty()) out_ += "\\noindent Holes: \\texttt{" + words(holeList) + "}\\par\n";
    if (steps_) derivation(steps, "");
    return;
  }
  std::string indent = "  ";
  if (!title.empty()) {
    out_ += "  " + title + "\n";
    indent = "    ";
  }
  out_ += indent + "wp: " + lines(wp, indent.size() + 4) + "\n";
  if (!holeList.empty()) out_ += indent + "holes: " + holeList + "\n";
  if (steps_) derivation(steps, indent);
}

void Report::obligation(const Obligation& o, const CheckOutcome* outcome) {
  std::string where = place(o.span);
  std::string about = o.equation.empty() ? where : where.empty() ? o.equation : o.equation + ", " + where;
  std::string title = o.name + (about.empty() ? "" : " (" + about + ")") + ": " + o.description +
                      (o.passive ? " (passive form)" : "");
  // A formula above the printing limit is summarised: its text could be megabytes.
  bool shown = o.formula.treeSize() <= kMaxPrintedNodes;
  std::string omitted = "(a formula of " + std::to_string(o.formula.treeSize()) + " nodes, not shown)";
  std::string verdict;
  if (outcome != nullptr) {
    verdict = outcome->verdict;
    if (!outcome->values.empty()) {
      verdict += "; counterexample: ";
      for (std::size_t i = 0; i < outcome->values.size(); ++i)
        verdict += (i > 0 ? ", " : "") + outcome->values[i].first + " = " + outcome->values[i].second;
    }
    if (!outcome->reason.empty()) verdict += " (" + outcome->reason + ")";
  }
  std::vector<std::string> details = outcome != nullptr ? detailLines(*outcome) : std::vector<std::string>{};
  if (format_ == Format::Latex) {
    out_ += "\\noindent\\texttt{" + words(o.name) + "}" + words(title.substr(o.name.size())) + "\n";
    out_ += shown ? display("", o.formula) : "\\noindent " + words(omitted) + "\\par\n";
    if (!verdict.empty()) out_ += "\\noindent\\textit{" + words(verdict) + "}\\par\n";
    for (const auto& d : details) out_ += "\\noindent\\quad " + words(d) + "\\par\n";
    if (steps_) derivation(o.steps, "");
    return;
  }
  out_ += "  " + title + "\n";
  out_ += "    " + (shown ? lines(o.formula, 4) : omitted) + "\n";
  if (!verdict.empty()) out_ += "    " + verdict + "\n";
  for (const auto& d : details) out_ += "      " + d + "\n";
  if (steps_) derivation(o.steps, "    ");
}

// Under the verdict: the false conjunct, the states before and after (the before state only
// for what the counterexample line does not show: array values read inside quantifiers), notes.
std::vector<std::string> Report::detailLines(const CheckOutcome& c) const {
  auto state = [](const std::vector<std::pair<std::string, std::string>>& values) {
    std::string out;
    for (const auto& [term, value] : values) out += (out.empty() ? "" : ", ") + term + " = " + value;
    return out;
  };
  std::vector<std::string> out;
  if (!c.failing.empty()) out.push_back(c.failing);
  if (!c.after.empty()) {
    std::size_t width = std::max(c.beforeLabel.size(), c.afterLabel.size()) + 1;
    auto label = [&](const std::string& l) { return l + ":" + std::string(width - l.size(), ' '); };
    out.push_back(label(c.beforeLabel) + state(c.before));
    out.push_back(label(c.afterLabel) + state(c.after));
  } else {
    std::vector<std::pair<std::string, std::string>> extra;
    for (const auto& v : c.before)
      if (std::find(c.values.begin(), c.values.end(), v) == c.values.end()) extra.push_back(v);
    if (!extra.empty()) out.push_back("also: " + state(extra));
  }
  for (const auto& n : c.notes) out.push_back(n);
  return out;
}

void Report::bare(const Term& wp, const std::vector<Step>& steps) {
  if (steps_) derivation(steps, "");
  out_ += format_ == Format::Latex ? display("", wp) : lines(wp, 0) + "\n";
  first_ = false;
}

void Report::summary(const std::string& line) {
  out_ += format_ == Format::Latex ? "\\noindent " + words(line) + "\\par\n" : "\n" + line + "\n";
}

void Report::derivation(const std::vector<Step>& steps, const std::string& indent) {
  if (steps.empty()) return;
  bool latex = format_ == Format::Latex;
  out_ += latex ? "\\begin{itemize}\n" : indent + "derivation:\n";
  for (const auto& s : steps) {
    std::string rule = s.rule + (s.equation.empty() ? "" : " (" + s.equation + ")");
    std::string pad = indent + std::string(2 + 2 * static_cast<std::size_t>(s.depth), ' ');
    std::string wpOf = "wp(" + s.command + ", " + math(s.post) + ")";
    if (latex) {
      out_ += "\\item " + words(rule) + ": $\\mathrm{wp}(" + s.command + ",\\ " + math(s.post) + ")";
      if (!s.raw.isNull()) out_ += " = " + math(s.raw);
      if (!s.result.isNull() && s.result != s.raw) out_ += " = " + math(s.result);
      out_ += "$\n";
      continue;
    }
    if (s.raw.isNull()) {  // a sequence: its parts follow, last first
      out_ += pad + "[" + rule + "] " + wpOf + ", from the last statement to the first\n";
      continue;
    }
    out_ += pad + "[" + rule + "] " + wpOf + "\n";
    out_ += pad + "  = " + math(s.raw) + "\n";
    if (s.result != s.raw) out_ += pad + "  = " + math(s.result) + "\n";
  }
  if (latex) out_ += "\\end{itemize}\n";
}

}  // namespace tampc::wp
