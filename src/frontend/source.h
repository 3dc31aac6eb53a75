#pragma once
// Source files and spans. Every AST node, world entity and diagnostic points back into a
// SourceFile through a Span, so that any error found in any phase can name `file:line:col`.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tampc::frontend {

using FileId = std::uint32_t;
inline constexpr FileId kNoFile = 0;

// A half-open byte range [begin, end) in one file. A default Span means "no location"
// (built-in entities, command-line arguments).
struct Span {
  FileId file = kNoFile;
  std::uint32_t begin = 0;
  std::uint32_t end = 0;

  bool valid() const { return file != kNoFile; }
  bool operator==(const Span&) const = default;
  // The smallest span covering both (same file); used to give compound nodes their extent.
  static Span cover(Span a, Span b);
};

struct LineCol {
  std::uint32_t line = 1;    // 1-based
  std::uint32_t column = 1;  // 1-based, in bytes
};

class SourceFile {
 public:
  SourceFile(std::string path, std::string text);

  const std::string& path() const { return path_; }
  const std::string& text() const { return text_; }
  LineCol lineCol(std::uint32_t offset) const;
  std::string_view lineText(std::uint32_t line) const;  // without the line terminator
  std::uint32_t lineCount() const { return static_cast<std::uint32_t>(lineStarts_.size()); }

 private:
  std::string path_;
  std::string text_;
  std::vector<std::uint32_t> lineStarts_;
};

// Owns every file read in one run; FileIds index into it (0 is reserved for "no file").
class SourceManager {
 public:
  FileId add(std::string path, std::string text);
  const SourceFile& file(FileId id) const { return *files_.at(id - 1); }
  std::optional<FileId> find(std::string_view path) const;

 private:
  std::vector<std::unique_ptr<SourceFile>> files_;
};

// Offset of the first byte that does not belong to a well-formed UTF-8 sequence (RFC 3629: no
// overlong forms, no surrogates, nothing above U+10FFFF), or npos.
std::size_t firstInvalidUtf8(std::string_view text);

}  // namespace tampc::frontend
