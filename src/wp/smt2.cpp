#include "wp/smt2.h"

#include <algorithm>
#include <cctype>
#include <set>
#include <stdexcept>

#include "wp/defined.h"
#include "wp/range.h"

namespace tampc::wp {

namespace {

bool reserved(const std::string& name) {
  static const std::set<std::string> words = {
      "and", "or", "not", "=>", "ite", "true", "false", "distinct", "let", "forall", "exists", "match", "par",
      "as", "xor", "div", "mod", "abs", "select", "store", "Int", "Bool", "Real", "Array", "assert",
      "check-sat", "push", "pop", "declare-fun", "define-fun", "declare-sort", "to_real", "to_int", "is_int",
      "NUMERAL", "DECIMAL", "STRING", "BINARY", "HEXADECIMAL"};
  return words.count(name) > 0;
}

// A simple symbol of SMT-LIB, or one that needs quoting: a reserved word, or a name with other
// characters (`initial(loc)`, wp/initial.h).
bool simple(const std::string& name) {
  static const std::string extra = "~!@$%^&*_-+=<>.?/";
  return std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || extra.find(c) != std::string::npos;
  });
}

std::string symbol(const std::string& name) { return reserved(name) || !simple(name) ? "|" + name + "|" : name; }

std::string smtSort(Sort s) {
  switch (s.base) {
    case BaseSort::Int: return "Int";
    case BaseSort::Bool: return "Bool";
    default: return frontend::ast::sortName(Sort{s.base, false});
  }
}

std::string noneName(Sort s) { return "|none:" + smtSort(s) + "|"; }

std::string nary(const char* op, const std::vector<Term>& args) {
  std::string out = std::string("(") + op;
  for (const auto& a : args) out += " " + smt2Term(a);
  return out + ")";
}

struct Declarations {
  std::vector<std::string> sorts;
  std::vector<std::string> lines;
  std::set<std::string> seen;

  void sort(Sort s) {
    if (s.base == BaseSort::Int || s.base == BaseSort::Bool) return;
    std::string name = smtSort(s);
    if (std::find(sorts.begin(), sorts.end(), name) == sorts.end()) sorts.push_back(name);
  }

  void fun(const std::string& printed, const std::vector<Sort>& args, Sort result) {
    if (!seen.insert(printed).second) return;
    for (const auto& a : args) sort(a);
    sort(result);
    std::string domain;
    for (std::size_t i = 0; i < args.size(); ++i) domain += (i > 0 ? " " : "") + smtSort(args[i]);
    lines.push_back("(declare-fun " + printed + " (" + domain + ") " + smtSort(result) + ")");
  }

  void collect(const Term& t) {
    for (const auto& v : freeVars(t)) fun(symbol(v.name), {}, v.sort);
    collectSymbols(t);
  }

  // What `t` applies (and its holes), not its free variables: a definition's are its parameters.
  void collectSymbols(const Term& t) {
    for (const auto& h : holes(t)) fun(symbol("?" + h.name), {}, h.sort);
    walk(t, [&](const Term& s) {
      if (s.kind() == Kind::App) {
        std::vector<Sort> args;
        for (const auto& a : s.args()) args.push_back(a.sort());
        fun(symbol(s.name()), args, s.sort());
      } else if (s.kind() == Kind::NoneConst) {
        fun(noneName(s.sort()), {}, s.sort());
      }
      for (const auto& b : s.binders()) sort(b.sort);
      return true;
    });
  }
};

}  // namespace

