#include "coordinator/evolution/mutation.h"

#include <algorithm>
#include <cstddef>
#include <numbers>

#include "coordinator/evolution/genome_edit.h"
#include "coordinator/evolution/random_parts.h"
#include "proto/assert.h"

namespace mg::coordinator {
namespace {

using proto::Genome;
using proto::NeuronKind;

constexpr int kStructuralEvents = 7;

int neuron_sites(const proto::Neuron& n) {
  switch (n.kind) {
    case NeuronKind::kComputational: return 2;  // bias, kind
    case NeuronKind::kOscillator: return 4;     // frequency, phase, amplitude, kind
    case NeuronKind::kEffector: return 1;       // bias
    default: return 0;                          // sensors have no parameters
  }
}

int subnetwork_sites(const proto::Subnetwork& net) {
  int sites = 2 * static_cast<int>(net.links.size());  // weight, source
  for (const proto::Neuron& n : net.neurons) sites += neuron_sites(n);
  return sites;
}

// One mutation pass over a genome; counts what changed.
class Mutator {
 public:
  Mutator(Genome& genome, Rng& rng, const MutationSettings& settings,
          const proto::GenomeBudget& budget, const proto::RandomGenomeSettings& random_settings,
          double scale)
      : g_(genome), rng_(rng), s_(settings), budget_(budget), random_(random_settings) {
    const double rate = std::max(0.0, settings.mutations_per_genome * scale);
    const double share = std::clamp(settings.structural_share, 0.0, 1.0);
    const int sites = std::max(1, mutation_sites(genome));
    p_site_ = std::min(1.0, rate * (1.0 - share) / sites);
    p_event_ = std::min(1.0, rate * share / kStructuralEvents);
  }

  MutationReport run() {
    for (proto::Node& n : g_.nodes) mutate_node(n);
    if (rng_.bernoulli(p_event_)) add_node();
    for (std::size_t i = 0; i < g_.nodes.size(); ++i) {
      for (proto::Link& l : g_.nodes[i].links) mutate_link(l);
    }
    if (rng_.bernoulli(p_event_)) add_link();
    if (rng_.bernoulli(p_event_)) remove_random_link();
    report_.removed_nodes = remove_unreachable_nodes(g_);
    for (std::size_t i = 0; i < g_.nodes.size(); ++i) mutate_subnetwork(static_cast<int>(i));
    mutate_subnetwork(kGlobalNet);
    if (rng_.bernoulli(p_event_)) add_neuron();
    if (rng_.bernoulli(p_event_)) remove_random_neuron();
    if (rng_.bernoulli(p_event_)) add_neural_link();
    if (rng_.bernoulli(p_event_)) remove_neural_link();
    repair_references(g_, rng_, budget_);
    return report_;
  }

 private:
  bool hit() { return rng_.bernoulli(p_site_); }

  void count(bool changed) {
    if (changed) ++report_.parameters;
  }

  void real(double& v, double lo, double hi) {
    const double old = v;
    v = std::clamp(v + s_.sigma_fraction * (hi - lo) * rng_.normal(), lo, hi);
    count(v != old);
  }

  void signed_real(double& v, double lo, double hi) {
    if (rng_.bernoulli(s_.sign_flip_probability)) {
      const double old = v;
      v = std::clamp(-v, lo, hi);
      count(v != old);
      return;
    }
    real(v, lo, hi);
  }

  template <typename Enum>
  void redraw(Enum& e, int count_of_values) {
    const int old = static_cast<int>(e);
    const int pick = static_cast<int>(rng_.below(static_cast<std::uint64_t>(count_of_values - 1)));
    e = static_cast<Enum>(pick >= old ? pick + 1 : pick);
    count(true);
  }

  void mutate_node(proto::Node& n) {
    for (double& size : n.size) {
      if (hit()) real(size, proto::kMinBoxSize, proto::kMaxBoxSize);
    }
    if (hit()) redraw(n.joint.axis, 3);
    if (hit()) real(n.joint.limit_lo, -proto::kMaxJointAngle, 0.0);
    if (hit()) real(n.joint.limit_hi, 0.0, proto::kMaxJointAngle);
    if (hit()) real(n.joint.strength, 0.0, 1.0);
    if (hit()) {
      const int old = n.recursion_limit;
      n.recursion_limit = std::clamp(old + (rng_.bernoulli(0.5) ? 1 : -1), 1,
                                     std::max(1, budget_.max_recursion));
      count(n.recursion_limit != old);
    }
  }

