#include "world/thesis_format.h"

#include <array>
#include <charconv>
#include <string>
#include <vector>

#include "world/builder.h"
#include "world/names.h"

namespace tampc::world::thesis {

using frontend::DiagKind;
using frontend::Diagnostics;
using frontend::FileId;
using frontend::SourceManager;

namespace {

enum class Section { Regions, Bases, Slots, Paths, Blocking, Robot, Objects };

struct SectionInfo {
  Section section;
  std::string_view header;
  bool inScene;
  std::size_t fields;
  std::string_view layout;
};

constexpr std::array<SectionInfo, 7> kSections = {{
    {Section::Regions, "Povrsine", false, 3, "<name> <x> <y>"},
    {Section::Bases, "B tacke", false, 3, "<region-index> <x> <y>"},
    {Section::Slots, "S tacke", false, 3, "<base-index> <x> <y>"},
    {Section::Paths, "Putanje", false, 3, "<base-index> <base-index> <length>"},
    {Section::Blocking, "Medjusobna blokiranja S tacaka", false, 2, "<blocking-slot-index> <blocked-slot-index>"},
    {Section::Robot, "Pocetna pozicija robota", true, 1, "<base-index>"},
    {Section::Objects, "Predmeti", true, 4, "<slot-index> <size> <waiting> <held>"},
}};

const SectionInfo& info(Section section) { return kSections[static_cast<std::size_t>(section)]; }

std::string headerList(bool scene) {
  std::string list;
  for (const auto& s : kSections) {
    if (s.inScene != scene) continue;
    if (!list.empty()) list += ", ";
    list += fmt::format("`{}`", s.header);
  }
  return list;
}

bool isBlank(char c) { return c == ' ' || c == '\t'; }

// The header a line is meant to be: words joined by one space, ASCII lowercase, and the Serbian
// Latin letters the thesis headers avoid written as the ASCII the headers use (`č` -> `c`,
// `đ` -> `dj`).
std::string normalizeHeader(std::string_view line) {
  static constexpr std::array<std::pair<std::string_view, std::string_view>, 10> kLetters = {{
      {"\xC4\x8D", "c"}, {"\xC4\x8C", "c"}, {"\xC4\x87", "c"}, {"\xC4\x86", "c"}, {"\xC5\xA1", "s"},
      {"\xC5\xA0", "s"}, {"\xC5\xBE", "z"}, {"\xC5\xBD", "z"}, {"\xC4\x91", "dj"}, {"\xC4\x90", "dj"},
  }};
  std::string out;
  bool pendingSpace = false;
  for (std::size_t i = 0; i < line.size();) {
    if (isBlank(line[i])) {
      pendingSpace = !out.empty();
      ++i;
      continue;
    }
    if (pendingSpace) out.push_back(' ');
    pendingSpace = false;
    bool replaced = false;
    for (const auto& [from, to] : kLetters) {
      if (line.substr(i, from.size()) == from) {
        out += to;
        i += from.size();
        replaced = true;
        break;
      }
    }
    if (replaced) continue;
    char c = line[i++];
    out.push_back(c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c);
  }
  return out;
}

const SectionInfo* intendedHeader(std::string_view line) {
  std::string normal = normalizeHeader(line);
  for (const auto& s : kSections)
    if (normalizeHeader(s.header) == normal) return &s;
  return nullptr;
}

struct Field {
  std::string_view text;
  Span span;
};

struct Record {
  std::vector<Field> fields;
  Span span;
};

struct SectionData {
  bool present = false;
  Span header;
  std::vector<Record> records;
};

// One line of the file, without its terminator.
struct Line {
  std::string_view text;
  std::uint32_t offset;
};

std::vector<Line> splitLines(std::string_view text) {
  std::vector<Line> lines;
  std::uint32_t start = 0;
  if (text.substr(0, 3) == "\xEF\xBB\xBF") start = 3;  // a UTF-8 byte order mark
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    bool last = end == std::string_view::npos;
    if (last) end = text.size();
    std::string_view line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (!last || !line.empty()) lines.push_back(Line{line, start});
    if (last) break;
    start = static_cast<std::uint32_t>(end + 1);
  }
  return lines;
}

// Reads the file into sections; reports header, order and section-presence errors.
class SectionReader {
 public:
  SectionReader(FileId file, const SourceManager& sources, Diagnostics& diags)
      : file_(file), text_(sources.file(file).text()), diags_(diags) {}

