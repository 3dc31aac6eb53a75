// Text -> AST for one file or one command-line fragment:
//   1. lex everything (the grammar turns every lexical mistake into a token of its own);
//   2. report lexical mistakes and stop, so the parser never sees them and cannot cascade;
//   3. bound the nesting depth by scanning the tokens, so neither ANTLR's recursive descent nor
//      our recursive passes can exhaust the C++ stack on hostile input;
//   4. parse, rewording ANTLR's messages in the language's terms;
//   5. build the AST only from an error-free parse tree.
#include <optional>
#include <set>

#include "frontend/frontend.h"
#include "frontend/parse_tree.h"

namespace tampc::frontend {

using tampc_generated::TampLexer;
using tampc_generated::TampParser;

namespace {

// Real nesting (brackets, blocks, prefix operators, quantifiers, the right-nested `==>`) counts
// levels: each is one more recursive call of ANTLR's descent and one more level of our passes.
// 256 levels is far beyond any hand-written outline.
constexpr std::size_t kMaxNesting = 256;
// A flat chain of left-associative operators (`a && b && c`, `1 + 2 + 3`) is a loop in ANTLR's
// descent, not a recursion, but it still makes a left-deep parse tree, AST and term, one level
// per operator, which the AST builder, the checker and wp's passes walk recursively. So chains
// have their own, larger limit: the operators of one expression (summed over the brackets open
// around it), kept well below the 20,000-term sum that crashes a later pass (docs/language.md,
// lexical structure; tests/golden/plan/flat_300_conjuncts.tp plans a 300-term chain).
constexpr std::size_t kMaxChain = 4096;

class TokenKinds {
 public:
  explicit TokenKinds(const antlr4::dfa::Vocabulary& vocabulary) {
    for (std::size_t type = 1; type <= vocabulary.getMaxTokenType(); ++type) {
      std::string literal = vocabulary.getLiteralName(type);
      if (literal.size() >= 2) byText_[literal.substr(1, literal.size() - 2)] = type;
    }
  }
  std::size_t type(const std::string& text) const { return byText_.at(text); }

 private:
  std::map<std::string, std::size_t> byText_;
};

const TokenKinds& tokenKinds(const antlr4::dfa::Vocabulary& vocabulary) {
  static const TokenKinds kinds(vocabulary);
  return kinds;
}

// Step 3: upper bounds of the parse tree's real nesting and of its flat chains, from the token
// stream alone. Per open bracket it keeps what the expression inside has opened so far: prefix
// operators (ending at the next binary operator: they bind tightest), quantifiers and `==>`
// (running to the end of the expression), and left-associative operators (the chain). A
// separator (`;`, `,`, `:=`, ...) ends the expression; the `,` between a quantifier's binders
// does not.
class NestingScanner {
 public:
  enum class Verdict { Fine, TooDeep, ChainTooLong };

  explicit NestingScanner(const TokenKinds& kinds) {
    for (const char* t : {"(", "{", "if", "do"}) opens_.insert(kinds.type(t));
    for (const char* t : {")", "}", "fi", "od"}) closes_.insert(kinds.type(t));
    for (const char* t : {";", ",", "->", "[]", ":=", "where", "requires", "ensures", "invariant",
                          "decreases"})
      separators_.insert(kinds.type(t));
    for (const char* t : {"*", "+", "-", "==", "!=", "<", "<=", ">", ">=", "&&", "||", "<==>"})
      leftAssociative_.insert(kinds.type(t));
    for (const char* t : {"(", "{", "if", "do", "!", "-", "*", "+", "==", "!=", "<", "<=", ">", ">=", "&&",
                          "||", "==>", "<==>", "forall", "exists", ".", "|"})
      operandNext_.insert(kinds.type(t));
    operandNext_.insert(separators_.begin(), separators_.end());
    minus_ = kinds.type("-");
    brace_ = kinds.type("{");
    not_ = kinds.type("!");
    implies_ = kinds.type("==>");
    rangeBar_ = kinds.type("|");
    dot_ = kinds.type(".");
    comma_ = kinds.type(",");
    quantifiers_ = {kinds.type("forall"), kinds.type("exists")};
  }

