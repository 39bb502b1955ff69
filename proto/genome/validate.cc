#include "proto/genome/validate.h"

#include <array>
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

// A field path, formatted only when a check fails ("nodes[3].links[1].scale").
// Each component is a name (a string literal) with an optional index and a
// pointer to the component before it, so building a path on the success
// path costs a few words on the stack and no allocation.
// REQUIRES: a Path's parent outlives it; name the parents (locals or
// arguments) and never store a Path made from a chain of temporaries.
class Path {
 public:
  explicit Path(std::string_view name) : Path(nullptr, name, kNoIndex) {}
  Path(std::string_view name, std::size_t index) : Path(nullptr, name, index) {}

  Path child(std::string_view name) const { return Path(this, name, kNoIndex); }
  Path child(std::string_view name, std::size_t index) const { return Path(this, name, index); }

  std::string str() const {
    std::string out;
    append_to(out);
    return out;
  }

 private:
  static constexpr std::size_t kNoIndex = static_cast<std::size_t>(-1);

  Path(const Path* parent, std::string_view name, std::size_t index)
      : parent_(parent), name_(name), index_(index) {}

  void append_to(std::string& out) const {
    if (parent_ != nullptr) {
      parent_->append_to(out);
      out += '.';
    }
    out += name_;
    if (index_ != kNoIndex) {
      out += '[';
      out += std::to_string(index_);
      out += ']';
    }
  }

  const Path* parent_;
  std::string_view name_;
  std::size_t index_;
};

// "nodes[i]", or "global" for node -1 (the global subnetwork).
std::string owner_name(int node) {
  return node < 0 ? std::string("global") : Path("nodes", static_cast<std::size_t>(node)).str();
}

Status check_count(const Path& path, std::size_t count, int max, std::string_view what,
                   std::string_view budget_name) {
  if (static_cast<long long>(count) <= static_cast<long long>(max)) return Status::ok();
  return Status::over_budget(path.str() + ": " + std::to_string(count) + " " + std::string(what) +
                             ", more than " + std::to_string(max) + " (budget " +
                             std::string(budget_name) + ")");
}

[[gnu::cold, gnu::noinline]] Status range_error(const Path& path, double v, double lo, double hi) {
  if (!std::isfinite(v)) {
    return Status::invalid_argument(path.str() + ": must be finite, got " + format_double(v));
  }
  return Status::invalid_argument(path.str() + ": must be in [" + format_double(lo) + ", " +
                                  format_double(hi) + "], got " + format_double(v));
}

inline bool in_range(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }

// Returns range_error() from the enclosing function when `v` is out of
// range. No Status is built for the values that pass (nearly all), and
// `path` is evaluated only for the ones that fail.
#define MG_CHECK_RANGE(path, v, lo, hi)                                   \
  do {                                                                    \
    if (!in_range((v), (lo), (hi))) return range_error((path), (v), (lo), (hi)); \
  } while (false)

// --- structure: counts against the budget ---------------------------------

Status check_subnetwork_counts(const Path& path, const Subnetwork& net, int max_neurons,
                               std::string_view neuron_budget, const GenomeBudget& budget) {
  MG_RETURN_IF_ERROR(check_count(path.child("neurons"), net.neurons.size(), max_neurons, "neurons",
                                 neuron_budget));
  return check_count(path.child("links"), net.links.size(), budget.max_links_per_subnetwork,
                     "links", "max_links_per_subnetwork");
}

Status check_structure(const Genome& g, const GenomeBudget& budget) {
  if (g.nodes.empty()) return Status::invalid_argument("nodes: a genome needs at least one node");
  MG_RETURN_IF_ERROR(
      check_count(Path("nodes"), g.nodes.size(), budget.max_nodes, "nodes", "max_nodes"));
  for (std::size_t i = 0; i < g.nodes.size(); ++i) {
    const Node& node = g.nodes[i];
    const Path path("nodes", i);
    MG_RETURN_IF_ERROR(check_count(path.child("links"), node.links.size(),
                                   budget.max_links_per_node, "links", "max_links_per_node"));
    MG_RETURN_IF_ERROR(check_subnetwork_counts(path.child("brain"), node.brain,
                                               budget.max_neurons_per_node, "max_neurons_per_node",
                                               budget));
  }
  return check_subnetwork_counts(Path("global"), g.global, budget.max_global_neurons,
                                 "max_global_neurons", budget);
}

