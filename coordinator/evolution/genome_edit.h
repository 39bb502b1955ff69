// Structural edits of a genome that keep its internal references coherent,
// shared by the evolution operators (mutation, crossover, grafting, vision
// infusion).
//
// A genome refers to itself by index: morphology links name child nodes,
// neural links name neurons of their own subnetwork, of the parent or child
// part (through a link index), of the global subnetwork, or of every part of
// a node. Removing a node, link or neuron shifts those indices; the
// functions here remove the element and fix or drop every reference to it,
// so the result passes validate_genome()'s reference checks whenever the
// input did. Budgets (counts, unrolled size) are not enforced here: the
// operators check the finished offspring with validate_genome().
//
// Parent references (Scope::kParent) name a neuron of whichever part is the
// parent; they are renumbered after a neuron removal only when the edited
// node is the sole node linking to the referencing node (otherwise the
// reference keeps its index and may now name another neuron, or none).
#pragma once

#include <cstdint>
#include <vector>

#include "proto/digest.h"
#include "proto/genome/genome.h"
#include "proto/genome/limits.h"
#include "proto/rng.h"

namespace mg::coordinator {

// Subnetwork selector: a node index, or kGlobalNet for the global subnetwork.
inline constexpr int kGlobalNet = -1;

// REQUIRES (all): `node` is kGlobalNet or a valid node index; element indices are valid.
proto::Subnetwork& subnetwork(proto::Genome& genome, int node);
const proto::Subnetwork& subnetwork(const proto::Genome& genome, int node);

// Removes neuron `neuron` of subnetwork `node`: drops every neural link that
// targets it or reads it, renumbers the rest.
void remove_neuron(proto::Genome& genome, int node, int neuron);

// Removes morphology link `link` of node `node` and the child references
// (Scope::kChild) of that node's brain that went through it.
void remove_link(proto::Genome& genome, int node, int link);

// Keeps the nodes with keep[i] true (keep[0] must be true), drops links to
// removed nodes and node references (Scope::kNode) to them, renumbers.
// REQUIRES: keep.size() == genome.nodes.size(), keep[0].
void remove_nodes(proto::Genome& genome, const std::vector<bool>& keep);

// Nodes reachable from the root through morphology links (graph reachability,
// recursion limits and terminal flags ignored).
std::vector<bool> reachable_nodes(const proto::Genome& genome);

// Garbage-collects unreachable nodes; returns how many were removed.
int remove_unreachable_nodes(proto::Genome& genome);

// Makes every neural reference legal for validate_genome(): a link whose
// target is gone or a sensor, or whose scope is not allowed in its
// subnetwork, or whose referenced link/node no longer exists, is dropped; a
// source neuron index past the referenced subnetwork is redrawn uniformly
// among its neurons (dropped if it has none). Neural links beyond the
// budget's per-subnetwork cap are dropped from the end. Returns the number
// of links dropped or redrawn.
int repair_references(proto::Genome& genome, Rng& rng, const proto::GenomeBudget& budget);

// A random legal source for a new input of a neuron in subnetwork `node`:
// node subnetworks draw among local, parent (only if some node links to
// this one), child (only if the node has links) and global (only if the
// global subnetwork has neurons); the global subnetwork among its own
// neurons and node references. Returns false if there is none.
bool random_source(const proto::Genome& genome, int node, Rng& rng,
                   const proto::GenomeBudget& budget, proto::NeuronRef& out);

// A random neuron of `net` that may be a link target (not a sensor), or -1.
int random_target(const proto::Subnetwork& net, Rng& rng);

// Nodes that have a morphology link to `node`.
std::vector<int> parent_nodes(const proto::Genome& genome, int node);

// A hash of everything in the genome except neural link weights: equal for
// two genomes that differ at most in weights.
Digest128 structure_digest(const proto::Genome& genome);

// Every neural link weight, in a fixed order (nodes in order, then global).
std::vector<double> neural_weights(const proto::Genome& genome);

}  // namespace mg::coordinator
