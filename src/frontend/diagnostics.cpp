#include "frontend/diagnostics.h"

#include <algorithm>
#include <ostream>

namespace tampc::frontend {

const std::vector<DiagInfo>& allDiagnostics() {
  static const std::vector<DiagInfo> infos = {
#define TAMPC_DIAG(name, code, severity, summary) {DiagKind::name, code, Severity::severity, summary},
#include "frontend/diagnostic_kinds.def"
#undef TAMPC_DIAG
  };
  return infos;
}

const DiagInfo& diagInfo(DiagKind kind) { return allDiagnostics()[static_cast<std::size_t>(kind)]; }

Diagnostics::Diagnostics(const SourceManager& sources, std::ostream& out, std::size_t errorLimit)
    : sources_(sources), out_(out), errorLimit_(errorLimit) {}

Diagnostics::~Diagnostics() { flush(); }

Diagnostic& Diagnostics::report(DiagKind kind, Span span, std::string message) {
  flush();
  const DiagInfo& info = diagInfo(kind);
  if (info.severity == Severity::Error) {
    ++errors_;
    if (errors_ > errorLimit_) {
      if (!limitReported_) {
        limitReported_ = true;
        const DiagInfo& limit = diagInfo(DiagKind::TooManyErrors);
        out_ << fmt::format("tampc: error: more than {} errors; stopping here [{}]\n", errorLimit_,
                            limit.code);
      }
      overflow_ = Diagnostic{kind, info.severity, span, std::move(message), {}};
      return overflow_;
    }
  }
  reported_.push_back(Diagnostic{kind, info.severity, span, std::move(message), {}});
  pending_ = true;
  return reported_.back();
}

void Diagnostics::addNote(Span span, std::string message) {
  if (!pending_) return;  // the diagnostic it belongs to was suppressed by the limit
  reported_.back().notes.push_back(Diagnostic::Note{span, std::move(message)});
}

void Diagnostics::flush() {
  if (!pending_) return;
  pending_ = false;
  out_ << render(reported_.back());
  out_.flush();
}

namespace {

// Length of the UTF-8 sequence starting at `text[i]`, or 0 when the bytes there are not valid
// UTF-8; the renderer prints such bytes as `?` so that a diagnostic is itself valid text.
std::size_t utf8SequenceLength(std::string_view text, std::size_t i) {
  auto byte = static_cast<unsigned char>(text[i]);
  std::size_t length = byte < 0x80 ? 1 : (byte >> 5) == 0x6 ? 2 : (byte >> 4) == 0xE ? 3 : (byte >> 3) == 0x1E ? 4 : 0;
  if (length == 0 || i + length > text.size()) return 0;
  for (std::size_t k = 1; k < length; ++k)
    if ((static_cast<unsigned char>(text[i + k]) & 0xC0) != 0x80) return 0;
  return length;
}

constexpr std::size_t kContextBefore = 60;   // bytes of a long line shown before the caret
constexpr std::size_t kContextAfter = 100;   // and after it

}  // namespace

std::string Diagnostics::renderLine(std::string_view severity, Span span, std::string_view message,
                                    std::string_view code) const {
  std::string suffix = code.empty() ? std::string() : fmt::format(" [{}]", code);
  if (!span.valid()) return fmt::format("tampc: {}: {}{}\n", severity, message, suffix);

  const SourceFile& file = sources_.file(span.file);
  LineCol start = file.lineCol(span.begin);
  std::string result = fmt::format("{}:{}:{}: {}: {}{}\n", file.path(), start.line, start.column,
                                   severity, message, suffix);
  std::string_view line = file.lineText(start.line);
  std::size_t column = start.column - 1;
  std::size_t spanEnd = span.end > span.begin ? column + (span.end - span.begin) : column + 1;

  // Show a window of a very long line, so a 10 MB line gives a readable diagnostic.
  std::size_t from = column > kContextBefore ? column - kContextBefore : 0;
  std::size_t to = std::min(line.size(), column + kContextAfter);
  while (from > 0 && (static_cast<unsigned char>(line[from]) & 0xC0) == 0x80) --from;

  std::string shown = from > 0 ? "..." : "";
  std::string marker(shown.size(), ' ');
  for (std::size_t i = from; i < to;) {
    std::size_t length = utf8SequenceLength(line, i);
    char c = line[i];
    bool printable = length > 1 || (length == 1 && (c == '\t' || (c >= 0x20 && c != 0x7f)));
    if (printable) shown.append(line.substr(i, length)); else shown.push_back('?');
    char mark = i < column ? (c == '\t' ? '\t' : ' ') : i == column ? '^' : i < spanEnd ? '~' : '\0';
    if (mark != '\0') marker.push_back(mark);
    i += length == 0 ? 1 : length;
  }
  if (to < line.size()) shown += "...";
  if (column >= to) marker.push_back('^');  // the span starts at the end of the line
  result += fmt::format("{}\n{}\n", shown, marker);
  return result;
}

std::string Diagnostics::render(const Diagnostic& diagnostic) const {
  std::string_view severity = diagnostic.severity == Severity::Warning ? "warning" : "error";
  std::string result =
      renderLine(severity, diagnostic.span, diagnostic.message, diagInfo(diagnostic.kind).code);
  for (const auto& note : diagnostic.notes) result += renderLine("note", note.span, note.message, "");
  return result;
}

}  // namespace tampc::frontend