  // Returns false when the file cannot be used as a file of the expected kind.
  bool read(bool expectScene) {
    const std::size_t errorsBefore = diags_.errorCount();
    std::optional<Section> current;
    bool reportedOrphan = false;
    bool skipping = false;  // inside a section of the wrong file kind
    for (const Line& line : splitLines(text_)) {
      std::size_t first = 0;
      while (first < line.text.size() && isBlank(line.text[first])) ++first;
      if (first == line.text.size()) continue;  // blank, even if it holds spaces
      if (const SectionInfo* header = intendedHeader(line.text)) {
        checkSpelling(*header, line);
        if (header->inScene != expectScene) {
          diags_.error(DiagKind::WorldWrongFileKind, span(line.offset, line.text.size()),
                       "`{}` is a section of a thesis {} file, but a {} file is expected here; its sections are {}",
                       header->header, header->inScene ? "scene" : "domain", expectScene ? "scene" : "domain",
                       headerList(expectScene));
          skipping = true;
          continue;
        }
        skipping = false;
        SectionData& data = sections_[static_cast<std::size_t>(header->section)];
        Span headerSpan = span(line.offset + first, line.text.size() - first);
        if (data.present) {
          diags_.error(DiagKind::WorldDuplicateSection, headerSpan, "section `{}` appears twice", header->header);
          diags_.note(data.header, "first given here");
        } else if (header->section == Section::Blocking && !section(Section::Slots).present) {
          diags_.error(DiagKind::WorldSectionOrder, headerSpan,
                       "section `{}` must come after `S tacke`: the blocking pairs refer to its slots",
                       header->header);
        }
        data.present = true;
        data.header = headerSpan;
        current = header->section;
        continue;
      }
      if (skipping) continue;
      Record record = splitFields(line);
      if (!current) {
        if (!reportedOrphan)
          diags_.error(DiagKind::WorldRecordOutsideSection, record.span,
                       "a record before any section header; a thesis {} file starts with `{}`",
                       expectScene ? "scene" : "domain", expectScene ? "Pocetna pozicija robota" : "Povrsine");
        reportedOrphan = true;
        continue;
      }
      sections_[static_cast<std::size_t>(*current)].records.push_back(std::move(record));
    }
    for (const auto& s : kSections) {
      if (s.inScene != expectScene || section(s.section).present) continue;
      diags_.error(DiagKind::WorldMissingSection, fileStart(),
                   "the thesis {} file has no `{}` section; write its header even when it has no records",
                   expectScene ? "scene" : "domain", s.header);
      if (const Record* lookalike = findLookalike(s))
        diags_.note(lookalike->span, "is this line meant to be the header `{}`?", s.header);
    }
    return diags_.errorCount() == errorsBefore;
  }

  const SectionData& section(Section s) const { return sections_[static_cast<std::size_t>(s)]; }
  Span span(std::size_t offset, std::size_t length) const {
    return Span{file_, static_cast<std::uint32_t>(offset), static_cast<std::uint32_t>(offset + length)};
  }
  Span fileStart() const { return span(text_.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0, 0); }

 private:
  void checkSpelling(const SectionInfo& header, const Line& line) {
    std::string_view text = line.text;
    if (text == header.header) return;
    std::size_t first = text.find_first_not_of(" \t");
    std::size_t last = text.find_last_not_of(" \t");
    if (last + 1 < text.size()) {
      diags_.error(DiagKind::WorldBadHeader, span(line.offset + last + 1, text.size() - last - 1),
                   "header `{}` has trailing spaces; a header must match exactly, with nothing after it",
                   header.header);
    } else if (first > 0) {
      diags_.error(DiagKind::WorldBadHeader, span(line.offset, first),
                   "header `{}` has leading spaces; a header must start at the beginning of its line",
                   header.header);
    } else {
      diags_.error(DiagKind::WorldBadHeader, span(line.offset, text.size()),
                   "this header must be written exactly `{}`: same case, single spaces, ASCII letters",
                   header.header);
    }
  }

