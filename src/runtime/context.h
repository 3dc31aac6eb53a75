#pragma once
// The parts of one search that its checks share, by reference: the preflight (preflight.h) and
// the travel bound (travel.h) walk the program and refute requirements as the search does, with
// the same hole names, labels and entity constants, so their answers can be mixed with the
// search's own (a label they make can end the search; a requirement they add is learned at a
// position like any other).
#include "frontend/source.h"
#include "runtime/block_facts.h"
#include "runtime/cursor.h"
#include "runtime/labels.h"
#include "runtime/query.h"
#include "runtime/refute.h"
#include "runtime/unroll.h"

namespace tampc::runtime {

struct SearchContext {
  const OutlineProgram& program;
  const frontend::SourceManager& sources;
  QueryBuilder& queries;
  ProgramWalker& walker;
  AssertCache& asserts;
  Labels& labels;
  Refuter& refuter;

  const smt::WorldView& view() const { return queries.view(); }
  // The segment's assert sites, and its requirements as labels of the current segment.
  std::vector<Requirement> requirementsOf(Segment& segment) {
    segment.sites = asserts.of(segment.block);
    return labels.requirementsOf(segment.sites, segment.where, segment.iteration);
  }
};

}  // namespace tampc::runtime
