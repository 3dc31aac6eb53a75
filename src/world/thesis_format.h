#pragma once
// The thesis's `.txt` domain and scene files (docs/world-format.md, examples/thesis/README.md),
// read as the thesis code meant them, with an error wherever that code silently misread or
// crashed: headers must be spelled exactly (a BOM is skipped, one trailing `\r` is stripped),
// fields are integers, indices name earlier-counted records, lengths are positive, every
// section is present and blocking comes after the slots.
//
// Entities are named `b0…`, `s0…`, `o0…` in file order; regions keep their names.
#include <optional>
#include <string_view>

#include "frontend/diagnostics.h"
#include "world/world.h"

namespace tampc::world::thesis {

// Whether some line of the text is a thesis section header, allowing for the mistakes the
// loader reports (case, spacing, `č` for `c`), so such files get thesis-format diagnostics.
bool looksLikeThesis(std::string_view text);

// Whether the headers say the file is a scene file (`Pocetna pozicija robota`, `Predmeti`).
bool isSceneFile(std::string_view text);

std::optional<Domain> loadDomain(frontend::FileId file, const frontend::SourceManager& sources,
                                 frontend::Diagnostics& diags);
std::optional<Scene> loadScene(frontend::FileId file, const Domain& domain,
                               const frontend::SourceManager& sources, frontend::Diagnostics& diags);

}  // namespace tampc::world::thesis
