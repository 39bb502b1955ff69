// The creature's brain (docs/model.md, "Brain"): a compiled recurrent network
// (BrainModel, fixed for the creature's life) and its changing state
// (Brain). One neuron per genome neuron per part, plus the global neurons.
//
// Update rule, once per control step (synchronous): sensor neurons take the
// current readings; every other neuron computes its new output from the
// *previous* step's outputs; then the brain's time advances by dt. Every
// output lies in [-1, 1].
//
// Thread rules: a BrainModel is immutable and may be shared; a Brain is used
// by one thread.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "proto/genome/genome.h"
#include "proto/genome/unroll.h"
#include "proto/status.h"

namespace mg::worker {

struct NeuronModel {
  proto::NeuronKind kind = proto::NeuronKind::kComputational;
  double bias = 0.0;
  double frequency = 1.0;  // [Hz]
  double phase = 0.0;      // [rad]
  double amplitude = 1.0;
  int part = -1;           // owning part, -1 for a global neuron
  std::uint32_t input_begin = 0;  // range in BrainModel::inputs
  std::uint32_t input_end = 0;
};

struct BrainInput {
  std::uint32_t source = 0;  // neuron index
  double weight = 0.0;
};

struct BrainModel {
  std::vector<NeuronModel> neurons;  // parts' neurons in part order, then global neurons
  std::vector<BrainInput> inputs;
  std::vector<int> part_sensor;      // per part: index of its joint-angle sensor neuron
  std::vector<int> part_effector;    // per part: index of its effector neuron
};

// Compiles the genome's subnetworks over the unrolled parts. Inputs that
// reference no neuron in this body (a parent reference at the root, a child
// link that grew no part, an index past the parent's neurons) are dropped;
// a kNode input becomes one input per part grown from that node, each with
// weight / count.
// REQUIRES: `genome` passed validate_genome(); `parts` is unroll(genome).
BrainModel compile_brain(const proto::Genome& genome, const std::vector<proto::UnrolledPart>& parts);

// The readings sensor neurons take at one control step.
struct SensorFrame {
  std::span<const double> joint_angles;  // per part, normalised to [-1, 1] (root: 0)
  double sva = 0.0;   // vision neuron outputs; all 0 when the task has no light
  double svd = 0.0;
  double svaz = 0.0;
};

class Brain {
 public:
  // REQUIRES: `model` outlives the Brain.
  explicit Brain(const BrainModel& model);

  // Time 0, every output 0. Called when measurement starts, so oscillator
  // phase never depends on how long settling took.
  void reset();
  // One synchronous update with the readings in `frame`, then time += dt.
  // REQUIRES: frame.joint_angles.size() == number of parts.
  void step(const SensorFrame& frame, double dt);

  double output(int neuron) const { return out_[static_cast<std::size_t>(neuron)]; }
  double effector(int part) const {
    return out_[static_cast<std::size_t>(model_->part_effector[static_cast<std::size_t>(part)])];
  }
  double time() const { return time_; }
  std::span<const double> outputs() const { return out_; }

 private:
  const BrainModel* model_;
  std::vector<double> out_;   // outputs after the last step
  std::vector<double> next_;  // scratch for the synchronous update
  double time_ = 0.0;
};

}  // namespace mg::worker
