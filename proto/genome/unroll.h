// Unrolling the morphology graph into a tree of parts (docs/model.md,
// "Phenotype"): the topological half of the phenotype, shared by validation
// (which counts parts and neurons against the budget) and by the worker's
// phenotype builder (which adds geometry and the brain).
//
// Rules, from the root node (nodes[0]):
// - a node appears at most `recursion_limit` times on any root-to-leaf path;
// - a link to node C is followed when C's count on the path so far is below
//   C's recursion limit;
// - a `terminal_only` link of node N is followed only from a part that is
//   N's last allowed repetition on the path (count == recursion_limit);
// - parts are listed depth-first, links in order, so parents precede
//   children and the order is a pure function of the genome.
#pragma once

#include <vector>

#include "proto/genome/genome.h"
#include "proto/status.h"

namespace mg::proto {

struct UnrolledPart {
  int node = 0;          // genotype node index
  int parent = -1;       // index of the parent part, -1 for the root part
  int parent_link = -1;  // index of the link in the parent's node, -1 for the root part
  bool mirrored = false; // an odd number of reflecting links on the path, this part's own included
  double scale = 1.0;    // product of the link scales on the path (unclamped)
  int depth = 0;         // 0 for the root part
};

// REQUIRES: every link's `child` is a valid node index and every
// recursion_limit >= 1 (validate_genome's structural checks).
// Returns the parts, or Status::over_budget naming the budget when the tree
// would exceed `max_parts` parts (unrolling stops there, so the cost is
// bounded by max_parts whatever the graph).
Result<std::vector<UnrolledPart>> unroll(const Genome& genome, int max_parts);

}  // namespace mg::proto
