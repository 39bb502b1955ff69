// The experiment runner: drives the ground instances of one or more
// experiments (topology.h) through an EvalBackend, keeping everything in a
// Store, so that a killed process restarts from the database and reaches
// the same final digest.
//
// Ground lifecycle (grounds.status in the store):
//   waiting  -> running   Tier 1 at once; Tier 2 when its pool is ready
//                         (pools.h): one seed member drawn, cloned,
//                         vision-infused (Ground::create_from_seed); the
//                         initial population is committed with the seed's
//                         promotion id (start_ground);
//   running  -> running   one step at a time: the plan goes to the backend,
//                         the results are applied in plan order and the
//                         step, its evaluations, tournaments, births,
//                         statistics and the GA state go to the store
//                         together (StepWriter: a step is never split
//                         across transactions; several waiting steps may
//                         share one);
//   running  -> finished  the last step's commit also holds the ground's
//                         promotions (pools.h), so a pool never holds part
//                         of a ground;
//   waiting/running -> failed     the ground cannot be made (empty pool, a
//                         seed that does not validate, infusion over budget)
//                         or a step failed max_batch_retries times; the
//                         others go on;
//   -> cancelled          cancel().
// An experiment ends when all its grounds have: finished, or failed if any
// ground failed.
//
// Commits (step_writer.h): a step is committed by the writer thread while
// the runner goes on applying and planning; the step's kStepCommitted
// event (and kGroundFinished, promotions, Tier-2 starts) come only after
// its transaction has committed, so every event describes the database.
// run() returns after everything applied is committed.
//
// Restart: attach() rebuilds every running ground with Ground::resume()
// from its stored GA state; steps in flight when the process died are
// planned again (plans are a pure function of the state) and committed
// once.
//
// Fair sharing: whenever the backend has a free slot, the runnable ground
// served next is chosen from the experiment with the fewest evaluations
// assigned so far (committed plus in flight; ties: lower experiment id),
// then within it the ground with the fewest (ties: instance order). So
// several experiments advance round by round, interleaved, and none waits
// for another to finish. Which ground goes first never changes any result.
//
// Memory: a running ground keeps its population in memory, a waiting or
// ended one nothing. RunnerOptions::max_running_grounds bounds the grounds
// running at once over all experiments; a ground that could start waits
// until one ends. With that bound in force, grounds that fill a pool start
// before the others (their pools gate the Tier-2 grounds), then instance
// order. When and in which order grounds start never changes any result.
//
// Thread rules: one thread drives a Runner and receives its events; it
// owns neither the store nor the backend, and its writer thread uses the
// store (whose methods are serialized) while it runs. Tier-1 grounds that
// start together are made on short-lived threads of their own (one per
// core), which touch nothing but the ground each makes.
#pragma once

#include <chrono>
#include <cstddef>
#include <deque>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "coordinator/evolution/ground.h"
#include "coordinator/experiment/backend.h"
#include "coordinator/experiment/step_writer.h"
#include "coordinator/store/store.h"
#include "coordinator/topology/topology.h"
#include "proto/status.h"

namespace mg::coordinator {

struct RunnerEvent {
  enum class Kind : std::uint8_t {
    kGroundStarted,       // message: "tier 1, random genotypes" / "tier 2, seed #<id> of <ground> (rank <r>) from pool <p>"
    kStepCommitted,
    kGroundFinished,      // message: the promotions
    kGroundFailed,        // message: why
    kExperimentFinished,  // message: the final status
  };
  Kind kind = Kind::kStepCommitted;
  std::int64_t experiment = 0;
  std::string experiment_name;
  std::string ground;                // instance label
  std::int64_t tournaments = 0;      // done
  std::int64_t total_tournaments = 0;
  PopulationStats stats;             // after the step
  std::string message;
};

// The default of RunnerOptions::max_running_grounds and of the commands'
// --max-running-grounds: enough grounds to keep about a thousand
// evaluations in flight at rounds of three tournaments (docs/runtime.md,
// "Memory").
inline constexpr std::size_t kDefaultMaxRunningGrounds = 128;

struct RunnerOptions {
  std::function<void(const RunnerEvent&)> on_event;  // may be empty
  int max_batch_retries = 3;                         // failed batches of one step before the ground fails
  std::chrono::milliseconds collect_wait{200};       // per poll() when nothing is ready
  // Steps that may wait for the writer thread; 0: no thread, each step is
  // committed inside poll() before it returns.
  std::size_t commit_queue = StepWriter::kDefaultQueued;
  // Grounds running at once, over all experiments (0: no bound). Grounds
  // resumed by attach() count, and are never stopped for it.
  std::size_t max_running_grounds = kDefaultMaxRunningGrounds;
};

class Runner {
 public:
  // REQUIRES: store (read-write) and backend outlive the runner.
  Runner(Store& store, EvalBackend& backend, RunnerOptions options = {});
  ~Runner();
  Runner(const Runner&) = delete;
  Runner& operator=(const Runner&) = delete;

