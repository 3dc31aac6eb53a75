#include "wp/limits.h"

namespace tampc::wp {

void reportTooDeep(const TermTooDeep& error, frontend::Diagnostics& diags) {
  diags.error(frontend::DiagKind::WpTooDeep, error.span,
              "the weakest precondition after this statement is nested {} levels deep, more than the limit of {}",
              error.depth, kMaxTermDepth);
  if (error.call.valid()) diags.note(error.call, "reached through this call");
}

}  // namespace tampc::wp
