// Genome validation speed (docs/performance.md, "Runtime"): the check the
// GA runs on every offspring before it enters a population.
//
//   BM_ValidateRandomGenomes   validate_genome() of 1,000 genomes from
//                              random_genome() (default budget and
//                              settings, fixed seed); every one passes
//   BM_ValidateFailingGenomes  the same genomes with the last node's joint
//                              strength set to 2 (outside [0, 1]): every
//                              one fails in the value checks, so the error
//                              message is formatted each time
//
// items_per_second is genomes per second; the counters "neurons" and
// "links" are the mean neurons and neural + morphology links per genome
// (what the validator walks). Run: bench_validate --benchmark_format=json
#include <benchmark/benchmark.h>

#include <cstddef>
#include <cstdint>
#include <vector>

#include "proto/genome/genome.h"
#include "proto/genome/random_genome.h"
#include "proto/genome/validate.h"
#include "proto/rng.h"

namespace mg {
namespace {

constexpr std::size_t kGenomes = 1000;
constexpr std::uint64_t kSeed = 20261213;

std::vector<proto::Genome> random_genomes() {
  Rng rng(kSeed);
  std::vector<proto::Genome> genomes;
  genomes.reserve(kGenomes);
  for (std::size_t i = 0; i < kGenomes; ++i) genomes.push_back(proto::random_genome(rng));
  return genomes;
}

void set_size_counters(benchmark::State& state, const std::vector<proto::Genome>& genomes) {
  double neurons = 0.0;
  double links = 0.0;
  for (const proto::Genome& g : genomes) {
    neurons += static_cast<double>(g.global.neurons.size());
    links += static_cast<double>(g.global.links.size());
    for (const proto::Node& n : g.nodes) {
      neurons += static_cast<double>(n.brain.neurons.size());
      links += static_cast<double>(n.brain.links.size() + n.links.size());
    }
  }
  state.counters["neurons"] = neurons / static_cast<double>(genomes.size());
  state.counters["links"] = links / static_cast<double>(genomes.size());
}

// Validates every genome once per iteration; aborts the benchmark when a
// genome's outcome is not the expected one (the numbers would mean nothing).
void run(benchmark::State& state, const std::vector<proto::Genome>& genomes, bool expect_ok) {
  for (auto _ : state) {
    std::size_t ok = 0;
    for (const proto::Genome& g : genomes) {
      const Status s = proto::validate_genome(g);
      if (s.is_ok()) ++ok;
      benchmark::DoNotOptimize(s);
    }
    if (ok != (expect_ok ? genomes.size() : 0)) {
      state.SkipWithError("a genome's validation outcome is not the expected one");
      return;
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(genomes.size()));
  set_size_counters(state, genomes);
}

void BM_ValidateRandomGenomes(benchmark::State& state) {
  const std::vector<proto::Genome> genomes = random_genomes();
  run(state, genomes, true);
}
BENCHMARK(BM_ValidateRandomGenomes)->Unit(benchmark::kMicrosecond);

void BM_ValidateFailingGenomes(benchmark::State& state) {
  std::vector<proto::Genome> genomes = random_genomes();
  for (proto::Genome& g : genomes) g.nodes.back().joint.strength = 2.0;
  run(state, genomes, false);
}
BENCHMARK(BM_ValidateFailingGenomes)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace mg

BENCHMARK_MAIN();
