// Shared between the topology parser and its cross-reference checks: where
// the keys that the checks complain about were written.
#pragma once

#include <string>
#include <vector>

#include "coordinator/topology/topology.h"
#include "proto/status.h"

namespace mg::coordinator::topology_internal {

struct GroundPositions {
  SourcePos table;
  SourcePos name;
  SourcePos source;          // the source value, or the table when absent
  SourcePos promotion_pool;  // the promotion.pool value, or the table
};

struct Positions {
  std::vector<SourcePos> pool_names;
  std::vector<GroundPositions> grounds;
};

// Names unique, references resolve, every pool filled, tiers and sources
// agree, no cycle, instance count bounded, GroundSpec consistent.
Status check_references(const Topology& topology, const Positions& positions);

}  // namespace mg::coordinator::topology_internal
