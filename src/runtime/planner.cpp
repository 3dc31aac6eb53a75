#include "runtime/planner.h"

#include <fmt/format.h>

#include <algorithm>
#include <memory>
#include <unordered_map>

#include "frontend/builtins.h"
#include "wp/print.h"
#include "wp/subst.h"
#include "wp/wp.h"

namespace tampc::runtime {

namespace gcl = wp::gcl;
using smt::GroundQuery;
using smt::Value;
using wp::Term;

namespace {

// Learned requirements make every later query of their position larger; past this many the
// planner blocks choices instead.
constexpr std::size_t kMaxLearnedPerPosition = 64;

// ---------------------------------------------------------------------------------------------
// Requirements and their labels

struct Label {
  enum class Kind { Requirement, Element, Final, Blocking };
  Kind kind = Kind::Requirement;
  frontend::Span span;    // where the requirement is written
  std::string origin;     // "`requires` of `place`"
  std::string where;      // "iteration 3 of `foreach ...` (line 13)"
  std::optional<std::uint64_t> iteration;
  std::size_t sequence = 0;  // the segment (in execution order) it was first asserted in
};

struct Requirement {
  Term term;  // over the state at the start of its segment; holes existential
  std::size_t label = 0;
};

// The conjuncts of a block: for each assert C, wp(prefix, C), where the prefix is the commands
// before it without their asserts (wp is conjunctive and an assert only adds its condition, so
// the block's wp is exactly the conjunction of these).
// An `if` counts as one command whose inner asserts stay inside its wp.
struct AssertSite {
  Term term;
  frontend::Span span;
  gcl::AssertKind kind;
  std::string origin;
};

void collectAsserts(const gcl::Block& block, gcl::Block& prefix, std::vector<AssertSite>& out,
                    const std::string& action) {
  for (const auto& c : block) {
    if (const auto* a = std::get_if<gcl::Assert>(&c.node)) {
      wp::WpContext ctx;
      std::string origin = a->origin;
      if (a->kind == gcl::AssertKind::Where || a->kind == gcl::AssertKind::Path ||
          a->kind == gcl::AssertKind::Always)
        if (!action.empty()) origin += fmt::format(" at `{}`", action);
      out.push_back({wp::wp(prefix, a->condition, ctx), c.span, a->kind, origin});
      continue;  // its own conjunct: later ones need not repeat it
    } else if (const auto* call = std::get_if<gcl::Call>(&c.node)) {
      collectAsserts(call->body, prefix, out, call->action);
      continue;
    } else if (std::holds_alternative<gcl::If>(c.node)) {
      wp::WpContext ctx;
      prefix.push_back(c);
      out.push_back({wp::wp(prefix, wp::trueTerm(), ctx), c.span, gcl::AssertKind::Requires, "`if` guards"});
      continue;
    }
    prefix.push_back(c);
  }
}

// The block's effects alone: regressing a later requirement through a segment must not repeat
// the segment's own asserts, which are conjuncts of its query already.
gcl::Block effectsOf(const gcl::Block& block) {
  gcl::Block out;
  for (const auto& c : block) {
    if (std::holds_alternative<gcl::Assert>(c.node)) continue;
    if (const auto* call = std::get_if<gcl::Call>(&c.node)) {
      gcl::Block inner = effectsOf(call->body);
      out.insert(out.end(), inner.begin(), inner.end());
      continue;
    }
    out.push_back(c);
  }
  return out;
}

// Top-level conjunctions become separate requirements, so that propagation sees each part (a
// `?p == route(..)` inside a larger `requires` still defines ?p) and cores name only the parts
// that conflict.
void splitConjuncts(const Term& t, std::vector<Term>& out) {
  if (t.kind() == wp::Kind::And) {
    for (const auto& a : t.args()) splitConjuncts(a, out);
    return;
  }
  if (!t.isTrue()) out.push_back(t);
}

// ---------------------------------------------------------------------------------------------
// The cursor over the program

struct Segment {
  gcl::Block block;           // prologue + body, renamed for its instance
  std::vector<AssertSite> sites;
  std::vector<wp::NameSort> holes;  // introduced here, renamed
  std::string key;            // the position
  std::string where;          // for messages
  std::optional<std::uint64_t> iteration;
  bool structural = false;    // reached through a decision that read the state
  bool final = false;         // carries `require final`
};

struct Item {
  gcl::Block block;                    // a segment body (renamed)
  const HandlerProgram* handler = nullptr;
  Renaming handlerEnv;
};

struct Frame {
  enum class Kind { Block, Items, Foreach, While };
  Kind kind = Kind::Block;
  const ProgramBlock* block = nullptr;
  std::shared_ptr<const std::vector<Item>> items;
  const ForeachNode* foreach = nullptr;
  const WhileNode* loop = nullptr;
  std::size_t index = 0;      // next node / item
  std::size_t total = 0;      // Foreach: elements
  std::size_t iteration = 0;  // Foreach/While: iterations started
  Renaming env;
  std::string where;          // description of the innermost loop iteration
  std::optional<std::uint64_t> iterationNumber;
};

class Planner;

class Cursor {
 public:
  std::vector<Frame> frames;
  gcl::Block prologue;  // a foreach iteration's element choice, for the next segment
  std::string prologueWhere;
  std::optional<std::uint64_t> prologueIteration;
  std::string prologueKey;
};

// ---------------------------------------------------------------------------------------------

std::string lineOf(frontend::Span span, const frontend::SourceManager& sources) {
  if (!span.valid()) return "";
  return fmt::format("line {}", sources.file(span.file).lineCol(span.begin).line);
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

struct Node {
  Cursor before;       // the cursor that yields this node's segment
  Cursor after;        // the cursor after it
  State state;         // before
  std::size_t steps = 0;
  Segment segment;
  std::vector<Requirement> base;     // the segment's own requirements
  std::vector<std::vector<std::pair<std::string, Value>>> blocked;
  std::vector<std::pair<std::string, Value>> model;  // own holes
  bool finalBefore = false;  // whether `require final` was asserted by an earlier segment
};

class Planner {
 public:
  Planner(const OutlineProgram& program, const smt::WorldView& view, const std::map<std::string, Value>& bindings,
          const PlanOptions& options, const frontend::SourceManager& sources)
      : program_(program), view_(view), bindings_(bindings), options_(options), sources_(sources),
        solver_(options.solver) {
    if (options.timeoutSeconds)
      deadline_ = std::chrono::steady_clock::now() +
                  std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                      std::chrono::duration<double>(*options.timeoutSeconds));
  }

  PlanOutcome run(const State& initial);

 private:
  // --- cursor ---
  std::optional<Segment> next(Cursor& cursor, const State& state, bool& unknown);
  void enterBlock(Cursor& cursor, const ProgramBlock& block, Renaming env, std::string where,
                  std::optional<std::uint64_t> iteration);
  void enterSteps(Cursor& cursor, const StepsNode& steps, const Frame& parent);
  std::string positionKey(const Cursor& cursor) const;
  std::string holeSuffix(const std::string& key);
  bool isLast(const Cursor& cursor) const;

  // --- queries ---
  GroundQuery makeQuery(const State& state) const;
  void declareHoles(GroundQuery& q, const std::vector<Requirement>& reqs, const std::vector<wp::NameSort>& own) const;
  smt::SolveResult solveNode(Node& node);
  std::vector<Requirement> requirementsOf(const Segment& segment);
  std::size_t addLabel(Label label);

  // --- execution ---
  void execute(const gcl::Block& block, State& state, GroundQuery& q, Plan& plan);
  void emitSteps(const gcl::Call& call, const State& before, const State& after, GroundQuery& q, Plan& plan);

  bool timedOut() const { return deadline_ && std::chrono::steady_clock::now() > *deadline_; }
  NoPlan noPlanFrom(const std::vector<std::size_t>& core, NoPlan::Kind kind, std::string reason = {});

  const OutlineProgram& program_;
  const smt::WorldView& view_;
  const std::map<std::string, Value>& bindings_;
  const PlanOptions& options_;
  const frontend::SourceManager& sources_;
  smt::Solver solver_;
  std::optional<std::chrono::steady_clock::time_point> deadline_;
  std::vector<Label> labels_;
  std::map<std::string, std::vector<Requirement>> learned_;  // by position
  std::map<std::string, std::size_t> positionIds_;
  std::size_t sequence_ = 0;
  PlanStats stats_;
  std::string unknownReason_;
};

std::size_t Planner::addLabel(Label label) {
  label.sequence = sequence_;
  labels_.push_back(std::move(label));
  return labels_.size() - 1;
}

std::string Planner::holeSuffix(const std::string& key) {
  auto [it, inserted] = positionIds_.emplace(key, positionIds_.size() + 1);
  return "#" + std::to_string(it->second);
}

std::string Planner::positionKey(const Cursor& cursor) const {
  std::string key;
  for (const auto& f : cursor.frames) {
    switch (f.kind) {
      case Frame::Kind::Block: key += fmt::format("b{}.", f.index); break;
      case Frame::Kind::Items: key += fmt::format("i{}.", f.index); break;
      case Frame::Kind::Foreach: key += fmt::format("f{}.", f.iteration); break;
      case Frame::Kind::While: key += fmt::format("w{}.", f.iteration); break;
    }
  }
  return key;
}

void Planner::enterBlock(Cursor& cursor, const ProgramBlock& block, Renaming env, std::string where,
                         std::optional<std::uint64_t> iteration) {
  Frame f;
  f.kind = Frame::Kind::Block;
  f.block = &block;
  f.env = std::move(env);
  f.where = std::move(where);
  f.iterationNumber = iteration;
  cursor.frames.push_back(std::move(f));
}

// A piece instance: its holes renamed for the position, cut around calls that have handlers.
void Planner::enterSteps(Cursor& cursor, const StepsNode& steps, const Frame& parent) {
  Renaming r = parent.env;
  std::string suffix = holeSuffix(positionKey(cursor));
  for (const auto& h : introducedHoles(steps.piece->body))
    if (!r.holes.count(h.name)) r.holes[h.name] = wp::hole(h.name + suffix, h.sort);
  gcl::Block body = rename(steps.piece->body, r);
  auto items = std::make_shared<std::vector<Item>>();
  gcl::Block current;
  auto flush = [&] {
    if (!current.empty()) items->push_back(Item{std::move(current), nullptr, {}});
    current.clear();
  };
  auto handlerFor = [&](const std::string& action, frontend::ast::HandlerWhen when) -> const HandlerProgram* {
    for (const auto& h : program_.handlers)
      if (h.action == action && h.when == when) return &h;
    return nullptr;
  };
  auto bindPatterns = [&](const HandlerProgram& h, const gcl::Call& call) {
    Renaming env = parent.env;
    for (std::size_t i = 0; i < h.patterns.size() && i < call.args.size(); ++i) {
      const auto& p = h.patterns[i];
      if (p.wildcard) continue;
      if (p.isHole) env.holes[p.name] = call.args[i];
      else env.vars[p.name] = call.args[i];
    }
    return env;
  };
  for (auto& c : body) {
    const auto* call = std::get_if<gcl::Call>(&c.node);
    const HandlerProgram* before = call ? handlerFor(call->action, frontend::ast::HandlerWhen::Before) : nullptr;
    const HandlerProgram* after = call ? handlerFor(call->action, frontend::ast::HandlerWhen::After) : nullptr;
    if (before) {
      flush();
      items->push_back(Item{{}, before, bindPatterns(*before, *call)});
    }
    Renaming afterEnv = after ? bindPatterns(*after, *call) : Renaming{};
    current.push_back(std::move(c));
    if (after) {
      flush();
      items->push_back(Item{{}, after, std::move(afterEnv)});
    }
  }
  flush();
  Frame f;
  f.kind = Frame::Kind::Items;
  f.items = std::move(items);
  f.env = parent.env;
  f.where = parent.where;
  f.iterationNumber = parent.iterationNumber;
  cursor.frames.push_back(std::move(f));
}

// Whether nothing can follow the segment the cursor just produced.
bool Planner::isLast(const Cursor& cursor) const {
  for (const auto& f : cursor.frames) {
    switch (f.kind) {
      case Frame::Kind::Block:
        for (std::size_t i = f.index; i < f.block->size(); ++i) {
          const auto& n = (*f.block)[i].node;
          if (!std::holds_alternative<ForeachNode>(n)) return false;
          // A later foreach may have no elements, but only a static one is known not to.
          return false;
        }
        break;
      case Frame::Kind::Items:
        if (f.index < f.items->size()) return false;
        break;
      case Frame::Kind::Foreach:
        if (f.iteration < f.total) return false;
        break;
      case Frame::Kind::While: return false;
    }
  }
  return true;
}

std::optional<Segment> Planner::next(Cursor& cursor, const State& state, bool& unknown) {
  bool structural = false;
  while (!cursor.frames.empty()) {
    Frame& top = cursor.frames.back();
    switch (top.kind) {
      case Frame::Kind::Block: {
        if (top.index >= top.block->size()) {
          cursor.frames.pop_back();
          break;
        }
        const ProgramNode& node = (*top.block)[top.index++];
        if (const auto* steps = std::get_if<StepsNode>(&node.node)) {
          Frame parent = top;
          enterSteps(cursor, *steps, parent);
        } else if (const auto* loop = std::get_if<ForeachNode>(&node.node)) {
          GroundQuery q = makeQuery(state);
          std::size_t total = 0;
          for (const auto& e : view_.entities(loop->sort.base)) {
            q.bindVar(loop->var, e);
            if (q.evaluate(loop->where).isTrue()) ++total;
          }
          if (!loop->staticSet) structural = true;
          Frame f;
          f.kind = Frame::Kind::Foreach;
          f.foreach = loop;
          f.total = total;
          f.env = top.env;
          cursor.frames.push_back(std::move(f));
        } else {
          Frame f;
          f.kind = Frame::Kind::While;
          f.loop = &std::get<WhileNode>(node.node);
          f.env = top.env;
          cursor.frames.push_back(std::move(f));
        }
        break;
      }
      case Frame::Kind::Items: {
        if (top.index >= top.items->size()) {
          cursor.frames.pop_back();
          break;
        }
        const Item& item = (*top.items)[top.index];
        std::string key = positionKey(cursor);
        ++top.index;
        if (item.handler) {
          Frame parent = top;
          enterBlock(cursor, item.handler->body, item.handlerEnv, parent.where, parent.iterationNumber);
          break;
        }
        Segment s;
        s.key = key;
        s.where = top.where;
        s.iteration = top.iterationNumber;
        if (!cursor.prologue.empty()) {
          s.block = std::move(cursor.prologue);
          cursor.prologue.clear();
        }
        s.block.insert(s.block.end(), item.block.begin(), item.block.end());
        s.holes = introducedHoles(s.block);
        s.structural = structural;
        return s;
      }
      case Frame::Kind::Foreach: {
        const ForeachNode& loop = *top.foreach;
        if (top.iteration >= top.total) {
          cursor.frames.pop_back();
          break;
        }
        ++top.iteration;
        std::string key = positionKey(cursor);
        std::string suffix = holeSuffix(key);
        Term element = wp::hole(loop.var + suffix, loop.sort);
        Term remaining = wp::app(wp::SymbolKind::State, loop.remaining, {element}, wp::boolSort());
        gcl::Block prologue;
        if (top.iteration == 1) {
          std::string x = "x";
          Term target = wp::app(wp::SymbolKind::State, loop.remaining, {wp::var(x, loop.sort)}, wp::boolSort());
          prologue.push_back({loop.span, gcl::ForallUpdate{{wp::Binder{x, loop.sort}}, wp::trueTerm(), target,
                                                           wp::substituteVar(loop.where, loop.var, wp::var(x, loop.sort))}});
        }
        prologue.push_back({loop.span, gcl::HoleIntro{{{element.name(), loop.sort}}}});
        prologue.push_back({loop.span, gcl::Assert{gcl::AssertKind::Where, remaining, "the element of the loop"}});
        prologue.push_back({loop.span, gcl::Assign{{remaining}, {wp::falseTerm()}}});
        cursor.prologue = std::move(prologue);
        Renaming env = top.env;
        env.vars[loop.var] = element;
        std::string where = fmt::format("iteration {} of `{}` ({})", top.iteration, loop.title, lineOf(loop.span, sources_));
        enterBlock(cursor, loop.body, std::move(env), where, top.iteration);
        break;
      }
      case Frame::Kind::While: {
        const WhileNode& loop = *top.loop;
        // The loop goes on while its condition has a solution on this state.
        GroundQuery q = makeQuery(state);
        Renaming probe = top.env;
        for (const auto& h : loop.holes) {
          q.addHole(h.name, h.sort);
          probe.holes.erase(h.name);
        }
        wp::Substitution s;
        for (const auto& [name, term] : probe.vars) s.bindVar(name, term);
        for (const auto& [name, term] : probe.holes) s.bindHole(name, term);
        q.addConjunct(s.apply(loop.condition), 0);
        structural = true;
        auto answer = solver_.solve(q);
        if (answer.status == smt::Status::Unknown) {
          unknown = true;
          unknownReason_ = answer.reason;
          return std::nullopt;
        }
        if (answer.status == smt::Status::Unsat) {
          cursor.frames.pop_back();
          break;
        }
        if (top.iteration >= options_.whileLimit) {
          unknown = true;
          unknownReason_ = fmt::format("`{}` did not end after {} iterations", loop.title, options_.whileLimit);
          return std::nullopt;
        }
        ++top.iteration;
        Renaming env = top.env;
        std::string suffix = holeSuffix(positionKey(cursor));
        for (const auto& h : loop.holes) env.holes[h.name] = wp::hole(h.name + suffix, h.sort);
        std::string where = fmt::format("iteration {} of `{}` ({})", top.iteration, loop.title, lineOf(loop.span, sources_));
        enterBlock(cursor, loop.body, std::move(env), where, top.iteration);
        break;
      }
    }
  }
  if (!cursor.prologue.empty()) {  // a foreach iteration with no steps still chooses its element
    Segment s;
    s.block = std::move(cursor.prologue);
    cursor.prologue.clear();
    s.holes = introducedHoles(s.block);
    s.key = "end.";
    s.structural = structural;
    return s;
  }
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------

GroundQuery Planner::makeQuery(const State& state) const {
  GroundQuery q(view_, state);
  for (const auto& [name, value] : bindings_) q.bindVar(name, value);
  return q;
}

void Planner::declareHoles(GroundQuery& q, const std::vector<Requirement>& reqs,
                           const std::vector<wp::NameSort>& own) const {
  for (const auto& h : own)
    if (!q.findHole(h.name)) q.addHole(h.name, h.sort);
  for (const auto& r : reqs)
    for (const auto& h : wp::holes(r.term))
      if (!q.findHole(h.name)) q.addHole(h.name, h.sort);
}

std::vector<Requirement> Planner::requirementsOf(const Segment& segment) {
  std::vector<Requirement> out;
  for (const auto& site : segment.sites) {
    Label label;
    label.kind = site.origin == "the element of the loop" ? Label::Kind::Element
                 : site.origin == "`require final`"        ? Label::Kind::Final
                                                           : Label::Kind::Requirement;
    label.span = site.span;
    label.origin = site.origin;
    label.where = segment.where;
    label.iteration = segment.iteration;
    std::vector<Term> parts;
    splitConjuncts(site.term, parts);
    for (auto& part : parts) out.push_back(Requirement{std::move(part), addLabel(label)});
  }
  return out;
}

smt::SolveResult Planner::solveNode(Node& node) {
  GroundQuery q = makeQuery(node.state);
  std::vector<Requirement> all = node.base;
  auto learnedIt = learned_.find(node.segment.key);
  if (learnedIt != learned_.end()) all.insert(all.end(), learnedIt->second.begin(), learnedIt->second.end());
  declareHoles(q, all, node.segment.holes);
  for (const auto& r : all) q.addConjunct(r.term, r.label);
  // Blocking clauses: one earlier choice of this segment's own holes each.
  for (const auto& choice : node.blocked) {
    std::vector<smt::GId> differs;
    for (const auto& [name, value] : choice)
      if (auto h = q.findHole(name))
        differs.push_back(q.make(smt::GKind::Ne, {q.holeRef(*h), q.constant(value)}));
    Label label;
    label.kind = Label::Kind::Blocking;
    q.addGroundConjunct(q.make(smt::GKind::Or, std::move(differs)), addLabel(std::move(label)));
  }
  auto result = solver_.solve(q);
  ++stats_.queries;
  if (result.usedZ3) ++stats_.z3Queries;
  if (result.status == smt::Status::Sat) {
    node.model.clear();
    for (const auto& h : node.segment.holes)
      if (auto id = q.findHole(h.name)) node.model.emplace_back(h.name, result.model[*id]);
  }
  return result;
}

// ---------------------------------------------------------------------------------------------
// Execution on the concrete state

void Planner::execute(const gcl::Block& block, State& state, GroundQuery& q, Plan& plan) {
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
            std::vector<std::size_t> at(n.binders.size(), 0);
            bool empty = false;
            for (const auto& b : n.binders) empty = empty || view_.entities(b.sort.base).empty();
            while (!empty) {
              for (std::size_t i = 0; i < n.binders.size(); ++i)
                q.bindVar(n.binders[i].name, view_.entities(n.binders[i].sort.base)[at[i]]);
              if (q.evaluate(n.guard).isTrue()) {
                std::vector<Value> args;
                for (const auto& a : n.target.args()) args.push_back(q.evaluate(a));
                writes.emplace_back(std::move(args), q.evaluate(n.value));
              }
              std::size_t i = n.binders.size();
              while (i > 0 && ++at[i - 1] == view_.entities(n.binders[i - 1].sort.base).size()) at[--i] = 0;
              if (i == 0) break;
            }
            for (const auto& [args, value] : writes) state.write(*id, args, value);
          } else if constexpr (std::is_same_v<T, gcl::Assert>) {
            // The model satisfies every assert; checking it here catches a grounding bug at
            // the step where it happens instead of in the checker.
            if (!q.evaluate(n.condition).isTrue())
              throw std::logic_error(fmt::format("the chosen values violate {} ({})", n.origin, wp::print(n.condition)));
          } else if constexpr (std::is_same_v<T, gcl::Call>) {
            State before = state;
            execute(n.body, state, q, plan);
            emitSteps(n, before, state, q, plan);
          } else if constexpr (std::is_same_v<T, gcl::If>) {
            for (const auto& b : n.branches)
              if (q.evaluate(b.guard).isTrue()) {
                execute(b.body, state, q, plan);
                return;
              }
            throw std::logic_error("no guard of an `if` holds");
          } else if constexpr (std::is_same_v<T, gcl::Abort>) {
            throw std::logic_error("`abort` reached");
          } else if constexpr (std::is_same_v<T, gcl::Do>) {
            throw smt::GroundError("a `do` loop in an outline");
          }
        },
        c.node);
  }
}