  // A record of words only that starts like the header (`Putanja` for `Putanje`).
  const Record* findLookalike(const SectionInfo& header) const {
    std::string prefix = normalizeHeader(header.header).substr(0, 4);
    for (const auto& data : sections_) {
      for (const auto& record : data.records) {
        std::string text = normalizeHeader(std::string_view(text_).substr(
            record.span.begin, record.span.end - record.span.begin));
        bool words = text.find_first_of("0123456789") == std::string::npos;
        if (words && text.compare(0, prefix.size(), prefix) == 0) return &record;
      }
    }
    return nullptr;
  }

  Record splitFields(const Line& line) const {
    Record record;
    std::size_t i = 0;
    while (i < line.text.size()) {
      while (i < line.text.size() && isBlank(line.text[i])) ++i;
      std::size_t start = i;
      while (i < line.text.size() && !isBlank(line.text[i])) ++i;
      if (i > start) record.fields.push_back(Field{line.text.substr(start, i - start), span(line.offset + start, i - start)});
    }
    record.span = Span::cover(record.fields.front().span, record.fields.back().span);
    return record;
  }

  FileId file_;
  std::string_view text_;
  Diagnostics& diags_;
  std::array<SectionData, kSections.size()> sections_;
};

// Field-level checks for one record of one section.
class RecordChecker {
 public:
  RecordChecker(const SectionInfo& section, Diagnostics& diags) : section_(section), diags_(diags) {}

  // Reports a record with too few fields; warns about ignored trailing fields.
  bool shape(const Record& record) {
    if (record.fields.size() < section_.fields) {
      diags_.error(DiagKind::WorldShortRecord, record.span, "a `{}` record needs {} fields, `{}`; this one has {}",
                   section_.header, section_.fields, section_.layout, record.fields.size());
      headerNote(record);
      return false;
    }
    if (record.fields.size() > section_.fields) {
      diags_.error(DiagKind::WarnExtraFields,
                   Span::cover(record.fields[section_.fields].span, record.fields.back().span),
                   "fields after `{}` are ignored", section_.layout);
    }
    return true;
  }

  std::optional<std::int64_t> integer(const Record& record, std::size_t index) {
    const Field& field = record.fields[index];
    std::string_view digits = field.text;
    bool plus = !digits.empty() && digits[0] == '+';  // C++ `>>` accepts a leading `+`
    if (plus) digits.remove_prefix(1);
    std::int64_t value = 0;
    auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
    if (error == std::errc::result_out_of_range) {
      diags_.error(DiagKind::WorldBadNumber, field.span, "`{}` does not fit in 64 bits", field.text);
      return std::nullopt;
    }
    if (error != std::errc() || end != digits.data() + digits.size() || (plus && digits[0] == '-')) {
      diags_.error(DiagKind::WorldBadNumber, field.span, "`{}` is not an integer; `{}` records are `{}`", field.text,
                   section_.header, section_.layout);
      headerNote(record);
      return std::nullopt;
    }
    return value;
  }

  // An index into the `count` records of section `target`.
  std::optional<std::uint32_t> index(const Record& record, std::size_t field, std::size_t count,
                                     const SectionInfo& target, const char* kind) {
    auto value = integer(record, field);
    if (!value) return std::nullopt;
    if (*value >= 0 && static_cast<std::uint64_t>(*value) < count) return static_cast<std::uint32_t>(*value);
    if (count == 0)
      diags_.error(DiagKind::WorldIndexRange, record.fields[field].span, "there is no {} {}: `{}` has no records",
                   kind, *value, target.header);
    else
      diags_.error(DiagKind::WorldIndexRange, record.fields[field].span,
                   "there is no {} {}: `{}` has {} records, numbered 0 to {}", kind, *value, target.header, count,
                   count - 1);
    return std::nullopt;
  }

