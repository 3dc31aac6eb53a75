#include "wp/print.h"

#include <fmt/format.h>

#include "frontend/ast.h"
#include "wp/range.h"

namespace tampc::wp {

namespace {

// Binding strength, loosest first (the grammar's order).
enum Prec : int { kQuant = 0, kIff, kImplies, kOr, kAnd, kCmp, kAdd, kMul, kUnary, kAtom };

struct Spelling {
  const char* notOp;
  const char* andOp;
  const char* orOp;
  const char* impliesOp;
  const char* iffOp;
  const char* cmp[6];  // Eq Ne Lt Le Gt Ge
  const char* mulOp;
  const char* forallOp;
  const char* existsOp;
  const char* divOp;
  const char* modOp;
};

const Spelling kText{"!", " && ", " || ", " ==> ", " <==> ", {" == ", " != ", " < ", " <= ", " > ", " >= "},
                     "*", "forall ", "exists ", " div ", " mod "};
const Spelling kUnicode{"¬", " ∧ ", " ∨ ", " ⇒ ", " ⇔ ", {" = ", " ≠ ", " < ", " ≤ ", " > ", " ≥ "},
                        "·", "∀", "∃", " div ", " mod "};
const Spelling kLatex{"\\lnot ", " \\land ", " \\lor ", " \\Rightarrow ", " \\Leftrightarrow ",
                      {" = ", " \\neq ", " < ", " \\leq ", " > ", " \\geq "},
                      " \\cdot ", "\\forall ", "\\exists ", " \\mathbin{\\mathrm{div}} ",
                      " \\mathbin{\\mathrm{mod}} "};

const Spelling& spelling(Format f) {
  switch (f) {
    case Format::Text: return kText;
    case Format::Unicode: return kUnicode;
    default: return kLatex;
  }
}

std::string latexName(const std::string& name) {
  std::string escaped;
  for (char c : name) {
    if (c == '_') escaped += "\\_";
    else escaped += c;
  }
  return name.size() == 1 ? escaped : "\\mathit{" + escaped + "}";
}

class Printer {
 public:
  explicit Printer(Format format) : format_(format), sp_(spelling(format)) {}

  std::string name(const std::string& n) const { return format_ == Format::Latex ? latexName(n) : n; }

  // `?` is a closing symbol in math mode: `\land ?\mathit{p}` set it as punctuation after the
  // operator ("∧?p"). As an ordinary symbol it stays part of the name.
  std::string hole(const std::string& n) const { return (format_ == Format::Latex ? "\\mathord{?}" : "?") + name(n); }

  std::string sortText(Sort s) const {
    std::string text = frontend::ast::sortName(s);
    return format_ == Format::Latex ? "\\mathrm{" + text + "}" : text;
  }

  std::string binders(const std::vector<Binder>& bs) const {
    std::string out;
    for (std::size_t i = 0; i < bs.size(); ++i) {
      if (i > 0) out += ", ";
      out += name(bs[i].name) + (format_ == Format::Latex ? "{:}\\," : ": ") + sortText(bs[i].sort);
    }
    return out;
  }

  // Breaks a long ∧ or ⇒ over lines: `a && b` as `a` / `&& b`, `h ==> g` as `h` / `==> g`.
  std::string lines(const Term& t, int minPrec, std::size_t indent, std::size_t width) const {
    std::string flat = term(t, minPrec);
    bool breakable = (t.kind() == Kind::And && t.arity() > 1 && minPrec <= kAnd) ||
                     (t.kind() == Kind::Implies && minPrec <= kImplies);
    if (indent + flat.size() <= width || !breakable) return flat;
    std::string pad = "\n" + std::string(indent, ' ');
    std::string op = t.kind() == Kind::And ? sp_.andOp : sp_.impliesOp;
    op = op.substr(1);  // without the leading space: it starts a line
    if (t.kind() == Kind::Implies)
      return lines(t.arg(0), kImplies + 1, indent, width) + pad + op + lines(t.arg(1), kImplies, indent + op.size(), width);
    std::string out;
    for (std::size_t i = 0; i < t.arity(); ++i)
      out += (i > 0 ? pad + op : "") + term(t.arg(i), kAnd + 1);
    return out;
  }

  std::string term(const Term& t, int minPrec = kQuant) const {
    int prec = kAtom;
    std::string s = render(t, prec);
    // Plain parentheses in LaTeX too: `\left( ... \right)` makes a box TeX cannot break, and a
    // long formula must break inside its parentheses to fit the page.
    if (prec < minPrec) return "(" + s + ")";
    return s;
  }

 private:
  std::string join(const std::vector<Term>& args, const char* op, int firstPrec, int restPrec) const {
    std::string out;
    for (std::size_t i = 0; i < args.size(); ++i) {
      if (i > 0) out += op;
      out += term(args[i], i == 0 ? firstPrec : restPrec);
    }
    return out;
  }