  // Feeds the next token.
  Verdict feed(const antlr4::Token& token) {
    const std::size_t type = token.getType();
    // `-` after an operand is binary, anywhere else (`- x`, `(-x`, `:= -1`) a prefix operator.
    const bool prefix = type == not_ || (type == minus_ && expectOperand_);
    Level& level = levels_.back();
    if (opens_.count(type)) {
      if (type == brace_) end(level);  // a block follows its statement's expression
      levels_.push_back(Level{});
      ++depth_;
    } else if (closes_.count(type)) {
      if (levels_.size() > 1) {
        end(levels_.back());
        levels_.pop_back();
        --depth_;
      }
    } else if (separators_.count(type) && !(type == comma_ && level.inBinders)) {
      end(level);
    } else if (prefix) {
      ++level.prefix;
      ++depth_;
    } else if (quantifiers_.count(type)) {
      ++level.open;
      ++depth_;
      level.inBinders = true;
    } else if (type == dot_) {
      level.inBinders = false;
    } else if (type == implies_ || type == rangeBar_) {  // `sum i: Int | ...` runs to the end, as `==>`
      endOperand(level);
      ++level.open;
      ++depth_;
    } else if (leftAssociative_.count(type)) {
      endOperand(level);
      ++level.chain;
      ++chain_;
    }
    expectOperand_ = operandNext_.count(type) > 0;
    if (depth_ > kMaxNesting) return Verdict::TooDeep;
    if (chain_ > kMaxChain) return Verdict::ChainTooLong;
    return Verdict::Fine;
  }

 private:
  struct Level {
    std::size_t prefix = 0;  // prefix operators applying to the operand being read
    std::size_t open = 0;    // quantifiers and `==>` running to the expression's end
    std::size_t chain = 0;   // left-associative operators
    bool inBinders = false;  // between `forall` and its `.`
  };
  void endOperand(Level& level) {
    depth_ -= level.prefix;
    level.prefix = 0;
  }
  void end(Level& level) {
    endOperand(level);
    depth_ -= level.open;
    chain_ -= level.chain;
    level = Level{};
  }

  std::set<std::size_t> opens_, closes_, separators_, leftAssociative_, operandNext_, quantifiers_;
  std::size_t minus_ = 0, brace_ = 0, not_ = 0, implies_ = 0, dot_ = 0, comma_ = 0, rangeBar_ = 0;
  std::vector<Level> levels_{Level{}};
  bool expectOperand_ = true;
  std::size_t depth_ = 0;  // open brackets + prefix operators, quantifiers and `==>` at every level
  std::size_t chain_ = 0;  // left-associative operators at every open level
};

bool startsStatement(const antlr4::atn::ATN& atn, std::size_t tokenType) {
  return atn.nextTokens(atn.ruleToStartState[TampParser::RuleSimpleStmt]).contains(tokenType) ||
         atn.nextTokens(atn.ruleToStartState[TampParser::RuleCompoundStmt]).contains(tokenType);
}

// Step 4: ANTLR reports "mismatched input 'x' expecting {';', '}'}"; we say
// "unexpected `x`; expected `;` or `}`", and name whole categories ("an expression").
class SyntaxErrorListener : public antlr4::BaseErrorListener {
 public:
  SyntaxErrorListener(FileId file, const OffsetMap& offsets, Diagnostics& diags)
      : file_(file), offsets_(offsets), diags_(diags) {}

  void syntaxError(antlr4::Recognizer* recognizer, antlr4::Token* offending, std::size_t, std::size_t,
                   const std::string&, std::exception_ptr) override {
    ++errors_;
    auto* parser = dynamic_cast<antlr4::Parser*>(recognizer);
    if (parser == nullptr || offending == nullptr) return;
    // ANTLR's recovery may report the same spot twice; one message per token is enough.
    if (static_cast<long>(offending->getTokenIndex()) == lastIndex_) return;
    lastIndex_ = static_cast<long>(offending->getTokenIndex());

    antlr4::misc::IntervalSet expectedSet = parser->getExpectedTokens();
    expectSeparatorOnly(expectedSet, *parser, offending);
    std::string expected = describeExpected(expectedSet, parser->getVocabulary());
    std::string found = describeToken(offending);
    const bool eof = offending->getType() == antlr4::Token::EOF;
    std::string message = !expected.empty() ? fmt::format("expected {} before {}", expected, found)
                          : eof             ? std::string("unexpected end of the file")
                                            : fmt::format("unexpected {}", found);
    // `--` is one token (it joins two bases in a world's `path`), so `--1` is no double negation.
    if (offending->getText() == "--") message += "; for a double negation write `- -` with a space";
    std::uint32_t begin = offsets_.byteOffset(offending->getStartIndex());
    std::uint32_t end = offending->getType() == antlr4::Token::EOF
                            ? begin
                            : offsets_.byteOffset(offending->getStopIndex() + 1);
    diags_.report(DiagKind::SyntaxError, Span{file_, begin, end}, std::move(message));
  }

