#include "wp/report.h"

#include <algorithm>

#include "wp/limits.h"

namespace tampc::wp {

Report::Report(Format format, bool steps, const frontend::SourceManager& sources, bool standalone)
    : format_(format), steps_(steps), standalone_(standalone), sources_(sources) {}

std::string Report::place(Span span) const {
  if (!span.valid()) return "";
  return "line " + std::to_string(sources_.file(span.file).lineCol(span.begin).line);
}

std::string Report::math(const Term& t) const { return print(t, format_); }

// A displayed LaTeX formula: `\[ ... \]` never breaks a line, so a long claim ran off the page.
// It is broken where the text printer breaks it (before the top-level `&&` and `==>`), one row a
// paragraph in a `flushleft` (standard LaTeX, no package); a row still too long for the page
// breaks after an operator, as inline math does, and hangs below its own start.
std::string Report::display(const std::string& prefix, const Term& t) const {
  return "\\begin{flushleft}\n" + latexRows(t, 0, prefix, "") + "\\end{flushleft}\n";
}

// The rows of a broken LaTeX formula, each a paragraph `{\leftskip=... $row$\par}`. The
// printer indents a consequent's conjuncts deeper than the antecedent's; each depth of
// indentation is one more step of 1.5em, so `\Rightarrow C` / `\land D` keep the shape of the
// text form instead of lining D up with the antecedent. `base` indents every row (in steps), `prefix` and `suffix` go
// around the whole formula (`\mathrm{wp}(S,\ ` ... `)`).
std::string Report::latexRows(const Term& t, int base, const std::string& prefix, const std::string& suffix) const {
  std::string broken = printLines(t, Format::Latex, 0, 70);
  std::vector<std::pair<std::size_t, std::string>> rows;  // indentation, text
  std::vector<std::size_t> depths;
  for (std::size_t start = 0; start <= broken.size();) {
    std::size_t end = broken.find('\n', start);
    if (end == std::string::npos) end = broken.size();
    std::string row = broken.substr(start, end - start);
    std::size_t indent = std::min(row.find_first_not_of(' '), row.size());
    rows.emplace_back(indent, row.substr(indent));
    if (std::find(depths.begin(), depths.end(), indent) == depths.end()) depths.push_back(indent);
    start = end + 1;
  }
  std::sort(depths.begin(), depths.end());
  std::string out;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    long level = base + (i == 0 ? 0 : 1 + (std::find(depths.begin(), depths.end(), rows[i].first) - depths.begin()));
    // A list (enumerate, flushleft) sets \parshape, which overrides \hangindent: the row hangs
    // by \leftskip, and its first line is pulled back by the hang.
    std::string skip = std::to_string(level * 3 / 2 + 3) + (level % 2 == 1 ? ".5em" : "em");
    out += "{\\leftskip=" + skip + " \\hspace*{-3em}$" + (i == 0 ? prefix : "{} ") + rows[i].second +
           (i + 1 == rows.size() ? suffix : "") + "$\\par}\n";
  }
  return out;
}

std::string Report::lines(const Term& t, std::size_t indent) const { return printLines(t, format_, indent); }

std::string Report::words(const std::string& s, bool inTexttt) const {
  if (format_ != Format::Latex) return s;
  std::string out;
  // Inside `...` (or text already in \texttt): code, set in typewriter type (a backtick would
  // print as ‘). The typewriter font has the ASCII glyphs themselves; `\textless` and its kin
  // would ask for a math-encoded typewriter font that does not exist (a font warning).
  bool tick = false;
  for (char c : s) {
    const bool code = tick || inTexttt;
    switch (c) {
      case '`': out += tick ? "}" : "\\texttt{"; tick = !tick; break;
      case '\\': out += "\\textbackslash{}"; break;
      case '{': case '}': case '_': case '#': case '&': case '%': case '$': out += std::string("\\") + c; break;
      case '^': out += "\\^{}"; break;
      case '~': out += "\\~{}"; break;
      case '<': out += code ? "{\\char60}" : "\\textless{}"; break;
      case '>': out += code ? "{\\char62}" : "\\textgreater{}"; break;
      case '|': out += code ? "{\\char124}" : "\\textbar{}"; break;
      default: out += c;
    }
  }
  if (tick) out += "}";
  return out;
}

