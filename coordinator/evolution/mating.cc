#include "coordinator/evolution/mating.h"

#include <algorithm>
#include <cstddef>
#include <vector>

#include "coordinator/evolution/genome_edit.h"
#include "coordinator/evolution/random_parts.h"
#include "proto/assert.h"

namespace mg::coordinator {

using proto::Genome;

Genome crossover(const Genome& a, const Genome& b, Rng& rng, const proto::GenomeBudget& budget) {
  MG_ASSERT(!a.nodes.empty() && !b.nodes.empty(), "crossover: parent without nodes");
  const std::size_t longest = std::max(a.nodes.size(), b.nodes.size());
  std::vector<std::size_t> points;
  if (longest > 1) {
    const int count = rng.bernoulli(0.5) ? 1 : 2;
    for (int i = 0; i < count; ++i) points.push_back(1 + rng.below(longest - 1));
    std::sort(points.begin(), points.end());
  }
  Genome child;
  child.global = rng.bernoulli(0.5) ? a.global : b.global;
  for (std::size_t i = 0; i < longest; ++i) {
    const auto switches = static_cast<std::size_t>(
        std::upper_bound(points.begin(), points.end(), i) - points.begin());
    const Genome& source = switches % 2 == 0 ? a : b;
    if (i >= source.nodes.size()) break;
    child.nodes.push_back(source.nodes[i]);
  }
  const std::size_t n = child.nodes.size();
  for (proto::Node& node : child.nodes) {
    for (proto::Link& l : node.links) {
      if (l.child >= n) l.child = static_cast<std::uint16_t>(rng.below(n));
    }
  }
  remove_unreachable_nodes(child);
  repair_references(child, rng, budget);
  return child;
}

Genome graft(const Genome& a, const Genome& b, Rng& rng, const proto::GenomeBudget& budget) {
  MG_ASSERT(!a.nodes.empty() && !b.nodes.empty(), "graft: parent without nodes");
  Genome child = a;
  const auto offset = static_cast<std::uint16_t>(a.nodes.size());
  for (const proto::Node& node : b.nodes) {
    proto::Node copy = node;
    for (proto::Link& l : copy.links) l.child = static_cast<std::uint16_t>(l.child + offset);
    child.nodes.push_back(std::move(copy));
  }
  // Vision neurons may live only in the root node; b's root is no longer one.
  proto::Subnetwork& b_root = child.nodes[offset].brain;
  for (int i = static_cast<int>(b_root.neurons.size()) - 1; i >= 0; --i) {
    if (proto::is_vision(b_root.neurons[static_cast<std::size_t>(i)].kind)) {
      remove_neuron(child, offset, i);
    }
  }

  const auto target = static_cast<std::uint16_t>(offset + rng.below(b.nodes.size()));
  std::size_t total_links = 0;
  for (std::size_t i = 0; i < a.nodes.size(); ++i) total_links += a.nodes[i].links.size();
  if (total_links > 0) {
    std::size_t pick = rng.below(total_links);
    for (std::size_t i = 0; i < a.nodes.size(); ++i) {
      if (pick < a.nodes[i].links.size()) {
        child.nodes[i].links[pick].child = target;
        break;
      }
      pick -= a.nodes[i].links.size();
    }
  } else {
    const std::size_t from = rng.below(a.nodes.size());
    child.nodes[from].links.push_back(random_link(rng, target));
  }
  remove_unreachable_nodes(child);
  repair_references(child, rng, budget);
  return child;
}

}  // namespace mg::coordinator
