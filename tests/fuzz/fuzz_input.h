#pragma once
// What every fuzz target shares (docs/fuzzing.md): splitting one fuzz input into the several
// texts an entry point takes, and a diagnostics sink.
//
// A target that needs more than one text (a domain and a scene; `--stmt`, `--post`, `--decl`)
// reads them from one input separated by lines holding only `%%`, a line no input language
// accepts, so a corpus file stays readable and the fuzzer can cut and splice the parts.
// Diagnostics are rendered as the command line renders them (the caret code runs too) and then
// dropped, since printing thousands of them a second would only slow the fuzzer; with
// TAMPC_FUZZ_VERBOSE=1 they go to stderr, which is how a finding is read (docs/fuzzing.md).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <ostream>
#include <streambuf>
#include <string>
#include <vector>

namespace tampc::fuzz {

inline std::vector<std::string> splitInput(const std::uint8_t* data, std::size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> parts;
  const std::string separator = "\n%%\n";
  std::size_t start = 0;
  for (std::size_t at; (at = text.find(separator, start)) != std::string::npos; start = at + separator.size())
    parts.push_back(text.substr(start, at - start + 1));  // keeps the part's last newline
  parts.push_back(text.substr(start));
  return parts;
}

// A stream buffer that accepts everything and keeps nothing.
class NullBuffer : public std::streambuf {
 protected:
  int overflow(int c) override { return c == traits_type::eof() ? 0 : c; }
  std::streamsize xsputn(const char*, std::streamsize n) override { return n; }
};

inline bool verbose() {
  static const bool on = [] {
    const char* v = std::getenv("TAMPC_FUZZ_VERBOSE");
    return v != nullptr && *v != '\0' && *v != '0';
  }();
  return on;
}

// Where a target's diagnostics go: stderr when verbose, else nowhere.
std::ostream& diagnosticStream();

}  // namespace tampc::fuzz
