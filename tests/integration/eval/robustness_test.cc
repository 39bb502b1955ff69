// Random genomes never crash the evaluator: each of MG_ROBUSTNESS_GENOMES
// random genomes (tasks in rotation, 1 simulated second after a shortened
// settling) gives either a valid result or an invalid one with a named
// failure and a detail. Prints the failure-kind counts.
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include <gtest/gtest.h>

#include "proto/eval_result.h"
#include "proto/genome/random_genome.h"
#include "proto/rng.h"
#include "worker/eval/evaluate.h"

#ifndef MG_ROBUSTNESS_GENOMES
#define MG_ROBUSTNESS_GENOMES 10000
#endif

namespace mg::worker {
namespace {

constexpr int kGenomes = MG_ROBUSTNESS_GENOMES;
constexpr int kFailureKinds = static_cast<int>(proto::Failure::kInvalidSettings) + 1;

TEST(EvalRobustness, RandomGenomesGiveValidResultsOrNamedFailures) {
  proto::TaskSpec task;
  task.eval_seconds = 1.0;
  task.settle.min_s = 0.2;
  task.settle.max_s = 1.0;
  const proto::PhysicsSettings physics;
  std::array<int, kFailureKinds> counts{};
  std::int64_t steps = 0;
  int max_bodies = 0;
  for (int i = 0; i < kGenomes; ++i) {
    Rng rng(Rng::derive(0x0b057, "robustness", {static_cast<std::uint64_t>(i)}));
    const proto::Genome g = proto::random_genome(rng);
    task.kind = static_cast<proto::TaskKind>(i % 3);
    const proto::EvalResult r = evaluate(g, task, physics, static_cast<std::uint64_t>(i));
    ASSERT_LT(static_cast<int>(r.failure), kFailureKinds);
    counts[static_cast<std::size_t>(r.failure)]++;
    steps += r.steps;
    max_bodies = std::max(max_bodies, r.bodies);
    if (r.valid) {
      EXPECT_EQ(r.failure, proto::Failure::kNone) << "genome " << i;
      EXPECT_TRUE(std::isfinite(r.fitness)) << "genome " << i;
      EXPECT_EQ(r.steps, r.settle_steps + 100) << "genome " << i;
    } else {
      EXPECT_NE(r.failure, proto::Failure::kNone) << "genome " << i;
      EXPECT_FALSE(r.detail.empty()) << "genome " << i;
      EXPECT_EQ(r.fitness, 0.0) << "genome " << i;
    }
  }
  // Random genomes are valid by construction and the settings are in range.
  EXPECT_EQ(counts[static_cast<std::size_t>(proto::Failure::kInvalidGenome)], 0);
  EXPECT_EQ(counts[static_cast<std::size_t>(proto::Failure::kInvalidSettings)], 0);
  EXPECT_GT(counts[static_cast<std::size_t>(proto::Failure::kNone)], kGenomes * 9 / 10);
  std::printf("robustness: %d genomes, %lld physics steps, up to %d bodies\n", kGenomes,
              static_cast<long long>(steps), max_bodies);
  for (int k = 0; k < kFailureKinds; ++k) {
    std::printf("  %-16s %d\n", std::string(proto::failure_name(static_cast<proto::Failure>(k))).c_str(),
                counts[static_cast<std::size_t>(k)]);
    RecordProperty(std::string(proto::failure_name(static_cast<proto::Failure>(k))),
                   counts[static_cast<std::size_t>(k)]);
  }
}

}  // namespace
}  // namespace mg::worker
