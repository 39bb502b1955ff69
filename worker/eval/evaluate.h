// Evaluating one creature (docs/model.md, "Physics" and "Tasks and
// fitness"): genome in, fitness out.
//
// evaluate() is a pure function of (genome, task, physics, env_seed): the
// same inputs give a bit-identical EvalResult (state_digest included) in any
// process, batch or order. It never throws and never ends the process on a
// bad genome, bad settings, an exploding creature or an ODE error: those
// become an invalid result (valid = false, fitness 0) with a named failure
// (kInvalidGenome, kInvalidSettings, kNonFinite, kSpeedLimit,
// kJointExplosion, kOdeError) and a detail naming the field, body or joint
// and the value. (Only memory exhaustion escapes, as std::bad_alloc: it says
// nothing about the creature.) Rank by `valid` first: a valid light
// follower can score below 0. Definitions and thresholds: docs/physics.md.
//
// Sequence: check the settings; validate and build the phenotype; create
// its own ODE world; drop it from the fixed spawn pose and settle (motors
// holding still) until the root rests (bounded by TaskSpec::settle); reset
// the brain's time; then run
// eval_seconds of control steps (sense, brain step, effectors, physics step,
// guards) while the task's fitness is accumulated. evaluate_observed()
// (observer.h) runs the same evaluation with per-step callbacks.
//
// Light trials (task.light.trials = K > 1, docs/model.md, "Tasks and
// fitness"): the sequence from "create its own ODE world" on runs K times,
// each trial from scratch (a new world, the same drop and settling, so every
// trial starts from the same settled pose bit for bit), trial k with the
// light at bearing offset + 2 pi k / K. The result: fitness the mean of the
// K trial scores (summed in trial order, then divided by K); steps and
// settle_steps summed over the trials (every simulated step counts);
// state_digest a digest of the K trials' digests. The first trial that
// fails ends the evaluation with its failure, its detail prefixed
// "light trial k of K: ". K = 1 is the single evaluation, bit for bit.
//
// Thread rules: with a QuickStep world ODE's process-global random seed is
// reset before each evaluation, so evaluate one creature at a time per
// process (parallelism comes from processes, docs/architecture.md,
// "Determinism contract").
#pragma once

#include <cstdint>
#include <span>

#include "proto/eval_result.h"
#include "proto/genome/genome.h"
#include "proto/genome/limits.h"
#include "proto/task.h"

namespace mg::worker {

proto::EvalResult evaluate(const proto::Genome& genome, const proto::TaskSpec& task,
                           const proto::PhysicsSettings& physics, std::uint64_t env_seed,
                           const proto::GenomeBudget& budget = {});

// Only trial `trial` (0-based, < task.light.trials) of a light task: its
// own score as the fitness, its own steps and state digest. A trial's result
// is exactly the one evaluate() averages; with trials = 1, trial 0 is
// evaluate(); another task has the one trial 0. A trial out of range gives
// an invalid result (kInvalidSettings, "trial: must lie in [0, 2], got 3").
proto::EvalResult evaluate_light_trial(const proto::Genome& genome, const proto::TaskSpec& task,
                                       const proto::PhysicsSettings& physics, std::uint64_t env_seed, int trial,
                                       const proto::GenomeBudget& budget = {});

// Decodes the binary genome first; a genome that does not decode or validate
// gives an invalid result with Failure::kInvalidGenome and the decoder's
// message in `detail`.
proto::EvalResult evaluate_encoded(std::span<const std::uint8_t> genome_bytes,
                                   const proto::TaskSpec& task,
                                   const proto::PhysicsSettings& physics, std::uint64_t env_seed,
                                   const proto::GenomeBudget& budget = {});

}  // namespace mg::worker
