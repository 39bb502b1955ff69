#include "proto/genome/validate.h"

#include <cmath>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "proto/genome/names_internal.h"
#include "proto/genome/unroll.h"

namespace mg::proto {
namespace {

using internal::describe;
using internal::format_double;

// Paths are built only when a check fails: `prefix` is the owner's path
// ("nodes[3].links[1]"), `field` the member ("scale").
std::string at(const std::string& prefix, std::string_view field) {
  return prefix + "." + std::string(field);
}
std::string indexed(const std::string& prefix, std::string_view field, std::size_t i) {
  return at(prefix, field) + "[" + std::to_string(i) + "]";
}
std::string node_path(std::size_t i) { return "nodes[" + std::to_string(i) + "]"; }

Status check_count(const std::string& path, std::size_t count, int max, std::string_view what,
                   std::string_view budget_name) {
  if (static_cast<long long>(count) <= static_cast<long long>(max)) return Status::ok();
  return Status::over_budget(path + ": " + std::to_string(count) + " " + std::string(what) +
                             ", more than " + std::to_string(max) + " (budget " +
                             std::string(budget_name) + ")");
}

Status check_range(const std::string& prefix, std::string_view field, double v, double lo,
                   double hi) {
  if (!std::isfinite(v)) {
    return Status::invalid_argument(at(prefix, field) + ": must be finite, got " + format_double(v));
  }
  if (v < lo || v > hi) {
    return Status::invalid_argument(at(prefix, field) + ": must be in [" + format_double(lo) + ", " +
                                    format_double(hi) + "], got " + format_double(v));
  }
  return Status::ok();
}

// --- structure: counts against the budget ---------------------------------

Status check_subnetwork_counts(const std::string& path, const Subnetwork& net, int max_neurons,
                               std::string_view neuron_budget, const GenomeBudget& budget) {
  MG_RETURN_IF_ERROR(
      check_count(at(path, "neurons"), net.neurons.size(), max_neurons, "neurons", neuron_budget));
  return check_count(at(path, "links"), net.links.size(), budget.max_links_per_subnetwork,
                     "links", "max_links_per_subnetwork");
}

Status check_structure(const Genome& g, const GenomeBudget& budget) {
  if (g.nodes.empty()) return Status::invalid_argument("nodes: a genome needs at least one node");
  MG_RETURN_IF_ERROR(check_count("nodes", g.nodes.size(), budget.max_nodes, "nodes", "max_nodes"));
  for (std::size_t i = 0; i < g.nodes.size(); ++i) {
    const Node& node = g.nodes[i];
    const std::string path = node_path(i);
    MG_RETURN_IF_ERROR(check_count(at(path, "links"), node.links.size(), budget.max_links_per_node,
                                   "links", "max_links_per_node"));
    MG_RETURN_IF_ERROR(check_subnetwork_counts(at(path, "brain"), node.brain,
                                               budget.max_neurons_per_node, "max_neurons_per_node",
                                               budget));
  }
  return check_subnetwork_counts("global", g.global, budget.max_global_neurons,
                                 "max_global_neurons", budget);
}

// --- numbers and enum values ------------------------------------------------

Status check_subnetwork_values(const std::string& path, const Subnetwork& net) {
  for (std::size_t i = 0; i < net.neurons.size(); ++i) {
    const Neuron& n = net.neurons[i];
    const std::string p = indexed(path, "neurons", i);
    if (static_cast<int>(n.kind) >= kNeuronKindCount) {
      return Status::invalid_argument(at(p, "kind") + ": unknown neuron kind " + describe(n.kind));
    }
    MG_RETURN_IF_ERROR(check_range(p, "bias", n.bias, -kMaxBias, kMaxBias));
    MG_RETURN_IF_ERROR(check_range(p, "frequency", n.frequency, kMinFrequency, kMaxFrequency));
    MG_RETURN_IF_ERROR(check_range(p, "phase", n.phase, -kMaxPhase, kMaxPhase));
    MG_RETURN_IF_ERROR(check_range(p, "amplitude", n.amplitude, 0.0, 1.0));
  }
  for (std::size_t i = 0; i < net.links.size(); ++i) {
    const NeuralLink& l = net.links[i];
    const std::string p = indexed(path, "links", i);
    if (static_cast<int>(l.source.scope) >= internal::kScopeCount) {
      return Status::invalid_argument(at(p, "source.scope") + ": unknown scope " +
                                      describe(l.source.scope));
    }
    MG_RETURN_IF_ERROR(check_range(p, "weight", l.weight, -kMaxWeight, kMaxWeight));
  }
  return Status::ok();
}

Status check_node_values(const std::string& path, const Node& node, const GenomeBudget& budget) {
  for (std::size_t k = 0; k < node.size.size(); ++k) {
    MG_RETURN_IF_ERROR(check_range(path, "size[" + std::to_string(k) + "]", node.size[k],
                                   kMinBoxSize, kMaxBoxSize));
  }
  const std::string joint = at(path, "joint");
  if (static_cast<int>(node.joint.axis) >= internal::kAxisCount) {
    return Status::invalid_argument(at(joint, "axis") + ": unknown axis " +
                                    describe(node.joint.axis));
  }
  MG_RETURN_IF_ERROR(check_range(joint, "limit_lo", node.joint.limit_lo, -kMaxJointAngle, 0.0));
  MG_RETURN_IF_ERROR(check_range(joint, "limit_hi", node.joint.limit_hi, 0.0, kMaxJointAngle));
  MG_RETURN_IF_ERROR(check_range(joint, "strength", node.joint.strength, 0.0, 1.0));
  if (node.recursion_limit < 1) {
    return Status::invalid_argument(at(path, "recursion_limit") + ": must be at least 1, got " +
                                    std::to_string(node.recursion_limit));
  }
  if (node.recursion_limit > budget.max_recursion) {
    return Status::over_budget(at(path, "recursion_limit") + ": " +
                               std::to_string(node.recursion_limit) + ", more than " +
                               std::to_string(budget.max_recursion) + " (budget max_recursion)");
  }
  for (std::size_t i = 0; i < node.links.size(); ++i) {
    const Link& l = node.links[i];
    const std::string p = indexed(path, "links", i);
    if (static_cast<int>(l.face) >= internal::kFaceCount) {
      return Status::invalid_argument(at(p, "face") + ": unknown face " + describe(l.face));
    }
    MG_RETURN_IF_ERROR(check_range(p, "u", l.u, -1.0, 1.0));
    MG_RETURN_IF_ERROR(check_range(p, "v", l.v, -1.0, 1.0));
    MG_RETURN_IF_ERROR(check_range(p, "roll", l.roll, -kMaxAngle, kMaxAngle));
    MG_RETURN_IF_ERROR(check_range(p, "pitch", l.pitch, -kMaxAngle, kMaxAngle));
    MG_RETURN_IF_ERROR(check_range(p, "yaw", l.yaw, -kMaxAngle, kMaxAngle));
    MG_RETURN_IF_ERROR(check_range(p, "scale", l.scale, kMinScale, kMaxScale));
  }
  return check_subnetwork_values(at(path, "brain"), node.brain);
}

// --- references ---------------------------------------------------------------

std::string no_neuron(std::size_t neuron, const std::string& owner, std::size_t count) {
  return "no neuron " + std::to_string(neuron) + " in " + owner + " (has " + std::to_string(count) +
         ")";
}

// `node` is the owning node's index, or -1 for the global subnetwork.
Status check_source(const Genome& g, int node, const std::string& p, const NeuronRef& src,
                    const GenomeBudget& budget) {
  const bool global = node < 0;
  const std::string owner = global ? "global" : node_path(static_cast<std::size_t>(node));
  const std::string scope = describe(src.scope);
  const bool uses_index = src.scope == Scope::kChild || src.scope == Scope::kNode;
  if (!uses_index && src.index != 0) {
    return Status::invalid_argument(at(p, "source.index") + ": must be 0 for scope " + scope +
                                    ", got " + std::to_string(src.index));
  }
  if (global && src.scope != Scope::kGlobal && src.scope != Scope::kNode) {
    return Status::invalid_argument(
        at(p, "source.scope") + ": scope " + scope +
        " is not allowed in the global subnetwork (global or node only)");
  }
  if (!global && src.scope == Scope::kNode) {
    return Status::invalid_argument(at(p, "source.scope") +
                                    ": scope node is allowed only in the global subnetwork");
  }
  const std::string neuron_path = at(p, "source.neuron");
  switch (src.scope) {
    case Scope::kLocal: {
      const std::size_t count = g.nodes[static_cast<std::size_t>(node)].brain.neurons.size();
      if (src.neuron >= count) {
        return Status::invalid_argument(neuron_path + ": " + no_neuron(src.neuron, owner, count));
      }
      return Status::ok();
    }
    case Scope::kParent:
      if (src.neuron >= budget.max_neurons_per_node) {
        return Status::invalid_argument(
            neuron_path + ": no parent can have neuron " + std::to_string(src.neuron) +
            " (budget max_neurons_per_node " + std::to_string(budget.max_neurons_per_node) + ")");
      }
      return Status::ok();
    case Scope::kChild: {
      const std::vector<Link>& links = g.nodes[static_cast<std::size_t>(node)].links;
      if (src.index >= links.size()) {
        return Status::invalid_argument(at(p, "source.index") + ": no link " +
                                        std::to_string(src.index) + " in " + owner + " (has " +
                                        std::to_string(links.size()) + ")");
      }
      const std::size_t child = links[src.index].child;
      const std::size_t count = g.nodes[child].brain.neurons.size();
      if (src.neuron >= count) {
        return Status::invalid_argument(neuron_path + ": " +
                                        no_neuron(src.neuron, node_path(child), count));
      }
      return Status::ok();
    }
    case Scope::kGlobal: {
      const std::size_t count = g.global.neurons.size();
      if (src.neuron >= count) {
        return Status::invalid_argument(neuron_path + ": " + no_neuron(src.neuron, "global", count));
      }
      return Status::ok();
    }
    case Scope::kNode: {
      if (src.index >= g.nodes.size()) {
        return Status::invalid_argument(at(p, "source.index") + ": no node " +
                                        std::to_string(src.index) + " (genome has " +
                                        std::to_string(g.nodes.size()) + ")");
      }
      const std::size_t count = g.nodes[src.index].brain.neurons.size();
      if (src.neuron >= count) {
        return Status::invalid_argument(neuron_path + ": " +
                                        no_neuron(src.neuron, node_path(src.index), count));
      }
      return Status::ok();
    }
  }
  return Status::invalid_argument(at(p, "source.scope") + ": unknown scope " + scope);
}

Status check_subnetwork_refs(const Genome& g, int node, const std::string& path,
                             const Subnetwork& net, const GenomeBudget& budget) {
  const std::string owner = node < 0 ? "global" : node_path(static_cast<std::size_t>(node));
  for (std::size_t i = 0; i < net.links.size(); ++i) {
    const NeuralLink& l = net.links[i];
    const std::string p = indexed(path, "links", i);
    if (l.target >= net.neurons.size()) {
      return Status::invalid_argument(at(p, "target") + ": " +
                                      no_neuron(l.target, owner, net.neurons.size()));
    }
    MG_RETURN_IF_ERROR(check_source(g, node, p, l.source, budget));
  }
  return Status::ok();
}

Status check_references(const Genome& g, const GenomeBudget& budget) {
  for (std::size_t i = 0; i < g.nodes.size(); ++i) {
    const Node& node = g.nodes[i];
    const std::string path = node_path(i);
    for (std::size_t k = 0; k < node.links.size(); ++k) {
      if (node.links[k].child >= g.nodes.size()) {
        return Status::invalid_argument(at(indexed(path, "links", k), "child") + ": no node " +
                                        std::to_string(node.links[k].child) + " (genome has " +
                                        std::to_string(g.nodes.size()) + ")");
      }
    }
  }
  for (std::size_t i = 0; i < g.nodes.size(); ++i) {
    MG_RETURN_IF_ERROR(check_subnetwork_refs(g, static_cast<int>(i), at(node_path(i), "brain"),
                                             g.nodes[i].brain, budget));
  }
  return check_subnetwork_refs(g, -1, "global", g.global, budget);
}

// --- neuron kinds -------------------------------------------------------------

Status check_no_sensor_targets(const std::string& path, const Subnetwork& net) {
  for (std::size_t i = 0; i < net.links.size(); ++i) {
    const NeuronKind k = net.neurons[net.links[i].target].kind;
    if (is_sensor(k)) {
      return Status::invalid_argument(at(indexed(path, "links", i), "target") + ": neuron " +
                                      std::to_string(net.links[i].target) + " is a " + describe(k) +
                                      " sensor; sensors cannot be link targets");
    }
  }
  return Status::ok();
}

Status check_node_kinds(std::size_t node, const Subnetwork& net) {
  const std::string path = at(node_path(node), "brain");
  int sensors = 0;
  int effectors = 0;
  std::vector<int> first_vision(static_cast<std::size_t>(kNeuronKindCount), -1);
  for (std::size_t i = 0; i < net.neurons.size(); ++i) {
    const NeuronKind k = net.neurons[i].kind;
    if (k == NeuronKind::kJointSensor) ++sensors;
    if (k == NeuronKind::kEffector) ++effectors;
    if (!is_vision(k)) continue;
    const std::string p = at(indexed(path, "neurons", i), "kind");
    if (node != 0) {
      return Status::invalid_argument(p + ": vision neuron " + describe(k) +
                                      " is allowed only in the root node (nodes[0])");
    }
    int& first = first_vision[static_cast<std::size_t>(k)];
    if (first >= 0) {
      return Status::invalid_argument(p + ": second " + describe(k) + " neuron (first is neurons[" +
                                      std::to_string(first) + "])");
    }
    first = static_cast<int>(i);
  }
  if (sensors != 1) {
    return Status::invalid_argument(at(path, "neurons") + ": needs exactly one joint_sensor, has " +
                                    std::to_string(sensors));
  }
  if (effectors != 1) {
    return Status::invalid_argument(at(path, "neurons") + ": needs exactly one effector, has " +
                                    std::to_string(effectors));
  }
  return check_no_sensor_targets(path, net);
}

Status check_kinds(const Genome& g) {
  for (std::size_t i = 0; i < g.nodes.size(); ++i) {
    MG_RETURN_IF_ERROR(check_node_kinds(i, g.nodes[i].brain));
  }
  for (std::size_t i = 0; i < g.global.neurons.size(); ++i) {
    const NeuronKind k = g.global.neurons[i].kind;
    if (k != NeuronKind::kComputational && k != NeuronKind::kOscillator) {
      return Status::invalid_argument(at(indexed("global", "neurons", i), "kind") +
                                      ": the global subnetwork holds only computational and "
                                      "oscillator neurons, got " + describe(k));
    }
  }
  return Status::ok();
}

// --- budgets after unrolling ----------------------------------------------------

Status check_unrolled(const Genome& g, const GenomeBudget& budget) {
  const std::string too_many_parts = "genome: unrolls to more than " +
                                     std::to_string(budget.max_parts) + " parts (budget max_parts)";
  if (budget.max_parts < 1) return Status::over_budget(too_many_parts);
  Result<std::vector<UnrolledPart>> parts = unroll(g, budget.max_parts);
  if (!parts.ok()) {
    if (parts.status().code() == Status::Code::kOverBudget) {
      return Status::over_budget(too_many_parts);
    }
    return parts.status().with_context("genome: unrolling");
  }
  long long neurons = static_cast<long long>(g.global.neurons.size());
  for (const UnrolledPart& part : *parts) {
    const Node& node = g.nodes[static_cast<std::size_t>(part.node)];
    neurons += static_cast<long long>(node.brain.neurons.size());
  }
  if (neurons > budget.max_total_neurons) {
    return Status::over_budget("genome: unrolls to " + std::to_string(neurons) +
                               " neurons, more than " + std::to_string(budget.max_total_neurons) +
                               " (budget max_total_neurons)");
  }
  return Status::ok();
}

}  // namespace

Status validate_genome(const Genome& genome, const GenomeBudget& budget) {
  MG_RETURN_IF_ERROR(check_structure(genome, budget));
  for (std::size_t i = 0; i < genome.nodes.size(); ++i) {
    MG_RETURN_IF_ERROR(check_node_values(node_path(i), genome.nodes[i], budget));
  }
  MG_RETURN_IF_ERROR(check_subnetwork_values("global", genome.global));
  MG_RETURN_IF_ERROR(check_references(genome, budget));
  MG_RETURN_IF_ERROR(check_kinds(genome));
  return check_unrolled(genome, budget);
}

}  // namespace mg::proto