// --- numbers and enum values ------------------------------------------------

Status check_subnetwork_values(const Path& path, const Subnetwork& net) {
  for (std::size_t i = 0; i < net.neurons.size(); ++i) {
    const Neuron& n = net.neurons[i];
    const Path p = path.child("neurons", i);
    if (static_cast<int>(n.kind) >= kNeuronKindCount) {
      return Status::invalid_argument(p.child("kind").str() + ": unknown neuron kind " +
                                      describe(n.kind));
    }
    MG_CHECK_RANGE(p.child("bias"), n.bias, -kMaxBias, kMaxBias);
    MG_CHECK_RANGE(p.child("frequency"), n.frequency, kMinFrequency, kMaxFrequency);
    MG_CHECK_RANGE(p.child("phase"), n.phase, -kMaxPhase, kMaxPhase);
    MG_CHECK_RANGE(p.child("amplitude"), n.amplitude, 0.0, 1.0);
  }
  for (std::size_t i = 0; i < net.links.size(); ++i) {
    const NeuralLink& l = net.links[i];
    const Path p = path.child("links", i);
    if (static_cast<int>(l.source.scope) >= internal::kScopeCount) {
      return Status::invalid_argument(p.child("source.scope").str() + ": unknown scope " +
                                      describe(l.source.scope));
    }
    MG_CHECK_RANGE(p.child("weight"), l.weight, -kMaxWeight, kMaxWeight);
  }
  return Status::ok();
}

Status check_node_values(const Path& path, const Node& node, const GenomeBudget& budget) {
  for (std::size_t k = 0; k < node.size.size(); ++k) {
    MG_CHECK_RANGE(path.child("size", k), node.size[k], kMinBoxSize, kMaxBoxSize);
  }
  const Path joint = path.child("joint");
  if (static_cast<int>(node.joint.axis) >= internal::kAxisCount) {
    return Status::invalid_argument(joint.child("axis").str() + ": unknown axis " +
                                    describe(node.joint.axis));
  }
  MG_CHECK_RANGE(joint.child("limit_lo"), node.joint.limit_lo, -kMaxJointAngle, 0.0);
  MG_CHECK_RANGE(joint.child("limit_hi"), node.joint.limit_hi, 0.0, kMaxJointAngle);
  MG_CHECK_RANGE(joint.child("strength"), node.joint.strength, 0.0, 1.0);
  if (node.recursion_limit < 1) {
    return Status::invalid_argument(path.child("recursion_limit").str() +
                                    ": must be at least 1, got " +
                                    std::to_string(node.recursion_limit));
  }
  if (node.recursion_limit > budget.max_recursion) {
    return Status::over_budget(path.child("recursion_limit").str() + ": " +
                               std::to_string(node.recursion_limit) + ", more than " +
                               std::to_string(budget.max_recursion) + " (budget max_recursion)");
  }
  for (std::size_t i = 0; i < node.links.size(); ++i) {
    const Link& l = node.links[i];
    const Path p = path.child("links", i);
    if (static_cast<int>(l.face) >= internal::kFaceCount) {
      return Status::invalid_argument(p.child("face").str() + ": unknown face " + describe(l.face));
    }
    MG_CHECK_RANGE(p.child("u"), l.u, -1.0, 1.0);
    MG_CHECK_RANGE(p.child("v"), l.v, -1.0, 1.0);
    MG_CHECK_RANGE(p.child("roll"), l.roll, -kMaxAngle, kMaxAngle);
    MG_CHECK_RANGE(p.child("pitch"), l.pitch, -kMaxAngle, kMaxAngle);
    MG_CHECK_RANGE(p.child("yaw"), l.yaw, -kMaxAngle, kMaxAngle);
    MG_CHECK_RANGE(p.child("scale"), l.scale, kMinScale, kMaxScale);
  }
  return check_subnetwork_values(path.child("brain"), node.brain);
}

// --- references ---------------------------------------------------------------

std::string no_neuron(std::size_t neuron, const std::string& owner, std::size_t count) {
  return "no neuron " + std::to_string(neuron) + " in " + owner + " (has " + std::to_string(count) +
         ")";
}

