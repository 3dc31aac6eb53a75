#include "runtime/explain.h"

#include <fmt/format.h>

namespace tampc::runtime {

std::string lineOf(frontend::Span span, const frontend::SourceManager& sources) {
  if (!span.valid()) return "";
  return fmt::format("line {}", sources.file(span.file).lineCol(span.begin).line);
}

std::string loopPlace(const std::string& title, frontend::Span span, const frontend::SourceManager& sources) {
  return fmt::format("`{}` ({})", title, lineOf(span, sources));
}

std::string sourceText(frontend::Span span, const frontend::SourceManager& sources) {
  if (!span.valid()) return "";
  const auto& text = sources.file(span.file).text();
  if (span.end > text.size() || span.begin > span.end) return "";
  std::string out = text.substr(span.begin, span.end - span.begin);
  for (auto prefix : {"requires ", "require always ", "require final ", "require path ", "where "})
    if (out.rfind(prefix, 0) == 0) out = out.substr(std::string(prefix).size());
  // One line in messages.
  std::string compact;
  bool space = false;
  for (char c : out) {
    if (c == '\n' || c == '\r' || c == '\t' || c == ' ') {
      space = !compact.empty();
      continue;
    }
    if (space) compact += ' ';
    compact += c;
    space = false;
  }
  return compact;
}

NoPlan explainNoPlan(const Labels& labels, const std::vector<std::size_t>& core, NoPlan::Kind kind,
                     const std::string& outline, const frontend::SourceManager& sources, std::string reason) {
  NoPlan out;
  out.kind = kind;
  out.outline = outline;
  // The requirement to name: a written one (not the loop's element, not a blocking clause),
  // from the latest segment, since that is where the search ran out.
  auto bestId = labels.best(core);
  const Label* best = bestId ? &labels[*bestId] : nullptr;
  if (best) {
    std::string where = best->where;
    if (!best->loop.empty() && !labels.agreeOn(core, *bestId)) where = best->loop;
    out.iteration = best->iteration;
    out.requirement = sourceText(best->span, sources);
    out.source = best->span;
    if (reason.empty()) {
      reason = fmt::format("{} cannot hold", best->origin.str());
      if (!out.requirement.empty()) reason = fmt::format("{} `{}` cannot hold", best->origin.str(), out.requirement);
      if (!where.empty()) reason += " in " + where;
      else if (best->kind == Label::Kind::Final) reason += " at the end";
    }
    if (best->restriction) {
      const Label& r = labels[*best->restriction];
      out.restriction = NoPlan::Restriction{r.span, r.origin, sourceText(r.span, sources), r.where, where};
    }
  }
  if (reason.empty()) reason = "no choice satisfies the outline";
  out.reason = std::move(reason);
  return out;
}


}  // namespace tampc::runtime