  std::size_t errors() const { return errors_; }

 private:
  // A token that starts a statement where a statement list expects its `;` or its closer
  // follows a simple statement: the usual mistake is the forgotten `;`, so only that is named.
  // (After the last statement of a block ANTLR expects only the closer, because the final `;` is
  // optional.)
  static void expectSeparatorOnly(antlr4::misc::IntervalSet& expected, antlr4::Parser& parser,
                                  antlr4::Token* offending) {
    antlr4::ParserRuleContext* context = parser.getContext();
    bool endsStatementList =
        dynamic_cast<TampParser::BlockContext*>(context) || dynamic_cast<TampParser::StmtListContext*>(context) ||
        dynamic_cast<TampParser::GuardedCommandContext*>(context) ||
        dynamic_cast<TampParser::CompoundStmtContext*>(context) || dynamic_cast<TampParser::StmtsOnlyContext*>(context);
    if (!endsStatementList) return;
    if (startsStatement(parser.getATN(), offending->getType()))
      expected = antlr4::misc::IntervalSet::of(tokenKinds(parser.getVocabulary()).type(";"));
  }

  static std::string describeToken(antlr4::Token* token) {
    if (token->getType() == antlr4::Token::EOF) return "the end of the file";
    std::string text = token->getText();
    if (text.size() > 40) text = text.substr(0, 40) + "...";
    return fmt::format("`{}`", text);
  }

  static std::string describeExpected(const antlr4::misc::IntervalSet& set,
                                      const antlr4::dfa::Vocabulary& vocabulary) {
    std::set<std::string> literals;
    bool name = false, integer = false, hole = false, string = false, eof = false;
    for (std::size_t type : set.toList()) {
      if (type == antlr4::Token::EOF) { eof = true; continue; }
      if (type == TampLexer::ID) { name = true; continue; }
      if (type == TampLexer::INT) { integer = true; continue; }
      if (type == TampLexer::HOLE) { hole = true; continue; }
      if (type == TampLexer::STRING) { string = true; continue; }
      std::string literal = vocabulary.getLiteralName(type);
      if (literal.size() >= 2) literals.insert(literal.substr(1, literal.size() - 2));
    }
    std::vector<std::string> items;
    auto take = [&](std::initializer_list<const char*> group) {
      for (const char* word : group) literals.erase(word);
    };
    if (literals.count("state") && literals.count("action")) {
      items.push_back("a declaration");
      take({"import", "state", "predicate", "function", "axiom", "action", "outline", "program",
            "domain", "scene"});
    }
    if (literals.count("skip") && literals.count("foreach")) {
      items.push_back("a statement");
      take({"skip", "abort", "require", "forall", "foreach", "while", "before", "after", "if", "do"});
    }
    if (integer && hole) {
      items.push_back("an expression");
      integer = hole = name = false;
      take({"(", "!", "-", "true", "false", "none", "forall", "exists", "sum", "prod", "count", "min", "max"});
    }
    if (name) {
      items.push_back("a name");
      take({"in", "at", "of", "region", "area", "base", "slot", "path", "length", "crosses",
            "blocks", "robot", "object", "held", "waiting", "sum", "prod", "count", "min", "max"});
    }
    if (integer) items.push_back("an integer");
    if (hole) items.push_back("a `?hole`");
    if (string) items.push_back("a string in double quotes");
    for (const auto& literal : literals) items.push_back(fmt::format("`{}`", literal));
    if (eof && items.empty()) items.push_back("the end of the file");
    if (items.empty() || items.size() > 6) return {};
    std::string result = items[0];
    for (std::size_t i = 1; i < items.size(); ++i)
      result += (i + 1 == items.size() ? " or " : ", ") + items[i];
    return result;
  }

