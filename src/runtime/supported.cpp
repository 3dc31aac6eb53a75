#include "runtime/supported.h"

#include <set>
#include <tuple>

#include "wp/range.h"

namespace tampc::runtime {

namespace gcl = wp::gcl;
using frontend::DiagKind;
using frontend::Span;
using wp::Term;

namespace {

class SupportCheck {
 public:
  SupportCheck(const State& state, Span outline, frontend::Diagnostics& diags)
      : state_(state), outline_(outline), diags_(diags) {}

  bool ok() const { return reported_.empty(); }

  void block(const gcl::Block& commands) {
    for (const auto& c : commands) command(c);
  }

  void program(const ProgramBlock& nodes) {
    for (const auto& n : nodes) {
      if (const auto* f = std::get_if<ForeachNode>(&n.node)) {
        term(f->where, f->span);
        program(f->body);
      } else if (const auto* w = std::get_if<WhileNode>(&n.node)) {
        term(w->condition, w->span);
        program(w->body);
      }
      // A StepsNode's piece is one of program.lowered.pieces, which checkSupported visits once.
    }
  }

  // Every construct of `t` the grounder cannot evaluate, reported at `span` (terms carry none).
  void term(const Term& t, Span span) {
    if (t.isNull()) return;
    wp::walk(t, [&](const Term& s) {
      switch (s.kind()) {
        case wp::Kind::App:
          if (s.symbol() == wp::SymbolKind::Function)
            report(DiagKind::PlanUninterpretedFunction, span, s.name(),
                   "function `{}` has no definition the planner can evaluate (it is declared without a body)");
          else if (s.symbol() == wp::SymbolKind::State)
            stateSymbol(s.name(), span);
          break;
        case wp::Kind::Forall:
        case wp::Kind::Exists:
          for (const auto& b : s.binders()) intBinder(b, span);
          break;
        case wp::Kind::Sum:
        case wp::Kind::Prod:
        case wp::Kind::Count:
        case wp::Kind::Min:
        case wp::Kind::Max: {
          // Its bounds are terms of the state, not a finite sort the grounder could expand. The
          // name is a local of its own block: a temporary in a case that `default:` jumps past
          // made clang 14's AddressSanitizer report a use after scope at every walk.
          const std::string name = wp::rangeSpelling(s.kind());
          report(DiagKind::PlanInfiniteQuantifier, span, name,
                 "a `{}` over a range of `Int` cannot be expanded: the planner grounds only world sorts");
          return false;
        }
        default: break;
      }
      return true;
    });
  }

 private:
  void command(const gcl::Command& c) {
    std::visit(
        [&](const auto& n) {
          using T = std::decay_t<decltype(n)>;
          if constexpr (std::is_same_v<T, gcl::Assign>) {
            for (const auto& target : n.targets) {
              if (target.kind() == wp::Kind::App) stateSymbol(target.name(), c.span);
              for (const auto& a : target.args()) term(a, c.span);
            }
            for (const auto& v : n.values) term(v, c.span);
          } else if constexpr (std::is_same_v<T, gcl::ForallUpdate>) {
            for (const auto& b : n.binders) intBinder(b, c.span);
            stateSymbol(n.target.name(), c.span);
            for (const auto& a : n.target.args()) term(a, c.span);
            term(n.guard, c.span);
            term(n.value, c.span);
          } else if constexpr (std::is_same_v<T, gcl::Assert>) {
            term(n.condition, c.span);
          } else if constexpr (std::is_same_v<T, gcl::Call>) {
            calls_.push_back({n.action, c.span});
            for (const auto& a : n.args) term(a, c.span);
            block(n.body);
            calls_.pop_back();
          } else if constexpr (std::is_same_v<T, gcl::If>) {
            for (const auto& b : n.branches) {
              term(b.guard, b.span.valid() ? b.span : c.span);
              block(b.body);
            }
          } else if constexpr (std::is_same_v<T, gcl::Do>) {
            report(DiagKind::PlanDoLoop, c.span, "", "a `do` loop cannot run in an outline{}");
          }
        },
        c.node);
  }

  void stateSymbol(const std::string& name, Span span) {
    if (!state_.symbolId(name))
      report(DiagKind::PlanStateWithoutValue, span, name, "state `{}` has no value in the planner's state");
  }

  void intBinder(const wp::Binder& b, Span span) {
    if (b.sort.base == wp::BaseSort::Int)
      report(DiagKind::PlanInfiniteQuantifier, span, b.name,
             "a quantifier over `{}: Int` cannot be expanded: `Int` has no finite range");
  }

  // One report per kind, place and name: a construct met again through another path (a piece
  // and its loop's condition, an action called twice from one statement) is one mistake.
  void report(DiagKind kind, Span span, const std::string& name, fmt::format_string<const std::string&> format) {
    if (!reported_.insert({static_cast<int>(kind), span.file, span.begin, span.end, name}).second) return;
    diags_.report(kind, span, fmt::format(format, name));
    // In an action's body (another declaration), the call says how the outline gets there; a
    // `require always` inlined into every call is the outline's own and needs no such note.
    bool inOutline = span.file == outline_.file && span.begin >= outline_.begin && span.end <= outline_.end;
    if (!inOutline && !calls_.empty() && calls_.back().second.valid())
      diags_.note(calls_.back().second, "in the call of `{}` here", calls_.back().first);
  }

  const State& state_;
  Span outline_;  // the outline's declaration
  frontend::Diagnostics& diags_;
  std::vector<std::pair<std::string, Span>> calls_;  // the inlined calls around the command
  std::set<std::tuple<int, frontend::FileId, std::uint32_t, std::uint32_t, std::string>> reported_;
};

}  // namespace

bool checkSupported(const OutlineProgram& program, const State& state, frontend::Diagnostics& diags) {
  SupportCheck check(state, program.lowered.span, diags);
  // Every piece, the handlers' included; a piece's `post` is `require final`, checked below
  // at the requirements themselves.
  for (const auto& piece : program.lowered.pieces) check.block(piece.body);
  check.program(program.body);
  for (const auto& handler : program.handlers) check.program(handler.body);
  for (const auto& part : program.finalParts) check.term(part.condition, part.conditionSpan);
  return check.ok();
}

}  // namespace tampc::runtime
