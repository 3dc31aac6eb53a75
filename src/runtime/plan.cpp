#include "runtime/plan.h"

#include <limits>

namespace tampc::runtime {

// Each addition saturates instead of wrapping, so an absurd stored plan cannot cause undefined
// behaviour; the checker rejects any plan whose running total overflows, so a checked plan's
// total is exact.
std::int64_t Plan::totalLength() const {
  std::int64_t total = 0;
  for (const auto& step : steps) {
    const auto* move = std::get_if<MoveStep>(&step.action);
    if (move == nullptr) continue;
    std::int64_t sum = 0;
    if (!__builtin_add_overflow(total, move->length, &sum))
      total = sum;
    else
      total = move->length > 0 ? std::numeric_limits<std::int64_t>::max()
                               : std::numeric_limits<std::int64_t>::min();
  }
  return total;
}

}  // namespace tampc::runtime