  FileId file_;
  const OffsetMap& offsets_;
  Diagnostics& diags_;
  std::size_t errors_ = 0;
  long lastIndex_ = -1;
};

// The tokens of the LL stage, which error recovery may repair.
class RepairableTokens : public antlr4::CommonTokenStream {
 public:
  using CommonTokenStream::CommonTokenStream;

  // Puts a `;` of type `separator` right before the current token, with no extent of its own.
  void insertBeforeCurrent(std::size_t separator) {
    lazyInit();
    antlr4::Token* next = _tokens[_p].get();
    auto inserted = std::make_unique<antlr4::CommonToken>(separator, ";");
    inserted->setLine(next->getLine());
    inserted->setCharPositionInLine(next->getCharPositionInLine());
    inserted->setStartIndex(next->getStartIndex());
    inserted->setStopIndex(next->getStartIndex() - 1);
    _tokens.insert(_tokens.begin() + static_cast<std::ptrdiff_t>(_p), std::move(inserted));
    for (std::size_t i = _p; i < _tokens.size(); ++i)
      static_cast<antlr4::WritableToken*>(_tokens[i].get())->setTokenIndex(i);
  }
};

// ANTLR's recovery, plus one repair: a statement that starts where a statement list wanted its
// `;` is reported once, as the missing `;`, and the `;` is put back, so the list goes on with that
// statement. Without it, ANTLR would leave the list there and report the enclosing `fi`, `od` or
// `[]` as unexpected too.
class SeparatorRepair : public antlr4::DefaultErrorStrategy {
 public:
  explicit SeparatorRepair(RepairableTokens& tokens) : tokens_(tokens) {}

  void sync(antlr4::Parser* parser) override {
    if (!inErrorRecoveryMode(parser) && repairs_ < kMaxRepairs && separatorForgotten(*parser)) {
      ++repairs_;
      parser->notifyErrorListeners(parser->getCurrentToken(), "missing `;`", nullptr);
      tokens_.insertBeforeCurrent(tokenKinds(parser->getVocabulary()).type(";"));
    }
    DefaultErrorStrategy::sync(parser);
  }

 private:
  // Each repair renumbers the tokens after it; past this many, plain recovery is good enough.
  static constexpr int kMaxRepairs = 100;

  static bool separatorForgotten(antlr4::Parser& parser) {
    const antlr4::atn::ATN& atn = parser.getATN();
    antlr4::atn::ATNState* state = atn.states[parser.getState()];
    if (state->ruleIndex != TampParser::RuleStmtList) return false;
    std::size_t next = parser.getTokenStream()->LA(1);
    antlr4::misc::IntervalSet expected = atn.nextTokens(state);
    return expected.contains(tokenKinds(parser.getVocabulary()).type(";")) && !expected.contains(next) &&
           startsStatement(atn, next);
  }

  RepairableTokens& tokens_;
  int repairs_ = 0;
};

// Lexer errors cannot happen (BAD_CHAR matches any character), but ANTLR's default listener
// would print to the console if one did; this one stays silent.
class SilentListener : public antlr4::BaseErrorListener {
  void syntaxError(antlr4::Recognizer*, antlr4::Token*, std::size_t, std::size_t, const std::string&,
                   std::exception_ptr) override {}
};

// Owns everything one parse needs, so that the parse tree (owned by the parser) lives as long
// as the builder uses it.
class ParseSession {
 public:
  ParseSession(FileId file, const SourceManager& sources, Diagnostics& diags)
      : file_(file),
        text_(sources.file(file).text()),
        offsets_(text_),
        diags_(diags),
        input_(text_),
        lexer_(&input_),
        tokens_(&lexer_),
        parser_(&tokens_),
        listener_(file, offsets_, diags) {
    lexer_.removeErrorListeners();
    lexer_.addErrorListener(&silent_);
    parser_.removeErrorListeners();
  }

