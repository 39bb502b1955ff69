#include "coordinator/scheduler/run_history.h"

#include "proto/assert.h"

namespace mg::coordinator {

RunHistory::RunHistory(std::size_t grounds) {
  for (std::size_t i = 0; i < grounds; ++i) digests_.push_back(std::make_unique<Digest>());
}

void RunHistory::on_step(std::size_t index, const GroundRun& run, const RoundPlan& plan,
                         std::span<const proto::EvalResult> results, const StepOutcome& outcome) {
  MG_ASSERT(index < digests_.size(), "RunHistory: ground index out of range");
  MG_ASSERT(results.size() == plan.ids.size(), "RunHistory: results do not match the plan");
  Digest& d = *digests_[index];
  d.str(plan.census ? "census" : "round").i64(plan.number).u64(results.size());
  for (std::size_t i = 0; i < results.size(); ++i) {
    const proto::EvalResult& r = results[i];
    d.u64(plan.ids[i]).i64(plan.slots[i]).u64(r.valid ? 1 : 0).f64(r.fitness);
    d.u64(static_cast<std::uint64_t>(r.failure)).i64(r.steps).i64(r.settle_steps).i64(r.bodies);
    d.u64(r.state_digest.high).u64(r.state_digest.low);
    ++evaluations_;
    steps_ += static_cast<std::uint64_t>(r.steps > 0 ? r.steps : 0);
  }
  d.u64(outcome.tournaments.size());
  for (const TournamentRecord& t : outcome.tournaments) {
    d.i64(t.index).i64(t.round).u64(t.env_seed).u64(t.ranked.size());
    for (const ParticipantResult& p : t.ranked) d.u64(p.id).u64(p.valid ? 1 : 0).f64(p.fitness);
    d.u64(t.loser).u64(t.offspring).u64(static_cast<std::uint64_t>(t.op)).u64(t.fell_back ? 1 : 0);
  }
  d.u64(outcome.births.size());
  for (const Birth& b : outcome.births) {
    d.u64(b.id).i64(b.slot).u64(b.lineage.parent_a).u64(b.lineage.parent_b);
    d.u64(static_cast<std::uint64_t>(b.lineage.op)).i64(b.lineage.birth_tournament);
  }
  const Digest128 population = population_digest(run.ground.state());
  d.u64(population.high).u64(population.low);
}

Digest128 RunHistory::ground_digest(std::size_t index) const {
  MG_ASSERT(index < digests_.size(), "RunHistory: ground index out of range");
  return digests_[index]->finish();
}

Digest128 RunHistory::run_digest(const std::vector<GroundRun>& grounds) const {
  MG_ASSERT(grounds.size() == digests_.size(), "RunHistory: ground count changed");
  Digest d;
  d.u64(grounds.size());
  for (std::size_t i = 0; i < grounds.size(); ++i) {
    const Digest128 history = ground_digest(i);
    const Digest128 population = population_digest(grounds[i].ground.state());
    d.u64(history.high).u64(history.low).u64(static_cast<std::uint64_t>(grounds[i].state));
    d.u64(population.high).u64(population.low);
  }
  return d.finish();
}

}  // namespace mg::coordinator
