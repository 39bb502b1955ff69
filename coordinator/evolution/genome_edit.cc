#include "coordinator/evolution/genome_edit.h"

#include <algorithm>
#include <cstddef>

#include "proto/assert.h"

namespace mg::coordinator {
namespace {

using proto::Genome;
using proto::NeuralLink;
using proto::NeuronRef;
using proto::Scope;
using proto::Subnetwork;

std::size_t to_index(int i) { return static_cast<std::size_t>(i); }
std::uint16_t to_u16(std::size_t i) { return static_cast<std::uint16_t>(i); }

// Applies `fix` to every neural link of every subnetwork; a link for which
// `fix` returns false is dropped. `owner` is the subnetwork selector.
template <typename Fix>
void for_each_link(Genome& genome, Fix fix) {
  // In place: the links kept move down over the dropped ones, in order.
  auto apply = [&](Subnetwork& net, int owner) {
    std::size_t kept = 0;
    for (std::size_t i = 0; i < net.links.size(); ++i) {
      if (fix(owner, net.links[i])) {
        if (kept != i) net.links[kept] = net.links[i];
        ++kept;
      }
    }
    net.links.resize(kept);
  };
  for (std::size_t i = 0; i < genome.nodes.size(); ++i) {
    apply(genome.nodes[i].brain, static_cast<int>(i));
  }
  apply(genome.global, kGlobalNet);
}

// Renumbers a neuron index after neuron `removed` is gone; false if it was `removed`.
bool shift_neuron(std::uint16_t& index, int removed) {
  if (index == removed) return false;
  if (index > removed) --index;
  return true;
}

}  // namespace

Subnetwork& subnetwork(Genome& genome, int node) {
  if (node == kGlobalNet) return genome.global;
  MG_ASSERT(node >= 0 && to_index(node) < genome.nodes.size(), "subnetwork: no such node");
  return genome.nodes[to_index(node)].brain;
}

const Subnetwork& subnetwork(const Genome& genome, int node) {
  if (node == kGlobalNet) return genome.global;
  MG_ASSERT(node >= 0 && to_index(node) < genome.nodes.size(), "subnetwork: no such node");
  return genome.nodes[to_index(node)].brain;
}

std::vector<int> parent_nodes(const Genome& genome, int node) {
  std::vector<int> parents;
  for (std::size_t i = 0; i < genome.nodes.size(); ++i) {
    for (const proto::Link& l : genome.nodes[i].links) {
      if (l.child == node) {
        parents.push_back(static_cast<int>(i));
        break;
      }
    }
  }
  return parents;
}

void remove_neuron(Genome& genome, int node, int neuron) {
  Subnetwork& net = subnetwork(genome, node);
  MG_ASSERT(neuron >= 0 && to_index(neuron) < net.neurons.size(), "remove_neuron: no such neuron");

  // Which (owner, link index) pairs reach the edited node as a child, and
  // which nodes have it as their only parent node.
  std::vector<std::vector<int>> child_links_to(genome.nodes.size());
  std::vector<bool> sole_parent(genome.nodes.size(), false);
  if (node != kGlobalNet) {
    for (std::size_t i = 0; i < genome.nodes.size(); ++i) {
      const auto& links = genome.nodes[i].links;
      for (std::size_t k = 0; k < links.size(); ++k) {
        if (links[k].child == node) child_links_to[i].push_back(static_cast<int>(k));
      }
    }
    for (std::size_t c = 0; c < genome.nodes.size(); ++c) {
      const std::vector<int> parents = parent_nodes(genome, static_cast<int>(c));
      sole_parent[c] = parents.size() == 1 && parents[0] == node;
    }
  }

  net.neurons.erase(net.neurons.begin() + neuron);
  for_each_link(genome, [&](int owner, NeuralLink& l) {
    NeuronRef& s = l.source;
    if (owner == node && !shift_neuron(l.target, neuron)) return false;
    if (node == kGlobalNet) {
      // Every subnetwork may read global neurons.
      if (s.scope == Scope::kGlobal) return shift_neuron(s.neuron, neuron);
      return true;
    }
    switch (s.scope) {
      case Scope::kLocal:
        return owner != node || shift_neuron(s.neuron, neuron);
      case Scope::kChild: {
        if (owner == kGlobalNet) return true;
        const auto& via = child_links_to[to_index(owner)];
        if (std::find(via.begin(), via.end(), static_cast<int>(s.index)) == via.end()) return true;
        return shift_neuron(s.neuron, neuron);
      }
      case Scope::kParent:
        if (owner == kGlobalNet || !sole_parent[to_index(owner)]) return true;
        return shift_neuron(s.neuron, neuron);
      case Scope::kNode:
        return s.index != node || shift_neuron(s.neuron, neuron);
      case Scope::kGlobal:
        return true;
    }
    return true;
  });
}

void remove_link(Genome& genome, int node, int link) {
  MG_ASSERT(node >= 0 && to_index(node) < genome.nodes.size(), "remove_link: no such node");
  auto& links = genome.nodes[to_index(node)].links;
  MG_ASSERT(link >= 0 && to_index(link) < links.size(), "remove_link: no such link");
  links.erase(links.begin() + link);
  std::vector<NeuralLink> kept;
  for (NeuralLink& l : genome.nodes[to_index(node)].brain.links) {
    if (l.source.scope == Scope::kChild) {
      if (l.source.index == link) continue;
      if (l.source.index > link) --l.source.index;
    }
    kept.push_back(l);
  }
  genome.nodes[to_index(node)].brain.links = std::move(kept);
}

void remove_nodes(Genome& genome, const std::vector<bool>& keep) {
  MG_ASSERT(keep.size() == genome.nodes.size(), "remove_nodes: keep has the wrong size");
  MG_ASSERT(!keep.empty() && keep[0], "remove_nodes: the root must be kept");
  std::vector<int> new_index(keep.size(), -1);
  int next = 0;
  for (std::size_t i = 0; i < keep.size(); ++i) {
    if (keep[i]) new_index[i] = next++;
  }
  // Drop links into removed nodes first (this fixes kChild references).
  for (std::size_t i = 0; i < genome.nodes.size(); ++i) {
    if (!keep[i]) continue;
    for (int k = static_cast<int>(genome.nodes[i].links.size()) - 1; k >= 0; --k) {
      if (!keep[genome.nodes[i].links[to_index(k)].child]) remove_link(genome, static_cast<int>(i), k);
    }
  }
  std::vector<proto::Node> nodes;
  nodes.reserve(static_cast<std::size_t>(next));
  for (std::size_t i = 0; i < genome.nodes.size(); ++i) {
    if (!keep[i]) continue;
    proto::Node n = std::move(genome.nodes[i]);
    for (proto::Link& l : n.links) l.child = to_u16(to_index(new_index[l.child]));
    nodes.push_back(std::move(n));
  }
  genome.nodes = std::move(nodes);
  std::vector<NeuralLink> kept;
  for (NeuralLink& l : genome.global.links) {
    if (l.source.scope == Scope::kNode) {
      if (l.source.index >= keep.size() || !keep[l.source.index]) continue;
      l.source.index = to_u16(to_index(new_index[l.source.index]));
    }
    kept.push_back(l);
  }
  genome.global.links = std::move(kept);
}

std::vector<bool> reachable_nodes(const Genome& genome) {
  std::vector<bool> seen(genome.nodes.size(), false);
  if (genome.nodes.empty()) return seen;
  std::vector<std::size_t> stack = {0};
  seen[0] = true;
  while (!stack.empty()) {
    const std::size_t n = stack.back();
    stack.pop_back();
    for (const proto::Link& l : genome.nodes[n].links) {
      if (l.child < seen.size() && !seen[l.child]) {
        seen[l.child] = true;
        stack.push_back(l.child);
      }
    }
  }
  return seen;
}

int remove_unreachable_nodes(Genome& genome) {
  const std::vector<bool> keep = reachable_nodes(genome);
  const auto removed = static_cast<int>(std::count(keep.begin(), keep.end(), false));
  if (removed > 0) remove_nodes(genome, keep);
  return removed;
}

int repair_references(Genome& genome, Rng& rng, const proto::GenomeBudget& budget) {
  int changed = 0;
  const Genome& g = genome;
  auto redraw = [&](std::uint16_t& neuron, std::size_t count) {
    if (neuron < count) return true;
    if (count == 0) return false;
    neuron = to_u16(rng.below(count));
    ++changed;
    return true;
  };
  for_each_link(genome, [&](int owner, NeuralLink& l) {
    const Subnetwork& own = subnetwork(g, owner);
    if (l.target >= own.neurons.size() || proto::is_sensor(own.neurons[l.target].kind)) {
      ++changed;
      return false;
    }
    NeuronRef& s = l.source;
    const bool global = owner == kGlobalNet;
    const bool indexed = s.scope == Scope::kChild || s.scope == Scope::kNode;
    if (!indexed) s.index = 0;
    bool keep = false;
    switch (s.scope) {
      case Scope::kLocal:
        keep = !global && redraw(s.neuron, own.neurons.size());
        break;
      case Scope::kParent:
        keep = !global && redraw(s.neuron, static_cast<std::size_t>(budget.max_neurons_per_node));
        break;
      case Scope::kChild: {
        if (global || s.index >= g.nodes[to_index(owner)].links.size()) break;
        const std::size_t child = g.nodes[to_index(owner)].links[s.index].child;
        keep = child < g.nodes.size() && redraw(s.neuron, g.nodes[child].brain.neurons.size());
        break;
      }
      case Scope::kGlobal:
        keep = redraw(s.neuron, g.global.neurons.size());
        break;
      case Scope::kNode:
        keep = global && s.index < g.nodes.size() &&
               redraw(s.neuron, g.nodes[s.index].brain.neurons.size());
        break;
    }
    if (!keep) ++changed;
    return keep;
  });
  const auto cap = static_cast<std::size_t>(std::max(0, budget.max_links_per_subnetwork));
  auto trim = [&](Subnetwork& net) {
    if (net.links.size() <= cap) return;
    changed += static_cast<int>(net.links.size() - cap);
    net.links.resize(cap);
  };
  for (proto::Node& n : genome.nodes) trim(n.brain);
  trim(genome.global);
  return changed;
}

bool random_source(const Genome& genome, int node, Rng& rng, const proto::GenomeBudget& budget,
                   NeuronRef& out) {
  const std::size_t n_global = genome.global.neurons.size();
  if (node == kGlobalNet) {
    // Own neurons or one node's neurons, with equal odds when both exist.
    const bool use_global = n_global > 0 && (genome.nodes.empty() || rng.bernoulli(0.5));
    if (use_global) {
      out = NeuronRef{Scope::kGlobal, 0, to_u16(rng.below(n_global))};
      return true;
    }
    if (genome.nodes.empty()) return false;
    const std::size_t target_node = rng.below(genome.nodes.size());
    const std::size_t count = genome.nodes[target_node].brain.neurons.size();
    if (count == 0) return false;
    out = NeuronRef{Scope::kNode, to_u16(target_node), to_u16(rng.below(count))};
    return true;
  }
  const proto::Node& own = genome.nodes[to_index(node)];
  const std::vector<int> parents = parent_nodes(genome, node);
  // Weights of the scopes that can resolve here: local, parent, child, global.
  const double weights[4] = {own.brain.neurons.empty() ? 0.0 : 0.5, parents.empty() ? 0.0 : 0.15,
                             own.links.empty() ? 0.0 : 0.2, n_global == 0 ? 0.0 : 0.15};
  const double total = weights[0] + weights[1] + weights[2] + weights[3];
  if (total <= 0.0) return false;
  double pick = rng.uniform(0.0, total);
  int scope = 0;
  while (scope < 3 && pick >= weights[scope]) pick -= weights[scope++];
  while (weights[scope] <= 0.0) --scope;  // guard against rounding at the top end
  switch (scope) {
    case 0:
      out = NeuronRef{Scope::kLocal, 0, to_u16(rng.below(own.brain.neurons.size()))};
      return true;
    case 1: {
      // A neuron that exists in one of the actual parent nodes.
      const int parent = parents[rng.below(parents.size())];
      const std::size_t count =
          std::min(genome.nodes[to_index(parent)].brain.neurons.size(),
                   static_cast<std::size_t>(std::max(0, budget.max_neurons_per_node)));
      if (count == 0) return false;
      out = NeuronRef{Scope::kParent, 0, to_u16(rng.below(count))};
      return true;
    }
    case 2: {
      const std::size_t link = rng.below(own.links.size());
      const std::size_t child = own.links[link].child;
      const std::size_t count = genome.nodes[child].brain.neurons.size();
      if (count == 0) return false;
      out = NeuronRef{Scope::kChild, to_u16(link), to_u16(rng.below(count))};
      return true;
    }
    default:
      out = NeuronRef{Scope::kGlobal, 0, to_u16(rng.below(n_global))};
      return true;
  }
}

int random_target(const Subnetwork& net, Rng& rng) {
  std::vector<int> targets;
  for (std::size_t i = 0; i < net.neurons.size(); ++i) {
    if (!proto::is_sensor(net.neurons[i].kind)) targets.push_back(static_cast<int>(i));
  }
  if (targets.empty()) return -1;
  return targets[rng.below(targets.size())];
}

namespace {

void hash_subnetwork_structure(Digest& d, const Subnetwork& net) {
  d.u64(net.neurons.size());
  for (const proto::Neuron& n : net.neurons) {
    d.u64(static_cast<std::uint64_t>(n.kind)).f64(n.bias).f64(n.frequency).f64(n.phase).f64(n.amplitude);
  }
  d.u64(net.links.size());
  for (const NeuralLink& l : net.links) {
    d.u64(static_cast<std::uint64_t>(l.source.scope)).u64(l.source.index).u64(l.source.neuron).u64(l.target);
  }
}

}  // namespace

Digest128 structure_digest(const Genome& genome) {
  Digest d;
  d.str("morphogrid-structure-v1");
  d.u64(genome.nodes.size());
  for (const proto::Node& n : genome.nodes) {
    d.f64(n.size[0]).f64(n.size[1]).f64(n.size[2]);
    d.u64(static_cast<std::uint64_t>(n.joint.axis)).f64(n.joint.limit_lo).f64(n.joint.limit_hi).f64(n.joint.strength);
    d.i64(n.recursion_limit);
    d.u64(n.links.size());
    for (const proto::Link& l : n.links) {
      d.u64(l.child).u64(static_cast<std::uint64_t>(l.face)).f64(l.u).f64(l.v);
      d.f64(l.roll).f64(l.pitch).f64(l.yaw).f64(l.scale).u64(l.reflect ? 1 : 0).u64(l.terminal_only ? 1 : 0);
    }
    hash_subnetwork_structure(d, n.brain);
  }
  hash_subnetwork_structure(d, genome.global);
  return d.finish();
}

std::vector<double> neural_weights(const Genome& genome) {
  std::vector<double> w;
  for (const proto::Node& n : genome.nodes) {
    for (const NeuralLink& l : n.brain.links) w.push_back(l.weight);
  }
  for (const NeuralLink& l : genome.global.links) w.push_back(l.weight);
  return w;
}

}  // namespace mg::coordinator