  std::string call(const std::string& callee, const std::vector<Term>& args) const {
    std::string out = callee + "(";
    for (std::size_t i = 0; i < args.size(); ++i) {
      if (i > 0) out += ", ";
      out += term(args[i]);
    }
    return out + ")";
  }

  std::string constant(bool value) const {
    if (format_ == Format::Latex) return value ? "\\mathrm{true}" : "\\mathrm{false}";
    return value ? "true" : "false";
  }

  std::string render(const Term& t, int& prec) const {
    prec = kAtom;
    switch (t.kind()) {
      case Kind::IntConst:
        if (t.intValue() < 0) prec = kUnary;
        return std::to_string(t.intValue());
      case Kind::BoolConst: return constant(t.boolValue());
      case Kind::NoneConst: return format_ == Format::Latex ? "\\mathsf{none}" : "none";
      case Kind::Var: return name(t.name());
      case Kind::Hole: return hole(t.name());
      case Kind::App: return t.arity() == 0 ? name(t.name()) : call(name(t.name()), t.args());
      case Kind::Ite: return call(format_ == Format::Latex ? "\\mathrm{ite}" : "ite", t.args());
      case Kind::Not:
        prec = kUnary;
        return sp_.notOp + term(t.arg(0), kUnary);
      case Kind::And:
        if (t.arity() == 0) return constant(true);
        prec = kAnd;
        return join(t.args(), sp_.andOp, kAnd + 1, kAnd + 1);
      case Kind::Or:
        if (t.arity() == 0) return constant(false);
        prec = kOr;
        return join(t.args(), sp_.orOp, kOr + 1, kOr + 1);
      case Kind::Implies:
        prec = kImplies;
        return term(t.arg(0), kImplies + 1) + sp_.impliesOp + term(t.arg(1), kImplies);
      case Kind::Iff:
        prec = kIff;
        return term(t.arg(0), kIff) + sp_.iffOp + term(t.arg(1), kIff + 1);
      case Kind::Eq:
      case Kind::Ne:
      case Kind::Lt:
      case Kind::Le:
      case Kind::Gt:
      case Kind::Ge:
        prec = kCmp;
        return term(t.arg(0), kCmp + 1) + sp_.cmp[static_cast<int>(t.kind()) - static_cast<int>(Kind::Eq)] +
               term(t.arg(1), kCmp + 1);
      case Kind::Add:
        prec = kAdd;
        return join(t.args(), " + ", kAdd, kAdd + 1);
      case Kind::Sub:
        prec = kAdd;
        return term(t.arg(0), kAdd) + " - " + term(t.arg(1), kAdd + 1);
      case Kind::Mul:
        prec = kMul;
        // `(x div y)*z`, not `x div y*z`, which means the same but reads as x div (y*z).
        return join(t.args(), sp_.mulOp, t.arg(0).kind() == Kind::Div || t.arg(0).kind() == Kind::Mod ? kMul + 1 : kMul,
                    kMul + 1);
      case Kind::Div:
      case Kind::Mod:
        // Left-associative at the precedence of `*`, as the grammar has them.
        prec = kMul;
        return term(t.arg(0), kMul) + (t.kind() == Kind::Div ? sp_.divOp : sp_.modOp) + term(t.arg(1), kMul + 1);
      case Kind::Neg:
        prec = kUnary;
        // `-(-x)`, never `--x`, which the lexer reads as one token.
        return "-" + term(t.arg(0), kAtom);
      case Kind::Forall:
      case Kind::Exists: {
        prec = kQuant;
        const char* q = t.kind() == Kind::Forall ? sp_.forallOp : sp_.existsOp;
        return q + binders(t.binders()) + (format_ == Format::Latex ? ".\\; " : ". ") + term(t.body(), kQuant);
      }
      case Kind::Lambda: return term(t.body(), kQuant);  // only inside a range quantifier
      case Kind::Sum:
      case Kind::Prod:
      case Kind::Count:
      case Kind::Min:
      case Kind::Max: return range(t, prec);
    }
    return "";
  }

  // Text: `sum i: Int | lo <= i < hi . e`, whose body reaches as far as a quantifier's. Unicode
  // and LaTeX: Gries's ⟨Σ i: lo ≤ i < hi: e⟩, which its brackets delimit.
  std::string range(const Term& t, int& prec) const {
    const Binder& i = rangeBinder(t);
    std::string lo = term(t.arg(0), kCmp + 1), hi = term(t.arg(1), kCmp + 1), body = term(rangeBody(t), kQuant);
    const char* word = rangeSpelling(t.kind());
    if (format_ == Format::Text) {
      prec = kQuant;
      return std::string(word) + " " + i.name + ": " + sortText(i.sort) + " | " + lo + " <= " + i.name + " < " + hi +
             " . " + body;
    }
    std::string symbol = word;
    switch (t.kind()) {
      case Kind::Sum: symbol = format_ == Format::Latex ? "\\Sigma" : "Σ"; break;
      case Kind::Prod: symbol = format_ == Format::Latex ? "\\Pi" : "Π"; break;
      case Kind::Count: symbol = format_ == Format::Latex ? "\\#" : "#"; break;
      default: if (format_ == Format::Latex) symbol = std::string("\\") + word;
    }
    if (format_ == Format::Unicode) return "⟨" + symbol + " " + i.name + ": " + lo + " ≤ " + i.name + " < " + hi + ": " + body + "⟩";
    return "\\langle " + symbol + " " + name(i.name) + "\\colon " + lo + " \\leq " + name(i.name) + " < " + hi + "\\colon " +
           body + " \\rangle";
  }

