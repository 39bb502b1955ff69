// `morphogrid assess` (docs/cli.md "assess"): stored individuals evaluated
// again on light placements that no tournament used, so a study compares
// settings on more than the one lucky placement a stored best-of-population
// fitness often is.
//
// Placements: an assessment of `placements` K with seed S evaluates the
// individual with environment seeds Rng::derive(S, "assess-placement", {k}),
// k = 0 .. K-1, each placing the light as a tournament's evaluation does
// from its seed (a bearing drawn from it), as one trial (a ground's
// `trials` does not apply: every setting is assessed alike). The default S
// derives from the
// experiment's seed, Rng::derive(experiment seed, "assess"), so every
// individual of an experiment meets the same K placements (comparisons
// between settings are paired by placement) and a tournament's seeds,
// drawn from other streams, are not among them.
//
// Summary: over the valid placements, the mean, the sample standard
// deviation and the Student-t interval of the mean at `level`
// (analysis/statistics.h); an exploding creature's placement is counted
// as not valid and named, not averaged.
//
// Chosen individuals: given ids, or every finished light-task ground's
// final best: the valid individual of its final population with the
// highest latest fitness (ties: the older, lower number), the one its
// fitness curve ends on.
//
// Thread rules: one thread; the evaluator processes are forked before the
// caller has other threads (worker/service/process_pool.h).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "coordinator/store/store.h"
#include "proto/status.h"
#include "worker/service/process_pool.h"

namespace mg::cli {

struct AssessOptions {
  int placements = 20;                // K, 1 .. 10000
  std::optional<std::uint64_t> seed;  // S; default Rng::derive(experiment seed, "assess")
  double level = 0.95;                // of the mean's interval, in (0, 1)
  int processes = 1;                  // evaluator processes, 1 .. 1024
};

// The environment seeds of K placements with seed S.
std::vector<std::uint64_t> assessment_env_seeds(std::uint64_t seed, int placements);

// The default S of an experiment.
std::uint64_t default_assessment_seed(std::uint64_t experiment_seed);

// Every finished light-task ground's final best, in (ground index,
// replica) order; grounds without a valid individual are left out.
Result<std::vector<coordinator::IndividualRef>> final_bests(const coordinator::Store& store,
                                                            std::int64_t experiment);

// Evaluates the individual `id` (the user-facing id) on its K placements
// with `pool`'s processes and summarises them; `seed` is S. Errors: an
// unknown id (kNotFound), a stored row that does not load, an evaluator
// process that died (naming the placement).
Result<coordinator::AssessmentRow> assess_individual(const coordinator::Store& store, std::int64_t id,
                                                     std::uint64_t seed, const AssessOptions& options,
                                                     worker::ProcessPool& pool);

}  // namespace mg::cli
