#pragma once
// The frontend's entry points. The pipeline, in order:
//   1. read the file (file errors: E00xx)
//   2. lex + parse into our AST (parser.cpp, ast_builder.cpp; syntax errors: E01xx)
//   3. load imports recursively, dependencies first (E0208, E0209)
//   4. resolve names and check sorts over the whole unit (checker.cpp; E02xx)
// Each step runs even after errors in earlier files, but checking stops when parsing failed,
// so a syntax error is never followed by a cascade of name errors.
#include <optional>
#include <string>
#include <vector>

#include "frontend/ast.h"
#include "frontend/diagnostics.h"

namespace tampc::frontend {

struct LoadOptions {
  std::vector<std::string> includeDirs;  // `-I DIR`, searched after the importing file's folder
  std::string bundledRoot;               // the folder that holds `stdlib/` (the install prefix)
};

// Reads a file into the source manager; reports E0001/E0002/E0003/E0004 and returns nothing when
// the file cannot be used.
std::optional<FileId> readSource(const std::string& path, SourceManager& sources, Diagnostics& diags,
                                 Span importedFrom = {});

// Checks that a file is text the lexer can take: UTF-8 without NUL bytes (E0003, E0004).
// parseModule calls it; the world loader calls it for thesis-format files.
bool checkText(FileId file, const SourceManager& sources, Diagnostics& diags);

// Parses one file. Always returns a module; parts that did not parse become error nodes.
ast::Module parseModule(FileId file, const SourceManager& sources, Diagnostics& diags);

// Parse pieces of text given on the command line (registered as pseudo-files named `origin`).
std::optional<ast::Block> parseStatements(const std::string& origin, const std::string& text,
                                          SourceManager& sources, Diagnostics& diags);
ast::ExprPtr parseExpression(const std::string& origin, const std::string& text,
                             SourceManager& sources, Diagnostics& diags);
// `x: Int, b: Bool, a: Int -> Int` (`tampc wp --decl`): one `state` declaration per name.
std::optional<std::vector<ast::DeclPtr>> parseVariables(const std::string& origin, const std::string& text,
                                                        SourceManager& sources, Diagnostics& diags);
std::optional<std::vector<ast::Binder>> parseBinders(const std::string& origin, const std::string& text,
                                                     SourceManager& sources, Diagnostics& diags);

// Steps 1-4 for a root file. Returns nothing only if the root file itself could not be read.
std::optional<ast::Unit> loadUnit(const std::string& path, SourceManager& sources, Diagnostics& diags,
                                  const LoadOptions& options);

// Steps 1-3 from a file already read: it and every file it imports (by the same search path,
// cycle and error rules), parsed, imports before their importers, the root last; names are not
// checked. The world loader reads world files so.
ast::Unit parseWithImports(FileId root, SourceManager& sources, Diagnostics& diags, const LoadOptions& options);

// Step 4 alone (for units assembled by hand in tests).
void checkUnit(ast::Unit& unit, Diagnostics& diags);

// A canonical, readable tree with `line:col-line:col` spans (`tampc parse --dump-ast`).
std::string dumpAst(const ast::Module& module, const SourceManager& sources);

}  // namespace tampc::frontend
