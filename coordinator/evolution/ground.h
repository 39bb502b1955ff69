// One Training Ground: the steady-state GA (docs/model.md, "Evolution")
// over a population of genotypes, driven in rounds through an Evaluator.
//
// Lifecycle: create() (Tier 1, random genotypes) or create_from_seed()
// (Tier 2, clones of one seed, vision-infused, weight mutation only), or
// resume() from a stored GaState; then plan() / apply() pairs (or step(),
// which is plan + Evaluator::evaluate + apply) until finished().
//
// Census: first the initial population is evaluated once, all in one
// environment (so the initial best is defined). Tier 1 only: if fewer than
// min_moving_fraction of the population "can move" (valid and fitness above
// moving_threshold), every non-mover is replaced by a new random genotype
// and the newcomers are evaluated, at most max_topup_passes times.
//
// Rounds: the ground's round stream draws `round size` disjoint tournaments
// of tournament_size individuals (a partial Fisher-Yates shuffle of the
// slots); all participants are evaluated, tournament j in its own
// environment seed; then the tournaments are applied in tournament order:
// participants take their new fitness as their latest; they are ranked
// (valid before invalid, then fitness descending, then draw order); the last
// one is replaced by an offspring of the first two (offspring.h: the best
// gives the root and is the parent of a mutation). Offspring are evaluated
// when they next take part. The outcome is a pure function of the spec, the
// state and the results, never of the order in which evaluations finished.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "coordinator/evolution/evaluator.h"
#include "coordinator/evolution/ga_state.h"
#include "coordinator/evolution/offspring.h"
#include "coordinator/evolution/vision_infusion.h"
#include "proto/eval_result.h"
#include "proto/genome/genome.h"
#include "proto/genome/limits.h"
#include "proto/genome/random_genome.h"
#include "proto/status.h"
#include "proto/task.h"

namespace mg::coordinator {

struct CensusSettings {
  // Fitness above which a creature counts as moving; NaN: the task's default
  // (default_moving_threshold).
  double moving_threshold = std::numeric_limits<double>::quiet_NaN();
  double min_moving_fraction = 0.5;
  int max_topup_passes = 3;
};

// walk 0.1 m (displacement), jump 0.02 m (height), light 0.01 m/s (approach speed).
double default_moving_threshold(proto::TaskKind task);

struct GroundSpec {
  std::uint64_t experiment_seed = 1;
  std::uint64_t ground = 0;        // index of the ground in its experiment
  int population = 60;
  std::int64_t tournaments = 600;  // total, census excluded
  int tournament_size = 3;         // >= 2
  int round_size = 0;              // tournaments per round; 0: population / (2 * tournament_size), at least 1
  proto::TaskSpec task;
  proto::PhysicsSettings physics;
  proto::GenomeBudget budget;
  proto::RandomGenomeSettings random;
  OperatorSettings operators;
  VisionList vision;               // infused into every initial genome (Tier 2: into each clone)
  InfusionSettings infusion;
  CensusSettings census;
};

// Checks ranges and consistency; errors name the field ("population: ...").
Status validate_spec(const GroundSpec& spec);
int effective_round_size(const GroundSpec& spec);

struct PlannedTournament {
  std::int64_t index = 0;          // tournament number, from 0
  std::uint64_t env_seed = 0;
  std::vector<int> slots;          // in draw order
};

// The evaluations one step needs. Item i of `batch` evaluates the occupant
// `ids[i]` of population slot `slots[i]`; census items come first in slot
// order, tournament items in tournament then draw order.
struct RoundPlan {
  bool census = false;
  std::int64_t number = 0;         // census pass or round number it was planned for
  std::vector<PlannedTournament> tournaments;
  std::vector<int> slots;
  std::vector<std::uint64_t> ids;
  EvalBatch batch;
};

struct ParticipantResult {
  std::uint64_t id = 0;
  bool valid = false;
  double fitness = 0.0;
};

struct TournamentRecord {
  std::int64_t index = 0;
  std::int64_t round = 0;
  std::uint64_t env_seed = 0;
  std::vector<ParticipantResult> ranked;  // best first
  std::uint64_t loser = 0;
  std::uint64_t offspring = 0;
  Operator op = Operator::kMutation;
  bool fell_back = false;
  PopulationStats stats;                  // of the population after this tournament
};

struct Birth {
  std::uint64_t id = 0;
  int slot = 0;
  Lineage lineage;
};

struct StepOutcome {
  bool census = false;
  std::vector<TournamentRecord> tournaments;  // tournament steps, in order
  std::vector<Birth> births;                  // individuals created by this step
  int moving = 0;                             // census: creatures that can move after the pass
  bool census_done = false;                   // census: this pass ended the census
  PopulationStats stats;                      // of the population after the step
};

class Ground {
 public:
  // Tier 1: `population` random genotypes (proto::random_genome), each
  // vision-infused if spec.vision is not empty.
  static Result<Ground> create(const GroundSpec& spec);
  // Tier 2: `population` clones of `seed`, each vision-infused with one
  // shared topology stream and its own weight stream; spec.operators is
  // switched to weights_only. Errors: the seed fails validation, or
  // infusion fails (both name the cause).
  static Result<Ground> create_from_seed(const GroundSpec& spec, const proto::Genome& seed);
  // Continues from a stored state. Errors: spec invalid, state inconsistent
  // with the spec (population size, counters) or a genome invalid.
  static Result<Ground> resume(const GroundSpec& spec, GaState state);

  const GroundSpec& spec() const { return spec_; }
  const GaState& state() const { return state_; }
  // What infusion added to each clone (the same for all of them) of a
  // ground made by create_from_seed; empty for any other ground.
  const std::optional<InfusionReport>& infusion() const { return infusion_; }
  bool census_done() const { return state_.phase == Phase::kEvolving; }
  bool finished() const { return census_done() && state_.tournaments >= spec_.tournaments; }

  // encode_genome() of the genome in `slot` (kept up to date with births).
  // REQUIRES: 0 <= slot < population.
  std::span<const std::uint8_t> encoded_genome(int slot) const { return encoded_[static_cast<std::size_t>(slot)]; }
  // Every slot's encode_genome(), by slot.
  std::span<const std::vector<std::uint8_t>> encoded_population() const { return encoded_; }

  // The evaluations of the next step. REQUIRES: !finished().
  RoundPlan plan() const;
  // Applies a plan's results. Errors (state unchanged): the plan is not the
  // current one (stale or from another ground), or results.size() differs.
  Result<StepOutcome> apply(const RoundPlan& plan, std::span<const proto::EvalResult> results);
  // plan(), evaluator.evaluate(), apply(). REQUIRES: !finished().
  Result<StepOutcome> step(Evaluator& evaluator);

 private:
  Ground(const GroundSpec& spec, GaState state) : spec_(spec), state_(std::move(state)) {}
  StepOutcome apply_census(const RoundPlan& plan, std::span<const proto::EvalResult> results);
  StepOutcome apply_round(const RoundPlan& plan, std::span<const proto::EvalResult> results);
  void encode_population();  // fills encoded_ from state_

  GroundSpec spec_;
  GaState state_;
  std::optional<InfusionReport> infusion_;
  // encode_genome() of each slot's genome, updated with every birth, so
  // plan() copies bytes instead of encoding every participant each round.
  std::vector<std::vector<std::uint8_t>> encoded_;
};

}  // namespace mg::coordinator
