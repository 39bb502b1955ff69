#include "coordinator/evolution/vision_infusion.h"

#include <algorithm>
#include <cstddef>
#include <map>

#include "proto/assert.h"
#include "proto/genome/unroll.h"
#include "proto/genome/validate.h"

namespace mg::coordinator {
namespace {

using proto::NeuronKind;

std::vector<std::uint16_t> valid_targets(const proto::Subnetwork& net) {
  std::vector<std::uint16_t> t;
  for (std::size_t i = 0; i < net.neurons.size(); ++i) {
    if (!proto::is_sensor(net.neurons[i].kind)) t.push_back(static_cast<std::uint16_t>(i));
  }
  return t;
}

using Candidates = std::map<int, std::vector<proto::NeuralLink>>;

// The root's children whose parts all hang directly off the root (their
// parent scope is the root's brain) get candidate links from the new
// vision neurons; the others are skipped. Neurons at index >= first_new
// are the new ones.
void add_child_candidates(const proto::Genome& g, const std::vector<proto::UnrolledPart>& parts,
                          std::uint16_t first_new, InfusionReport& report, Candidates& candidates) {
  std::vector<int> children;
  for (const proto::UnrolledPart& p : parts) {
    if (p.parent == 0 && std::find(children.begin(), children.end(), p.node) == children.end()) {
      children.push_back(p.node);
    }
  }
  for (int c : children) {
    bool only_root = true;
    for (std::size_t i = 1; i < parts.size(); ++i) {
      if (parts[i].node != c || parts[i].parent == 0) continue;
      const int parent_node = parts[static_cast<std::size_t>(parts[i].parent)].node;
      if (parent_node == 0 || g.nodes[static_cast<std::size_t>(parent_node)].brain.neurons.size() > first_new) {
        only_root = false;
        break;
      }
    }
    if (!only_root) {
      report.skipped_children.push_back(c);
      continue;
    }
    report.linked_children.push_back(c);
    for (int v : report.neurons) {
      for (std::uint16_t t : valid_targets(g.nodes[static_cast<std::size_t>(c)].brain)) {
        candidates[c].push_back({{proto::Scope::kParent, 0, static_cast<std::uint16_t>(v)}, t, 0.0});
      }
    }
  }

}

// Per receiving node, as many candidates as its link budget leaves room
// for (a seeded choice when there are more), each with a uniform weight.
void add_chosen_links(proto::Genome& g, Candidates& candidates, const proto::GenomeBudget& budget,
                      Rng& topology_rng, Rng& weight_rng, double weight_range, InfusionReport& report) {
  for (auto& [node, links] : candidates) {
    proto::Subnetwork& net = g.nodes[static_cast<std::size_t>(node)].brain;
    const auto free_slots = static_cast<std::size_t>(
        std::max(0, budget.max_links_per_subnetwork - static_cast<int>(net.links.size())));
    std::vector<std::size_t> chosen(links.size());
    for (std::size_t i = 0; i < chosen.size(); ++i) chosen[i] = i;
    if (chosen.size() > free_slots) {
      for (std::size_t i = 0; i < free_slots; ++i) {
        std::swap(chosen[i], chosen[i + topology_rng.below(chosen.size() - i)]);
      }
      chosen.resize(free_slots);
      std::sort(chosen.begin(), chosen.end());
    }
    for (std::size_t i : chosen) {
      proto::NeuralLink l = links[i];
      l.weight = weight_rng.uniform(-weight_range, weight_range);
      net.links.push_back(l);
      ++report.links;
    }
  }
}

}  // namespace

proto::GenomeBudget with_vision_allowance(const proto::GenomeBudget& budget, std::size_t vision_count) {
  const int n = static_cast<int>(vision_count);
  proto::GenomeBudget b = budget;
  b.max_neurons_per_node += n;
  b.max_links_per_subnetwork += n * budget.max_neurons_per_node;
  b.max_total_neurons += n * budget.max_parts;
  return b;
}

Result<InfusionReport> infuse_vision(proto::Genome& genome, const VisionList& vision,
                                     Rng& topology_rng, Rng& weight_rng,
                                     const proto::GenomeBudget& budget,
                                     const InfusionSettings& settings) {
  MG_ASSERT(is_canonical(vision), "infuse_vision: the vision list is not canonical");
  InfusionReport report;
  if (vision.empty()) return report;
  proto::Genome g = genome;
  proto::Subnetwork& root = g.nodes[0].brain;

  std::vector<NeuronKind> kinds;
  for (VisionNeuron v : vision) kinds.push_back(vision_neuron_kind(v));
  for (NeuronKind k : kinds) {
    for (const proto::Neuron& n : root.neurons) {
      if (n.kind == k) {
        return Status::invalid_argument("nodes[0].brain: already has vision neuron kind " +
                                        std::to_string(static_cast<int>(k)));
      }
    }
  }
  if (static_cast<int>(root.neurons.size() + kinds.size()) > budget.max_neurons_per_node) {
    return Status::over_budget("nodes[0].brain.neurons: " + std::to_string(root.neurons.size()) +
                               " + " + std::to_string(kinds.size()) +
                               " vision neurons, more than " +
                               std::to_string(budget.max_neurons_per_node) +
                               " (budget max_neurons_per_node)");
  }
  Result<std::vector<proto::UnrolledPart>> unrolled = proto::unroll(g, budget.max_parts);
  if (!unrolled.ok()) return unrolled.status();
  const std::vector<proto::UnrolledPart>& parts = *unrolled;

  const std::vector<std::uint16_t> root_targets = valid_targets(root);
  const auto first_new = static_cast<std::uint16_t>(root.neurons.size());
  for (NeuronKind k : kinds) {
    proto::Neuron n;
    n.kind = k;
    report.neurons.push_back(static_cast<int>(root.neurons.size()));
    root.neurons.push_back(n);
  }

  // Candidate links per receiving node, in a fixed order.
  Candidates candidates;
  for (int v : report.neurons) {
    for (std::uint16_t t : root_targets) {
      candidates[0].push_back({{proto::Scope::kLocal, 0, static_cast<std::uint16_t>(v)}, t, 0.0});
    }
  }
  add_child_candidates(g, parts, first_new, report, candidates);
  add_chosen_links(g, candidates, budget, topology_rng, weight_rng, settings.weight_range, report);
  MG_RETURN_IF_ERROR(proto::validate_genome(g, budget).with_context("vision infusion"));
  genome = std::move(g);
  return report;
}

}  // namespace mg::coordinator