  void mutate_link(proto::Link& l) {
    if (hit() && g_.nodes.size() > 1) {
      const auto n = static_cast<std::uint16_t>(g_.nodes.size());
      std::uint16_t pick = static_cast<std::uint16_t>(rng_.below(n - 1u));
      if (pick >= l.child) ++pick;
      l.child = pick;
      count(true);
    }
    if (hit()) redraw(l.face, 6);
    if (hit()) signed_real(l.u, -1.0, 1.0);
    if (hit()) signed_real(l.v, -1.0, 1.0);
    if (hit()) signed_real(l.roll, -proto::kMaxAngle, proto::kMaxAngle);
    if (hit()) signed_real(l.pitch, -proto::kMaxAngle, proto::kMaxAngle);
    if (hit()) signed_real(l.yaw, -proto::kMaxAngle, proto::kMaxAngle);
    if (hit()) real(l.scale, proto::kMinScale, proto::kMaxScale);
    if (hit()) {
      l.reflect = !l.reflect;
      count(true);
    }
    if (hit()) {
      l.terminal_only = !l.terminal_only;
      count(true);
    }
  }

  void mutate_subnetwork(int owner) {
    proto::Subnetwork& net = subnetwork(g_, owner);
    for (proto::Neuron& n : net.neurons) {
      switch (n.kind) {
        case NeuronKind::kComputational:
        case NeuronKind::kOscillator:
          if (n.kind == NeuronKind::kComputational) {
            if (hit()) signed_real(n.bias, -proto::kMaxBias, proto::kMaxBias);
          } else {
            if (hit()) real(n.frequency, proto::kMinFrequency, proto::kMaxFrequency);
            if (hit()) signed_real(n.phase, -proto::kMaxPhase, proto::kMaxPhase);
            if (hit()) real(n.amplitude, 0.0, 1.0);
          }
          if (hit()) {
            n.kind = n.kind == NeuronKind::kComputational ? NeuronKind::kOscillator
                                                          : NeuronKind::kComputational;
            count(true);
          }
          break;
        case NeuronKind::kEffector:
          if (hit()) signed_real(n.bias, -proto::kMaxBias, proto::kMaxBias);
          break;
        default:
          break;
      }
    }
    for (proto::NeuralLink& l : net.links) {
      if (hit()) signed_real(l.weight, -proto::kMaxWeight, proto::kMaxWeight);
      if (hit()) {
        proto::NeuronRef src;
        if (random_source(g_, owner, rng_, budget_, src) && !(src == l.source)) {
          l.source = src;
          count(true);
        }
      }
    }
  }

  void add_node() {
    if (static_cast<int>(g_.nodes.size()) >= budget_.max_nodes) return;
    g_.nodes.push_back(random_node(rng_, budget_, random_, static_cast<int>(g_.nodes.size())));
    ++report_.structural;
  }

  void add_link() {
    std::vector<int> open;
    for (std::size_t i = 0; i < g_.nodes.size(); ++i) {
      if (static_cast<int>(g_.nodes[i].links.size()) < budget_.max_links_per_node) {
        open.push_back(static_cast<int>(i));
      }
    }
    if (open.empty()) return;
    const int from = open[rng_.below(open.size())];
    const auto child = static_cast<int>(rng_.below(g_.nodes.size()));
    g_.nodes[static_cast<std::size_t>(from)].links.push_back(random_link(rng_, child));
    ++report_.structural;
  }

  void remove_random_link() {
    std::size_t total = 0;
    for (const proto::Node& n : g_.nodes) total += n.links.size();
    if (total == 0) return;
    std::size_t pick = rng_.below(total);
    for (std::size_t i = 0; i < g_.nodes.size(); ++i) {
      if (pick < g_.nodes[i].links.size()) {
        remove_link(g_, static_cast<int>(i), static_cast<int>(pick));
        ++report_.structural;
        return;
      }
      pick -= g_.nodes[i].links.size();
    }
  }

