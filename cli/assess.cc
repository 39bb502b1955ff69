#include "cli/assess.h"

#include <cstddef>
#include <deque>
#include <string>

#include "analysis/statistics.h"
#include "coordinator/experiment/pools.h"
#include "proto/genome/binary_codec.h"
#include "proto/rng.h"
#include "replay/stored_individual.h"

namespace mg::cli {
namespace {

// The final population's best valid individual: rank 0 of the promotion
// ranking (fitness, then the older), what a `best = 1` promotion takes.
std::optional<std::uint64_t> best_of(const coordinator::GaState& state) {
  coordinator::PromotionRule first;
  first.best = 1;
  const std::vector<coordinator::NewPromotion> top = coordinator::select_promotions(state, first, 0);
  if (top.empty()) return std::nullopt;
  return top.front().individual;
}

// Runs `jobs` on the pool's processes, each on the first idle one; the
// results in job order.
Result<std::vector<proto::EvalResult>> evaluate_all(worker::ProcessPool& pool,
                                                    const std::vector<worker::EvalJob>& jobs) {
  std::vector<proto::EvalResult> out(jobs.size());
  std::deque<std::pair<int, std::size_t>> busy;  // (process, job), oldest first
  std::size_t next = 0;
  while (next < jobs.size() || !busy.empty()) {
    for (int i = 0; i < pool.size() && next < jobs.size(); ++i) {
      if (!pool.is_alive(i) || pool.is_busy(i)) continue;
      MG_RETURN_IF_ERROR(pool.submit(i, jobs[next]).with_context("placement " + std::to_string(next)));
      busy.emplace_back(i, next++);
    }
    if (busy.empty()) return Status::internal("no evaluator process is left");
    const auto [i, job] = busy.front();
    busy.pop_front();
    auto r = pool.collect(i);
    if (!r.ok()) return r.status().with_context("placement " + std::to_string(job));
    out[job] = std::move(r).value();
  }
  return out;
}

}  // namespace

std::vector<std::uint64_t> assessment_env_seeds(std::uint64_t seed, int placements) {
  std::vector<std::uint64_t> out;
  for (int k = 0; k < placements; ++k) {
    out.push_back(Rng::derive(seed, "assess-placement", {static_cast<std::uint64_t>(k)}));
  }
  return out;
}

std::uint64_t default_assessment_seed(std::uint64_t experiment_seed) { return Rng::derive(experiment_seed, "assess"); }

Result<std::vector<coordinator::IndividualRef>> final_bests(const coordinator::Store& store,
                                                            std::int64_t experiment) {
  auto grounds = store.grounds(experiment);
  MG_RETURN_IF_ERROR(grounds);
  std::vector<coordinator::IndividualRef> out;
  for (const coordinator::GroundRow& g : *grounds) {
    if (g.status != coordinator::GroundStage::kFinished || g.task != "light") continue;
    auto state = store.ground_state(g.id);
    MG_RETURN_IF_ERROR(state);
    if (!*state) continue;
    const std::optional<std::uint64_t> best = best_of((*state)->state);
    if (!best) continue;
    auto ref = store.individual_ref(g.id, *best);
    MG_RETURN_IF_ERROR(ref);
    out.push_back(*ref);
  }
  return out;
}

Result<coordinator::AssessmentRow> assess_individual(const coordinator::Store& store, std::int64_t id,
                                                     std::uint64_t seed, const AssessOptions& options,
                                                     worker::ProcessPool& pool) {
  auto ind = replay::load_stored_individual(store, id);
  MG_RETURN_IF_ERROR(ind);
  const std::vector<std::uint64_t> seeds = assessment_env_seeds(seed, options.placements);
  std::vector<worker::EvalJob> jobs;
  const std::vector<std::uint8_t> genome = proto::encode_genome(ind->genome);
  // One placement is one trial, whatever the ground's own `trials`: every
  // setting is assessed the same way.
  proto::TaskSpec task = ind->spec.task;
  task.light.trials = 1;
  for (std::uint64_t s : seeds) jobs.push_back({{task, ind->spec.physics, ind->spec.budget}, s, genome});
  auto results = evaluate_all(pool, jobs);
  if (!results.ok()) return results.status().with_context("individual " + std::to_string(id));

  coordinator::AssessmentRow row;
  row.ground_id = ind->ref.ground_id;
  row.individual = ind->ref.number;
  row.placements = options.placements;
  row.seed = seed;
  row.level = options.level;
  if (!ind->evaluations.empty()) row.tournament_fitness = ind->evaluations.back().fitness;
  std::vector<double> valid;
  for (std::size_t k = 0; k < results->size(); ++k) {
    const proto::EvalResult& r = (*results)[k];
    row.by_placement.push_back({static_cast<int>(k), seeds[k], r.valid, r.valid ? r.fitness : 0.0,
                                std::string(proto::failure_name(r.failure))});
    if (r.valid) valid.push_back(r.fitness);
  }
  row.valid = static_cast<int>(valid.size());
  if (!valid.empty()) row.mean = *analysis::mean(valid);
  if (valid.size() >= 2) {
    row.sd = *analysis::sample_sd(valid);
    auto ci = analysis::mean_confidence_interval(valid, options.level);
    MG_RETURN_IF_ERROR(ci);
    row.ci_low = ci->lower;
    row.ci_high = ci->upper;
  }
  return row;
}

}  // namespace mg::cli