bool updatesProcessed(const gcl::Block& block) {
  for (const auto& c : block) {
    if (const auto* u = std::get_if<gcl::ForallUpdate>(&c.node); u && u->target.name() == "processed") return true;
    if (const auto* a = std::get_if<gcl::Assign>(&c.node))
      for (const auto& t : a->targets)
        if (t.name() == "processed") return true;
  }
  return false;
}

// The physical steps of one executed call, read off the stdlib's physical state (plan.h).
void Planner::emitSteps(const gcl::Call& call, const State& before, const State& after, GroundQuery& q, Plan& plan) {
  auto read = [](const State& s, const char* name, std::span<const Value> args = {}) -> std::optional<Value> {
    auto id = s.symbolId(name);
    if (!id) return std::nullopt;
    return s.read(*id, args);
  };
  auto r0 = read(before, "robot"), r1 = read(after, "robot");
  if (r0 && r1 && *r0 != *r1 && r0->tag == Value::Tag::Entity && r1->tag == Value::Tag::Entity) {
    auto route = view_.routes().route(world::BaseId{r0->index()}, world::BaseId{r1->index()});
    if (!route) throw std::logic_error("the robot moved between unconnected bases");
    plan.steps.push_back(Step{MoveStep{route->bases, route->length}});
  }
  auto h0 = read(before, "holding"), h1 = read(after, "holding");
  if (h0 && h1 && *h0 != *h1) {
    if (h0->tag == Value::Tag::Entity) {  // put down
      auto slot = read(after, "loc", std::span<const Value>(&*h0, 1));
      if (slot && slot->tag == Value::Tag::Entity)
        plan.steps.push_back(Step{PlaceStep{world::ObjectId{h0->index()}, world::SlotId{slot->index()}}});
    }
    if (h1->tag == Value::Tag::Entity) {  // taken
      auto slot = read(before, "loc", std::span<const Value>(&*h1, 1));
      if (slot && slot->tag == Value::Tag::Entity)
        plan.steps.push_back(Step{PickupStep{world::ObjectId{h1->index()}, world::SlotId{slot->index()}}});
    }
  }
  if (updatesProcessed(call.body))
    for (const auto& a : call.args)
      if (a.sort().base == wp::BaseSort::Region) {
        plan.steps.push_back(Step{RunStep{world::RegionId{q.evaluate(a).index()}}});
        break;
      }
}