void Report::heading(const std::string& kind, const std::string& signature) {
  if (format_ == Format::Latex) {
    // A heading of its own line (`\paragraph` ran the first obligation into it): a numbered
    // section in a whole document, an unnumbered third-level heading in a fragment to `\input`.
    // Only the name in typewriter type: its spaces do not stretch, so a long parameter list
    // there could not be broken over lines without running into the margin.
    std::size_t paren = std::min(signature.find('('), signature.size());
    out_ += std::string(standalone_ ? "\\section{" : "\\subsubsection*{") + kind + " \\texttt{" +
            words(signature.substr(0, paren)) + "}" + words(signature.substr(paren)) + "}\n";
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
    if (!holeList.empty()) out_ += "\\noindent Holes: \\texttt{" + words(holeList, true) + "}\\par\n";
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

namespace {

// A rule of the calculus as the thesis (chapter 2.1.2) names and states it, for the head of each
// step; the key is Step::rule. Rules of tampc's own (function updates, calls) have no number.
struct RuleText {
  const char* key;
  const char* name;
  const char* text;     // the rule in the language's syntax
  const char* unicode;
  const char* latex;
};

const RuleText kRules[] = {
    {"skip", "identity", "wp(skip, R) = R", "wp(skip, R) = R", "\\mathrm{wp}(\\mathbf{skip}, R) = R"},
    {"abort", "abort", "wp(abort, R) = false", "wp(abort, R) = false", "\\mathrm{wp}(\\mathbf{abort}, R) = \\mathrm{false}"},
    {"assignment", "assignment, by substitution", "wp(x := E, R) = R[x := E]", "wp(x := E, R) = R[x := E]",
     "\\mathrm{wp}(x \\mathrel{:=} E, R) = R[x \\mathrel{:=} E]"},
    {"function update", "function update", "wp(f(a) := E, R) = R[f(t) := ite(t == a, E, f(t))]",
     "wp(f(a) := E, R) = R[f(t) := ite(t = a, E, f(t))]",
     "\\mathrm{wp}(f(a) \\mathrel{:=} E, R) = R[f(t) \\mathrel{:=} \\mathrm{ite}(t = a, E, f(t))]"},
    {"sequence", "functional composition", "wp(S1; S2, R) = wp(S1, wp(S2, R))", "wp(S1; S2, R) = wp(S1, wp(S2, R))",
     "\\mathrm{wp}(S_1; S_2, R) = \\mathrm{wp}(S_1, \\mathrm{wp}(S_2, R))"},
    {"if", "alternative", "wp(IF, R) = (B1 || ... || Bn) && (B1 ==> wp(S1, R)) && ... && (Bn ==> wp(Sn, R))",
     "wp(IF, R) = (B1 ∨ … ∨ Bn) ∧ (B1 ⇒ wp(S1, R)) ∧ … ∧ (Bn ⇒ wp(Sn, R))",
     "\\mathrm{wp}(\\mathit{IF}, R) = BB \\land (B_1 \\Rightarrow \\mathrm{wp}(S_1, R)) \\land \\dots \\land (B_n "
     "\\Rightarrow \\mathrm{wp}(S_n, R))"},
    {"loop invariant", "repetition", "P ==> wp(DO, P && !BB): the loop stands for its invariant P",
     "P ⇒ wp(DO, P ∧ ¬BB): the loop stands for its invariant P", "P \\Rightarrow \\mathrm{wp}(\\mathit{DO}, P \\land \\lnot BB)"},
};

const RuleText* ruleText(const std::string& key) {
  for (const auto& r : kRules)
    if (key == r.key) return &r;
  return nullptr;
}

// The steps that step `i` combines: those one level deeper, back to the previous step at its
// level or above (steps are recorded innermost first).
std::vector<std::size_t> parts(const std::vector<Step>& steps, std::size_t i) {
  std::vector<std::size_t> out;
  for (std::size_t j = i; j-- > 0 && steps[j].depth > steps[i].depth;)
    if (steps[j].depth == steps[i].depth + 1) out.insert(out.begin(), j);
  return out;
}

}  // namespace

// A derivation in the calculational layout of Dijkstra and Gries: each step names its rule and
// states it, then `wp(S, R)`, `= { hint }` and the formula the rule writes, and, as a step of its
// own, `= { simplification }` and the simplified formula, so what the calculus gives and what the
// simplifier tidies stay apart. Steps are numbered; a rule that combines others cites them.
void Report::derivation(const std::vector<Step>& steps, const std::string& indent) {
  if (steps.empty()) return;
  bool latex = format_ == Format::Latex;
  out_ += latex ? "\\begin{enumerate}\n" : indent + "derivation (innermost statement first):\n";
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const Step& s = steps[i];
    // The rule is stated where the derivation first uses it; later uses give its name only.
    const RuleText* rule = ruleText(s.rule);
    bool state = rule != nullptr && std::none_of(steps.begin(), steps.begin() + static_cast<long>(i),
                                                 [&](const Step& earlier) { return earlier.rule == s.rule; });
    std::string name = (rule != nullptr ? std::string(rule->name) : s.rule) + (s.equation.empty() ? "" : " (" + s.equation + ")");
    // The hint: the rule's number, the substitution it makes, the steps it builds on.
    std::string head = s.equation.empty() ? s.rule : s.equation;
    std::string substitution = s.rule == "assignment" ? "R[" + s.command + "]" : "";
    std::string cite;
    std::vector<std::size_t> from = parts(steps, i);
    for (std::size_t k = 0; k < from.size(); ++k)
      cite += (k == 0 ? from.size() == 1 ? "with step " : "with steps " : k + 1 == from.size() ? " and " : ", ") +
              std::to_string(from[k] + 1);
    std::string hint = head + (substitution.empty() ? "" : ", " + substitution) + (cite.empty() ? "" : ", " + cite);
    // Each rewrite of the simplifier a row of its own, numbered within the step and named.
    std::vector<std::pair<std::string, Term>> tidying;
    for (std::size_t k = 0; k < s.simplification.size(); ++k) {
      const SimplifyRow& row = s.simplification[k];
      std::string names;
      for (std::size_t r = 0; r < row.rules.size(); ++r) {
        std::string rule = simplifyRuleText(row.rules[r], format_);
        names += (r == 0 ? "" : latex ? ";\\ " : "; ") + rule;
      }
      std::string number = std::to_string(i + 1) + "." + std::to_string(k + 1);
      std::string label = latex ? "\\mbox{simplification " + number + (names.empty() ? "}" : ": }" + names)
                                : "simplification " + number + (names.empty() ? "" : ": " + names);
      tidying.emplace_back(label, row.formula);
    }
    if (tidying.empty() && !s.result.isNull() && s.result != s.raw)
      tidying.emplace_back(latex ? "\\mbox{simplification}" : "simplification", s.result);
    if (latex) {
      std::string latexHint = "\\mbox{" + words(head) + "}" + (substitution.empty() ? "" : ",\\ " + substitution) +
                              (cite.empty() ? "" : "\\mbox{, " + words(cite) + "}");
      out_ += "\\item " + words(name) + (state ? std::string(": $") + rule->latex + "$" : "") + "\n";
      out_ += "\\begin{flushleft}\n" + latexRows(s.post, 1, "\\mathrm{wp}(" + s.command + ",\\ ", ")");
      out_ += "$=\\quad \\{\\ " + latexHint + "\\ \\}$\\par\n" + latexRows(s.raw, 1, "", "");
      for (const auto& [label, formula] : tidying)
        out_ += "$=\\quad \\{\\ " + label + "\\ \\}$\\par\n" + latexRows(formula, 1, "", "");
      out_ += "\\end{flushleft}\n";
      continue;
    }
    std::string pad = indent + "  ";
    std::string body = pad + std::string(4, ' ');
    std::string stated = state ? std::string(": ") + (format_ == Format::Unicode ? rule->unicode : rule->text) : "";
    out_ += pad + std::to_string(i + 1) + ". " + name + stated + "\n";
    out_ += body + "wp(" + s.command + ", " + lines(s.post, body.size() + 4) + ")\n";
    out_ += pad + "  =   { " + hint + " }\n";
    out_ += body + lines(s.raw, body.size()) + "\n";
    for (const auto& [label, formula] : tidying) {
      out_ += pad + "  =   { " + label + " }\n";
      out_ += body + lines(formula, body.size()) + "\n";
    }
  }
  if (latex) out_ += "\\end{enumerate}\n";
}

// The preamble of `--standalone`: only what texlive-latex-base has (the formulas use plain LaTeX;
// geometry gives long formulas the width of the page). Ragged right, because names in typewriter
// type and long formulas leave justified lines nowhere to stretch (overfull boxes otherwise).
std::string Report::document(const std::string& title) const {
  return "\\documentclass[11pt]{article}\n"
         "\\usepackage[a4paper,margin=2cm]{geometry}\n"
         "\\setlength{\\parindent}{0pt}\n"
         "\\begin{document}\n"
         "\\raggedright\n"
         "\\begin{center}\\Large " + words(title) + "\\end{center}\n" + out_ + "\\end{document}\n";
}

}  // namespace tampc::wp
