// The hand-designed sample creatures of experiments/genomes (README.md
// there): each file parses and validates, has the body plan it claims, and
// walks forward along its root's +x axis under `walk` for several
// environment seeds and evaluation lengths; under `light` it stays valid,
// also after the Tier-2 vision infusion (svd, svaz) that light-following
// evolution applies to it. The distance margins are about half of the
// distances measured (experiments/genomes/README.md), so a change of the
// physics or of the phenotype that breaks a gait fails here.
#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "coordinator/evolution/vision_infusion.h"
#include "proto/genome/genome.h"
#include "proto/genome/json_codec.h"
#include "proto/genome/unroll.h"
#include "proto/rng.h"
#include "proto/task.h"
#include "worker/eval/evaluate.h"
#include "worker/eval/observer.h"

namespace mg::worker {
namespace {

struct Sample {
  const char* file;            // under experiments/genomes/
  double min_forward_5s_m;     // along the settled root's +x axis
  double min_forward_10s_m;
  double min_forward_20s_m;
  double min_infused_moved_m;  // horizontal distance after vision infusion (light task)
};

// Margins about half of the measured distances (README.md: worm 1.24 / 2.61
// / 5.17 m, quadruped 2.34 / 4.70 / 9.46 m for 5 / 10 / 20 s). The four
// infused quadruped clones below move 4.0-4.6 m; infused worms may nearly
// stall (0.05-2.2 m over ten weight streams), so the worm gets no infused
// distance margin, only validity.
const Sample kSamples[] = {
    {"worm.json", 0.6, 1.3, 2.6, 0.0},
    {"quadruped.json", 1.2, 2.4, 4.7, 2.0},
};

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Reads and validates experiments/genomes/<file> into `out`.
::testing::AssertionResult load(const char* file, proto::Genome& out) {
  const std::string path = std::string(MG_SOURCE_DIR) + "/experiments/genomes/" + file;
  Result<proto::Genome> g = proto::parse_genome_json(read_text(path));
  if (!g.ok()) return ::testing::AssertionFailure() << path << ": " << g.status().message();
  out = *g;
  return ::testing::AssertionSuccess();
}

// The root's horizontal displacement from its settled pose, split into the
// component along the settled root's x axis and the one across it.
class RootTrack : public EvalObserver {
 public:
  void on_measurement_start(const MeasurementStart& start, const World& /*world*/) override {
    start_ = start.settled_root_position;
    Eigen::Vector3d x = start.settled_root_rotation.col(0);
    x.z() = 0.0;
    forward_axis_ = x.normalized();
  }
  void on_finish(const proto::EvalResult& /*result*/, const World* world) override {
    if (world == nullptr) return;
    end_ = world->position(0);
    end_x_ = world->rotation(0).col(0);
  }
  double forward() const { return horizontal().dot(forward_axis_); }
  double sideways() const {
    const Eigen::Vector3d across(-forward_axis_.y(), forward_axis_.x(), 0.0);
    return horizontal().dot(across);
  }
  double moved() const { return horizontal().norm(); }
  // Heading change of the root's x axis about the world z axis [rad], + to the left.
  double turned() const {
    const Eigen::Vector3d across(-forward_axis_.y(), forward_axis_.x(), 0.0);
    return std::atan2(end_x_.dot(across), end_x_.dot(forward_axis_));
  }

