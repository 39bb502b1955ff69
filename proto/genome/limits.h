// Legal ranges of genome fields and the budgets that bound a creature.
//
// Ranges (kMin*/kMax*) are fixed by the format: a genome outside them is
// malformed. Budgets (GenomeBudget) bound the size of a creature; the
// defaults below are what every ground uses unless its topology says
// otherwise. Both are documented in docs/genome.md.
#pragma once

namespace mg::proto {

// Box edge lengths [m]. The genome range; the phenotype also floors and caps
// every grown (scaled) box to the same range, so no part is thinner than
// kMinBoxSize (thin boxes give unstable contacts).
inline constexpr double kMinBoxSize = 0.05;
inline constexpr double kMaxBoxSize = 1.0;

// Link scale factor range.
inline constexpr double kMinScale = 0.25;
inline constexpr double kMaxScale = 2.0;

// Joint limits [rad]: limit_lo in [-kMaxJointAngle, 0], limit_hi in [0, kMaxJointAngle].
// The phenotype widens a range narrower than +-kMinJointHalfRange around 0,
// so no joint can be locked.
inline constexpr double kMaxJointAngle = 2.5;
inline constexpr double kMinJointHalfRange = 0.1;

// Link orientation angles [rad], each in [-kMaxAngle, kMaxAngle].
inline constexpr double kMaxAngle = 3.14159265358979323846;

// Neural parameters.
inline constexpr double kMaxWeight = 5.0;    // |weight| <= kMaxWeight
inline constexpr double kMaxBias = 5.0;      // |bias| <= kMaxBias
inline constexpr double kMinFrequency = 0.05;  // oscillator [Hz]
inline constexpr double kMaxFrequency = 5.0;
inline constexpr double kMaxPhase = kMaxAngle;  // |phase| <= kMaxPhase [rad]

struct GenomeBudget {
  int max_nodes = 12;             // nodes in the graph
  int max_links_per_node = 6;     // outgoing morphology links per node
  int max_recursion = 4;          // recursion_limit in [1, max_recursion]
  int max_parts = 32;             // boxes after unrolling
  int max_neurons_per_node = 10;  // neurons in one node's subnetwork (sensor and effector included)
  int max_global_neurons = 6;     // neurons in the global subnetwork
  int max_links_per_subnetwork = 24;  // neural links in one subnetwork
  int max_total_neurons = 256;    // neurons after unrolling (all parts plus global)
};

}  // namespace mg::proto
