// Preparing a checked outline for the planner (planner_setup.h). The program is built from the
// outline's lowered IR alone (unroll.h); the parameters are bound from the outline's AST.
#include "runtime/planner_setup.h"

#include "runtime/stdlib_symbols.h"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <stdexcept>

#include "frontend/builtins.h"
#include "runtime/goal.h"
#include "runtime/supported.h"
#include "wp/lower.h"
#include "wp/print.h"

namespace tampc::runtime {

namespace ast = frontend::ast;
using frontend::DiagKind;
using smt::Value;

frontend::ast::Decl* findOutline(ast::Unit& unit, frontend::Diagnostics& diags) {
  ast::Decl* found = nullptr;
  for (auto& decl : unit.modules.back().decls) {
    if (!std::holds_alternative<ast::OutlineDecl>(decl->node)) continue;
    if (found) {
      diags.error(DiagKind::PlanNoOutline, decl->nameSpan,
                  "this file has more than one outline; tampc runs the first, `{}`", found->name);
      return nullptr;
    }
    found = decl.get();
  }
  if (!found)
    diags.error(DiagKind::PlanNoOutline, frontend::Span{unit.modules.back().file, 0, 0},
                "this file has no `outline` to run");
  return found;
}

namespace {

std::optional<std::int64_t> parseInt(const std::string& text) {
  std::int64_t value = 0;
  auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

// The value of `text` for a parameter of `sort`, or nothing.
std::optional<Value> entityNamed(const std::string& text, ast::Sort sort, const world::World& world) {
  const auto& d = world.domain;
  switch (sort.base) {
    case ast::BaseSort::Int:
      if (auto v = parseInt(text)) return Value::integer(*v);
      return std::nullopt;
    case ast::BaseSort::Bool:
      if (text == "true" || text == "false") return Value::boolean(text == "true");
      return std::nullopt;
    case ast::BaseSort::Region:
      if (auto id = d.findRegion(text)) return Value::entity(sort.base, id->index);
      return std::nullopt;
    case ast::BaseSort::Area:
      if (auto id = d.findArea(text)) return Value::entity(sort.base, id->index);
      return std::nullopt;
    case ast::BaseSort::Base:
      if (auto id = d.findBase(text)) return Value::entity(sort.base, id->index);
      return std::nullopt;
    case ast::BaseSort::Slot:
      if (auto id = d.findSlot(text)) return Value::entity(sort.base, id->index);
      return std::nullopt;
    case ast::BaseSort::Object:
      if (world.scene)
        if (auto id = world.scene->findObject(text)) return Value::entity(sort.base, id->index);
      return std::nullopt;
    default: return std::nullopt;
  }
}

// An integer the outline fixes: a literal, or a parameter bound to an integer.
std::optional<std::int64_t> fixedInt(const ast::Expr& e, const std::map<std::string, Value>& bindings) {
  if (const auto* n = std::get_if<ast::NameRef>(&e.node)) {
    auto it = bindings.find(n->name);
    if (n->ref == ast::RefKind::Local && it != bindings.end() && it->second.tag == Value::Tag::Int) return it->second.v;
  } else if (const auto* i = std::get_if<ast::IntLiteral>(&e.node)) {
    return i->value;
  }
  return std::nullopt;
}

bool isTraveled(const ast::Expr& e) {
  const auto* n = std::get_if<ast::NameRef>(&e.node);
  return n && n->name == physicalSymbol(Physical::Traveled).name && n->ref == ast::RefKind::State;
}

// The travel bounds of a `require always` condition, in either order (`traveled < X`,
// `X >= traveled`), also inside a conjunction: (X, whether the comparison is strict).
void travelBounds(const ast::Expr& e, const std::map<std::string, Value>& bindings,
                  std::vector<std::pair<std::int64_t, bool>>& out) {
  const auto* b = std::get_if<ast::Binary>(&e.node);
  if (!b) return;
  if (b->op == ast::BinaryOp::And) {
    travelBounds(*b->lhs, bindings, out);
    travelBounds(*b->rhs, bindings, out);
    return;
  }
  const ast::Expr* other = nullptr;
  std::optional<bool> strict;
  if (isTraveled(*b->lhs) && (b->op == ast::BinaryOp::Lt || b->op == ast::BinaryOp::Le)) {
    other = b->rhs.get();
    strict = b->op == ast::BinaryOp::Lt;
  } else if (isTraveled(*b->rhs) && (b->op == ast::BinaryOp::Gt || b->op == ast::BinaryOp::Ge)) {
    other = b->lhs.get();
    strict = b->op == ast::BinaryOp::Gt;
  }
  if (!other) return;
  if (auto value = fixedInt(*other, bindings)) out.emplace_back(*value, *strict);
}

// The travel bound the checker replays with: the tightest `require always` bound on `traveled`
// with the outline's own comparison (`traveled < 40` is tighter than `traveled <= 40`). Any other
// form of the requirement is still the planner's to keep; only the checker does not see it.
void findBound(const ast::OutlineDecl& outline, const std::map<std::string, Value>& bindings,
               std::optional<std::int64_t>& bound, bool& strict) {
  std::vector<std::pair<std::int64_t, bool>> found;
  for (const auto& r : outline.requirements)
    if (r.kind == ast::RequireKind::Always) travelBounds(*r.condition, bindings, found);
  for (const auto& [value, isStrict] : found)
    if (!bound || value < *bound || (value == *bound && isStrict && !strict)) {
      bound = value;
      strict = isStrict;
    }
}

// The areas every Path hole must not cross: top-level `!crosses(?p, A)` conjuncts of the
// outline's `require path`, which DESIGN.md §3 turns into routes over the remaining graph.
void findAvoided(const wp::Term& t, const std::map<std::string, Value>& bindings, std::vector<world::AreaId>& out) {
  if (t.kind() == wp::Kind::And) {
    for (const auto& a : t.args()) findAvoided(a, bindings, out);
    return;
  }
  if (t.kind() != wp::Kind::Not) return;
  const wp::Term& inner = t.arg(0);
  if (inner.kind() != wp::Kind::App || inner.symbol() != wp::SymbolKind::Builtin ||
      inner.builtin() != static_cast<int>(frontend::Builtin::Crosses))
    return;
  const wp::Term& area = inner.arg(1);
  if (area.kind() != wp::Kind::Var) return;
  auto it = bindings.find(area.name());
  if (it == bindings.end() || it->second.tag != Value::Tag::Entity) return;
  world::AreaId id{it->second.index()};
  if (std::find(out.begin(), out.end(), id) == out.end()) out.push_back(id);
}

}  // namespace

CheckValue checkValueOf(const Value& v) {
  switch (v.tag) {
    case Value::Tag::Undefined: return GoalValue::undefined();
    case Value::Tag::None: return GoalValue::none();
    case Value::Tag::Bool: return GoalValue::boolean(v.isTrue());
    case Value::Tag::Int: return GoalValue::integer(v.v);
    case Value::Tag::Entity: return GoalValue::entity(v.sort, v.index());
  }
  return GoalValue::undefined();
}

OutlineParams checkParams(const std::map<std::string, Value>& bindings) {
  OutlineParams params;
  for (const auto& [name, value] : bindings) params[name] = checkValueOf(value);
  return params;
}

namespace {

void scanPathAsserts(const wp::gcl::Block& block, const std::map<std::string, Value>& bindings,
                     std::vector<world::AreaId>& out) {
  for (const auto& c : block) {
    if (const auto* a = std::get_if<wp::gcl::Assert>(&c.node); a && a->kind == wp::gcl::AssertKind::Path)
      findAvoided(a->condition, bindings, out);
    if (const auto* call = std::get_if<wp::gcl::Call>(&c.node)) scanPathAsserts(call->body, bindings, out);
  }
}

}  // namespace

// Every parameter's value (planner_setup.h, "Binding rules"), or nothing after reporting why.
std::optional<std::map<std::string, Value>> bindParameters(const ast::Decl& outline, const world::World& world,
                                                           const PlanRequest& request, frontend::Diagnostics& diags) {
  const auto& decl = std::get<ast::OutlineDecl>(outline.node);
  std::map<std::string, std::string> given;  // parameter -> its value's text
  std::map<std::string, std::string> givenBy;  // parameter -> the option that gave it, as written
  bool ok = true;
  // `--max-length N` is `--bind max_length=N` under another spelling: one parameter, one value.
  std::vector<std::pair<std::string, std::string>> options;  // NAME=VALUE, the option as written
  for (const auto& bind : request.binds) options.emplace_back(bind, fmt::format("`--bind {}`", bind));
  if (request.maxLength)
    options.emplace_back(fmt::format("max_length={}", *request.maxLength),
                         fmt::format("`--max-length {}`", *request.maxLength));
  for (const auto& [bind, spelled] : options) {
    auto eq = bind.find('=');
    if (eq == std::string::npos || eq == 0) {
      diags.error(DiagKind::PlanBadBinding, {}, "`--bind {}` is not of the form NAME=VALUE", bind);
      ok = false;
      continue;
    }
    std::string name = bind.substr(0, eq);
    // Wrong whatever the outline says, as any option given twice is: a usage error, not E0502.
    if (auto earlier = givenBy.find(name); earlier != givenBy.end()) {
      diags.error(DiagKind::UsageError, {}, "{} and {} both bind `{}`; give it one value", earlier->second, spelled,
                  name);
      ok = false;
      continue;
    }
    givenBy[name] = spelled;
    if (std::none_of(decl.params.begin(), decl.params.end(), [&](const ast::Param& p) { return p.name == name; })) {
      diags.error(DiagKind::PlanBadBinding, {}, "outline `{}` has no parameter `{}` to bind{}", outline.name, name,
                  request.maxLength && spelled.starts_with("`--max-length")
                      ? ", so `--max-length` has no bound to set; the outline states its own, if any"
                      : "");
      ok = false;
      continue;
    }
    given[name] = bind.substr(eq + 1);
  }
  std::map<std::string, Value> bindings;
  for (const auto& p : decl.params) {
    ast::Sort sort = p.sort.sort;
    std::string text;
    if (auto it = given.find(p.name); it != given.end()) {
      text = it->second;
    } else if (entityNamed(p.name, sort, world)) {
      text = p.name;
    } else if (auto fallback = thesisRegionName(p.name); fallback && entityNamed(std::string(*fallback), sort, world)) {
      text = std::string(*fallback);
    } else {
      diags.error(DiagKind::PlanUnboundParameter, p.span,
                  "parameter `{}: {}` has no value; give one with `--bind {}=...`{}", p.name,
                  ast::sortName(sort), p.name, p.name == "max_length" ? " or `--max-length N`" : "");
      ok = false;
      continue;
    }
    if (auto v = entityNamed(text, sort, world)) {
      bindings[p.name] = *v;
    } else {
      diags.error(DiagKind::PlanBadBinding, p.span, "{} names no {} of the world", givenBy[p.name],
                  sort.base == ast::BaseSort::Int ? std::string("integer") : fmt::format("`{}`", ast::sortName(sort)));
      ok = false;
    }
  }
  if (!ok) return std::nullopt;
  return bindings;
}

std::optional<PreparedOutline> prepareOutline(const ast::Unit& unit, const ast::Decl& outline, const world::World& world,
                                              const PlanRequest& request, frontend::Diagnostics& diags) {
  const auto& decl = std::get<ast::OutlineDecl>(outline.node);
  auto bindings = bindParameters(outline, world, request, diags);
  if (!bindings) return std::nullopt;

  // lowerUnit lowers the whole root module; the program is built from this outline's IR alone.
  wp::LoweredUnit lowered = wp::lowerUnit(unit, diags);
  if (diags.hasErrors()) return std::nullopt;
  auto ir = std::find_if(lowered.outlines.begin(), lowered.outlines.end(),
                         [&](const wp::LoweredOutline& o) { return o.name == outline.name; });
  if (ir == lowered.outlines.end()) throw std::logic_error("an outline of the unit that lowering left out");
  OutlineProgram program = buildProgram(std::move(*ir));
  PreparedOutline prepared;
  prepared.bindings = std::move(*bindings);
  for (const auto& piece : program.lowered.pieces) scanPathAsserts(piece.body, prepared.bindings, prepared.avoided);
  prepared.routes = std::make_unique<world::Routes>(world::Routes::compute(
      world.domain, prepared.avoided.empty() ? world::EdgeFilter{} : world::avoidingAreas(prepared.avoided)));
  prepared.view = std::make_unique<smt::WorldView>(world, *prepared.routes);
  auto initial = initialState(unit, *prepared.view, diags);
  if (!initial) return std::nullopt;
  for (const auto& symbol : program.synthetic)
    initial->add(symbol, *prepared.view, symbol.result.base == wp::BaseSort::Bool ? Value::boolean(false) : Value::none());
  // What the grounder cannot evaluate is refused here, at its source, rather than met mid-search.
  if (!checkSupported(program, *initial, diags)) return std::nullopt;
  prepared.initial = std::move(*initial);
  findBound(decl, prepared.bindings, prepared.bound, prepared.strictBound);
  prepared.program = std::move(program);
  prepared.program.actions = actionSignatures(unit);
  return prepared;
}

CheckOptions checkOptionsFor(const PreparedOutline& prepared) {
  CheckOptions options;
  options.maxLength = prepared.bound;
  options.strict = prepared.strictBound;
  if (!prepared.avoided.empty()) options.allowedPaths = world::avoidingAreas(prepared.avoided);
  if (!prepared.program.final.isTrue()) {
    // The checker judges `require final` with its own evaluator (goal.h), never through the
    // planner's grounding; only the parameter values cross over.
    GoalParams params;
    for (const auto& [name, value] : prepared.bindings) params[name] = checkValueOf(value);
    OutlineGoal goal = outlineGoal(prepared.program.final, std::move(params), prepared.view->world(),
                                   options.allowedPaths);
    options.goal = std::move(goal.check);
    options.goalUnsupported = std::move(goal.unsupported);
  }
  return options;
}

}  // namespace tampc::runtime
