// Vision infusion (docs/model.md, "Vision infusion"): adds a chosen subset of
// the vision neurons {sva, svd, svaz} to the root part's subnetwork and links
// each new neuron, with random weights, to the valid neurons of the root part
// and of the root's direct children, and to nothing else.
//
// Definitions:
// - The new neurons are appended to nodes[0]'s subnetwork in the order sva,
//   svd, svaz. Vision neurons are sensors: they take no inputs, so "linked
//   to" means they feed the valid neurons, i.e. every non-sensor neuron
//   (computational, oscillator, effector).
// - Root: local links {local, new neuron} -> each valid neuron of nodes[0].
// - Direct children: the parts grown directly from the root part (unrolled
//   body). For each distinct node C among them, parent links
//   {parent, new neuron} -> each valid neuron of C's subnetwork. Such a
//   parent reference also acts in every other part grown from C; C is left
//   out (reported in `skipped_children`) unless in every such part the
//   reference is inert (its parent part's node has fewer neurons than the
//   new neuron's index, and is not the root node) so the link reaches the
//   root's neuron only.
// - Link budget: where a subnetwork has fewer free link slots than new
//   links, a subset is drawn from `topology_rng`; the weights are drawn from
//   `weight_rng`, uniform in +-weight_range. Clones of one seed infused with
//   copies of one topology stream and different weight streams therefore
//   share morphology and network topology and differ only in weights.
//
// `vision` is canonical (vision_list.h).
//
// Errors (the genome is left unchanged): a chosen kind already present in
// the root (kInvalidArgument); the root's neurons over max_neurons_per_node
// or the result over another budget (kOverBudget).
#pragma once

#include <cstddef>
#include <vector>

#include "coordinator/evolution/vision_list.h"
#include "proto/genome/genome.h"
#include "proto/genome/limits.h"
#include "proto/rng.h"
#include "proto/status.h"

namespace mg::coordinator {

struct InfusionSettings {
  double weight_range = 1.0;  // new link weights uniform in [-weight_range, weight_range]
};

struct InfusionReport {
  std::vector<int> neurons;          // indices of the new neurons in nodes[0]'s subnetwork
  int links = 0;                     // neural links added
  std::vector<int> linked_children;  // nodes whose subnetwork received parent links
  std::vector<int> skipped_children; // direct-child nodes left out (see above)
};

// The budget of a Tier-2 ground whose clones get `vision_count` vision
// neurons: `budget` with room for exactly what infusion adds to a genome
// that fits `budget`, so that infusion never fails or thins out for want of
// room, and every vision setting gets every link the definition names.
// Per vision neuron: one neuron in the root's subnetwork
// (max_neurons_per_node), one link to each valid neuron of a receiving
// subnetwork (max_links_per_subnetwork grows by max_neurons_per_node), and
// one neuron in every part grown from the root's node (max_total_neurons
// grows by max_parts). The other limits are unchanged.
proto::GenomeBudget with_vision_allowance(const proto::GenomeBudget& budget, std::size_t vision_count);

// REQUIRES: `genome` passes validate_genome(genome, budget).
Result<InfusionReport> infuse_vision(proto::Genome& genome, const VisionList& vision,
                                     Rng& topology_rng, Rng& weight_rng,
                                     const proto::GenomeBudget& budget,
                                     const InfusionSettings& settings = {});

}  // namespace mg::coordinator