  std::optional<bool> boolean(const Record& record, std::size_t index) {
    const Field& field = record.fields[index];
    if (field.text == "true") return true;
    if (field.text == "false") return false;
    if (normalizeHeader(field.text) == "true" || normalizeHeader(field.text) == "false")
      diags_.error(DiagKind::WorldBadBool, field.span,
                   "`{}` is not a truth value; write `true` or `false` in lowercase", field.text);
    else
      diags_.error(DiagKind::WorldBadBool, field.span,
                   "`{}` is not a truth value; only `true` and `false` are accepted", field.text);
    return std::nullopt;
  }

 private:
  // A record made only of words is probably a misspelt header.
  void headerNote(const Record& record) {
    for (const auto& field : record.fields)
      for (char c : field.text)
        if (c >= '0' && c <= '9') return;
    diags_.note(record.span, "if this line is meant as a section header, the headers are {}",
                headerList(section_.inScene));
  }

  const SectionInfo& section_;
  Diagnostics& diags_;
};

std::optional<Point> point(RecordChecker& check, const Record& record, std::size_t first) {
  auto x = check.integer(record, first);
  auto y = check.integer(record, first + 1);
  if (!x || !y) return std::nullopt;
  return Point{*x, *y};
}

// `b12`, `s0`, `o7`: the names thesis entities get, which a region name must not take.
bool isGeneratedName(std::string_view name) {
  return name.size() > 1 && (name[0] == 'b' || name[0] == 's' || name[0] == 'o') &&
         name.find_first_not_of("0123456789", 1) == std::string_view::npos;
}

}  // namespace

bool looksLikeThesis(std::string_view text) {
  for (const Line& line : splitLines(text))
    if (intendedHeader(line.text) != nullptr) return true;
  return false;
}

bool isSceneFile(std::string_view text) {
  for (const Line& line : splitLines(text))
    if (const SectionInfo* header = intendedHeader(line.text)) return header->inScene;
  return false;
}

