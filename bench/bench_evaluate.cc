// Evaluation speed: raw ODE stepping against the full evaluation, and the
// two ODE steppers, at 3, 6, 12 and 24 bodies (docs/performance.md).
//
//   BM_RawOdeStep/B        the creature's World stepped with fixed motor
//                          targets and nothing else (stepper: kAuto)
//   BM_RawStepper/B/S      the same with the stepper forced: S = 1 dWorldStep,
//                          S = 2 dWorldQuickStep
//   BM_RawOdeReplay/B      a fresh World per iteration driven by the motor
//                          commands recorded from one evaluate() of the same
//                          genome: the ODE work of BM_Evaluate, bit for bit,
//                          without the rest of the evaluation
//   BM_Evaluate/B          evaluate(): phenotype, world, settling, brain,
//                          sensors, guards, fitness bookkeeping (walk task)
//   BM_EvaluateStepper/B/S evaluate() with the stepper forced
//   BM_EvaluateLightTrials/K  evaluate() of a 6-body light follower (the
//                          bench creature with sva and svd in its root
//                          feeding every leg) on the light task with
//                          trials = K: the cost of K trials per evaluation
//
// items_per_second is creature-steps per second (physics steps of one
// creature); the "contacts" counter is the mean number of ground contacts
// per step (the solvers' cost grows with it). Run: bench_evaluate --benchmark_format=json
//
// The creatures are built here from code: a root box with min(B - 1, 6)
// legs, each leg a chain of segments grown from its own node by a self
// link (recursion = its length), legs in mirrored pairs, so the body has
// exactly B parts. Every part's subnetwork is a joint sensor, an effector
// and an oscillator driving it; two global neurons (an oscillator and a
// computational neuron) feed every effector: 3 B + 2 neurons (20 at B = 6).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "proto/genome/genome.h"
#include "proto/genome/validate.h"
#include "proto/task.h"
#include "worker/eval/evaluate.h"
#include "worker/eval/observer.h"
#include "worker/phenotype/phenotype.h"
#include "worker/physics/world.h"

