#include "proto/genome/random_genome.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <vector>

#include "proto/genome/unroll.h"
#include "proto/genome/validate.h"

// The distributions drawn here are documented in docs/genome.md ("Random
// genomes"); keep the two in step.

namespace mg::proto {
namespace {

constexpr int kMaxMorphologyDraws = 8;  // re-draws of an over-budget body before shrinking it
constexpr int kMaxInputsPerNeuron = 3;  // random inputs per neuron (an effector's drive extra)
constexpr double kPi = std::numbers::pi;

// The settings intersected with the budget; nonsensical settings are clamped.
struct Caps {
  int min_nodes = 1;
  int max_nodes = 1;
  int max_links = 0;       // per node
  int max_recursion = 1;
  int max_extra = 0;       // neurons per node beyond sensor and effector
  int max_global = 0;
  int max_neural_links = 0;  // per subnetwork
  double density = 0.5;
  double oscillator_fraction = 0.5;
};

Caps caps_for(const GenomeBudget& b, const RandomGenomeSettings& s) {
  MG_ASSERT(b.max_nodes >= 1 && b.max_parts >= 1 && b.max_recursion >= 1 &&
                b.max_neurons_per_node >= 2 && b.max_total_neurons >= 2,
            "random_genome: the budget admits no genome (one node, one part, two neurons)");
  Caps c;
  c.max_nodes = std::clamp(s.max_nodes, 1, b.max_nodes);
  c.min_nodes = std::clamp(s.min_nodes, 1, c.max_nodes);
  c.max_links = std::clamp(s.max_links_per_node, 0, std::max(0, b.max_links_per_node));
  c.max_recursion = std::clamp(s.max_recursion, 1, b.max_recursion);
  c.max_extra = std::clamp(s.max_extra_neurons, 0, b.max_neurons_per_node - 2);
  c.max_global = std::clamp(s.max_global_neurons, 0, std::max(0, b.max_global_neurons));
  c.max_neural_links = std::max(0, b.max_links_per_subnetwork);
  if (std::isfinite(s.neural_link_density)) c.density = std::clamp(s.neural_link_density, 0.0, 10.0);
  if (std::isfinite(s.oscillator_fraction)) {
    c.oscillator_fraction = std::clamp(s.oscillator_fraction, 0.0, 1.0);
  }
  return c;
}

// Index drawn with probability proportional to weights[i].
std::size_t pick_weighted(Rng& rng, const std::vector<double>& weights) {
  double total = 0.0;
  for (double w : weights) total += w;
  double x = rng.uniform(0.0, total);
  for (std::size_t i = 0; i + 1 < weights.size(); ++i) {
    if (x < weights[i]) return i;
    x -= weights[i];
  }
  return weights.size() - 1;
}

// --- morphology -------------------------------------------------------------------

Joint random_joint(Rng& rng) {
  Joint j;
  j.axis = static_cast<Axis>(pick_weighted(rng, {0.4, 0.4, 0.2}));
  j.limit_lo = -rng.uniform(0.3, 1.5);
  j.limit_hi = rng.uniform(0.3, 1.5);
  j.strength = rng.uniform(0.3, 1.0);
  return j;
}

Node root_node(Rng& rng) {
  Node n;
  n.size = {rng.uniform(0.2, 0.6), rng.uniform(0.15, 0.5), rng.uniform(0.08, 0.3)};
  n.joint = random_joint(rng);
  return n;
}

// A limb: one long edge, two short ones; the long edge is usually z, which a
// link with zero angles points along the parent face's outward normal.
Node limb_node(Rng& rng) {
  Node n;
  const std::size_t long_axis = pick_weighted(rng, {0.2, 0.2, 0.6});
  for (std::size_t k = 0; k < 3; ++k) {
    n.size[k] = k == long_axis ? rng.uniform(0.2, 0.6) : rng.uniform(0.06, 0.18);
  }
  n.joint = random_joint(rng);
  return n;
}

double maybe_zero(Rng& rng, double p_zero, double lo, double hi) {
  return rng.bernoulli(p_zero) ? 0.0 : rng.uniform(lo, hi);
}

Link random_link(Rng& rng, std::uint16_t child, bool self_loop) {
  Link l;
  l.child = child;
  // +x -x +y -y +z -z: sides and underside preferred (legs), top rarer.
  l.face = static_cast<Face>(pick_weighted(rng, {2.0, 2.0, 3.0, 3.0, 1.0, 3.0}));
  l.u = maybe_zero(rng, 0.3, -0.8, 0.8);
  l.v = maybe_zero(rng, 0.3, -0.8, 0.8);
  const double angle = self_loop ? 0.3 : 0.6;
  l.roll = maybe_zero(rng, 0.5, -angle, angle);
  l.pitch = maybe_zero(rng, 0.5, -angle, angle);
  l.yaw = maybe_zero(rng, 0.5, -angle, angle);
  l.scale = self_loop ? rng.uniform(0.6, 0.95) : (rng.bernoulli(0.5) ? 1.0 : rng.uniform(0.7, 1.3));
  return l;
}

// The mirrored twin of `l`: the same link with reflect set. On the +-x and
// +-z faces the twin would land on `l` unless `l` sits off the x-z plane, so
// its face coordinate along the parent's y axis is moved away from 0.
Link reflected_twin(Rng& rng, Link& l) {
  double* along_y = nullptr;
  switch (l.face) {
    case Face::kPosX: along_y = &l.u; break;  // face axes (Y, Z)
    case Face::kNegX: along_y = &l.v; break;  // (Z, Y)
    case Face::kPosZ: along_y = &l.v; break;  // (X, Y)
    case Face::kNegZ: along_y = &l.u; break;  // (Y, X)
    default: break;                           // +-y: the twin is on the opposite face
  }
  if (along_y != nullptr) *along_y = (rng.bernoulli(0.5) ? 1.0 : -1.0) * rng.uniform(0.4, 0.9);
  Link twin = l;
  twin.reflect = true;
  return twin;
}

// A body graph under construction: `tree[i][k]` marks the link that first
// reached node i's child (the spanning tree from the root); other links (twins,
// self-loops, cross links) may be dropped when shrinking.
struct Body {
  Genome genome;
  std::vector<std::vector<bool>> tree;