  Format format_;
  const Spelling& sp_;
};

std::string keyword(Format f, const char* word) {
  return f == Format::Latex ? std::string("\\mathbf{") + word + "}" : word;
}

std::string printTerms(const Printer& p, const std::vector<Term>& terms) {
  std::string out;
  for (std::size_t i = 0; i < terms.size(); ++i) out += (i > 0 ? ", " : "") + p.term(terms[i]);
  return out;
}

std::string printGuarded(const std::vector<gcl::Guarded>& branches, Format f) {
  Printer p(f);
  std::string arrow = f == Format::Unicode ? " → " : f == Format::Latex ? " \\rightarrow " : " -> ";
  std::string out;
  for (std::size_t i = 0; i < branches.size(); ++i) {
    if (i > 0) out += f == Format::Latex ? " \\mathbin{[\\,]} " : " [] ";
    out += p.term(branches[i].guard) + arrow + print(branches[i].body, f);
  }
  return out;
}

}  // namespace

std::string print(const Term& t, Format format) { return Printer(format).term(t); }

std::string printLines(const Term& t, Format format, std::size_t indent, std::size_t width) {
  return Printer(format).lines(t, kQuant, indent, width);
}

std::string printSort(Sort sort) { return frontend::ast::sortName(sort); }

std::string print(const gcl::Command& command, Format f) {
  Printer p(f);
  const std::string sp = f == Format::Latex ? "\\ " : " ";  // math mode drops plain spaces
  std::string assign = f == Format::Latex ? " \\mathrel{:=} " : " := ";
  return std::visit(
      [&](const auto& c) -> std::string {
        using T = std::decay_t<decltype(c)>;
        if constexpr (std::is_same_v<T, gcl::Skip>) {
          return keyword(f, "skip");
        } else if constexpr (std::is_same_v<T, gcl::Abort>) {
          return keyword(f, "abort");
        } else if constexpr (std::is_same_v<T, gcl::Assign>) {
          return printTerms(p, c.targets) + assign + printTerms(p, c.values);
        } else if constexpr (std::is_same_v<T, gcl::ForallUpdate>) {
          return keyword(f, f == Format::Unicode ? "∀" : "forall") + sp + p.binders(c.binders) + "." + sp +
                 p.term(c.guard, kImplies + 1) + (f == Format::Text ? " ==> " : f == Format::Unicode ? " ⇒ " : " \\Rightarrow ") +
                 p.term(c.target) + assign + p.term(c.value);
        } else if constexpr (std::is_same_v<T, gcl::Assert>) {
          return keyword(f, "assert") + sp + p.term(c.condition);
        } else if constexpr (std::is_same_v<T, gcl::HoleIntro>) {
          std::string out = keyword(f, "hole");
          for (std::size_t i = 0; i < c.holes.size(); ++i)
            out += (i > 0 ? ", " : sp) + p.hole(c.holes[i].name) + ": " + p.sortText(c.holes[i].sort);
          return out;
        } else if constexpr (std::is_same_v<T, gcl::Call>) {
          return p.name(c.action) + "(" + printTerms(p, c.args) + ")";
        } else if constexpr (std::is_same_v<T, gcl::Cut>) {
          return f == Format::Latex ? "\\{" + p.term(c.condition) + "\\}" : "{" + p.term(c.condition) + "}";
        } else if constexpr (std::is_same_v<T, gcl::Havoc>) {
          return printTerms(p, c.targets) + assign + p.name(c.procedure) + "(" + printTerms(p, c.args) + ")";
        } else if constexpr (std::is_same_v<T, gcl::If>) {
          return keyword(f, "if") + sp + printGuarded(c.branches, f) + sp + keyword(f, "fi");
        } else {
          return keyword(f, "do") + sp + printGuarded(c.branches, f) + sp + keyword(f, "od");
        }
      },
      command.node);
}

std::string print(const gcl::Block& block, Format f) {
  if (block.empty()) return keyword(f, "skip");
  std::string out;
  // TeX breaks math only after an operator or relation, never after `;`: allow it there.
  const char* separator = f == Format::Latex ? ";\\allowbreak\\ " : "; ";
  for (std::size_t i = 0; i < block.size(); ++i) out += (i > 0 ? separator : "") + print(block[i], f);
  return out;
}

}  // namespace tampc::wp
