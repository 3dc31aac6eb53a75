#pragma once
// No-plan explanations: the sentence and source location a user reads when the search ends
// without a plan (exit 1) or gives up (exit 3).
//
// Expects: label ids of one search (labels.h). Guarantees: the requirement named is a written one
// (never the loop's element; a blocking clause stands for the conflict its choice led into) of
// the deepest segment in program order among `core` (Labels::best), quoted from the source on
// one line; with no such label the reason says so in general terms.
#include <string>
#include <vector>

#include "frontend/source.h"
#include "runtime/labels.h"
#include "runtime/plan_writer.h"

namespace tampc::runtime {

// "line 12", or "" for an invalid span.
std::string lineOf(frontend::Span span, const frontend::SourceManager& sources);
// "`foreach o in Object where waiting0(o)` (line 20)": a loop as messages name it.
std::string loopPlace(const std::string& title, frontend::Span span, const frontend::SourceManager& sources);
// The text of a requirement, without its keyword (`requires`, `where`, ...), on one line.
std::string sourceText(frontend::Span span, const frontend::SourceManager& sources);

// Why the search ended: `reason` when given (a limit, an undecided test), else the best
// requirement of `core` "cannot hold" where and when it was asserted.
NoPlan explainNoPlan(const Labels& labels, const std::vector<std::size_t>& core, NoPlan::Kind kind,
                     const std::string& outline, const frontend::SourceManager& sources, std::string reason = {});

}  // namespace tampc::runtime