  bool has_room(std::size_t node, const Caps& c) const {
    return static_cast<int>(genome.nodes[node].links.size()) < c.max_links;
  }
  void add(std::size_t node, const Link& l, bool is_tree) {
    genome.nodes[node].links.push_back(l);
    tree[node].push_back(is_tree);
  }
};

Body random_body(Rng& rng, const Caps& c) {
  Body b;
  const int n = rng.range(c.min_nodes, c.max_nodes);
  b.genome.nodes.push_back(root_node(rng));
  b.tree.emplace_back();
  for (int i = 1; i < n; ++i) {
    std::vector<std::size_t> open;  // earlier nodes with room for a link
    for (std::size_t p = 0; p < b.genome.nodes.size(); ++p) {
      if (b.has_room(p, c)) open.push_back(p);
    }
    if (open.empty()) break;
    const bool to_root = open.front() == 0 && (open.size() == 1 || rng.bernoulli(0.6));
    const std::size_t parent = to_root ? 0 : open[rng.below(open.size())];
    b.genome.nodes.push_back(limb_node(rng));
    b.tree.emplace_back();
    Link l = random_link(rng, static_cast<std::uint16_t>(i), false);
    if (parent == 0 && static_cast<int>(b.genome.nodes[0].links.size()) + 2 <= c.max_links &&
        rng.bernoulli(0.5)) {
      const Link twin = reflected_twin(rng, l);
      b.add(parent, l, true);
      b.add(parent, twin, false);
    } else {
      b.add(parent, l, true);
    }
  }
  const std::size_t count = b.genome.nodes.size();
  // Self-loops: repeated segments. A lone root always becomes a chain.
  for (std::size_t i = 0; i < count && c.max_recursion >= 2; ++i) {
    const bool loop = count == 1 || (i > 0 && rng.bernoulli(0.3));
    if (!loop || !b.has_room(i, c)) continue;
    Node& node = b.genome.nodes[i];
    node.recursion_limit = rng.range(2, std::min(3, c.max_recursion));
    for (Link& l : node.links) l.terminal_only = rng.bernoulli(0.5);  // hands and feet
    b.add(i, random_link(rng, static_cast<std::uint16_t>(i), true), false);
  }
  // Occasional cross links grow a second copy of a limb elsewhere.
  for (std::size_t i = 0; i < count && count > 2; ++i) {
    if (!b.has_room(i, c) || !rng.bernoulli(0.15)) continue;
    auto target = static_cast<std::uint16_t>(1 + rng.below(count - 1));
    if (target == i) continue;
    b.add(i, random_link(rng, target, false), false);
  }
  return b;
}

// Parts per node after unrolling, or empty when the body is over budget
// (parts, or the two neurons every part needs).
std::vector<int> parts_per_node(const Genome& g, const GenomeBudget& budget) {
  Result<std::vector<UnrolledPart>> parts = unroll(g, budget.max_parts);
  if (!parts.ok() || 2 * static_cast<long long>(parts->size()) > budget.max_total_neurons) return {};
  std::vector<int> per_node(g.nodes.size(), 0);
  for (const UnrolledPart& p : *parts) ++per_node[static_cast<std::size_t>(p.node)];
  return per_node;
}

// One step towards a smaller body: lower the highest recursion limit, else
// drop the last link outside the spanning tree, else drop the last node.
void shrink(Body& b) {
  std::vector<Node>& nodes = b.genome.nodes;
  auto deepest = std::max_element(nodes.begin(), nodes.end(), [](const Node& x, const Node& y) {
    return x.recursion_limit < y.recursion_limit;
  });
  if (deepest->recursion_limit > 1) {
    --deepest->recursion_limit;
    return;
  }
  for (std::size_t i = nodes.size(); i-- > 0;) {
    for (std::size_t k = nodes[i].links.size(); k-- > 0;) {
      if (b.tree[i][k]) continue;
      nodes[i].links.erase(nodes[i].links.begin() + static_cast<std::ptrdiff_t>(k));
      b.tree[i].erase(b.tree[i].begin() + static_cast<std::ptrdiff_t>(k));
      return;
    }
  }
  MG_ASSERT(nodes.size() > 1, "random_genome: a one-part body over budget");
  // Only the tree link from an earlier node reaches the last node.
  const auto last = static_cast<std::uint16_t>(nodes.size() - 1);
  for (std::size_t i = 0; i < last; ++i) {
    std::erase_if(nodes[i].links, [&](const Link& l) { return l.child == last; });
    b.tree[i].resize(nodes[i].links.size(), true);
  }
  nodes.pop_back();
  b.tree.pop_back();
}

// --- brain ------------------------------------------------------------------------

Neuron extra_neuron(Rng& rng, const Caps& c) {
  Neuron n;
  if (rng.bernoulli(c.oscillator_fraction)) {
    n.kind = NeuronKind::kOscillator;
    n.frequency = rng.uniform(0.3, 2.0);
    n.phase = rng.uniform(-kPi, kPi);
    n.amplitude = rng.uniform(0.5, 1.0);
  } else {
    n.kind = NeuronKind::kComputational;
    n.bias = rng.uniform(-1.0, 1.0);
  }
  return n;
}

Neuron oscillator(Rng& rng) {
  Caps always;
  always.oscillator_fraction = 1.0;
  return extra_neuron(rng, always);
}

// Neuron counts: sensor + effector + extras per node, then global neurons,
// cut back (extras of the most repeated nodes first) to max_total_neurons.
void add_neurons(Rng& rng, Genome& g, const std::vector<int>& parts, const Caps& c,
                 const GenomeBudget& budget) {
  std::vector<int> extra(g.nodes.size());
  for (int& e : extra) e = rng.range(0, c.max_extra);
  int global = c.max_global >= 1 ? rng.range(1, c.max_global) : 0;
  long long total = global;
  for (std::size_t i = 0; i < extra.size(); ++i) total += static_cast<long long>(parts[i]) * (2 + extra[i]);
  while (total > budget.max_total_neurons) {
    std::size_t best = extra.size();
    for (std::size_t i = 0; i < extra.size(); ++i) {
      if (extra[i] > 0 && (best == extra.size() || parts[i] >= parts[best])) best = i;
    }
    if (best < extra.size()) {
      --extra[best];
      total -= parts[best];
    } else {
      MG_ASSERT(global > 0, "random_genome: neuron budget below two per part");
      --global;
      --total;
    }
  }
  for (std::size_t i = 0; i < g.nodes.size(); ++i) {
    std::vector<Neuron>& neurons = g.nodes[i].brain.neurons;
    neurons.push_back(Neuron{.kind = NeuronKind::kJointSensor});
    neurons.push_back(Neuron{.kind = NeuronKind::kEffector, .bias = rng.uniform(-0.2, 0.2)});
    for (int k = 0; k < extra[i]; ++k) neurons.push_back(extra_neuron(rng, c));
  }
  // Global neuron 0 is always an oscillator, so every effector can be driven.
  for (int k = 0; k < global; ++k) {
    g.global.neurons.push_back(k == 0 ? oscillator(rng) : extra_neuron(rng, c));
  }
}

// `count` distinct elements of `candidates`, uniformly (partial Fisher-Yates).
std::vector<NeuronRef> pick_distinct(Rng& rng, std::vector<NeuronRef> candidates, std::size_t count) {
  count = std::min(count, candidates.size());
  for (std::size_t m = 0; m < count; ++m) {
    std::swap(candidates[m], candidates[m + rng.below(candidates.size() - m)]);
  }
  candidates.resize(count);
  return candidates;
}

// floor(e) + Bernoulli(frac(e)) inputs, capped: expected value e below the cap.
std::size_t input_count(Rng& rng, double expected) {
  expected = std::min(expected, static_cast<double>(kMaxInputsPerNeuron));
  const double whole = std::floor(expected);
  return static_cast<std::size_t>(whole) + (rng.bernoulli(expected - whole) ? 1 : 0);
}

// Adds random inputs to every non-sensor neuron of `net` from `candidates`;
// an effector first gets `drive` (when given) with a strong weight.
void wire(Rng& rng, Subnetwork& net, const std::vector<NeuronRef>& candidates,
          const NeuronRef* drive, const Caps& c) {
  const auto room = [&] { return static_cast<int>(net.links.size()) < c.max_neural_links; };
  for (std::size_t t = 0; t < net.neurons.size(); ++t) {
    const NeuronKind kind = net.neurons[t].kind;
    if (is_sensor(kind)) continue;
    std::vector<NeuronRef> pool = candidates;
    if (kind == NeuronKind::kEffector && drive != nullptr && room()) {
      const double weight = (rng.bernoulli(0.5) ? 1.0 : -1.0) * rng.uniform(1.0, 3.0);
      net.links.push_back({*drive, static_cast<std::uint16_t>(t), weight});
      std::erase(pool, *drive);
    }
    const std::size_t k = input_count(rng, c.density * static_cast<double>(pool.size()));
    for (const NeuronRef& src : pick_distinct(rng, std::move(pool), k)) {
      if (!room()) return;
      net.links.push_back({src, static_cast<std::uint16_t>(t), rng.uniform(-2.0, 2.0)});
    }
  }
}

NeuronRef ref(Scope scope, std::size_t index, std::size_t neuron) {
  return {scope, static_cast<std::uint16_t>(index), static_cast<std::uint16_t>(neuron)};
}

void wire_brains(Rng& rng, Genome& g, const Caps& c) {
  const std::size_t globals = g.global.neurons.size();
  for (std::size_t i = 0; i < g.nodes.size(); ++i) {
    Node& node = g.nodes[i];
    const std::size_t own = node.brain.neurons.size();
    std::vector<NeuronRef> candidates;
    std::vector<NeuronRef> oscillators;
    for (std::size_t j = 0; j < own; ++j) {
      candidates.push_back(ref(Scope::kLocal, 0, j));
      if (node.brain.neurons[j].kind == NeuronKind::kOscillator) oscillators.push_back(candidates.back());
    }
    // Parent neurons that exist in every node with a link to this one.
    std::size_t parent_neurons = 0;
    bool has_parent = false;
    for (const Node& p : g.nodes) {
      for (const Link& l : p.links) {
        if (l.child != i) continue;
        parent_neurons = has_parent ? std::min(parent_neurons, p.brain.neurons.size())
                                    : p.brain.neurons.size();
        has_parent = true;
      }
    }
    for (std::size_t j = 0; j < parent_neurons; ++j) candidates.push_back(ref(Scope::kParent, 0, j));
    for (std::size_t k = 0; k < node.links.size(); ++k) {
      const std::size_t n = g.nodes[node.links[k].child].brain.neurons.size();
      for (std::size_t j = 0; j < n; ++j) candidates.push_back(ref(Scope::kChild, k, j));
    }
    for (std::size_t j = 0; j < globals; ++j) {
      candidates.push_back(ref(Scope::kGlobal, 0, j));
      if (oscillators.empty() && g.global.neurons[j].kind == NeuronKind::kOscillator) {
        oscillators.push_back(candidates.back());  // a global drive only without a local one
      }
    }
    std::vector<NeuronRef> drive;
    if (!oscillators.empty()) drive = pick_distinct(rng, oscillators, 1);
    wire(rng, node.brain, candidates, drive.empty() ? nullptr : &drive[0], c);
  }
  std::vector<NeuronRef> candidates;
  for (std::size_t j = 0; j < globals; ++j) candidates.push_back(ref(Scope::kGlobal, 0, j));
  for (std::size_t i = 0; i < g.nodes.size(); ++i) {
    for (std::size_t j = 0; j < g.nodes[i].brain.neurons.size(); ++j) {
      candidates.push_back(ref(Scope::kNode, i, j));
    }
  }
  wire(rng, g.global, candidates, nullptr, c);
}

}  // namespace

Genome random_genome(Rng& rng, const GenomeBudget& budget, const RandomGenomeSettings& settings) {
  const Caps caps = caps_for(budget, settings);
  Body body = random_body(rng, caps);
  std::vector<int> parts = parts_per_node(body.genome, budget);
  for (int draw = 1; parts.empty() && draw < kMaxMorphologyDraws; ++draw) {
    body = random_body(rng, caps);
    parts = parts_per_node(body.genome, budget);
  }
  while (parts.empty()) {
    shrink(body);
    parts = parts_per_node(body.genome, budget);
  }
  Genome g = std::move(body.genome);
  add_neurons(rng, g, parts, caps, budget);
  wire_brains(rng, g, caps);
  MG_ASSERT(validate_genome(g, budget).is_ok(), "random_genome produced an invalid genome");
  return g;
}

}  // namespace mg::proto