std::string smt2Term(const Term& t) {
  switch (t.kind()) {
    case Kind::IntConst: {
      // SMT-LIB has no negative literals; the magnitude is computed unsigned so INT64_MIN works.
      std::int64_t v = t.intValue();
      if (v >= 0) return std::to_string(v);
      return "(- " + std::to_string(0ULL - static_cast<unsigned long long>(v)) + ")";
    }
    case Kind::BoolConst: return t.boolValue() ? "true" : "false";
    case Kind::NoneConst: return noneName(t.sort());
    case Kind::Var: return symbol(t.name());
    case Kind::Hole: return symbol("?" + t.name());
    case Kind::App: return t.arity() == 0 ? symbol(t.name()) : nary(symbol(t.name()).c_str(), t.args());
    case Kind::Ite: return nary("ite", t.args());
    case Kind::Not: return nary("not", t.args());
    case Kind::And: return t.arity() == 0 ? "true" : nary("and", t.args());
    case Kind::Or: return t.arity() == 0 ? "false" : nary("or", t.args());
    case Kind::Implies: return nary("=>", t.args());
    case Kind::Iff:
    case Kind::Eq: return nary("=", t.args());
    case Kind::Ne: return "(not " + nary("=", t.args()) + ")";
    case Kind::Lt: return nary("<", t.args());
    case Kind::Le: return nary("<=", t.args());
    case Kind::Gt: return nary(">", t.args());
    case Kind::Ge: return nary(">=", t.args());
    case Kind::Add: return nary("+", t.args());
    case Kind::Sub: return nary("-", t.args());
    case Kind::Mul: return nary("*", t.args());
    case Kind::Neg: return nary("-", t.args());
    // SMT-LIB's `div` and `mod` are Euclidean already; a zero divisor is ruled out by the
    // definedness conjuncts explicitDefinedness adds.
    case Kind::Div: return nary("div", t.args());
    case Kind::Mod: return nary("mod", t.args());
    case Kind::Forall:
    case Kind::Exists: {
      std::string out = t.kind() == Kind::Forall ? "(forall (" : "(exists (";
      for (std::size_t i = 0; i < t.binders().size(); ++i)
        out += (i > 0 ? " (" : "(") + symbol(t.binders()[i].name) + " " + smtSort(t.binders()[i].sort) + ")";
      return out + ") " + smt2Term(t.body()) + ")";
    }
    case Kind::Lambda:
    case Kind::Sum:
    case Kind::Prod:
    case Kind::Count:
    case Kind::Min:
    case Kind::Max:
      // smt2Script replaces them by calls of their functions (wp/range.h) before printing.
      throw std::logic_error("smt2Term: a range quantifier outside smt2Script");
  }
  return "";
}

std::string smt2Script(const std::vector<Term>& givenAxioms, const std::vector<NamedFormula>& given,
                       const std::string& comment) {
  // The formulas as `tampc wp --check` decides them (smt/validity.h): definedness explicit,
  // Int as ℤ.
  std::vector<Term> axioms;
  for (const auto& a : givenAxioms) axioms.push_back(explicitDefinedness(a, Arithmetic::Mathematical));
  std::vector<NamedFormula> formulas = given;
  for (auto& f : formulas) {
    Term facts = freeNameFacts(f.formula, Arithmetic::Mathematical);
    Term encoded = explicitDefinedness(f.formula, Arithmetic::Mathematical);
    if (!facts.isTrue()) encoded = f.mode == Smt2Mode::Valid ? implies(facts, encoded) : mkAnd(facts, encoded);
    f.formula = encoded;
  }
  // Range quantifiers become calls of recursive functions, the same that --check defines.
  RangeFunctions ranges;
  for (auto& a : axioms) a = ranges.abstract(a);
  for (auto& f : formulas) f.formula = ranges.abstract(f.formula);
  Declarations decls;
  for (const auto& d : ranges.definitions()) decls.seen.insert(symbol(d.name));
  for (const auto& a : axioms) decls.collect(a);
  for (const auto& f : formulas) decls.collect(f.formula);
  for (const auto& d : ranges.definitions()) {
    for (const auto& p : d.params) decls.sort(p.sort);
    decls.collectSymbols(d.body);
  }

  std::string out;
  if (!comment.empty()) out += "; " + comment + "\n";
  for (const auto& s : decls.sorts) out += "(declare-sort " + s + " 0)\n";
  for (const auto& line : decls.lines) out += line + "\n";
  for (const auto& d : ranges.definitions()) {
    std::string params;
    for (const auto& p : d.params) params += (params.empty() ? "(" : " (") + symbol(p.name) + " " + smtSort(p.sort) + ")";
    out += "(define-fun-rec " + symbol(d.name) + " (" + params + ") " + smtSort(d.result) + " " + smt2Term(d.body) + ")\n";
  }
  for (const auto& a : axioms) out += "(assert " + smt2Term(a) + ")\n";
  for (const auto& f : formulas) out += "(define-fun " + symbol(f.name) + " () Bool " + smt2Term(f.formula) + ")\n";
  if (formulas.size() == 1 && formulas.front().mode == Smt2Mode::Satisfiable)
    return out + "(assert " + symbol(formulas.front().name) + ")\n(check-sat)\n";
  for (const auto& f : formulas) {
    std::string claim = f.mode == Smt2Mode::Valid ? "(not " + symbol(f.name) + ")" : symbol(f.name);
    out += "(echo \"" + f.name + "\")\n(push)\n(assert " + claim + ")\n(check-sat)\n(pop)\n";
  }
  return out;
}

}  // namespace tampc::wp
