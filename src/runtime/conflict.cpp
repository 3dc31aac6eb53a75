#include "runtime/conflict.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <stdexcept>

#include "runtime/explain.h"
#include "smt/tuples.h"
#include "wp/subst.h"

namespace tampc::runtime {

using smt::Value;
using wp::Term;

namespace {

// The sort of a literal's value: the cell's, or the chain's result.
wp::Sort literalSort(const Literal& l, const StateSymbol& sym) {
  if (l.kind == Literal::Kind::MapsTo) return wp::Sort{frontend::builtinInfo(l.chain.back()).result, false};
  return sym.result;
}

// The literal as a formula, with the cell's arguments and the value given as terms.
Term literalTerm(const Literal& l, const StateSymbol& sym, std::vector<Term> args, const Term& value) {
  Term cell = wp::app(wp::SymbolKind::State, sym.name, std::move(args), sym.result);
  switch (l.kind) {
    case Literal::Kind::Equals: return wp::eq(cell, value);
    case Literal::Kind::AtLeast: return wp::compare(wp::Kind::Ge, cell, value);
    case Literal::Kind::MapsTo:
      for (auto fn : l.chain) {
        const auto& info = frontend::builtinInfo(fn);
        cell = wp::app(wp::SymbolKind::Builtin, std::string(info.name), {cell}, wp::Sort{info.result, false},
                       static_cast<int>(fn));
      }
      return wp::eq(cell, value);
  }
  return wp::trueTerm();
}

// The state as a conflict reads it: every cell the grounder and the decision procedure look at

// `element` when `reqs` treat its entities alike but the one named `except`: they name no other
// and apply no world function to one. Permuting the entities then maps a refutation of `reqs` to
// a refutation on the permuted state, so a nogood need not name them (ConflictAnalysis::nogoodFrom).
std::optional<Alike> alikeSort(const std::vector<Requirement>& reqs, wp::BaseSort element, const std::string& except) {
  if (appliesWorldFunctionTo(reqs, element, except)) return std::nullopt;
  for (const auto& r : reqs)
    for (const auto& v : wp::freeVars(r.term))
      if (v.sort.base == element && v.name != except) return std::nullopt;
  return Alike{element, std::nullopt};
}


}  // namespace

std::optional<Nogood> ConflictAnalysis::analyze(const Conflict& c) {
  std::optional<Nogood> nogood = strongest(c);
  if (nogood && !queries_.make(c.state).evaluate(nogood->term).isTrue())
    throw std::logic_error("a nogood that excludes its own conflict's state");
  return nogood;
}

std::optional<Nogood> ConflictAnalysis::kindOf(NogoodKind kind, std::optional<Nogood> nogood) const {
  if (nogood) nogood->kind = kind;
  return nogood;
}

// The core's requirements first, then the segment's others: the decision procedure looks at
// conjuncts in order, so with cells open it meets the conflict before it enumerates the rest.
// First the strongest generalisation: the whole segment with every finite cell open. When that
// stays unsatisfiable the segment fails whatever happened before, up to Int cells; its
// requirements are then minimised under the open cells (the minimal core of the concrete state
// may lean on a cell, such as where an object stands, that a fuller core does not need). Else,
// in a loop iteration, an element still to come that can never be done, then the elements as a
// set; else (and after the first) cell by cell.
std::optional<Nogood> ConflictAnalysis::strongest(const Conflict& c) {
  auto inCore = [&](const Requirement& r) { return std::find(c.core.begin(), c.core.end(), r.label) != c.core.end(); };
  for (std::size_t id : c.core)
    if (labels_[id].kind == Label::Kind::Blocking) return std::nullopt;  // tied to one concrete state
  std::vector<Requirement> own = c.base, coreReqs;
  own.insert(own.end(), c.learned.begin(), c.learned.end());
  std::copy_if(own.begin(), own.end(), std::back_inserter(coreReqs), inCore);
  if (coreReqs.empty()) return std::nullopt;
  std::vector<Requirement> allReqs = coreReqs;
  for (const auto& r : own)
    if (!inCore(r)) allReqs.push_back(r);
  RecordingState whole(c.state);
  if (!refuter_.refutes(c.state, whole, {}, allReqs, kAnalysisBudget)) return std::nullopt;
  std::vector<OpenCell> open;
  for (const auto& cell : whole.reads())
    if (Refuter::openable(c.state, cell)) open.push_back({cell, {}});
  if (enabled(NogoodKind::WholeSegment) && refuter_.refutes(c.state, open, allReqs, kAnalysisBudget))
    return kindOf(NogoodKind::WholeSegment, wholeSegmentNogood(c, std::move(open), std::move(allReqs)));
  if (c.segment.loop) {
    if (enabled(NogoodKind::StuckElement))
      if (auto stuck = stuckElementNogood(c)) return kindOf(NogoodKind::StuckElement, std::move(stuck));
    RecordingState concrete(c.state);
    if (!refuter_.refutes(c.state, concrete, {}, coreReqs, kAnalysisBudget)) return std::nullopt;
    std::set<std::size_t> bounds;
    auto literals = literalsOf(c, concrete.reads(), coreReqs, bounds);
    std::size_t label = labelOf(c, coreReqs, bounds);
    // Checked against the core and what was learned here (the conflicts of later iterations):
    // the segment's other requirements, over every cell open, would only make the check harder.
    std::vector<Requirement> checked = coreReqs;
    for (const auto& r : c.learned)
      if (!inCore(r)) checked.push_back(r);
    if (enabled(NogoodKind::Symmetric))
      if (auto symmetric = symmetricNogood(c, checked, literals, label)) {
        Nogood nogood{NogoodKind::Symmetric, std::move(*symmetric), {c.segment.loop->remaining}, label};
        for (const auto& l : literals) nogood.symbols.insert(c.state.symbols()[l.cell.symbol].name);
        return nogood;
      }
  }
  if (!enabled(NogoodKind::CellByCell)) return std::nullopt;
  return kindOf(NogoodKind::CellByCell, cellByCellNogood(c, {}, coreReqs, {}));
}

// The segment fails with every finite cell it reads `open`, whatever happened before, up to Int
// cells: its requirements are minimised under the open cells (the minimal core of the concrete
// state may lean on a cell, such as where an object stands, that a fuller core does not need),
// and what is still read is kept cell by cell.
std::optional<Nogood> ConflictAnalysis::wholeSegmentNogood(const Conflict& c, std::vector<OpenCell> open,
                                                           std::vector<Requirement> reqs) {
  CellSet tried;
  for (const auto& o : open) tried.insert(o.cell);
  refuter_.minimise(c.state, open, reqs);
  return cellByCellNogood(c, std::move(open), reqs, std::move(tried));
}

// The cells the decision reads are opened while the refutation holds; those still read are kept
// up to a world function of their value where that suffices (`base(loc(o)) == b4` instead of
// `loc(o) == s43` when every slot of b4 conflicts alike, so the nogood covers every earlier
// choice among those slots). What remains depends on history only through those cells, so the
// parent must avoid them.
std::optional<Nogood> ConflictAnalysis::cellByCellNogood(const Conflict& c, std::vector<OpenCell> open,
                                                         const std::vector<Requirement>& reqs, CellSet tried) {
  CellSet reads;
  if (!refuter_.openWhileRefuted(c.state, reqs, open, tried, reads)) return std::nullopt;
  CellSet finalReads = reads;  // of the refutation with the final `open`
  for (const auto& cell : reads) {
    if (c.state.read(cell.symbol, cell.args).tag != Value::Tag::Entity) continue;
    for (auto& chain : entityChains(c.state.symbols()[cell.symbol].result.base)) {
      std::vector<OpenCell> trial = open;
      trial.push_back({cell, std::move(chain)});
      RecordingState recording(c.state);
      if (refuter_.openDomain(c.state, trial.back()).size() > 1 &&
          refuter_.refutes(c.state, recording, trial, reqs, kAnalysisBudget)) {
        open = std::move(trial);
        finalReads = recording.reads();
        break;
      }
    }
  }
  return nogoodFrom(c, open, reqs, finalReads,
                    c.segment.loop ? alikeSort(reqs, c.segment.loop->sort.base, "") : std::nullopt);
}


// Literals for the cells a decision read: each equal to its value, except an Int state
// variable that every requirement only bounds from above, which becomes a lower bound.
std::vector<Literal> ConflictAnalysis::literalsOf(const Conflict& c, const CellSet& reads,
                                         const std::vector<Requirement>& reqs, std::set<std::size_t>& bounds) const {
  const auto& symbols = c.state.symbols();
  std::vector<Literal> out;
  for (const auto& cell : reads) {
    const auto& sym = symbols[cell.symbol];
    bool isInt = sym.result.base == wp::BaseSort::Int && !sym.result.optional;
    bool bound = isInt && sym.args.empty() && std::all_of(reqs.begin(), reqs.end(), [&](const Requirement& r) {
                   return antiMonotone(r.term, sym.name);
                 });
    if (bound) bounds.insert(cell.symbol);
    out.push_back({bound ? Literal::Kind::AtLeast : Literal::Kind::Equals, cell, {}, c.state.read(cell.symbol, cell.args)});
  }
  return out;
}

// The requirement to name: one that bounds an Int kept as a lower bound when there is one (the
// travel ran out: the bound is the cause, not the route that would exceed it), else the latest
// written one; but first of all one that every conflict of this state needs (refute.h): a
// restriction that left this iteration no other choice comes before the later iteration's
// conflict (a learned requirement) that the remaining choices all lead into.
std::size_t ConflictAnalysis::labelOf(const Conflict& c, const std::vector<Requirement>& reqs,
                             const std::set<std::size_t>& bounds) const {
  std::vector<std::size_t> needed = refuter_.neededLabels(c.state, labels_, c.base, c.learned, reqs);
  std::vector<std::size_t> used, bounding, neededBounding;
  for (const auto& r : reqs) {
    used.push_back(r.label);
    if (std::any_of(bounds.begin(), bounds.end(), [&](std::size_t id) { return readsSymbol(r.term, c.state.symbols()[id].name); }))
      bounding.push_back(r.label);
  }
  for (std::size_t id : bounding)
    if (std::find(needed.begin(), needed.end(), id) != needed.end()) neededBounding.push_back(id);
  std::vector<std::size_t> alone;
  if (needed.empty()) alone = refuter_.aloneLabels(c.state, labels_, c.base);
  std::optional<std::size_t> chosen, deepest = labels_.best(used);
  for (const auto* ids : {&neededBounding, &needed, &alone, &bounding, &used})
    if ((chosen = labels_.best(*ids))) break;
  if (!chosen) return used.front();
  // A needed requirement of this segment that only narrowed the choices that all lead into a
  // later iteration's conflict (learned here) is not named as the cause: the choices it excluded
  // were never tried, so whether dropping it helps is not known here. The later conflict is
  // named, with its iteration (the one no run gets past), and carries it as a restriction to try.
  if (deepest && labels_[*deepest].depth > labels_[*chosen].depth) {
    // Only a rule the outline writes on a choice, which a user can drop; an action's physics stays.
    if (labels_[*chosen].kind != Label::Kind::Requirement || !labels_[*chosen].outlineRule) return *deepest;
    Label later = labels_[*deepest];
    later.restriction = *chosen;
    return labels_.add(std::move(later), later.depth);
  }
  return *chosen;
}


// The nogood of a refutation: every cell it reads that is not open, and the class of every cell
// opened up to a chain; an Int state variable that every requirement only bounds from above
// becomes a lower bound. With `alike`, a sort whose entities the refutation holds for under any
// permutation, each element's literals become `exists y. ...` where that is sound (anonymous).
Nogood ConflictAnalysis::nogoodFrom(const Conflict& c, const std::vector<OpenCell>& open, const std::vector<Requirement>& reqs,
                           const CellSet& reads, std::optional<Alike> alike) {
  const auto& symbols = c.state.symbols();
  CellSet kept = reads;
  for (const auto& o : open) kept.erase(o.cell);
  std::set<std::size_t> boundSymbols;
  std::vector<Literal> literals = literalsOf(c, kept, reqs, boundSymbols);
  for (const auto& o : open)
    if (!o.chain.empty())
      literals.push_back({Literal::Kind::MapsTo, o.cell, o.chain,
                          applyChain(queries_.view(), c.state.read(o.cell.symbol, o.cell.args), o.chain)});
  Nogood nogood;
  nogood.label = labelOf(c, reqs, boundSymbols);
  std::vector<Term> conditions;
  for (const auto& l : literals) {
    const auto& sym = symbols[l.cell.symbol];
    nogood.symbols.insert(sym.name);
    std::vector<Term> args;
    for (std::size_t i = 0; i < l.cell.args.size(); ++i) args.push_back(queries_.constant(l.cell.args[i], sym.args[i]));
    conditions.push_back(literalTerm(l, sym, std::move(args), queries_.constant(l.value, literalSort(l, sym))));
  }
  if (alike)
    if (auto anonymous = anonymousElements(c, literals, conditions, *alike)) {
      nogood.term = std::move(*anonymous);
      return nogood;
    }
  nogood.term = wp::mkAnd(std::move(conditions));
  return nogood;
}

// The literals (and their `conditions`) with each element of `element` they name replaced by an
// existential: `loc(#Object3) == #Slot12 && !#remaining(#Object3)` becomes
// `exists y. loc(y) == #Slot12 && !#remaining(y)`. One existential per element, without saying
// that they differ, so it is done only where no element can satisfy two of them (they give one
// cell different values); and only where each literal names at most one element. An element
// named only as one of the loop's remaining ones says no more than that some remain: when the
// loop's set is fixed, every state at this position has as many remaining as this one, so up to
// that many such elements are dropped.
std::optional<Term> ConflictAnalysis::anonymousElements(const Conflict& c, const std::vector<Literal>& literals,
                                               const std::vector<Term>& conditions, const Alike& alike) {
  const wp::BaseSort element = alike.sort;
  std::vector<Term> global;
  std::map<Value, std::vector<std::size_t>, decltype(&smt::valueLess)> groups(&smt::valueLess);
  for (std::size_t i = 0; i < literals.size(); ++i) {
    std::vector<Value> named;
    for (const auto& a : literals[i].cell.args)
      if (a.tag == Value::Tag::Entity && a.sort == element && std::find(named.begin(), named.end(), a) == named.end())
        named.push_back(a);
    if (literals[i].value.tag == Value::Tag::Entity && literals[i].value.sort == element &&
        std::find(named.begin(), named.end(), literals[i].value) == named.end())
      named.push_back(literals[i].value);
    if (named.size() > 1) return std::nullopt;
    if (named.empty()) global.push_back(conditions[i]);
    else groups[named.front()].push_back(i);
  }
  if (const ForeachNode* loop = c.segment.loop; loop && loop->staticSet && loop->sort.base == element) {
    auto remainingId = c.state.symbolId(loop->remaining);
    std::size_t remainingNow = 0;
    for (const auto& e : queries_.view().entities(element))
      remainingNow += remainingId && c.state.read(*remainingId, std::span<const Value>(&e, 1)).isTrue();
    std::vector<Value> onlyRemaining;
    for (const auto& [e, members] : groups)
      if (!(alike.fixed && e == *alike.fixed) && members.size() == 1 && literals[members[0]].kind == Literal::Kind::Equals &&
          literals[members[0]].cell.symbol == remainingId && literals[members[0]].value.isTrue())
        onlyRemaining.push_back(e);
    if (onlyRemaining.size() <= remainingNow)
      for (const auto& e : onlyRemaining) groups.erase(e);
  }
  if (groups.empty() && global.empty()) return std::nullopt;
  // Two elements' literals exclude each other when they set one cell shape (symbol, the element
  // at the same place, the same other arguments) to different values.
  auto shape = [&](const Literal& l, Value e) {
    std::vector<Value> args = l.cell.args;
    for (auto& a : args)
      if (a == e) a = Value::none();
    return std::pair{l.cell.symbol, args};
  };
  auto exclude = [&](Value a, const std::vector<std::size_t>& la, Value b, const std::vector<std::size_t>& lb) {
    for (std::size_t i : la)
      for (std::size_t j : lb)
        if (literals[i].kind == Literal::Kind::Equals && literals[j].kind == Literal::Kind::Equals &&
            shape(literals[i], a) == shape(literals[j], b) && literals[i].value != literals[j].value)
          return true;
    return false;
  };
  for (auto a = groups.begin(); a != groups.end(); ++a)
    for (auto b = std::next(a); b != groups.end(); ++b)
      if (!exclude(a->first, a->second, b->first, b->second)) return std::nullopt;
  const wp::Sort sort{element, false};
  for (const auto& [e, members] : groups) {
    if (alike.fixed && e == *alike.fixed) {
      for (std::size_t i : members) global.push_back(conditions[i]);
      continue;
    }
    std::vector<Term> body;
    std::string constant = queries_.constant(e, sort).name();
    for (std::size_t i : members) body.push_back(wp::substituteVar(conditions[i], constant, wp::var("#y", sort)));
    global.push_back(wp::exists({wp::Binder{"#y", sort}}, wp::mkAnd(std::move(body))));
  }
  return wp::mkAnd(std::move(global));
}

// A remaining element x of the loop whose own iteration must fail whenever it comes, so the
// iteration at hand fails with it: the body with x as its element is refuted with open every
// cell a later iteration may write (of the symbols the body writes: the global ones and those of
// other remaining elements) and kept only x's own cells, those of elements done, and the state
// the body does not write. Sound where the body writes element-indexed state only at its element
// (writesOnlyAtElement): the kept cells then stay as they are until x's iteration. Requirements
// on an Int the body writes (the travel) are left out, since it changes in between, and so is
// `require final`, which only the last iteration carries. In Domen_UNSAT_19mesta, storing an
// object on s33 blocks machine slot s40 for good: the object still on s40 is stuck, whatever
// order the other objects go in.
std::optional<Nogood> ConflictAnalysis::stuckElementNogood(const Conflict& c) {
  constexpr std::size_t kMaxOpenCells = 4096;
  const ForeachNode& loop = *c.segment.loop;
  if (!loop.carrier.empty()) return std::nullopt;
  auto element = iterationElement(c.segment.block, loop.remaining);
  std::set<std::string> written;
  if (!element || !writesOnlyAtElement(c.segment.block, *element, loop.remaining, written)) return std::nullopt;
  written.insert(loop.remaining);
  const auto& symbols = c.state.symbols();
  auto remainingId = c.state.symbolId(loop.remaining);
  if (!remainingId) return std::nullopt;
  auto isRemaining = [&](Value e) { return c.state.read(*remainingId, std::span<const Value>(&e, 1)).isTrue(); };
  std::vector<Value> candidates;
  for (const auto& e : queries_.view().entities(loop.sort.base))
    if (isRemaining(e)) candidates.push_back(e);
  std::vector<Requirement> body;
  for (const auto& r : c.base) {
    if (labels_[r.label].kind == Label::Kind::Final) continue;
    bool changingInt = std::any_of(written.begin(), written.end(), [&](const std::string& name) {
      auto id = c.state.symbolId(name);
      return id && symbols[*id].result.base == wp::BaseSort::Int && readsSymbol(r.term, name);
    });
    if (!changingInt) body.push_back(r);
  }
  if (candidates.empty() || body.empty()) return std::nullopt;
  for (const auto& x : candidates) {
    // The cells later iterations may change before x's own: every cell of a written symbol,
    // except those at x or at an element done.
    std::vector<OpenCell> open;
    for (const auto& name : written) {
      auto id = c.state.symbolId(name);
      if (!id || symbols[*id].result.base == wp::BaseSort::Int) continue;
      std::vector<std::vector<Value>> domains;
      for (const auto& argSort : symbols[*id].args) {
        auto& domain = domains.emplace_back();
        for (const auto& v : queries_.view().entities(argSort.base))
          if (argSort.base != loop.sort.base || (v != x && isRemaining(v))) domain.push_back(v);
      }
      auto count = smt::tupleCount(domains.size(), [&](std::size_t i) { return domains[i].size(); }, kMaxOpenCells - open.size());
      if (!count) return std::nullopt;
      smt::forEachTuple(domains, [&](std::span<const Value> t) { open.push_back({Cell{*id, {t.begin(), t.end()}}, {}}); });
    }
    Renaming fixed;
    fixed.holes[element->name()] = queries_.constant(x, loop.sort);
    std::vector<Requirement> reqs;
    for (const auto& r : body) reqs.push_back(Requirement{rename(r.term, fixed), r.label});
    if (!refuter_.refutes(c.state, open, reqs, kAnalysisBudget)) continue;
    CellSet tried;
    for (const auto& o : open) tried.insert(o.cell);
    refuter_.minimise(c.state, open, reqs);
    CellSet finalReads;
    if (!refuter_.openWhileRefuted(c.state, reqs, open, tried, finalReads)) return std::nullopt;
    // A kept cell of a written symbol stays as it is only while x remains, or once its element
    // is done.
    CellSet opened, reads = finalReads;
    for (const auto& o : open) opened.insert(o.cell);
    reads.insert(Cell{*remainingId, {x}});
    for (const auto& cell : finalReads)
      if (!opened.count(cell) && written.count(symbols[cell.symbol].name))
        for (std::size_t i = 0; i < cell.args.size(); ++i)
          if (symbols[cell.symbol].args[i].base == loop.sort.base) reads.insert(Cell{*remainingId, {cell.args[i]}});
    // The other elements are alike where the requirements name none and apply no world function
    // to one; x itself only where no world function applies to it either (`size(x) > 3`).
    auto alike = alikeSort(reqs, loop.sort.base, queries_.constant(x, loop.sort).name());
    if (alike && appliesWorldFunctionTo(reqs, loop.sort.base, "")) alike->fixed = x;
    Nogood nogood = nogoodFrom(c, open, reqs, reads, alike);
    // The requirement fails in the iteration that takes x, whichever that is: this one when x is
    // the last element remaining, else one still to come, named by its element.
    // A nogood that covers every element alike (x among them, as `exists y`) holds wherever some
    // remaining element is stuck so, which need not be x: it names the loop, not x.
    Label later = labels_[nogood.label];
    std::string xName = queries_.constant(x, loop.sort).name();
    auto free = wp::freeVars(nogood.term);
    bool namesX = std::any_of(free.begin(), free.end(), [&](const wp::NameSort& v) { return v.name == xName; });
    if (candidates.size() > 1) {
      later.loop = loopPlace(loop.title, loop.span, sources_);
      later.where = namesX ? "the iteration of " + later.loop + " that takes " + queries_.view().name(x)
                           : "a later iteration of " + later.loop;
      later.iteration.reset();
    }
    nogood.label = labels_.add(std::move(later));
    return nogood;
  }
  return std::nullopt;
}

// A nogood over the elements of the innermost foreach as a set, not as particular entities:
// G && forall x. #remaining(x) ==> P(x), where G is the conflict's literals on cells of no
// element, and P what every remaining element has in common on the element-indexed state the
// conflict reads (its value, or the coarsest class of a world-function chain they share, such
// as `region(base(loc(x))) == machine`). Proposed from the state, then verified: the position's
// requirements (its own and those learned there) must be unsatisfiable on every state where it
// holds (every element-indexed cell open, constrained only by the formula). So the storing
// loop's conflict "travel 95, robot at the storage, every remaining object in the machine"
// covers every order of storing, where the per-cell nogood pins which objects are stored and the
// search meets each subset again.
std::optional<Term> ConflictAnalysis::symmetricNogood(const Conflict& c, const std::vector<Requirement>& reqs,
                                             const std::vector<Literal>& literals, std::size_t label) {
  const ForeachNode* loop = c.segment.loop;
  if (!loop) return std::nullopt;
  const wp::BaseSort element = loop->sort.base;
  const auto& symbols = c.state.symbols();
  auto remainingId = c.state.symbolId(loop->remaining);
  if (!remainingId) return std::nullopt;
  auto overElement = [&](std::size_t symbol) {
    return symbols[symbol].args.size() == 1 && symbols[symbol].args[0].base == element;
  };
  // Requirements that tell elements apart by a world function (`size(o)` in the thesis's packing
  // order) make such a formula fail its check; do not spend the check on them.
  if (appliesWorldFunctionTo(reqs, element, "")) return std::nullopt;
  std::vector<Value> remaining;
  for (const auto& e : queries_.view().entities(element))
    if (c.state.read(*remainingId, std::span<const Value>(&e, 1)).isTrue()) remaining.push_back(e);
  // G, and the element-indexed symbols the conflict reads.
  std::vector<Term> conditions;
  std::set<std::size_t> indexed;
  bool mentionsElement = false;
  for (const auto& l : literals) {
    const auto& sym = symbols[l.cell.symbol];
    if (overElement(l.cell.symbol)) {
      indexed.insert(l.cell.symbol);
      continue;
    }
    for (const auto& a : l.cell.args) mentionsElement = mentionsElement || (a.tag == Value::Tag::Entity && a.sort == element);
    std::vector<Term> args;
    for (std::size_t i = 0; i < l.cell.args.size(); ++i) args.push_back(queries_.constant(l.cell.args[i], sym.args[i]));
    conditions.push_back(literalTerm(l, sym, std::move(args), queries_.constant(l.value, literalSort(l, sym))));
  }
  indexed.erase(*remainingId);
  if (mentionsElement || indexed.empty() || remaining.empty()) return std::nullopt;
  std::vector<Requirement> base = reqs;
  for (const auto& l : literals)  // a lower bound stays sound only over requirements it bounds
    if (l.kind == Literal::Kind::AtLeast &&
        !std::all_of(base.begin(), base.end(), [&](const Requirement& r) { return antiMonotone(r.term, symbols[l.cell.symbol].name); }))
      return std::nullopt;
  for (const auto& condition : conditions) base.push_back(Requirement{condition, label});
  // P: per symbol, the coarsest class of a world-function chain that every remaining element's
  // value falls in (`region(base(loc(x)))`), tried first since it covers the most states; then
  // the value they all have, where they have one.
  Term x = wp::var("#element", wp::Sort{element, false});
  auto pattern = [&](bool coarse) {
    std::vector<Term> shared;
    for (std::size_t id : indexed) {
      const auto& sym = symbols[id];
      std::vector<Value> values;
      for (const auto& e : remaining) values.push_back(c.state.read(id, std::span<const Value>(&e, 1)));
      auto agree = [&](const std::vector<frontend::Builtin>& chain) {
        Value first = applyChain(queries_.view(), values.front(), chain);
        return first.defined() && std::all_of(values.begin(), values.end(), [&](Value v) { return applyChain(queries_.view(), v, chain) == first; });
      };
      std::optional<Literal> common;
      if (coarse && values.front().tag == Value::Tag::Entity)
        for (const auto& chain : entityChains(values.front().sort))
          if (agree(chain)) {
            common = Literal{Literal::Kind::MapsTo, {}, chain, applyChain(queries_.view(), values.front(), chain)};
            break;
          }
      if (!common && std::all_of(values.begin(), values.end(), [&](Value v) { return v == values.front(); }))
        common = Literal{Literal::Kind::Equals, {}, {}, values.front()};
      if (common) shared.push_back(literalTerm(*common, sym, {x}, queries_.constant(common->value, literalSort(*common, sym))));
    }
    return wp::implies(wp::app(wp::SymbolKind::State, loop->remaining, {x}, wp::boolSort()), wp::mkAnd(shared));
  };
  // Verify: the requirements with the formula, one conjunct per element, and every cell the
  // decision reads open, until no new cell is read.
  auto holds = [&](const Term& each) {
    std::vector<Requirement> check = base;
    for (const auto& e : queries_.view().entities(element))
      check.push_back(Requirement{wp::substituteVar(each, "#element", queries_.constant(e, wp::Sort{element, false})), label});
    std::vector<OpenCell> open;
    return refuter_.refutedWithReadsOpen(c.state, check, open, true, kAnalysisBudget);
  };
  std::optional<Term> chosen;
  Term coarse = pattern(true);
  if (holds(coarse)) {
    chosen = coarse;
  } else if (Term exact = pattern(false); !(exact == coarse) && holds(exact)) {
    chosen = exact;
  }
  if (!chosen) return std::nullopt;
  conditions.push_back(wp::forall({wp::Binder{"#element", wp::Sort{element, false}}}, *chosen));
  return wp::mkAnd(std::move(conditions));
}

}  // namespace tampc::runtime