  int random_owner() {
    const auto pick = static_cast<int>(rng_.below(g_.nodes.size() + 1));
    return pick == static_cast<int>(g_.nodes.size()) ? kGlobalNet : pick;
  }

  void add_neuron() {
    const int owner = random_owner();
    proto::Subnetwork& net = subnetwork(g_, owner);
    const int cap = owner == kGlobalNet ? budget_.max_global_neurons : budget_.max_neurons_per_node;
    if (static_cast<int>(net.neurons.size()) >= cap) return;
    net.neurons.push_back(random_hidden_neuron(rng_, random_));
    const auto added = static_cast<std::uint16_t>(net.neurons.size() - 1);
    ++report_.structural;
    // One input and one output, so the new neuron can matter.
    proto::NeuronRef src;
    if (static_cast<int>(net.links.size()) < budget_.max_links_per_subnetwork &&
        random_source(g_, owner, rng_, budget_, src)) {
      net.links.push_back({src, added, rng_.uniform(-s_.new_link_weight, s_.new_link_weight)});
    }
    const int reader = owner == kGlobalNet ? static_cast<int>(rng_.below(g_.nodes.size())) : owner;
    proto::Subnetwork& reader_net = subnetwork(g_, reader);
    const int target = random_target(reader_net, rng_);
    if (target >= 0 && static_cast<int>(reader_net.links.size()) < budget_.max_links_per_subnetwork) {
      const proto::Scope scope = owner == kGlobalNet ? proto::Scope::kGlobal : proto::Scope::kLocal;
      reader_net.links.push_back({{scope, 0, added}, static_cast<std::uint16_t>(target),
                                  rng_.uniform(-s_.new_link_weight, s_.new_link_weight)});
    }
  }

  void remove_random_neuron() {
    const int owner = random_owner();
    const proto::Subnetwork& net = subnetwork(g_, owner);
    std::vector<int> hidden;
    for (std::size_t i = 0; i < net.neurons.size(); ++i) {
      const NeuronKind k = net.neurons[i].kind;
      if (k == NeuronKind::kComputational || k == NeuronKind::kOscillator) {
        hidden.push_back(static_cast<int>(i));
      }
    }
    if (hidden.empty()) return;
    remove_neuron(g_, owner, hidden[rng_.below(hidden.size())]);
    ++report_.structural;
  }

  void add_neural_link() {
    const int owner = random_owner();
    proto::Subnetwork& net = subnetwork(g_, owner);
    if (static_cast<int>(net.links.size()) >= budget_.max_links_per_subnetwork) return;
    const int target = random_target(net, rng_);
    proto::NeuronRef src;
    if (target < 0 || !random_source(g_, owner, rng_, budget_, src)) return;
    net.links.push_back({src, static_cast<std::uint16_t>(target),
                         rng_.uniform(-s_.new_link_weight, s_.new_link_weight)});
    ++report_.structural;
  }

  void remove_neural_link() {
    const int owner = random_owner();
    proto::Subnetwork& net = subnetwork(g_, owner);
    if (net.links.empty()) return;
    net.links.erase(net.links.begin() + static_cast<std::ptrdiff_t>(rng_.below(net.links.size())));
    ++report_.structural;
  }

  Genome& g_;
  Rng& rng_;
  const MutationSettings& s_;
  const proto::GenomeBudget& budget_;
  const proto::RandomGenomeSettings& random_;
  double p_site_ = 0.0;
  double p_event_ = 0.0;
  MutationReport report_;
};

}  // namespace

int mutation_sites(const Genome& genome) {
  int sites = subnetwork_sites(genome.global);
  for (const proto::Node& n : genome.nodes) {
    sites += 8 + 10 * static_cast<int>(n.links.size()) + subnetwork_sites(n.brain);
  }
  return sites;
}

MutationReport mutate(Genome& genome, Rng& rng, const MutationSettings& settings,
                      const proto::GenomeBudget& budget,
                      const proto::RandomGenomeSettings& random_settings, double scale) {
  MG_ASSERT(!genome.nodes.empty(), "mutate: genome without nodes");
  MG_ASSERT(scale >= 0.0, "mutate: negative scale");
  return Mutator(genome, rng, settings, budget, random_settings, scale).run();
}

}  // namespace mg::coordinator