// ---------------------------------------------------------------------------------------------

NoPlan Planner::noPlanFrom(const std::vector<std::size_t>& core, NoPlan::Kind kind, std::string reason) {
  NoPlan out;
  out.kind = kind;
  out.outline = program_.name;
  // The requirement to name: a written one (not the loop's element, not a blocking clause),
  // from the latest segment, since that is where the search ran out.
  const Label* best = nullptr;
  for (std::size_t id : core) {
    const Label& l = labels_[id];
    if (l.kind == Label::Kind::Blocking || l.kind == Label::Kind::Element) continue;
    if (!best || l.sequence > best->sequence) best = &l;
  }
  if (best) {
    out.iteration = best->iteration;
    out.requirement = sourceText(best->span, sources_);
    out.source = best->span;
    if (reason.empty()) {
      reason = fmt::format("{} cannot hold", best->origin);
      if (!out.requirement.empty()) reason = fmt::format("{} `{}` cannot hold", best->origin, out.requirement);
      if (!best->where.empty()) reason += " in " + best->where;
      else if (best->kind == Label::Kind::Final) reason += " at the end";
    }
  }
  if (reason.empty()) reason = "no choice satisfies the outline";
  out.reason = std::move(reason);
  return out;
}

PlanOutcome Planner::run(const State& initial) {
  PlanOutcome outcome;
  Plan plan;
  plan.outline = program_.name;
  plan.strategy = "incremental";
  std::vector<Node> stack;
  Cursor cursor;
  enterBlock(cursor, program_.body, {}, "", std::nullopt);
  State state = initial;
  bool finalDone = program_.final.isTrue();
  auto finish = [&](PlanOutcome::Kind kind) {
    outcome.kind = kind;
    outcome.stats = stats_;
    return outcome;
  };

  // Makes the node for the next segment; false at the end of the outline.
  auto prepare = [&](Node& node, bool& unknown) -> bool {
    node.before = cursor;
    node.finalBefore = finalDone;
    node.state = state;
    node.steps = plan.steps.size();
    auto segment = next(cursor, state, unknown);
    if (unknown) return false;
    if (!segment) {
      if (finalDone) return false;
      segment = Segment{};
      segment->key = "final.";
      segment->where = "";
      segment->final = true;
    } else if (!finalDone && isLast(cursor)) {
      segment->final = true;
    }
    if (segment->final) {
      segment->block.push_back({program_.finalSpan, gcl::Assert{gcl::AssertKind::Always, program_.final, "`require final`"}});
      finalDone = true;
    }
    gcl::Block prefix;
    collectAsserts(segment->block, prefix, segment->sites, "");
    node.segment = std::move(*segment);
    node.after = cursor;
    ++sequence_;
    node.base = requirementsOf(node.segment);
    return true;
  };

  while (true) {
    if (timedOut()) {
      outcome.noPlan = noPlanFrom({}, NoPlan::Kind::Unknown, "the time limit ran out");
      return finish(PlanOutcome::Kind::Unknown);
    }
    Node node;
    bool unknown = false;
    if (!prepare(node, unknown)) {
      if (unknown) {
        outcome.noPlan = noPlanFrom({}, NoPlan::Kind::Unknown, unknownReason_);
        return finish(PlanOutcome::Kind::Unknown);
      }
      outcome.plan = std::move(plan);
      outcome.finalState = state;
      return finish(PlanOutcome::Kind::Found);
    }
    smt::SolveResult result = solveNode(node);
    // Backtrack until some segment has a choice again.
    while (result.status == smt::Status::Unsat) {
      if (stack.empty()) {
        outcome.noPlan = noPlanFrom(result.core, NoPlan::Kind::Unsat);
        return finish(PlanOutcome::Kind::NoPlan);
      }
      Node parent = std::move(stack.back());
      stack.pop_back();
      ++stats_.backtracks;
      if (options_.maxBacktracks && stats_.backtracks > *options_.maxBacktracks) {
        outcome.noPlan = noPlanFrom(result.core, NoPlan::Kind::Unknown,
                                    fmt::format("gave up after {} backtracks", *options_.maxBacktracks));
        return finish(PlanOutcome::Kind::Unknown);
      }
      if (timedOut()) {
        outcome.noPlan = noPlanFrom({}, NoPlan::Kind::Unknown, "the time limit ran out");
        return finish(PlanOutcome::Kind::Unknown);
      }
      // Learn from the failure where that is sound and small; block the choice otherwise.
      bool regressed = false;
      if (options_.learn && !node.segment.structural) {
        std::vector<Requirement> core;
        bool usable = true;
        for (std::size_t id : result.core) {
          if (labels_[id].kind == Label::Kind::Blocking) usable = false;
        }
        if (usable) {
          std::vector<Requirement> all = node.base;
          auto it = learned_.find(node.segment.key);
          if (it != learned_.end()) all.insert(all.end(), it->second.begin(), it->second.end());
          for (const auto& r : all)
            if (std::find(result.core.begin(), result.core.end(), r.label) != result.core.end()) core.push_back(r);
          std::vector<Requirement> lifted;
          std::vector<std::string> foreign;
          gcl::Block effects = effectsOf(parent.segment.block);
          for (const auto& r : core) {
            wp::WpContext ctx;
            Term t = wp::wp(effects, r.term, ctx);
            for (const auto& h : wp::holes(t))
              if (std::none_of(parent.segment.holes.begin(), parent.segment.holes.end(),
                               [&](const wp::NameSort& own) { return own.name == h.name; }) &&
                  std::find(foreign.begin(), foreign.end(), h.name) == foreign.end())
                foreign.push_back(h.name);
            std::vector<Term> parts;
            splitConjuncts(t, parts);
            for (auto& part : parts) {
              labels_.push_back(labels_[r.label]);  // the same requirement, one level up
              lifted.push_back(Requirement{std::move(part), labels_.size() - 1});
            }
          }
          auto& list = learned_[parent.segment.key];
          if (!core.empty() && foreign.size() <= options_.regressionHoleLimit &&
              list.size() + lifted.size() <= kMaxLearnedPerPosition) {
            for (auto& r : lifted) list.push_back(std::move(r));
            stats_.learned += lifted.size();
            regressed = true;
          }
        }
      }
      if (!regressed) parent.blocked.push_back(parent.model);
      state = parent.state;
      cursor = parent.before;
      plan.steps.resize(parent.steps);
      finalDone = parent.finalBefore;
      node = std::move(parent);
      result = solveNode(node);
    }
    if (result.status == smt::Status::Unknown) {
      outcome.noPlan = noPlanFrom({}, NoPlan::Kind::Unknown, result.reason);
      return finish(PlanOutcome::Kind::Unknown);
    }
    // Execute the chosen values.
    cursor = node.after;
    finalDone = node.finalBefore || node.segment.final;
    GroundQuery q = makeQuery(state);
    for (const auto& [name, value] : node.model) q.fixHole(name, value);
    state = node.state;
    execute(node.segment.block, state, q, plan);
    ++stats_.segments;
    stack.push_back(std::move(node));
  }
}

}  // namespace

PlanOutcome planIncremental(const OutlineProgram& program, const smt::WorldView& view, const State& initial,
                            const std::map<std::string, Value>& bindings, const PlanOptions& options,
                            const frontend::SourceManager& sources) {
  Planner planner(program, view, bindings, options, sources);
  PlanOutcome outcome = planner.run(initial);
  return outcome;
}

bool holdsOn(const wp::Term& formula, const smt::WorldView& view, const State& state,
             const std::map<std::string, Value>& bindings) {
  GroundQuery q(view, state);
  for (const auto& [name, value] : bindings) q.bindVar(name, value);
  return q.evaluate(formula).isTrue();
}

}  // namespace tampc::runtime
