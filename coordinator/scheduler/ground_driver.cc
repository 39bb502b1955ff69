#include "coordinator/scheduler/ground_driver.h"

#include <utility>

namespace mg::coordinator {
namespace {

class Driver {
 public:
  Driver(Runtime& runtime, std::vector<GroundRun>& grounds, StepObserver* observer)
      : runtime_(runtime), grounds_(grounds), observer_(observer), steps_(grounds.size()) {}
  Driver(const Driver&) = delete;
  Driver& operator=(const Driver&) = delete;
  // The scheduler's callbacks point here: drop whatever is still open.
  ~Driver() {
    for (const Step& step : steps_) {
      if (step.job != 0) runtime_.scheduler().cancel_job(step.job);
    }
  }

  void start() {
    for (std::size_t i = 0; i < grounds_.size(); ++i) {
      GroundRun& run = grounds_[i];
      if (run.state != proto::GroundState::kRunning) continue;
      steps_[i].job = runtime_.scheduler().add_job(run.name);
      if (run.ground.finished()) {
        finish(i);
      } else {
        publish(i);
        submit(i);
      }
    }
  }

  bool done() const {
    for (const GroundRun& run : grounds_) {
      if (run.state == proto::GroundState::kRunning) return false;
    }
    return true;
  }

 private:
  struct Step {
    JobId job = 0;
    RoundPlan plan;
  };

  void submit(std::size_t i) {
    GroundRun& run = grounds_[i];
    Step& step = steps_[i];
    step.plan = run.ground.plan();
    if (step.plan.batch.items.empty()) {
      completed(i, std::vector<proto::EvalResult>{});
      return;
    }
    RoundWork work;
    work.ground = run.ground.spec().ground;
    work.round = step.plan.number;
    work.census = step.plan.census;
    work.batch = step.plan.batch;
    for (const PlannedTournament& t : step.plan.tournaments) {
      work.tournaments.push_back({t.index, t.slots.size()});
    }
    const Status s = runtime_.scheduler().submit(
        step.job, std::move(work),
        [this, i](RoundOutcome r) { completed(i, std::move(r.results)); });
    if (!s.is_ok()) fail(i, s.with_context("submit"));
  }

  void completed(std::size_t i, Result<std::vector<proto::EvalResult>> results) {
    GroundRun& run = grounds_[i];
    if (!results.ok()) {
      fail(i, results.status());
      return;
    }
    const RoundPlan& plan = steps_[i].plan;
    auto outcome = run.ground.apply(plan, *results);
    if (!outcome.ok()) {
      fail(i, outcome.status().with_context("apply"));
      return;
    }
    if (observer_ != nullptr) observer_->on_step(i, run, plan, *results, *outcome);
    if (run.ground.finished()) {
      finish(i);
    } else {
      publish(i);
      submit(i);
    }
  }

  void finish(std::size_t i) {
    grounds_[i].state = proto::GroundState::kFinished;
    publish(i);
  }

  void fail(std::size_t i, const Status& status) {
    GroundRun& run = grounds_[i];
    run.state = proto::GroundState::kFailed;
    run.message = status.message();
    runtime_.scheduler().cancel_job(steps_[i].job);
    publish(i);
  }

  void publish(std::size_t i) {
    const Status s = runtime_.transport().publish_ground_status(ground_status(grounds_[i]));
    if (!s.is_ok()) runtime_.log("ground " + grounds_[i].name + ": status not published: " + s.message());
  }

  Runtime& runtime_;
  std::vector<GroundRun>& grounds_;
  StepObserver* observer_;
  std::vector<Step> steps_;
};

}  // namespace

proto::GroundStatus ground_status(const GroundRun& run) {
  const GaState& state = run.ground.state();
  const GroundSpec& spec = run.ground.spec();
  const PopulationStats stats = population_stats(state);
  proto::GroundStatus s;
  s.experiment = spec.experiment_seed;
  s.ground = spec.ground;
  s.name = run.name;
  s.state = run.state;
  s.census = !run.ground.census_done();
  s.census_passes = state.census_passes;
  s.rounds = state.rounds;
  s.tournaments = state.tournaments;
  s.tournaments_total = spec.tournaments;
  s.population = spec.population;
  s.evaluated = stats.evaluated;
  s.valid = stats.valid;
  s.best = stats.best;
  s.mean = stats.mean;
  s.message = run.message;
  return s;
}

Status run_grounds(Runtime& runtime, std::vector<GroundRun>& grounds, StepObserver* observer,
                   const RunLimits& limits) {
  Driver driver(runtime, grounds, observer);
  driver.start();
  return runtime.run_until([&] { return driver.done(); }, limits);
}

}  // namespace mg::coordinator