  // Steps 1-3 in one pass. Hostile input (a 10 MB line of operators) is rejected at its first
  // too-deep token, so the tokens kept are at most those up to it; the parser reads the kept
  // tokens rather than lexing the text again (lexing, with the lexer's DFA still cold, was a
  // third of parsing the stdlib and an outline; bench/README.md, session 6). After a lexical
  // mistake no token is kept: the text is not parsed. False when the text must not be parsed.
  bool prepare() {
    NestingScanner nesting(tokenKinds(parser_.getVocabulary()));
    bool clean = true;
    std::vector<std::unique_ptr<antlr4::Token>> kept;
    for (;;) {
      std::unique_ptr<antlr4::Token> token = lexer_.nextToken();
      if (token->getType() == antlr4::Token::EOF) {
        kept.push_back(std::move(token));
        break;
      }
      Span where{file_, offsets_.byteOffset(token->getStartIndex()),
                 offsets_.byteOffset(token->getStopIndex() + 1)};
      switch (token->getType()) {
        case TampLexer::BAD_CHAR:
          diags_.error(DiagKind::UnexpectedCharacter, where, "unexpected character `{}`", printable(token->getText()));
          clean = false;
          break;
        case TampLexer::UNTERMINATED_COMMENT:
          where.end = where.begin + 2;
          diags_.error(DiagKind::UnterminatedComment, where, "`/*` comment is never closed with `*/`");
          clean = false;
          break;
        case TampLexer::UNTERMINATED_STRING:
          diags_.error(DiagKind::UnterminatedString, where, "string is not closed before the end of the line");
          clean = false;
          break;
        default:
          if (!clean) break;
          switch (nesting.feed(*token)) {
            case NestingScanner::Verdict::Fine: kept.push_back(std::move(token)); break;
            case NestingScanner::Verdict::TooDeep:
              diags_.error(DiagKind::NestingTooDeep, where,
                           "brackets and operators nest more than {} levels deep here; split the expression",
                           kMaxNesting);
              return false;
            case NestingScanner::Verdict::ChainTooLong:
              diags_.error(DiagKind::NestingTooDeep, where,
                           "an expression chains more than {} operators here; split it into named parts", kMaxChain);
              return false;
          }
      }
    }
    if (!clean) return false;
    lexed_.emplace(std::move(kept));
    tokens_.setTokenSource(&*lexed_);
    return true;
  }

  // Step 4 in two stages, the usual ANTLR recipe: SLL prediction never falls back to full-context
  // LL and is several times faster on a cold start, which is every run of a command-line tool;
  // it is exact whenever it succeeds. Only a file it rejects (a syntax error, or a rare
  // construct SLL cannot decide) is parsed again with full LL, error recovery and our messages.
  template <typename Context>
  Context* parse(Context* (TampParser::*rule)()) {
    auto* interpreter = parser_.getInterpreter<antlr4::atn::ParserATNSimulator>();
    parser_.removeErrorListeners();
    parser_.setErrorHandler(std::make_shared<antlr4::BailErrorStrategy>());
    interpreter->setPredictionMode(antlr4::atn::PredictionMode::SLL);
    try {
      return (parser_.*rule)();
    } catch (const antlr4::ParseCancellationException&) {
    }
    parser_.reset();
    parser_.addErrorListener(&listener_);
    parser_.setErrorHandler(std::make_shared<SeparatorRepair>(tokens_));
    interpreter->setPredictionMode(antlr4::atn::PredictionMode::LL);
    return (parser_.*rule)();
  }
  bool parsedCleanly() const { return listener_.errors() == 0; }
  AstBuilder builder() { return AstBuilder(file_, offsets_, diags_); }

 private:
  static std::string printable(const std::string& text) {
    std::string result;
    for (unsigned char c : text) {
      if (c < 0x20 || c == 0x7f) result += fmt::format("\\x{:02x}", c);
      else result.push_back(static_cast<char>(c));
    }
    return result;
  }

