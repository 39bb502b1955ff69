#include "coordinator/evolution/ground.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "coordinator/evolution/streams.h"
#include "proto/assert.h"
#include "proto/genome/binary_codec.h"
#include "proto/genome/validate.h"

namespace mg::coordinator {
namespace {

constexpr int kMaxGenomeAttempts = 16;

std::size_t at(int i) { return static_cast<std::size_t>(i); }

// A random genotype from `rng`, vision-infused when asked; redrawn (from the
// stream `make(attempt)`) when infusion does not fit the budget.
template <typename MakeRng>
Result<proto::Genome> random_infused_genome(const GroundSpec& spec, MakeRng make) {
  Status last;
  for (int attempt = 0; attempt < kMaxGenomeAttempts; ++attempt) {
    Rng rng = make(static_cast<std::uint64_t>(attempt));
    proto::Genome g = proto::random_genome(rng, spec.budget, spec.random);
    if (spec.vision.empty()) return g;
    Rng topology = rng.child("infusion-topology");
    Rng weights = rng.child("infusion-weights");
    Result<InfusionReport> r = infuse_vision(g, spec.vision, topology, weights, spec.budget, spec.infusion);
    if (r.ok()) return g;
    last = r.status();
  }
  return last.with_context("random genome with vision " + format_vision_list(spec.vision) + ": no draw of " +
                           std::to_string(kMaxGenomeAttempts) + " fits");
}

double moving_threshold(const GroundSpec& spec) {
  return std::isnan(spec.census.moving_threshold) ? default_moving_threshold(spec.task.kind)
                                                  : spec.census.moving_threshold;
}

bool moves(const Individual& ind, double threshold) {
  return ind.evaluated && ind.valid && ind.fitness > threshold;
}

void record(Individual& ind, const proto::EvalResult& r, std::int64_t tournament) {
  ind.evaluated = true;
  ind.valid = r.valid && std::isfinite(r.fitness);
  ind.fitness = ind.valid ? r.fitness : 0.0;
  ind.evaluated_in = tournament;
}

}  // namespace

double default_moving_threshold(proto::TaskKind task) {
  switch (task) {
    case proto::TaskKind::kWalk: return 0.1;
    case proto::TaskKind::kJump: return 0.02;
    case proto::TaskKind::kLight: return 0.01;
  }
  return 0.0;
}

int effective_round_size(const GroundSpec& spec) {
  if (spec.round_size > 0) return spec.round_size;
  return std::max(1, spec.population / (2 * std::max(1, spec.tournament_size)));
}

Status validate_spec(const GroundSpec& spec) {
  if (spec.tournament_size < 2) {
    return Status::invalid_argument("tournament_size: must be at least 2, got " +
                                    std::to_string(spec.tournament_size));
  }
  if (spec.population < spec.tournament_size) {
    return Status::invalid_argument("population: must be at least tournament_size (" +
                                    std::to_string(spec.tournament_size) + "), got " +
                                    std::to_string(spec.population));
  }
  if (spec.population > 100000) {
    return Status::invalid_argument("population: at most 100000, got " + std::to_string(spec.population));
  }
  if (spec.tournaments < 0) {
    return Status::invalid_argument("tournaments: must be >= 0, got " + std::to_string(spec.tournaments));
  }
  if (spec.round_size < 0) {
    return Status::invalid_argument("round_size: must be >= 0, got " + std::to_string(spec.round_size));
  }
  const long long needed = static_cast<long long>(effective_round_size(spec)) * spec.tournament_size;
  if (needed > spec.population) {
    return Status::invalid_argument("round_size: " + std::to_string(effective_round_size(spec)) +
                                    " disjoint tournaments of " + std::to_string(spec.tournament_size) +
                                    " need " + std::to_string(needed) + " individuals, population has " +
                                    std::to_string(spec.population));
  }
  const OperatorSettings& op = spec.operators;
  if (!(op.p_mutation >= 0 && op.p_crossover >= 0 && op.p_graft >= 0) ||
      !(op.p_mutation + op.p_crossover + op.p_graft > 0)) {
    return Status::invalid_argument("operators: probabilities must be >= 0 with a positive sum");
  }
  if (!(op.weights.probability >= 0 && op.weights.probability <= 1) ||
      !(op.weights.sigma >= 0 && std::isfinite(op.weights.sigma))) {
    return Status::invalid_argument("operators.weights: probability in [0, 1] and sigma >= 0 required");
  }
  if (!(spec.infusion.weight_range >= 0 && spec.infusion.weight_range <= proto::kMaxWeight)) {
    return Status::invalid_argument("infusion.weight_range: must be in [0, " +
                                    std::to_string(proto::kMaxWeight) + "], got " +
                                    std::to_string(spec.infusion.weight_range));
  }
  if (!(op.mutation.mutations_per_genome >= 0) || !(op.mating_mutation_scale >= 0)) {
    return Status::invalid_argument("operators.mutation: rates must be >= 0");
  }
  if (!(spec.task.eval_seconds > 0) || !std::isfinite(spec.task.eval_seconds)) {
    return Status::invalid_argument("task.eval_seconds: must be positive, got " +
                                    std::to_string(spec.task.eval_seconds));
  }
  if (!(spec.census.min_moving_fraction >= 0 && spec.census.min_moving_fraction <= 1) ||
      spec.census.max_topup_passes < 0) {
    return Status::invalid_argument("census: min_moving_fraction in [0, 1], max_topup_passes >= 0");
  }
  return Status::ok();
}

Result<Ground> Ground::create(const GroundSpec& spec) {
  MG_RETURN_IF_ERROR(validate_spec(spec));
  GaState s;
  s.ground_key = streams::ground_key(spec.experiment_seed, spec.ground);
  s.tier = 1;
  for (int slot = 0; slot < spec.population; ++slot) {
    const std::uint64_t key = s.ground_key;
    Result<proto::Genome> g = random_infused_genome(spec, [&](std::uint64_t attempt) {
      return streams::initial_genome(key, static_cast<std::uint64_t>(slot), attempt);
    });
    if (!g.ok()) return g.status().with_context("population[" + std::to_string(slot) + "]");
    Individual ind;
    ind.id = s.next_id++;
    ind.genome = std::move(g).value();
    ind.lineage.op = Operator::kRandom;
    s.population.push_back(std::move(ind));
  }
  Ground g(spec, std::move(s));
  g.encode_population();
  return g;
}

Result<Ground> Ground::create_from_seed(const GroundSpec& spec_in, const proto::Genome& seed) {
  GroundSpec spec = spec_in;
  spec.operators.weights_only = true;
  MG_RETURN_IF_ERROR(validate_spec(spec));
  MG_RETURN_IF_ERROR(proto::validate_genome(seed, spec.budget).with_context("seed genome"));
  GaState s;
  s.ground_key = streams::ground_key(spec.experiment_seed, spec.ground);
  s.tier = 2;
  InfusionReport report;
  for (int slot = 0; slot < spec.population; ++slot) {
    Individual ind;
    ind.id = s.next_id++;
    ind.genome = seed;
    Rng topology = streams::infusion_topology(s.ground_key);
    Rng weights = streams::infusion_weights(s.ground_key, static_cast<std::uint64_t>(slot));
    Result<InfusionReport> r =
        infuse_vision(ind.genome, spec.vision, topology, weights, spec.budget, spec.infusion);
    if (!r.ok()) return r.status().with_context("seed genome");
    if (slot == 0) report = std::move(r).value();
    ind.lineage.op = Operator::kClone;
    s.population.push_back(std::move(ind));
  }
  Ground g(spec, std::move(s));
  g.infusion_ = std::move(report);
  g.encode_population();
  return g;
}

Result<Ground> Ground::resume(const GroundSpec& spec_in, GaState state) {
  GroundSpec spec = spec_in;
  if (state.tier == 2) spec.operators.weights_only = true;
  MG_RETURN_IF_ERROR(validate_spec(spec));
  if (state.ground_key != streams::ground_key(spec.experiment_seed, spec.ground)) {
    return Status::invalid_argument("ga state: ground_key does not belong to this ground's seed");
  }
  if (static_cast<int>(state.population.size()) != spec.population) {
    return Status::invalid_argument("ga state: population has " + std::to_string(state.population.size()) +
                                    " individuals, spec says " + std::to_string(spec.population));
  }
  if (state.tournaments > spec.tournaments) {
    return Status::invalid_argument("ga state: " + std::to_string(state.tournaments) +
                                    " tournaments done, more than the spec's " +
                                    std::to_string(spec.tournaments));
  }
  for (std::size_t i = 0; i < state.population.size(); ++i) {
    const Individual& ind = state.population[i];
    if (ind.id == 0 || ind.id >= state.next_id) {
      return Status::invalid_argument("ga state: population[" + std::to_string(i) + "].id " +
                                      std::to_string(ind.id) + " not below next_id");
    }
    MG_RETURN_IF_ERROR(proto::validate_genome(ind.genome, spec.budget)
                           .with_context("ga state: population[" + std::to_string(i) + "].genome"));
  }
  Ground g(spec, std::move(state));
  g.encode_population();
  return g;
}

void Ground::encode_population() {
  encoded_.clear();
  encoded_.reserve(state_.population.size());
  for (const Individual& ind : state_.population) encoded_.push_back(proto::encode_genome(ind.genome));
}

RoundPlan Ground::plan() const {
  MG_ASSERT(!finished(), "plan() of a finished ground");
  RoundPlan p;
  p.batch.task = spec_.task;
  p.batch.physics = spec_.physics;
  p.batch.budget = spec_.budget;
  auto add = [&](int slot, std::uint64_t env_seed) {
    const Individual& ind = state_.population[at(slot)];
    p.slots.push_back(slot);
    p.ids.push_back(ind.id);
    p.batch.items.push_back({encoded_[at(slot)], env_seed});
  };
  if (!census_done()) {
    p.census = true;
    p.number = state_.census_passes;
    const std::uint64_t env = streams::census_environment(state_.ground_key);
    for (int slot = 0; slot < spec_.population; ++slot) {
      if (!state_.population[at(slot)].evaluated) add(slot, env);
    }
    return p;
  }
  p.number = state_.rounds;
  const int k = spec_.tournament_size;
  const auto count = static_cast<int>(std::min<std::int64_t>(
      effective_round_size(spec_), spec_.tournaments - state_.tournaments));
  std::vector<int> order(at(spec_.population));
  std::iota(order.begin(), order.end(), 0);
  Rng rng = streams::round_draw(state_.ground_key, static_cast<std::uint64_t>(state_.rounds));
  const int picks = count * k;
  for (int i = 0; i < picks; ++i) {
    const auto j = i + static_cast<int>(rng.below(static_cast<std::uint64_t>(spec_.population - i)));
    std::swap(order[at(i)], order[at(j)]);
  }
  for (int t = 0; t < count; ++t) {
    PlannedTournament pt;
    pt.index = state_.tournaments + t;
    pt.env_seed = streams::tournament_environment(state_.ground_key, static_cast<std::uint64_t>(pt.index));
    for (int m = 0; m < k; ++m) {
      pt.slots.push_back(order[at(t * k + m)]);
      add(pt.slots.back(), pt.env_seed);
    }
    p.tournaments.push_back(std::move(pt));
  }
  return p;
}

Result<StepOutcome> Ground::apply(const RoundPlan& plan, std::span<const proto::EvalResult> results) {
  if (finished()) return Status::invalid_argument("apply: the ground is finished");
  const bool census = !census_done();
  const std::int64_t number = census ? state_.census_passes : state_.rounds;
  if (plan.census != census || plan.number != number) {
    return Status::invalid_argument("apply: the plan is for " + std::string(plan.census ? "census pass " : "round ") +
                                    std::to_string(plan.number) + ", the ground expects " +
                                    std::string(census ? "census pass " : "round ") + std::to_string(number));
  }
  if (results.size() != plan.slots.size() || plan.ids.size() != plan.slots.size()) {
    return Status::invalid_argument("apply: " + std::to_string(results.size()) + " results for " +
                                    std::to_string(plan.slots.size()) + " evaluations");
  }
  for (std::size_t i = 0; i < plan.slots.size(); ++i) {
    const int slot = plan.slots[i];
    if (slot < 0 || slot >= spec_.population || state_.population[at(slot)].id != plan.ids[i]) {
      return Status::invalid_argument("apply: plan item " + std::to_string(i) +
                                      " does not match the population (stale plan)");
    }
  }
  return census ? apply_census(plan, results) : apply_round(plan, results);
}

StepOutcome Ground::apply_census(const RoundPlan& plan, std::span<const proto::EvalResult> results) {
  StepOutcome out;
  out.census = true;
  for (std::size_t i = 0; i < plan.slots.size(); ++i) {
    record(state_.population[at(plan.slots[i])], results[i], -1);
  }
  const int pass = state_.census_passes++;
  const double threshold = moving_threshold(spec_);
  for (const Individual& ind : state_.population) out.moving += moves(ind, threshold) ? 1 : 0;
  const auto wanted = static_cast<int>(std::ceil(spec_.census.min_moving_fraction * spec_.population));
  const bool top_up = state_.tier == 1 && out.moving < wanted && pass < spec_.census.max_topup_passes;
  if (top_up) {
    for (int slot = 0; slot < spec_.population; ++slot) {
      Individual& old = state_.population[at(slot)];
      if (moves(old, threshold)) continue;
      const std::uint64_t key = state_.ground_key;
      Result<proto::Genome> g = random_infused_genome(spec_, [&](std::uint64_t attempt) {
        return streams::topup_genome(key, static_cast<std::uint64_t>(pass), static_cast<std::uint64_t>(slot), attempt);
      });
      if (!g.ok()) continue;  // keep the non-mover rather than fail the census
      Individual ind;
      ind.id = state_.next_id++;
      ind.genome = std::move(g).value();
      ind.lineage.op = Operator::kRandom;
      out.births.push_back({ind.id, slot, ind.lineage});
      encoded_[at(slot)] = proto::encode_genome(ind.genome);
      old = std::move(ind);
    }
  }
  if (out.births.empty()) {
    state_.phase = Phase::kEvolving;
    out.census_done = true;
  }
  out.stats = population_stats(state_);
  return out;
}

StepOutcome Ground::apply_round(const RoundPlan& plan, std::span<const proto::EvalResult> results) {
  StepOutcome out;
  std::size_t item = 0;
  for (const PlannedTournament& pt : plan.tournaments) {
    TournamentRecord rec;
    rec.index = pt.index;
    rec.round = state_.rounds;
    rec.env_seed = pt.env_seed;
    std::vector<int> ranked;  // positions in the draw
    for (std::size_t m = 0; m < pt.slots.size(); ++m, ++item) {
      record(state_.population[at(pt.slots[m])], results[item], pt.index);
      ranked.push_back(static_cast<int>(m));
    }
    std::stable_sort(ranked.begin(), ranked.end(), [&](int x, int y) {
      const Individual& a = state_.population[at(pt.slots[at(x)])];
      const Individual& b = state_.population[at(pt.slots[at(y)])];
      if (a.valid != b.valid) return a.valid;
      return a.fitness > b.fitness;
    });
    for (int m : ranked) {
      const Individual& ind = state_.population[at(pt.slots[at(m)])];
      rec.ranked.push_back({ind.id, ind.valid, ind.fitness});
    }
    const Individual& first = state_.population[at(pt.slots[at(ranked[0])])];
    const Individual& second = state_.population[at(pt.slots[at(ranked[ranked.size() > 2 ? 1 : 0])])];
    Rng rng = streams::offspring(state_.ground_key, static_cast<std::uint64_t>(pt.index));
    Offspring child = make_offspring(first.genome, second.genome, rng, spec_.operators, spec_.budget, spec_.random);

    Individual ind;
    ind.id = state_.next_id++;
    ind.genome = std::move(child.genome);
    ind.lineage.parent_a = first.id;
    ind.lineage.parent_b = child.two_parents ? second.id : 0;
    ind.lineage.op = child.op;
    ind.lineage.birth_tournament = pt.index;
    const int loser_slot = pt.slots[at(ranked.back())];
    rec.loser = state_.population[at(loser_slot)].id;
    rec.offspring = ind.id;
    rec.op = child.op;
    rec.fell_back = child.fell_back;
    out.births.push_back({ind.id, loser_slot, ind.lineage});
    encoded_[at(loser_slot)] = proto::encode_genome(ind.genome);
    state_.population[at(loser_slot)] = std::move(ind);
    ++state_.tournaments;
    rec.stats = population_stats(state_);
    out.tournaments.push_back(std::move(rec));
  }
  ++state_.rounds;
  out.stats = population_stats(state_);
  return out;
}

Result<StepOutcome> Ground::step(Evaluator& evaluator) {
  const RoundPlan p = plan();
  Result<std::vector<proto::EvalResult>> results = evaluator.evaluate(p.batch);
  if (!results.ok()) return results.status().with_context("evaluation");
  return apply(p, *results);
}

}  // namespace mg::coordinator
