#include "wp/range.h"

#include <stdexcept>

#include "wp/subst.h"

namespace tampc::wp {

const char* rangeSpelling(Kind k) {
  switch (k) {
    case Kind::Sum: return "sum";
    case Kind::Prod: return "prod";
    case Kind::Count: return "count";
    case Kind::Min: return "min";
    case Kind::Max: return "max";
    default: throw std::logic_error("rangeSpelling: not a range quantifier");
  }
}

const Binder& rangeBinder(const Term& r) { return r.arg(2).binders().front(); }
const Term& rangeBody(const Term& r) { return r.arg(2).body(); }

Term rangeBodyAt(const Term& r, const Term& at) { return substituteVar(rangeBody(r), rangeBinder(r).name, at); }

Term forallInRange(const Term& r, const Term& p) {
  const Binder& i = rangeBinder(r);
  std::vector<std::string> taken;
  for (const Term* t : {&r.arg(0), &r.arg(1)})
    for (const auto& v : freeVars(*t)) taken.push_back(v.name);
  for (const auto& v : freeVars(p))
    if (v.name != i.name) taken.push_back(v.name);
  std::string x = freshName(i.name, taken);
  Term body = x == i.name ? p : substituteVar(p, i.name, var(x, i.sort));
  Term xv = var(x, i.sort);
  Term inRange = mkAnd(compare(Kind::Le, r.arg(0), xv), compare(Kind::Lt, xv, r.arg(1)));
  return forall({Binder{x, i.sort}}, implies(inRange, body));
}

Term RangeFunctions::abstract(const Term& t) {
  if (t.args().empty()) return t;
  auto it = done_.find(t.node());
  if (it != done_.end()) return it->second.second;
  std::vector<Term> args;
  args.reserve(t.arity());
  for (const auto& a : t.args()) args.push_back(abstract(a));
  Term out = withArgs(t, std::move(args));
  if (isRangeQuantifier(t.kind())) out = call(out);
  done_.emplace(t.node(), std::make_pair(t, out));
  return out;
}

const std::string& RangeFunctions::binary(Kind k) {
  auto it = binaries_.find(k);
  if (it != binaries_.end()) return it->second;
  std::string name = std::string(rangeSpelling(k)) + ".binary";
  Term x = var("x", intSort()), y = var("y", intSort());
  Term body = ite(compare(k == Kind::Max ? Kind::Ge : Kind::Le, x, y), x, y);
  definitions_.push_back(RangeDefinition{name, {Binder{"x", intSort()}, Binder{"y", intSort()}}, intSort(), body});
  return binaries_.emplace(k, name).first->second;
}

Term RangeFunctions::call(const Term& r) {
  const Term& lambda = r.arg(2);
  std::vector<NameSort> free = freeVars(lambda);
  std::vector<Term> args{r.arg(0), r.arg(1)};
  for (const auto& v : free) args.push_back(var(v.name, v.sort));
  Term shape = withArgs(r, {intConst(0), intConst(0), lambda});
  auto known = byShape_.find(shape);
  if (known != byShape_.end()) return app(SymbolKind::Function, known->second, std::move(args), intSort());

  // The formal parameters: lo and hi, named apart from the body's own names, then its free
  // variables under their own names.
  std::vector<std::string> taken{rangeBinder(r).name};
  for (const auto& v : free) taken.push_back(v.name);
  std::string loName = freshName("lo", taken);
  taken.push_back(loName);
  std::string hiName = freshName("hi", taken);
  std::vector<Binder> params{Binder{loName, intSort()}, Binder{hiName, intSort()}};
  for (const auto& v : free) params.push_back(Binder{v.name, v.sort});
  Term lo = var(loName, intSort()), hi = var(hiName, intSort());

  Kind k = r.kind();
  std::string name = std::string(rangeSpelling(k)) + "." + std::to_string(++counts_[k]);
  const std::string* helper = k == Kind::Min || k == Kind::Max ? &binary(k) : nullptr;
  byShape_.emplace(shape, name);
  auto recurse = [&](Term newHi) {
    std::vector<Term> a{lo, std::move(newHi)};
    for (const auto& v : free) a.push_back(var(v.name, v.sort));
    return app(SymbolKind::Function, name, std::move(a), intSort());
  };
  Term below = sub(hi, intConst(1));
  Term rest = recurse(below);
  Term top = rangeBodyAt(r, below);
  Term body;
  switch (k) {
    case Kind::Sum: body = ite(compare(Kind::Le, hi, lo), intConst(0), add(rest, top)); break;
    case Kind::Prod: body = ite(compare(Kind::Le, hi, lo), intConst(1), mul(rest, top)); break;
    case Kind::Count:
      body = ite(compare(Kind::Le, hi, lo), intConst(0), add(rest, ite(top, intConst(1), intConst(0))));
      break;
    default:
      body = ite(compare(Kind::Le, hi, add(lo, intConst(1))), rangeBodyAt(r, lo),
                 app(SymbolKind::Function, *helper, {rest, top}, intSort()));
  }
  definitions_.push_back(RangeDefinition{name, std::move(params), intSort(), std::move(body)});
  return app(SymbolKind::Function, name, std::move(args), intSort());
}

}  // namespace tampc::wp
