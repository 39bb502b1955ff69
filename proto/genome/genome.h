// The genome data model (docs/model.md, "Creatures and genome"): a directed
// morphology graph whose nodes carry neural subnetworks, plus one global
// subnetwork.
//
// This header holds plain data only. Which values are legal is decided by
// validate_genome() (validate.h) against the ranges in limits.h and a
// GenomeBudget; the two encodings are json_codec.h and binary_codec.h; the
// field-by-field reference is docs/genome.md.
//
// Conventions:
// - Units: metres, radians, seconds, hertz.
// - nodes[0] is the root node (the "main body part").
// - A part's frame: origin at the box centre, axes along its edges.
// - A link's *face frame* sits on the chosen face of the parent box:
//   columns (t1, t2, n), n the outward normal, t1 x t2 = n
//   (+X: Y,Z  -X: Z,Y  +Y: Z,X  -Y: X,Z  +Z: X,Y  -Z: Y,X in parent axes).
//   The hinge axis is one of the face frame's axes; the child's orientation
//   is the face frame rotated by roll (about t1), pitch (t2), yaw (n),
//   applied in that order (R = Rz(yaw) * Ry(pitch) * Rx(roll)).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace mg::proto {

enum class Axis : std::uint8_t { kX = 0, kY = 1, kZ = 2 };

enum class Face : std::uint8_t { kPosX = 0, kNegX = 1, kPosY = 2, kNegY = 3, kPosZ = 4, kNegZ = 5 };

enum class NeuronKind : std::uint8_t {
  kComputational = 0,         // tanh(sum(w * x) + bias)
  kOscillator = 1,            // amplitude * sin(2 pi frequency t + phase + pi * tanh(sum(w * x)))
  kJointSensor = 2,           // the part's hinge angle, normalised to [-1, 1] over its range
  kEffector = 3,              // tanh(sum(w * x) + bias); drives the part's joint motor
  kVisionAlpha = 4,           // "sva":  alpha (heading error), docs/model.md "Vision"
  kVisionSignedDistance = 5,  // "svd":  s_alpha * d_n
  kVisionBeta = 6,            // "svaz": s_beta * beta
};
inline constexpr int kNeuronKindCount = 7;

// True for kinds whose output is read from the world, not computed from inputs.
constexpr bool is_sensor(NeuronKind k) {
  return k == NeuronKind::kJointSensor || k == NeuronKind::kVisionAlpha ||
         k == NeuronKind::kVisionSignedDistance || k == NeuronKind::kVisionBeta;
}
constexpr bool is_vision(NeuronKind k) {
  return k == NeuronKind::kVisionAlpha || k == NeuronKind::kVisionSignedDistance ||
         k == NeuronKind::kVisionBeta;
}

struct Neuron {
  NeuronKind kind = NeuronKind::kComputational;
  double bias = 0.0;       // computational, effector
  double frequency = 1.0;  // oscillator [Hz]
  double phase = 0.0;      // oscillator [rad]
  double amplitude = 1.0;  // oscillator, in [0, 1]
  friend bool operator==(const Neuron&, const Neuron&) = default;
};

// Where a neural link's input comes from.
enum class Scope : std::uint8_t {
  kLocal = 0,   // neuron `neuron` of the same part
  kParent = 1,  // neuron `neuron` of the parent part; inert at the root part,
                // or when the parent's node has fewer neurons
  kChild = 2,   // neuron `neuron` of the part grown through link `index` of
                // this node; inert where that link grows no part
  kGlobal = 3,  // neuron `neuron` of the global subnetwork
  kNode = 4,    // global subnetwork only: neuron `neuron` of every part grown
                // from node `index`, averaged over those parts
};

struct NeuronRef {
  Scope scope = Scope::kLocal;
  std::uint16_t index = 0;   // link index (kChild) or node index (kNode); 0 otherwise
  std::uint16_t neuron = 0;  // neuron index within the referenced subnetwork
  friend bool operator==(const NeuronRef&, const NeuronRef&) = default;
};

// An input of neuron `target` of the subnetwork that owns this link.
struct NeuralLink {
  NeuronRef source;
  std::uint16_t target = 0;
  double weight = 0.0;
  friend bool operator==(const NeuralLink&, const NeuralLink&) = default;
};

struct Subnetwork {
  std::vector<Neuron> neurons;
  std::vector<NeuralLink> links;
  friend bool operator==(const Subnetwork&, const Subnetwork&) = default;
};

// The hinge that attaches a part made from this node to its parent part.
// Ignored for the root part (which has no parent).
struct Joint {
  Axis axis = Axis::kX;   // an axis of the link's face frame
  double limit_lo = -1.0; // [rad], <= 0 (0 is the pose the part is grown in)
  double limit_hi = 1.0;  // [rad], >= 0
  double strength = 0.5;  // in [0, 1]; maximum motor torque is strength x a
                          // torque scaled with the part's size (PhysicsSettings)
  friend bool operator==(const Joint&, const Joint&) = default;
};

struct Link {
  std::uint16_t child = 0;            // node index
  Face face = Face::kPosX;            // face of the parent box the child attaches to
  double u = 0.0, v = 0.0;            // position on the face along t1, t2, in [-1, 1]
  double roll = 0.0, pitch = 0.0, yaw = 0.0;  // child orientation in the face frame [rad]
  double scale = 1.0;                 // applied to the child and all grown from it
  bool reflect = false;               // mirror the child's subtree across the parent's x-z plane
  bool terminal_only = false;         // followed only at the node's last recursion
  friend bool operator==(const Link&, const Link&) = default;
};

struct Node {
  std::array<double, 3> size = {0.3, 0.3, 0.3};  // box edge lengths along x, y, z [m]
  Joint joint;
  int recursion_limit = 1;            // times the node may appear on one root-to-leaf path
  std::vector<Link> links;
  // Every node's subnetwork holds exactly one kJointSensor and one kEffector.
  Subnetwork brain;
  friend bool operator==(const Node&, const Node&) = default;
};

struct Genome {
  std::vector<Node> nodes;  // nodes[0] is the root
  Subnetwork global;        // computational and oscillator neurons only
  friend bool operator==(const Genome&, const Genome&) = default;
};

}  // namespace mg::proto