// `node` is the owning node's index, or -1 for the global subnetwork.
Status check_source(const Genome& g, int node, const Path& p, const NeuronRef& src,
                    const GenomeBudget& budget) {
  const bool global = node < 0;
  const bool uses_index = src.scope == Scope::kChild || src.scope == Scope::kNode;
  if (!uses_index && src.index != 0) {
    return Status::invalid_argument(p.child("source.index").str() + ": must be 0 for scope " +
                                    describe(src.scope) + ", got " + std::to_string(src.index));
  }
  if (global && src.scope != Scope::kGlobal && src.scope != Scope::kNode) {
    return Status::invalid_argument(
        p.child("source.scope").str() + ": scope " + describe(src.scope) +
        " is not allowed in the global subnetwork (global or node only)");
  }
  if (!global && src.scope == Scope::kNode) {
    return Status::invalid_argument(p.child("source.scope").str() +
                                    ": scope node is allowed only in the global subnetwork");
  }
  const Path neuron_path = p.child("source.neuron");
  switch (src.scope) {
    case Scope::kLocal: {
      const std::size_t count = g.nodes[static_cast<std::size_t>(node)].brain.neurons.size();
      if (src.neuron >= count) {
        return Status::invalid_argument(neuron_path.str() + ": " +
                                        no_neuron(src.neuron, owner_name(node), count));
      }
      return Status::ok();
    }
    case Scope::kParent:
      if (src.neuron >= budget.max_neurons_per_node) {
        return Status::invalid_argument(
            neuron_path.str() + ": no parent can have neuron " + std::to_string(src.neuron) +
            " (budget max_neurons_per_node " + std::to_string(budget.max_neurons_per_node) + ")");
      }
      return Status::ok();
    case Scope::kChild: {
      const std::vector<Link>& links = g.nodes[static_cast<std::size_t>(node)].links;
      if (src.index >= links.size()) {
        return Status::invalid_argument(p.child("source.index").str() + ": no link " +
                                        std::to_string(src.index) + " in " + owner_name(node) +
                                        " (has " + std::to_string(links.size()) + ")");
      }
      const std::size_t child = links[src.index].child;
      const std::size_t count = g.nodes[child].brain.neurons.size();
      if (src.neuron >= count) {
        return Status::invalid_argument(neuron_path.str() + ": " +
                                        no_neuron(src.neuron, Path("nodes", child).str(), count));
      }
      return Status::ok();
    }
    case Scope::kGlobal: {
      const std::size_t count = g.global.neurons.size();
      if (src.neuron >= count) {
        return Status::invalid_argument(neuron_path.str() + ": " +
                                        no_neuron(src.neuron, "global", count));
      }
      return Status::ok();
    }
    case Scope::kNode: {
      if (src.index >= g.nodes.size()) {
        return Status::invalid_argument(p.child("source.index").str() + ": no node " +
                                        std::to_string(src.index) + " (genome has " +
                                        std::to_string(g.nodes.size()) + ")");
      }
      const std::size_t count = g.nodes[src.index].brain.neurons.size();
      if (src.neuron >= count) {
        return Status::invalid_argument(
            neuron_path.str() + ": " +
            no_neuron(src.neuron, Path("nodes", src.index).str(), count));
      }
      return Status::ok();
    }
  }
  return Status::invalid_argument(p.child("source.scope").str() + ": unknown scope " +
                                  describe(src.scope));
}

Status check_subnetwork_refs(const Genome& g, int node, const Path& path, const Subnetwork& net,
                             const GenomeBudget& budget) {
  for (std::size_t i = 0; i < net.links.size(); ++i) {
    const NeuralLink& l = net.links[i];
    const Path p = path.child("links", i);
    if (l.target >= net.neurons.size()) {
      return Status::invalid_argument(p.child("target").str() + ": " +
                                      no_neuron(l.target, owner_name(node), net.neurons.size()));
    }
    MG_RETURN_IF_ERROR(check_source(g, node, p, l.source, budget));
  }
  return Status::ok();
}