  FileId file_;
  const std::string& text_;
  OffsetMap offsets_;
  Diagnostics& diags_;
  antlr4::ANTLRInputStream input_;
  TampLexer lexer_;
  std::optional<antlr4::ListTokenSource> lexed_;  // the tokens of prepare(), which the parser reads
  RepairableTokens tokens_;
  TampParser parser_;
  SilentListener silent_;
  SyntaxErrorListener listener_;
};

// Text given on the command line has no file; register it under a descriptive name so that its
// diagnostics still point at a line and column.
FileId registerFragment(const std::string& origin, const std::string& text, SourceManager& sources,
                        Diagnostics& diags) {
  FileId file = sources.add(origin, text);
  return checkText(file, sources, diags) ? file : kNoFile;
}

}  // namespace

bool checkText(FileId file, const SourceManager& sources, Diagnostics& diags) {
  const std::string& text = sources.file(file).text();
  auto at = [&](std::size_t offset) {
    return Span{file, static_cast<std::uint32_t>(offset), static_cast<std::uint32_t>(offset + 1)};
  };
  std::size_t nul = text.find('\0');
  std::size_t invalid = firstInvalidUtf8(text);
  if (nul != std::string::npos) diags.error(DiagKind::NulByte, at(nul), "a NUL byte in a source file");
  if (invalid != std::string::npos)
    diags.error(DiagKind::InvalidUtf8, at(invalid), "a byte that is not valid UTF-8; source files are UTF-8 text");
  return nul == std::string::npos && invalid == std::string::npos;
}

ast::Module parseModule(FileId file, const SourceManager& sources, Diagnostics& diags) {
  ast::Module module;
  module.file = file;
  if (!checkText(file, sources, diags)) return module;
  ParseSession session(file, sources, diags);
  if (!session.prepare()) return module;
  auto* tree = session.parse(&TampParser::file);
  if (!session.parsedCleanly()) return module;
  return session.builder().buildFile(*tree);
}

namespace {

// The common path of the command-line fragments: register, check, parse with `rule`, and hand
// the error-free tree to `build`, whose result is kept only if building reported nothing.
template <typename Context, typename Build>
auto parseFragment(const std::string& origin, const std::string& text, SourceManager& sources,
                   Diagnostics& diags, Context* (TampParser::*rule)(), Build build)
    -> std::optional<decltype(build(std::declval<AstBuilder&>(), std::declval<Context&>()))> {
  FileId file = registerFragment(origin, text, sources, diags);
  if (file == kNoFile) return std::nullopt;
  ParseSession session(file, sources, diags);
  if (!session.prepare()) return std::nullopt;
  Context* tree = session.parse(rule);
  if (!session.parsedCleanly()) return std::nullopt;
  std::size_t before = diags.errorCount();
  AstBuilder builder = session.builder();
  auto result = build(builder, *tree);
  if (diags.errorCount() != before) return std::nullopt;
  return result;
}

}  // namespace

std::optional<ast::Block> parseStatements(const std::string& origin, const std::string& text,
                                          SourceManager& sources, Diagnostics& diags) {
  return parseFragment(origin, text, sources, diags, &TampParser::stmtsOnly,
                       [](AstBuilder& b, TampParser::StmtsOnlyContext& c) { return b.buildStmtList(*c.stmtList()); });
}

ast::ExprPtr parseExpression(const std::string& origin, const std::string& text, SourceManager& sources,
                             Diagnostics& diags) {
  auto expr = parseFragment(origin, text, sources, diags, &TampParser::exprOnly,
                            [](AstBuilder& b, TampParser::ExprOnlyContext& c) { return b.buildExpr(*c.expr()); });
  return expr ? std::move(*expr) : nullptr;
}

std::optional<std::vector<ast::DeclPtr>> parseVariables(const std::string& origin, const std::string& text,
                                                        SourceManager& sources, Diagnostics& diags) {
  return parseFragment(origin, text, sources, diags, &TampParser::variablesOnly,
                       [](AstBuilder& b, TampParser::VariablesOnlyContext& c) {
                         std::vector<ast::DeclPtr> out;
                         for (auto* v : c.programVar()) out.push_back(b.buildVariable(*v));
                         return out;
                       });
}

std::optional<std::vector<ast::Binder>> parseBinders(const std::string& origin, const std::string& text,
                                                     SourceManager& sources, Diagnostics& diags) {
  return parseFragment(origin, text, sources, diags, &TampParser::bindersOnly,
                       [](AstBuilder& b, TampParser::BindersOnlyContext& c) {
                         return c.binders() ? b.buildBinders(*c.binders()) : std::vector<ast::Binder>{};
                       });
}

}  // namespace tampc::frontend
