// The experiment runner's EvalBackend (coordinator/experiment/backend.h)
// over the distributed runtime: each submitted step is a round of its own
// job in the scheduler (so the steps in flight, one per ground, share the
// workers fairly), cut at its tournaments; collect() turns the runtime
// until steps complete.
//
// Flow control: the runner may submit while fewer batches wait unissued
// than queue_factor times the workers' total capacity (at least
// min_queued_batches), so workers never starve between rounds and the
// coordinator never holds an unbounded queue.
//
// Thread rules: one thread, the runner's.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <vector>

#include "coordinator/experiment/backend.h"
#include "coordinator/scheduler/runtime.h"

namespace mg::coordinator {

struct RuntimeBackendSettings {
  std::size_t min_queued_batches = 4;
  double queue_factor = 2.0;
  int stop_fd = -1;  // readable: collect() returns at once (the caller checks its stop condition)
};

class RuntimeBackend : public EvalBackend {
 public:
  // REQUIRES: `runtime` outlives the backend.
  RuntimeBackend(Runtime& runtime, RuntimeBackendSettings settings = {});
  ~RuntimeBackend() override;
  RuntimeBackend(const RuntimeBackend&) = delete;
  RuntimeBackend& operator=(const RuntimeBackend&) = delete;

  std::size_t free_slots() const override;
  // Errors: a malformed plan (batching.h), nothing queued.
  Status submit(std::uint64_t key, RoundPlan& plan) override;
  // Errors: the transport failed.
  Result<std::vector<BatchDone>> collect(std::chrono::milliseconds max_wait) override;
  void discard(std::uint64_t key) override;
  // kStandIn when the scheduler runs the benchmark stand-in mode.
  EvaluationMode evaluation() const override;

  std::size_t in_flight() const { return jobs_.size(); }

 private:
  Runtime& runtime_;
  RuntimeBackendSettings settings_;
  std::map<std::uint64_t, JobId> jobs_;  // key -> job
  std::vector<BatchDone> done_;
};

}  // namespace mg::coordinator
