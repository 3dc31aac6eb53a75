#include "runtime/cursor.h"

#include <fmt/format.h>

#include <algorithm>

#include "runtime/explain.h"

namespace tampc::runtime {

namespace gcl = wp::gcl;
using Frame = Cursor::Frame;
using smt::GroundQuery;
using wp::Term;

Position Position::withoutIterations() const {
  Position out = *this;
  for (auto& p : out.parts_)
    if (p.step == Step::Foreach || p.step == Step::While) p.index = 0;
  return out;
}

Position Position::end() {
  Position p;
  p.push(Step::End, 0);
  return p;
}

Position Position::final() {
  Position p;
  p.push(Step::Final, 0);
  return p;
}

std::size_t Position::hash() const {
  std::size_t h = parts_.size();
  for (const auto& p : parts_)
    h = h * 1000003u ^ (static_cast<std::size_t>(p.step) << 32 | p.index);
  return h;
}

Cursor ProgramWalker::start() const {
  Cursor cursor;
  enterBlock(cursor, program_.body, {}, "", std::nullopt);
  return cursor;
}

// Hole instances are numbered by the position they are first made at, so a position revisited
// after backtracking names its holes as before (its learned requirements mention them).
std::string ProgramWalker::holeSuffix(const Position& position) {
  auto [it, inserted] = ids_.emplace(position, ids_.size() + 1);
  return fmt::format("#{}", it->second);
}

Position ProgramWalker::positionOf(const Cursor& cursor) const {
  Position position;
  for (const auto& f : cursor.frames_) {
    switch (f.kind) {
      case Frame::Kind::Block: position.push(Position::Step::Block, f.index); break;
      case Frame::Kind::Items: position.push(Position::Step::Items, f.index); break;
      case Frame::Kind::Foreach: position.push(Position::Step::Foreach, f.iteration); break;
      case Frame::Kind::While: position.push(Position::Step::While, f.iteration); break;
    }
  }
  return position;
}

void ProgramWalker::enterBlock(Cursor& cursor, const ProgramBlock& block, Renaming env, std::string where,
                               std::optional<std::uint64_t> iteration) const {
  Frame f;
  f.kind = Frame::Kind::Block;
  f.block = &block;
  f.env = std::make_shared<const Renaming>(std::move(env));
  f.where = std::move(where);
  f.iterationNumber = iteration;
  cursor.frames_.push_back(std::move(f));
}

// A piece instance: its holes renamed for the position, cut around calls that have handlers.
// In a cut piece each segment assigns the holes it introduces to their carriers, and the
// segments and handlers after it read the carriers instead of the holes (unroll.h).
void ProgramWalker::enterSteps(Cursor& cursor, const StepsNode& steps, const Cursor::Frame& parent) {
  Renaming r = *parent.env;
  std::string suffix = holeSuffix(positionOf(cursor));
  for (const auto& h : steps.holes) {
    if (auto it = steps.reads.find(h.name); it != steps.reads.end())
      r.holes[h.name] = wp::stateVar(it->second, wp::Sort{h.sort.base, true});
    else if (!r.holes.count(h.name))
      r.holes[h.name] = wp::hole(h.name + suffix, h.sort);
  }
  static const std::map<std::string, std::string> none;
  auto carriersIt = program_.carriers.find(steps.index);
  const auto& carriers = carriersIt != program_.carriers.end() ? carriersIt->second : none;
  gcl::Block body = rename(steps.piece->body, r);
  auto items = std::make_shared<std::vector<Cursor::Item>>();
  Renaming carried;  // renamed hole -> its carrier, for the holes earlier segments chose
  gcl::Block current;
  auto flush = [&] {
    if (current.empty()) return;
    gcl::Block block = rename(current, carried);
    auto introduced = carriers.empty() ? std::vector<wp::NameSort>{} : introducedHoles(block);
    for (const auto& [name, carrier] : carriers) {
      const Term& chosen = r.holes.at(name);
      bool here = std::any_of(introduced.begin(), introduced.end(),
                              [&](const wp::NameSort& h) { return h.name == chosen.name(); });
      if (!here || carried.holes.count(chosen.name())) continue;
      Term state = wp::stateVar(carrier, wp::Sort{chosen.sort().base, true});
      block.push_back({steps.piece->span, gcl::Assign{{state}, {chosen}}});
      carried.holes[chosen.name()] = state;
    }
    items->push_back(Cursor::Item{std::move(block), nullptr, {}});
    current.clear();
  };
  auto handlerFor = [&](const std::string& action, wp::HandlerWhen when) -> const HandlerProgram* {
    if (steps.inHandler) return nullptr;
    for (const auto& h : program_.handlers)
      if (h.action == action && h.when == when) return &h;
    return nullptr;
  };
  auto handlerItem = [&](const HandlerProgram& h, const std::vector<Term>& args) {
    Renaming env = *parent.env;
    for (std::size_t i = 0; i < h.patterns.size() && i < args.size(); ++i) {
      const auto& p = h.patterns[i];
      if (p.wildcard) continue;
      Term arg = rename(args[i], carried);
      if (p.isHole) env.holes[p.name] = arg;
      else env.vars[p.name] = arg;
    }
    return Cursor::Item{{}, &h, std::move(env)};
  };
  for (auto& c : body) {
    const auto* call = std::get_if<gcl::Call>(&c.node);
    const HandlerProgram* before = call ? handlerFor(call->action, wp::HandlerWhen::Before) : nullptr;
    const HandlerProgram* after = call ? handlerFor(call->action, wp::HandlerWhen::After) : nullptr;
    std::vector<Term> args = call ? call->args : std::vector<Term>{};
    if (before) {
      flush();
      items->push_back(handlerItem(*before, args));
    }
    current.push_back(std::move(c));
    if (after) {
      flush();
      items->push_back(handlerItem(*after, args));
    }
  }
  flush();
  Cursor::Frame f;
  f.kind = Cursor::Frame::Kind::Items;
  f.items = std::move(items);
  f.env = parent.env;
  f.where = parent.where;
  f.iterationNumber = parent.iterationNumber;
  cursor.frames_.push_back(std::move(f));
}

bool ProgramWalker::isLast(const Cursor& cursor) const {
  for (const auto& f : cursor.frames_) {
    switch (f.kind) {
      case Frame::Kind::Block:
        // A later node may yield a segment; even a later foreach may have elements.
        if (f.index < f.block->size()) return false;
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

void ProgramWalker::appendFinal(Segment& segment) const {
  // One assert per `require final`: under one label for all of them, a conflict that needs only
  // the second was named by the first one's text.
  for (const auto& part : program_.finalParts)
    segment.block.push_back({part.span, gcl::Assert{gcl::AssertKind::Final, part.condition, "`require final`"}});
  segment.final = true;
}

std::vector<smt::Value> loopElements(const ForeachNode& loop, const QueryBuilder& queries, const State& state) {
  std::vector<smt::Value> elements;
  GroundQuery where = queries.make(state);
  for (const auto& x : queries.view().entities(loop.sort.base)) {
    where.bindVar(loop.var, x);
    if (where.evaluate(loop.where).isTrue()) elements.push_back(x);
  }
  return elements;
}

// The next iteration of the foreach at the top: a fresh element hole, chosen among the loop's
// remaining elements (the set is fixed at the first iteration), and the body entered with the
// loop variable bound to it (or to its carrier, when the body is cut).
void ProgramWalker::startIteration(Cursor& cursor, Frame& top) {
  const ForeachNode& loop = *top.foreach;
  ++top.iteration;
  std::string suffix = holeSuffix(positionOf(cursor));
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
  prologue.push_back({loop.span, gcl::Assert{gcl::AssertKind::Element, remaining, "the element of the loop"}});
  prologue.push_back({loop.span, gcl::Assign{{remaining}, {wp::falseTerm()}}});
  Renaming env = *top.env;
  env.vars[loop.var] = element;
  if (!loop.carrier.empty()) {  // the body is cut: its later segments read the element from state
    Term state = wp::stateVar(loop.carrier, wp::Sort{loop.sort.base, true});
    prologue.push_back({loop.span, gcl::Assign{{state}, {element}}});
    env.vars[loop.var] = state;
  }
  cursor.prologue_ = std::move(prologue);
  std::string where = fmt::format("iteration {} of `{}` ({})", top.iteration, loop.title, lineOf(loop.span, sources_));
  enterBlock(cursor, loop.body, std::move(env), where, top.iteration);
}

// The next node of the block at the top: a piece's segments, or a loop's frame. A foreach whose
// set reads the state makes what follows `structural`.
void ProgramWalker::enterNode(Cursor& cursor, const State& state, bool& structural) {
  Frame& top = cursor.frames_.back();
  const ProgramNode& node = (*top.block)[top.index++];
  if (const auto* steps = std::get_if<StepsNode>(&node.node)) {
    Frame parent = top;
    enterSteps(cursor, *steps, parent);
  } else if (const auto* loop = std::get_if<ForeachNode>(&node.node)) {
    GroundQuery q = queries_.make(state);
    std::size_t total = 0;
    for (const auto& e : queries_.view().entities(loop->sort.base)) {
      q.bindVar(loop->var, e);
      if (q.evaluate(loop->where).isTrue()) ++total;
    }
    if (!loop->staticSet) structural = true;
    Frame f;
    f.kind = Frame::Kind::Foreach;
    f.foreach = loop;
    f.total = total;
    f.env = top.env;
    cursor.frames_.push_back(std::move(f));
  } else {
    Frame f;
    f.kind = Frame::Kind::While;
    f.loop = &std::get<WhileNode>(node.node);
    f.env = top.env;
    cursor.frames_.push_back(std::move(f));
  }
}

// The exit test of the `while exists` at the top: the loop goes on while its condition has a
// solution on this state. The reason when that cannot be decided or the loop runs too long.
std::optional<std::string> ProgramWalker::continueWhile(Cursor& cursor, const State& state) {
  Frame& top = cursor.frames_.back();
  const WhileNode& loop = *top.loop;
  GroundQuery q = queries_.make(state);
  Renaming probe = *top.env;
  for (const auto& h : loop.holes) {
    q.addHole(h.name, h.sort);
    probe.holes.erase(h.name);
  }
  q.addConjunct(rename(loop.condition, probe), 0);
  auto answer = solver_.solve(q);
  if (answer.status == smt::Status::Unknown) return answer.reason;
  if (answer.status == smt::Status::Unsat) {
    cursor.frames_.pop_back();
    return std::nullopt;
  }
  if (top.iteration >= whileLimit_)
    return fmt::format("`{}` did not end after {} iterations", loop.title, whileLimit_);
  ++top.iteration;
  Renaming env = *top.env;
  std::string suffix = holeSuffix(positionOf(cursor));
  for (const auto& h : loop.holes) env.holes[h.name] = wp::hole(h.name + suffix, h.sort);
  std::string where = fmt::format("iteration {} of `{}` ({})", top.iteration, loop.title, lineOf(loop.span, sources_));
  enterBlock(cursor, loop.body, std::move(env), where, top.iteration);
  return std::nullopt;
}

Advance ProgramWalker::next(Cursor& cursor, const State& state) {
  bool structural = false;
  auto segment = [&](gcl::Block block, Position position) {
    Advance out;
    out.kind = Advance::Kind::Segment;
    Segment& s = out.segment;
    s.block = std::move(cursor.prologue_);
    cursor.prologue_.clear();
    s.block.insert(s.block.end(), block.begin(), block.end());
    s.holes = introducedHoles(s.block);
    s.position = std::move(position);
    s.structural = structural;
    for (auto f = cursor.frames_.rbegin(); f != cursor.frames_.rend() && !s.loop; ++f)
      if (f->kind == Frame::Kind::Foreach) {
        s.loop = f->foreach;
        s.loopIteration = f->iteration;
        s.loopIterations = f->total;
      }
    return out;
  };
  while (!cursor.frames_.empty()) {
    Frame& top = cursor.frames_.back();
    switch (top.kind) {
      case Frame::Kind::Block:
        if (top.index >= top.block->size()) cursor.frames_.pop_back();
        else enterNode(cursor, state, structural);
        break;
      case Frame::Kind::Items: {
        if (top.index >= top.items->size()) {
          cursor.frames_.pop_back();
          break;
        }
        const Cursor::Item& item = (*top.items)[top.index];
        Position position = positionOf(cursor);
        ++top.index;
        if (item.handler) {
          Frame parent = top;
          enterBlock(cursor, item.handler->body, item.handlerEnv, parent.where, parent.iterationNumber);
          break;
        }
        Advance out = segment(item.block, std::move(position));
        out.segment.where = top.where;
        out.segment.iteration = top.iterationNumber;
        return out;
      }
      case Frame::Kind::Foreach: {
        if (top.iteration >= top.total) {
          cursor.frames_.pop_back();
          break;
        }
        startIteration(cursor, top);
        break;
      }
      case Frame::Kind::While:
        if (auto undecided = continueWhile(cursor, state)) return Advance{Advance::Kind::Undecided, {}, *undecided};
        structural = true;
        break;
    }
  }
  if (!cursor.prologue_.empty()) return segment({}, Position::end());  // a foreach iteration with no steps still chooses its element
  return Advance{};
}

}  // namespace tampc::runtime
