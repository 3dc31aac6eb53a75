#pragma once
// Diagnostics: every phase reports through one Diagnostics object, which renders
// `file:line:col: error: message [E0204]`, the source line and a `^~~~` under the span.
// Messages start lowercase, have no trailing period and put code in backticks.
#include <fmt/format.h>

#include <cstddef>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

#include "frontend/source.h"

namespace tampc::frontend {

enum class DiagKind {
#define TAMPC_DIAG(name, code, severity, summary) name,
#include "frontend/diagnostic_kinds.def"
#undef TAMPC_DIAG
};

enum class Severity { Error, Warning, Note };

struct DiagInfo {
  DiagKind kind;
  std::string_view code;
  Severity severity;
  std::string_view summary;
};

const DiagInfo& diagInfo(DiagKind kind);
const std::vector<DiagInfo>& allDiagnostics();

struct Diagnostic {
  DiagKind kind;
  Severity severity;
  Span span;
  std::string message;
  struct Note {
    Span span;
    std::string message;
  };
  std::vector<Note> notes;
};

class Diagnostics {
 public:
  // Diagnostics are printed to `out` as they are reported (nothing is lost if a later phase
  // stops early) and kept for tests. After `errorLimit` errors only a count is kept.
  Diagnostics(const SourceManager& sources, std::ostream& out, std::size_t errorLimit = 100);
  ~Diagnostics();
  Diagnostics(const Diagnostics&) = delete;
  Diagnostics& operator=(const Diagnostics&) = delete;

  // Prints the last diagnostic with its notes; call before writing anything else to `out`.
  void flush();

  template <typename... Args>
  Diagnostic& error(DiagKind kind, Span span, fmt::format_string<Args...> format, Args&&... args) {
    return report(kind, span, fmt::format(format, std::forward<Args>(args)...));
  }
  // Adds a note to the most recent diagnostic ("previous definition is here").
  template <typename... Args>
  void note(Span span, fmt::format_string<Args...> format, Args&&... args) {
    addNote(span, fmt::format(format, std::forward<Args>(args)...));
  }

  Diagnostic& report(DiagKind kind, Span span, std::string message);
  void addNote(Span span, std::string message);

  std::size_t errorCount() const { return errors_; }
  bool hasErrors() const { return errors_ > 0; }
  const std::vector<Diagnostic>& reported() const { return reported_; }
  const SourceManager& sources() const { return sources_; }

  // Renders one diagnostic exactly as the command line shows it.
  std::string render(const Diagnostic& diagnostic) const;

 private:
  std::string renderLine(std::string_view severity, Span span, std::string_view message,
                         std::string_view code) const;

  const SourceManager& sources_;
  std::ostream& out_;
  std::size_t errorLimit_;
  std::size_t errors_ = 0;
  bool limitReported_ = false;
  bool pending_ = false;  // the last diagnostic may still receive notes
  std::vector<Diagnostic> reported_;
  Diagnostic overflow_;   // receives reports beyond the limit, never printed
};

}  // namespace tampc::frontend