  // Stores a validated topology as a new experiment, recorded in the
  // backend's evaluation mode, and attaches it.
  Result<std::int64_t> submit(const Topology& topology);
  // Loads a stored experiment (from its stored topology text) to run or
  // resume it; an ended experiment is loaded but has nothing to do.
  // Errors: unknown id (kNotFound), rows inconsistent with the topology
  // (kCorruption naming the table and row), an experiment recorded in
  // another evaluation mode than the backend's (kInvalidArgument: a physics
  // experiment never gets stand-in results, nor the reverse).
  Status attach(std::int64_t experiment);
  // Cancels an attached or stored experiment: its steps in flight are
  // discarded and its unfinished grounds marked cancelled. Errors: unknown
  // id (kNotFound), the experiment has already ended (kInvalidArgument).
  Status cancel(std::int64_t experiment);

  // One pass: starts grounds that became ready, fills the backend's free
  // slots fairly, collects what completed, applies and commits it.
  // Returns whether work remains. Errors: the store or the backend failed
  // (the database stays at its last commit; attach again to resume).
  Result<bool> poll();
  // poll() until no work remains or `stop` returns true (checked after
  // every pass, so after the latest commit).
  Status run(const std::function<bool()>& stop = {});

  bool has_work() const;
  // Evaluations committed in this process, per experiment (for tests).
  std::int64_t evaluations_committed(std::int64_t experiment) const;

 private:
  struct Active;
  struct Experiment;
  struct Pending;  // a step pushed to the writer, not yet settled
  struct Made;     // a ground made, not yet stored

  // Starts the experiment's waiting grounds that can start (Tier 2: when
  // their source pool is ready), all in one transaction.
  Status start_waiting(Experiment& e);
  // The experiment's waiting grounds in the order they start.
  std::vector<Active*> start_order(Experiment& e, std::size_t room) const;
  // Grounds with a population in memory, over all experiments.
  std::size_t running_grounds() const;
  // Grounds that may start now under max_running_grounds.
  std::size_t start_room() const;
  bool wants_start(const Experiment& e) const;
  // A Tier-2 ground made from its pool's seed; none when the pool is not
  // ready, or when the ground failed (then marked so).
  Result<std::optional<Made>> make_tier2(Experiment& e, Active& g);
  Status resume_ground(Experiment& e, Active& g);
  Status fill_backend();
  Status handle(BatchDone& done);
  Status commit(Experiment& e, Active& g, std::vector<proto::EvalResult> results,
                std::vector<std::string> workers);
  // Events and state changes of the steps committed so far; a failed
  // commit forgets the experiments whose steps it dropped (attach() reloads
  // them from the database) and returns the error.
  Status settle();
  // Waits until every pushed step is committed, then settle().
  Status sync_writes();
  void forget(const Experiment& e);
  // A failed commit (from the writer) forgets the experiments whose steps
  // it dropped; returns `failure` unchanged.
  Status forget_dropped(Status failure);
  Status fail(Experiment& e, Active& g, const std::string& why);
  Status end_if_done(Experiment& e);
  void emit(const Experiment& e, const Active* g, RunnerEvent::Kind kind, std::string message = {},
            const Pending* step = nullptr) const;

  Store& store_;
  EvalBackend& backend_;
  RunnerOptions options_;
  std::vector<std::unique_ptr<Experiment>> experiments_;
  std::map<std::uint64_t, std::pair<Experiment*, std::size_t>> in_flight_;  // key -> ground
  std::uint64_t next_key_ = 1;
  std::deque<Pending> pending_;  // by sequence number
  StepWriter writer_;            // declared last, destroyed first: it finishes writing before the rest goes
};

}  // namespace mg::coordinator
