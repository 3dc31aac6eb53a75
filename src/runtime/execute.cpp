#include "runtime/execute.h"

#include <fmt/format.h>

#include <stdexcept>

#include "smt/tuples.h"
#include "wp/print.h"

namespace tampc::runtime {

namespace gcl = wp::gcl;
using smt::Value;
using wp::Term;

void execute(const gcl::Block& block, State& state, smt::GroundQuery& q, Plan& plan, const StepRecorder& steps,
             TakenBranches* taken) {
  for (const auto& c : block) {
    std::visit(
        [&](const auto& n) {
          using T = std::decay_t<decltype(n)>;
          if constexpr (std::is_same_v<T, gcl::Assign>) {
            std::vector<std::pair<std::size_t, std::vector<Value>>> cells;
            std::vector<Value> values;
            for (std::size_t i = 0; i < n.targets.size(); ++i) {
              const Term& t = n.targets[i];
              auto id = state.symbolId(t.name());
              if (!id) throw smt::GroundError(fmt::format("`{}` is not state", t.name()));
              std::vector<Value> args;
              for (const auto& a : t.args()) args.push_back(q.evaluate(a));
              cells.emplace_back(*id, std::move(args));
              values.push_back(q.evaluate(n.values[i]));
            }
            for (std::size_t i = 0; i < cells.size(); ++i) state.write(cells[i].first, cells[i].second, values[i]);
          } else if constexpr (std::is_same_v<T, gcl::ForallUpdate>) {
            auto id = state.symbolId(n.target.name());
            if (!id) throw smt::GroundError(fmt::format("`{}` is not state", n.target.name()));
            std::vector<std::pair<std::vector<Value>, Value>> writes;
            smt::forEachTuple(n.binders.size(), smt::BinderDomains{q.world(), n.binders}, [&](std::span<const Value> at) {
              for (std::size_t i = 0; i < n.binders.size(); ++i) q.bindVar(n.binders[i].name, at[i]);
              if (!q.evaluate(n.guard).isTrue()) return;
              std::vector<Value> args;
              for (const auto& a : n.target.args()) args.push_back(q.evaluate(a));
              writes.emplace_back(std::move(args), q.evaluate(n.value));
            });
            for (const auto& [args, value] : writes) state.write(*id, args, value);
          } else if constexpr (std::is_same_v<T, gcl::Assert>) {
            // The model satisfies every assert; checking it here catches a grounding bug at
            // the step where it happens instead of in the checker.
            if (!q.evaluate(n.condition).isTrue())
              throw std::logic_error(fmt::format("the chosen values violate {} ({})", n.origin, wp::print(n.condition)));
          } else if constexpr (std::is_same_v<T, gcl::Call>) {
            // The state before the call is read through the journal, not copied.
            const bool journaling = state.journaling();
            state.setJournaling(true);
            const std::size_t mark = state.mark();
            execute(n.body, state, q, plan, steps, taken);
            steps.record(n, State::At(state, mark), state, q, plan);
            state.setJournaling(journaling);
            if (!journaling) state.dropJournal(mark);
          } else if constexpr (std::is_same_v<T, gcl::If>) {
            // An outline's `if` is the solver's choice: its guards carry the selectors of the
            // choice holes (gcl.h), so the model enables exactly the branch the solver chose.
            // Taking the first enabled guard of guards that could overlap would be wrong there.
            const gcl::Guarded* chosen = nullptr;
            for (const auto& b : n.branches) {
              if (!q.evaluate(b.guard).isTrue()) continue;
              if (chosen != nullptr)
                throw std::logic_error("two branches of an outline's `if` are enabled by one choice");
              chosen = &b;
            }
            if (chosen == nullptr) throw std::logic_error("no guard of an `if` holds");
            if (taken != nullptr) taken->insert(chosen);
            execute(chosen->body, state, q, plan, steps, taken);
          } else if constexpr (std::is_same_v<T, gcl::Abort>) {
            throw std::logic_error("`abort` reached");
          } else if constexpr (std::is_same_v<T, gcl::Do>) {
            throw smt::GroundError("a `do` loop in an outline");
          }
        },
        c.node);
  }
}

std::set<std::string> holesRead(const gcl::Block& block, const TakenBranches& taken) {
  std::set<std::string> out;
  gcl::forEachTerm(
      block,
      [&](const Term& t) {
        for (const auto& h : wp::holes(t)) out.insert(h.name);
      },
      [&](const gcl::If& i, const gcl::Guarded& b) { return !i.angelic || taken.count(&b) > 0; });
  return out;
}

}  // namespace tampc::runtime