Status check_references(const Genome& g, const GenomeBudget& budget) {
  for (std::size_t i = 0; i < g.nodes.size(); ++i) {
    const Node& node = g.nodes[i];
    for (std::size_t k = 0; k < node.links.size(); ++k) {
      if (node.links[k].child >= g.nodes.size()) {
        const Path path("nodes", i);
        const Path link = path.child("links", k);
        return Status::invalid_argument(link.child("child").str() + ": no node " +
                                        std::to_string(node.links[k].child) + " (genome has " +
                                        std::to_string(g.nodes.size()) + ")");
      }
    }
  }
  for (std::size_t i = 0; i < g.nodes.size(); ++i) {
    const Path path("nodes", i);
    MG_RETURN_IF_ERROR(check_subnetwork_refs(g, static_cast<int>(i), path.child("brain"),
                                             g.nodes[i].brain, budget));
  }
  return check_subnetwork_refs(g, -1, Path("global"), g.global, budget);
}

// --- neuron kinds -------------------------------------------------------------

Status check_no_sensor_targets(const Path& path, const Subnetwork& net) {
  for (std::size_t i = 0; i < net.links.size(); ++i) {
    const NeuronKind k = net.neurons[net.links[i].target].kind;
    if (is_sensor(k)) {
      const Path link = path.child("links", i);
      return Status::invalid_argument(link.child("target").str() + ": neuron " +
                                      std::to_string(net.links[i].target) + " is a " + describe(k) +
                                      " sensor; sensors cannot be link targets");
    }
  }
  return Status::ok();
}

Status check_node_kinds(std::size_t node, const Subnetwork& net) {
  const Path node_path("nodes", node);
  const Path path = node_path.child("brain");
  int sensors = 0;
  int effectors = 0;
  std::array<int, static_cast<std::size_t>(kNeuronKindCount)> first_vision;
  first_vision.fill(-1);
  for (std::size_t i = 0; i < net.neurons.size(); ++i) {
    const NeuronKind k = net.neurons[i].kind;
    if (k == NeuronKind::kJointSensor) ++sensors;
    if (k == NeuronKind::kEffector) ++effectors;
    if (!is_vision(k)) continue;
    const Path neuron = path.child("neurons", i);
    const Path p = neuron.child("kind");
    if (node != 0) {
      return Status::invalid_argument(p.str() + ": vision neuron " + describe(k) +
                                      " is allowed only in the root node (nodes[0])");
    }
    int& first = first_vision[static_cast<std::size_t>(k)];
    if (first >= 0) {
      return Status::invalid_argument(p.str() + ": second " + describe(k) +
                                      " neuron (first is neurons[" + std::to_string(first) + "])");
    }
    first = static_cast<int>(i);
  }
  if (sensors != 1) {
    return Status::invalid_argument(path.child("neurons").str() +
                                    ": needs exactly one joint_sensor, has " +
                                    std::to_string(sensors));
  }
  if (effectors != 1) {
    return Status::invalid_argument(path.child("neurons").str() +
                                    ": needs exactly one effector, has " +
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
      const Path global("global");
      const Path neuron = global.child("neurons", i);
      return Status::invalid_argument(neuron.child("kind").str() +
                                      ": the global subnetwork holds only computational and "
                                      "oscillator neurons, got " + describe(k));
    }
  }
  return Status::ok();
}

// --- budgets after unrolling ----------------------------------------------------

Status too_many_parts(const GenomeBudget& budget) {
  return Status::over_budget("genome: unrolls to more than " + std::to_string(budget.max_parts) +
                             " parts (budget max_parts)");
}

Status check_unrolled(const Genome& g, const GenomeBudget& budget) {
  if (budget.max_parts < 1) return too_many_parts(budget);
  Result<std::vector<UnrolledPart>> parts = unroll(g, budget.max_parts);
  if (!parts.ok()) {
    if (parts.status().code() == Status::Code::kOverBudget) return too_many_parts(budget);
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
    MG_RETURN_IF_ERROR(check_node_values(Path("nodes", i), genome.nodes[i], budget));
  }
  MG_RETURN_IF_ERROR(check_subnetwork_values(Path("global"), genome.global));
  MG_RETURN_IF_ERROR(check_references(genome, budget));
  MG_RETURN_IF_ERROR(check_kinds(genome));
  return check_unrolled(genome, budget);
}

}  // namespace mg::proto

#undef MG_CHECK_RANGE