namespace mg {
namespace {

using proto::NeuronKind;
using proto::Scope;

constexpr double kPi = 3.14159265358979323846;
// Steps of one raw world before it is rebuilt: about one evaluation
// (settling plus 10 s at dt 0.01), so the raw creature's state stays
// comparable to an evaluated one's.
constexpr int kRawStepsPerWorld = 1200;

proto::Subnetwork part_brain(double phase) {
  proto::Subnetwork net;
  net.neurons.push_back({NeuronKind::kJointSensor});
  proto::Neuron effector{NeuronKind::kEffector};
  net.neurons.push_back(effector);
  proto::Neuron osc{NeuronKind::kOscillator};
  osc.frequency = 1.0;
  osc.phase = phase;
  net.neurons.push_back(osc);
  net.links.push_back({{Scope::kLocal, 0, 2}, 1, 2.0});   // oscillator -> effector
  net.links.push_back({{Scope::kLocal, 0, 0}, 1, -0.5});  // sensor -> effector
  net.links.push_back({{Scope::kGlobal, 0, 1}, 1, 0.7});  // global -> effector
  return net;
}

proto::Genome bench_genome(int bodies) {
  proto::Genome g;
  proto::Node root;
  root.size = {0.35, 0.2, 0.1};
  root.brain = part_brain(0.0);
  g.nodes.push_back(root);
  const int segments = bodies - 1;
  const int legs = std::min(segments, 6);
  for (int k = 0; k < legs; ++k) {
    const int length = segments / legs + (k < segments % legs ? 1 : 0);
    proto::Node leg;
    leg.size = {0.1, 0.1, 0.3};
    leg.recursion_limit = length;
    leg.joint.axis = (k / 2) % 2 == 0 ? proto::Axis::kX : proto::Axis::kY;
    leg.joint.limit_lo = -0.8;
    leg.joint.limit_hi = 0.8;
    leg.joint.strength = 1.0;
    leg.brain = part_brain(kPi / 3.0 * k - kPi);
    proto::Link self;
    self.child = static_cast<std::uint16_t>(g.nodes.size());
    self.face = proto::Face::kPosZ;
    self.scale = 0.9;
    leg.links.push_back(self);
    proto::Link attach;
    attach.child = static_cast<std::uint16_t>(g.nodes.size());
    attach.face = proto::Face::kPosY;
    attach.v = -0.7 + 0.7 * (k / 2);
    attach.pitch = -0.6;  // leaning down toward the ground
    attach.reflect = k % 2 == 1;
    g.nodes[0].links.push_back(attach);
    g.nodes.push_back(leg);
  }
  proto::Neuron gosc{NeuronKind::kOscillator};
  gosc.frequency = 0.5;
  g.global.neurons.push_back(gosc);
  g.global.neurons.push_back({NeuronKind::kComputational});
  g.global.links.push_back({{Scope::kGlobal, 0, 0}, 1, 1.5});
  return g;
}

proto::GenomeBudget bench_budget() {
  proto::GenomeBudget b;
  b.max_parts = 32;
  return b;
}

// The genome for B bodies; false (the benchmark skipped) if it is not valid.
bool checked_genome(benchmark::State& state, int bodies, proto::Genome& out) {
  out = bench_genome(bodies);
  const Status st = proto::validate_genome(out, bench_budget());
  if (!st.is_ok()) state.SkipWithError(st.to_string().c_str());
  return st.is_ok();
}

// The creature's phenotype for B bodies under `physics`; false (the
// benchmark skipped) on a bug in the bench genome.
bool bench_phenotype(benchmark::State& state, int bodies, const proto::PhysicsSettings& physics,
                     proto::Genome& genome, worker::Phenotype& out) {
  if (!checked_genome(state, bodies, genome)) return false;
  Result<worker::Phenotype> ph = worker::build_phenotype(genome, physics, bench_budget());
  if (!ph.ok()) {
    state.SkipWithError(ph.status().to_string().c_str());
    return false;
  }
  if (static_cast<int>(ph->parts.size()) != bodies) {
    state.SkipWithError("bench genome grew the wrong number of parts");
    return false;
  }
  out = std::move(ph).value();
  return true;
}

void run_raw(benchmark::State& state, proto::Stepper stepper) {
  const int bodies = static_cast<int>(state.range(0));
  proto::PhysicsSettings physics;
  physics.stepper = stepper;
  proto::Genome g;
  worker::Phenotype ph;
  if (!bench_phenotype(state, bodies, physics, g, ph)) return;
  std::vector<double> targets(ph.parts.size());
  for (std::size_t i = 0; i < targets.size(); ++i) targets[i] = i % 2 == 0 ? 0.5 : -0.5;
  auto make = [&]() {
    worker::World w = std::move(worker::World::create(ph, physics)).value();
    w.drive_motors(targets);
    return w;
  };
  worker::World world = make();
  std::int64_t steps = 0, contacts = 0;
  for (auto _ : state) {
    if (world.steps() == kRawStepsPerWorld) {
      state.PauseTiming();
      world = make();
      state.ResumeTiming();
    }
    benchmark::DoNotOptimize(world.step());
    contacts += world.last_contact_count();
    ++steps;
  }
  state.SetItemsProcessed(steps);
  state.counters["contacts"] = static_cast<double>(contacts) / static_cast<double>(std::max<std::int64_t>(1, steps));
  state.SetLabel(worker::stepper_name(world.stepper()));
}

// The motor commands of one evaluation: settling (motors held) for
// settle_steps, then one effector vector per control step.
class CommandRecorder final : public worker::EvalObserver {
 public:
  void on_measurement_start(const worker::MeasurementStart& start, const worker::World&) override {
    settle_steps = start.settle_steps;
  }
  void on_control_step(const worker::ControlStepView& view, const worker::World&) override {
    effectors.emplace_back(view.effectors.begin(), view.effectors.end());
  }
  std::int64_t settle_steps = 0;
  std::vector<std::vector<double>> effectors;
};

// The ODE work of BM_Evaluate without the evaluation: a fresh world per
// iteration driven by the motor commands recorded from evaluate() of the
// same genome, so both step bit-identical trajectories (checked by digest).
void BM_RawOdeReplay(benchmark::State& state) {
  const int bodies = static_cast<int>(state.range(0));
  const proto::PhysicsSettings physics;
  const proto::TaskSpec task;
  proto::Genome g;
  worker::Phenotype ph;
  if (!bench_phenotype(state, bodies, physics, g, ph)) return;
  CommandRecorder rec;
  const proto::EvalResult reference = worker::evaluate_observed(g, task, physics, 1, bench_budget(), rec);
  const int period = physics.control_period_steps;
  std::int64_t steps = 0, contacts = 0;
  Digest128 digest;
  for (auto _ : state) {
    worker::World world = std::move(worker::World::create(ph, physics)).value();
    world.hold_motors();
    for (std::int64_t n = 0; n < rec.settle_steps; ++n) {
      benchmark::DoNotOptimize(world.step());
      contacts += world.last_contact_count();
    }
    for (const std::vector<double>& e : rec.effectors) {
      world.drive_motors(e);
      for (int k = 0; k < period; ++k) {
        benchmark::DoNotOptimize(world.step());
        contacts += world.last_contact_count();
      }
    }
    steps += world.steps();
    digest = world.state_digest();
  }
  if (!reference.valid || digest != reference.state_digest) {
    state.SkipWithError("the replay did not reproduce the evaluation's trajectory");
  }
  state.SetItemsProcessed(steps);
  state.counters["contacts"] = static_cast<double>(contacts) / static_cast<double>(std::max<std::int64_t>(1, steps));
  state.SetLabel(worker::stepper_name(worker::choose_stepper(physics, bodies)));
}

void run_evaluate(benchmark::State& state, proto::Stepper stepper) {
  const int bodies = static_cast<int>(state.range(0));
  proto::PhysicsSettings physics;
  physics.stepper = stepper;
  proto::TaskSpec task;
  task.kind = proto::TaskKind::kWalk;
  proto::Genome g;
  if (!checked_genome(state, bodies, g)) return;
  std::int64_t steps = 0;
  bool valid = true;
  for (auto _ : state) {
    const proto::EvalResult r = worker::evaluate(g, task, physics, 1, bench_budget());
    valid = valid && r.valid && r.bodies == bodies;
    steps += r.steps;
    benchmark::DoNotOptimize(r.fitness);
  }
  if (!valid) state.SkipWithError("an evaluation was invalid or had the wrong body count");
  state.SetItemsProcessed(steps);
  state.SetLabel(worker::stepper_name(worker::choose_stepper(physics, bodies)));
}

// bench_genome(6) (five legs, each one segment on the root) with sva and
// svd in the root, read by every leg's effector through its parent link.
proto::Genome light_follower() {
  proto::Genome g = bench_genome(6);
  proto::Subnetwork& root = g.nodes[0].brain;
  const auto sva = static_cast<std::uint16_t>(root.neurons.size());
  root.neurons.push_back({NeuronKind::kVisionAlpha});
  root.neurons.push_back({NeuronKind::kVisionSignedDistance});
  for (std::size_t node = 1; node < g.nodes.size(); ++node) {
    proto::Subnetwork& leg = g.nodes[node].brain;
    leg.links.push_back({{Scope::kParent, 0, sva}, 1, 1.5});
    leg.links.push_back({{Scope::kParent, 0, static_cast<std::uint16_t>(sva + 1)}, 1, node % 2 == 0 ? 2.0 : -2.0});
  }
  return g;
}

void BM_EvaluateLightTrials(benchmark::State& state) {
  const proto::PhysicsSettings physics;
  proto::TaskSpec task;
  task.kind = proto::TaskKind::kLight;
  task.light.trials = static_cast<int>(state.range(0));
  const proto::Genome g = light_follower();
  if (const Status st = proto::validate_genome(g, bench_budget()); !st.is_ok()) {
    state.SkipWithError(st.to_string().c_str());
    return;
  }
  std::int64_t steps = 0;
  bool valid = true;
  for (auto _ : state) {
    const proto::EvalResult r = worker::evaluate(g, task, physics, 1, bench_budget());
    valid = valid && r.valid && r.bodies == 6;
    steps += r.steps;
    benchmark::DoNotOptimize(r.fitness);
  }
  if (!valid) state.SkipWithError("an evaluation was invalid or had the wrong body count");
  state.SetItemsProcessed(steps);
  state.counters["trials"] = static_cast<double>(task.light.trials);
}

void BM_RawOdeStep(benchmark::State& state) { run_raw(state, proto::Stepper::kAuto); }
void BM_RawStepper(benchmark::State& state) { run_raw(state, static_cast<proto::Stepper>(state.range(1))); }
void BM_Evaluate(benchmark::State& state) { run_evaluate(state, proto::Stepper::kAuto); }
void BM_EvaluateStepper(benchmark::State& state) {
  run_evaluate(state, static_cast<proto::Stepper>(state.range(1)));
}

BENCHMARK(BM_RawOdeStep)->Arg(3)->Arg(6)->Arg(12)->Arg(24);
BENCHMARK(BM_RawOdeReplay)->Arg(3)->Arg(6)->Arg(12)->Arg(24)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Evaluate)->Arg(3)->Arg(6)->Arg(12)->Arg(24)->Unit(benchmark::kMillisecond);
// The stepper comparison, with extra sizes around the crossover.
BENCHMARK(BM_RawStepper)->ArgsProduct({{3, 4, 5, 6, 8, 12, 24}, {1, 2}});
BENCHMARK(BM_EvaluateStepper)->ArgsProduct({{3, 4, 5, 6, 8, 12, 24}, {1, 2}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EvaluateLightTrials)->Arg(1)->Arg(4)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace mg

BENCHMARK_MAIN();
