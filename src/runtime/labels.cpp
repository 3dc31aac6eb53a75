#include "runtime/labels.h"

#include <tuple>

#include "runtime/block_facts.h"

namespace tampc::runtime {

std::size_t Labels::add(Label label) {
  label.sequence = sequence_;
  label.depth = depth_;
  labels_.push_back(std::move(label));
  return labels_.size() - 1;
}

std::size_t Labels::add(Label label, std::size_t depth) {
  std::size_t id = add(std::move(label));
  labels_[id].depth = depth;
  return id;
}

std::size_t Labels::copy(std::size_t id) {
  labels_.push_back(labels_[id]);
  return labels_.size() - 1;
}

std::size_t Labels::resolve(std::size_t id) const {
  // A blocked choice stands for the conflict it led into.
  for (int hops = 0; labels_[id].kind == Label::Kind::Blocking && labels_[id].cause && hops < 64; ++hops)
    id = *labels_[id].cause;
  return id;
}

std::optional<std::size_t> Labels::best(const std::vector<std::size_t>& core) const {
  std::optional<std::size_t> best;
  for (std::size_t id : core) {
    id = resolve(id);
    const Label& l = labels_[id];
    if (l.kind == Label::Kind::Blocking || l.kind == Label::Kind::Element) continue;
    const Label& b = best ? labels_[*best] : l;
    if (!best || std::tie(l.depth, l.outlineRule, l.sequence, id) > std::tie(b.depth, b.outlineRule, b.sequence, *best))
      best = id;
  }
  return best;
}

bool Labels::agreeOn(const std::vector<std::size_t>& core, std::size_t id) const {
  for (std::size_t other : core) {
    const Label& l = labels_[resolve(other)];
    if (l.kind == Label::Kind::Blocking || l.kind == Label::Kind::Element) continue;
    if (l.where != labels_[id].where) return false;
  }
  return true;
}

namespace {

// Each top-level conjunct of each site, in order: the requirements of a segment, however labelled.
template <class Each>
void eachConjunct(const std::vector<AssertSite>& sites, Each&& each) {
  for (const auto& site : sites) {
    std::vector<wp::Term> parts;
    splitConjuncts(site.term, parts);
    for (auto& part : parts) each(site, std::move(part));
  }
}

}  // namespace

std::vector<Requirement> Labels::requirementsOf(const std::vector<AssertSite>& sites, const std::string& where,
                                                std::optional<std::uint64_t> iteration) {
  std::vector<Requirement> out;
  const AssertSite* labelled = nullptr;
  const Text place(where);
  Label label;
  eachConjunct(sites, [&](const AssertSite& site, wp::Term part) {
    if (labelled != &site) {
      labelled = &site;
      label = Label{};
      label.kind = site.kind == wp::gcl::AssertKind::Element ? Label::Kind::Element
                   : site.kind == wp::gcl::AssertKind::Final ? Label::Kind::Final
                                                             : Label::Kind::Requirement;
      label.span = site.span;
      label.origin = site.origin;
      label.where = place;
      label.iteration = iteration;
      label.outlineRule = site.kind == wp::gcl::AssertKind::Where || site.kind == wp::gcl::AssertKind::Always ||
                          site.kind == wp::gcl::AssertKind::Path;
    }
    out.push_back(Requirement{std::move(part), add(label)});
  });
  return out;
}

std::vector<Requirement> Labels::requirementsAgain(const std::vector<AssertSite>& sites, std::size_t first) const {
  std::vector<Requirement> out;
  eachConjunct(sites, [&](const AssertSite&, wp::Term part) {
    out.push_back(Requirement{std::move(part), first + out.size()});
  });
  return out;
}

}  // namespace tampc::runtime
