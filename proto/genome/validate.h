// Genome validation: the one gate between untrusted input and the rest of
// the system. A genome that passes can be unrolled, compiled and simulated
// without further checks.
//
// Checked, in order: structure (at least one node, counts against the
// budget), every number finite and within limits.h, every reference valid
// (link children, neural link targets and sources, scopes allowed in the
// subnetwork that uses them), neuron-kind rules (exactly one joint sensor
// and one effector per node; vision neurons only in the root node and at
// most one of each kind; the global subnetwork holds only computational and
// oscillator neurons; sensors are never link targets), and finally the
// budgets after unrolling (parts, total neurons).
//
// The error names the field path and the offending value, e.g.
//   "nodes[3].links[1].scale: must be finite, got nan"
//   "nodes[0].brain.links[4].source.neuron: no neuron 9 in nodes[2] (has 5)"
//   "genome: unrolls to more than 32 parts (budget max_parts)"
// Over-budget genomes give Status::Code::kOverBudget, all else kInvalidArgument.
#pragma once

#include "proto/genome/genome.h"
#include "proto/genome/limits.h"
#include "proto/status.h"

namespace mg::proto {

Status validate_genome(const Genome& genome, const GenomeBudget& budget = {});

}  // namespace mg::proto