 private:
  Eigen::Vector3d horizontal() const {
    Eigen::Vector3d d = end_ - start_;
    d.z() = 0.0;
    return d;
  }
  Eigen::Vector3d start_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d end_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d forward_axis_ = Eigen::Vector3d::UnitX();
  Eigen::Vector3d end_x_ = Eigen::Vector3d::UnitX();
};

struct Outcome {
  proto::EvalResult result;
  double forward = 0.0, sideways = 0.0, moved = 0.0, turned = 0.0;
};

Outcome run_sample(const proto::Genome& g, proto::TaskKind kind, double seconds, std::uint64_t env_seed) {
  proto::TaskSpec task;
  task.kind = kind;
  task.eval_seconds = seconds;
  RootTrack track;
  Outcome r;
  r.result = evaluate_observed(g, task, proto::PhysicsSettings{}, env_seed, proto::GenomeBudget{}, track);
  r.forward = track.forward();
  r.sideways = track.sideways();
  r.moved = track.moved();
  r.turned = track.turned();
  return r;
}

class SampleGenomes : public ::testing::TestWithParam<Sample> {};

TEST_P(SampleGenomes, WalkForwardAlongTheRootXAxisForEnvSeeds0To2) {
  proto::Genome g;
  ASSERT_TRUE(load(GetParam().file, g));
  for (std::uint64_t seed = 0; seed < 3; ++seed) {
    const Outcome r = run_sample(g, proto::TaskKind::kWalk, 10.0, seed);
    ASSERT_TRUE(r.result.valid) << "seed " << seed << ": " << r.result.detail;
    EXPECT_GE(r.result.fitness, GetParam().min_forward_10s_m) << "seed " << seed;
    EXPECT_GE(r.forward, GetParam().min_forward_10s_m) << "seed " << seed;
    // "Mostly along +x": the drift across is well below the progress.
    EXPECT_LE(std::abs(r.sideways), 0.35 * r.forward) << "seed " << seed;
  }
}

TEST_P(SampleGenomes, KeepWalkingInShortAndLongEvaluations) {
  proto::Genome g;
  ASSERT_TRUE(load(GetParam().file, g));
  const Outcome short_run = run_sample(g, proto::TaskKind::kWalk, 5.0, 0);
  ASSERT_TRUE(short_run.result.valid) << short_run.result.detail;
  EXPECT_GE(short_run.forward, GetParam().min_forward_5s_m);
  const Outcome long_run = run_sample(g, proto::TaskKind::kWalk, 20.0, 0);
  ASSERT_TRUE(long_run.result.valid) << long_run.result.detail;
  EXPECT_GE(long_run.forward, GetParam().min_forward_20s_m);
  EXPECT_LE(std::abs(long_run.sideways), 0.5 * long_run.forward);
}

TEST_P(SampleGenomes, StayValidUnderLight) {
  proto::Genome g;
  ASSERT_TRUE(load(GetParam().file, g));
  for (std::uint64_t seed = 0; seed < 3; ++seed) {
    const Outcome r = run_sample(g, proto::TaskKind::kLight, 10.0, seed);
    EXPECT_TRUE(r.result.valid) << "seed " << seed << ": " << r.result.detail;
    EXPECT_TRUE(std::isfinite(r.result.fitness));
  }
}

// What a Tier-2 ground does to the seed creature (`evolve --task light
// --from FILE --vision svd,svaz`): clones infused with random weights. They
// stay valid and keep moving.
TEST_P(SampleGenomes, StayValidAndMoveAfterVisionInfusion) {
  proto::Genome seed_genome;
  ASSERT_TRUE(load(GetParam().file, seed_genome));
  const coordinator::VisionList vision = {coordinator::VisionNeuron::kSvd, coordinator::VisionNeuron::kSvaz};
  for (std::uint64_t clone = 0; clone < 4; ++clone) {
    proto::Genome g = seed_genome;
    Rng topology(Rng::derive(0x5a3b1e, "infusion-topology"));
    Rng weights(Rng::derive(0x5a3b1e, "infusion-weights", {clone}));
    Result<coordinator::InfusionReport> report =
        coordinator::infuse_vision(g, vision, topology, weights, proto::GenomeBudget{});
    ASSERT_TRUE(report.ok()) << report.status().message();
    EXPECT_GT(report->links, 0);
    const Outcome r = run_sample(g, proto::TaskKind::kLight, 10.0, clone);
    ASSERT_TRUE(r.result.valid) << "clone " << clone << ": " << r.result.detail;
    EXPECT_GE(r.moved, GetParam().min_infused_moved_m) << "clone " << clone;
  }
}

INSTANTIATE_TEST_SUITE_P(Samples, SampleGenomes, ::testing::ValuesIn(kSamples),
                         [](const ::testing::TestParamInfo<Sample>& param_info) {
                           const std::string name = param_info.param.file;
                           return name.substr(0, name.find('.'));
                         });

// Body plans as README.md describes them.
TEST(SampleGenomeBodies, WormIsARootAndARecursiveSegment) {
  proto::Genome g;
  ASSERT_TRUE(load("worm.json", g));
  ASSERT_EQ(g.nodes.size(), 2u);
  const proto::Node& segment = g.nodes[1];
  EXPECT_GT(segment.recursion_limit, 1);
  bool self_loop = false;
  for (const proto::Link& link : segment.links) self_loop = self_loop || link.child == 1;
  EXPECT_TRUE(self_loop);
  Result<std::vector<proto::UnrolledPart>> parts = proto::unroll(g, proto::GenomeBudget{}.max_parts);
  ASSERT_TRUE(parts.ok());
  EXPECT_EQ(parts->size(), static_cast<std::size_t>(1 + segment.recursion_limit));
}

TEST(SampleGenomeBodies, QuadrupedHasTwoMirroredPairsOfLegs) {
  proto::Genome g;
  ASSERT_TRUE(load("quadruped.json", g));
  Result<std::vector<proto::UnrolledPart>> parts = proto::unroll(g, proto::GenomeBudget{}.max_parts);
  ASSERT_TRUE(parts.ok());
  // Chest, pelvis and four legs; one leg of each pair grown through a reflecting link.
  EXPECT_EQ(parts->size(), 6u);
  int mirrored = 0;
  for (const proto::UnrolledPart& p : *parts) mirrored += p.mirrored ? 1 : 0;
  EXPECT_EQ(mirrored, 2);
  // Front and rear legs are different nodes, driven by different global oscillators.
  EXPECT_EQ(g.global.neurons.size(), 2u);
}

// The spine hinge steers: a constant bias on its effector (what a vision
// link can supply) curves the walk, opposite biases opposite ways (measured
// +1.17 rad for -1.5 and -1.12 rad for +1.5 over 10 s), and it keeps walking.
TEST(SampleGenomeBodies, QuadrupedSteersWithItsSpine) {
  proto::Genome g;
  ASSERT_TRUE(load("quadruped.json", g));
  constexpr int kPelvis = 2;
  ASSERT_EQ(g.nodes[kPelvis].joint.axis, proto::Axis::kX);  // the chest's -x face: t1 = world z
  proto::Neuron* effector = nullptr;
  for (proto::Neuron& n : g.nodes[kPelvis].brain.neurons) {
    if (n.kind == proto::NeuronKind::kEffector) effector = &n;
  }
  ASSERT_NE(effector, nullptr);
  effector->bias = -1.5;
  const Outcome left = run_sample(g, proto::TaskKind::kWalk, 10.0, 0);
  effector->bias = 1.5;
  const Outcome right = run_sample(g, proto::TaskKind::kWalk, 10.0, 0);
  ASSERT_TRUE(left.result.valid) << left.result.detail;
  ASSERT_TRUE(right.result.valid) << right.result.detail;
  EXPECT_GT(left.turned, 0.5);
  EXPECT_LT(right.turned, -0.5);
  EXPECT_GT(left.moved, 2.0);
  EXPECT_GT(right.moved, 2.0);
}

}  // namespace
}  // namespace mg::worker