std::optional<Domain> loadDomain(FileId file, const SourceManager& sources, Diagnostics& diags) {
  SectionReader reader(file, sources, diags);
  if (!reader.read(false)) return std::nullopt;
  const std::size_t errorsBefore = diags.errorCount();
  const std::string& path = sources.file(file).path();
  DomainBuilder builder(nameFromPath(path), reader.fileStart(), diags);

  // Rejected entities leave a gap (nullopt) so that later indices still mean file order.
  std::vector<std::optional<RegionId>> regions;
  {
    RecordChecker check(info(Section::Regions), diags);
    for (const Record& record : reader.section(Section::Regions).records) {
      std::optional<RegionId> id;
      if (check.shape(record)) {
        auto at = point(check, record, 1);
        std::string_view name = record.fields[0].text;
        if (isGeneratedName(name))
          diags.error(DiagKind::WorldBadName, record.fields[0].span,
                      "`{}` cannot name a region in a thesis file: bases, slots and objects are named `b0`, `s0`, "
                      "`o0`, ... in file order",
                      name);
        else if (at)
          id = builder.addRegion(std::string(name), at, record.span, record.fields[0].span);
      }
      regions.push_back(id);
    }
  }

  auto generatedName = [](char prefix, std::size_t index) { return prefix + std::to_string(index); };

  std::vector<std::optional<BaseId>> bases;
  {
    RecordChecker check(info(Section::Bases), diags);
    const auto& records = reader.section(Section::Bases).records;
    for (std::size_t i = 0; i < records.size(); ++i) {
      const Record& record = records[i];
      std::optional<BaseId> id;
      if (check.shape(record)) {
        auto region = check.index(record, 0, regions.size(), info(Section::Regions), "region");
        auto at = point(check, record, 1);
        if (region && at && regions[*region]) {
          std::string name = generatedName('b', i);
          id = builder.addBase(name, *regions[*region], at, record.span, record.span);
        }
      }
      bases.push_back(id);
    }
  }

  std::vector<std::optional<SlotId>> slots;
  {
    RecordChecker check(info(Section::Slots), diags);
    const auto& records = reader.section(Section::Slots).records;
    for (std::size_t i = 0; i < records.size(); ++i) {
      const Record& record = records[i];
      std::optional<SlotId> id;
      if (check.shape(record)) {
        auto base = check.index(record, 0, bases.size(), info(Section::Bases), "base");
        auto at = point(check, record, 1);
        if (base && at && bases[*base]) {
          std::string name = generatedName('s', i);
          id = builder.addSlot(name, *bases[*base], at, record.span, record.span);
        }
      }
      slots.push_back(id);
    }
  }

  {
    RecordChecker check(info(Section::Paths), diags);
    for (const Record& record : reader.section(Section::Paths).records) {
      if (!check.shape(record)) continue;
      auto a = check.index(record, 0, bases.size(), info(Section::Bases), "base");
      auto b = check.index(record, 1, bases.size(), info(Section::Bases), "base");
      auto length = check.integer(record, 2);
      if (a && b && length && bases[*a] && bases[*b])
        builder.addPath(*bases[*a], *bases[*b], *length, {}, record.span, record.fields[2].span);
    }
  }

  {
    RecordChecker check(info(Section::Blocking), diags);
    for (const Record& record : reader.section(Section::Blocking).records) {
      if (!check.shape(record)) continue;
      auto blocker = check.index(record, 0, slots.size(), info(Section::Slots), "slot");
      auto blocked = check.index(record, 1, slots.size(), info(Section::Slots), "slot");
      if (blocker && blocked && slots[*blocker] && slots[*blocked])
        builder.addBlocking(*slots[*blocker], *slots[*blocked], record.span);
    }
  }

  auto domain = builder.finish();
  if (diags.errorCount() != errorsBefore) return std::nullopt;
  return domain;
}

std::optional<Scene> loadScene(FileId file, const Domain& domain, const SourceManager& sources, Diagnostics& diags) {
  SectionReader reader(file, sources, diags);
  if (!reader.read(true)) return std::nullopt;
  const std::size_t errorsBefore = diags.errorCount();
  SceneBuilder builder(domain, nameFromPath(sources.file(file).path()), reader.fileStart(), diags);

  {
    RecordChecker check(info(Section::Robot), diags);
    for (const Record& record : reader.section(Section::Robot).records) {
      if (!check.shape(record)) continue;
      auto base = check.index(record, 0, domain.bases().size(), info(Section::Bases), "base");
      builder.setRobot(base ? std::optional(BaseId{*base}) : std::nullopt, record.span);
    }
  }

  {
    RecordChecker check(info(Section::Objects), diags);
    const auto& records = reader.section(Section::Objects).records;
    for (std::size_t i = 0; i < records.size(); ++i) {
      const Record& record = records[i];
      if (!check.shape(record)) continue;
      auto slot = check.index(record, 0, domain.slots().size(), info(Section::Slots), "slot");
      auto size = check.integer(record, 1);
      auto waiting = check.boolean(record, 2);
      auto held = check.boolean(record, 3);
      if (!slot || !size || !waiting || !held) continue;
      Object object;
      object.name = fmt::format("o{}", i);
      // A held object is in the robot's hand; the slot field is range-checked and then ignored.
      if (!*held) object.slot = SlotId{*slot};
      object.size = *size;
      object.waiting = *waiting;
      object.span = record.span;
      builder.addObject(std::move(object), record.span, *held ? record.fields[3].span : record.fields[0].span);
    }
  }

  auto scene = builder.finish(reader.section(Section::Robot).header,
                              "put the robot's base index on the line after `Pocetna pozicija robota`");
  if (diags.errorCount() != errorsBefore) return std::nullopt;
  return scene;
}

}  // namespace tampc::world::thesis
