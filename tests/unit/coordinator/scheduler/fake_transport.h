// Test doubles for the coordinator runtime: a deterministic stand-in
// evaluation, and an in-memory CoordinatorTransport whose fake workers
// answer batches in a seeded pseudo-random order, can be killed, and can
// announce themselves at any time.
#pragma once

#include <sys/eventfd.h>
#include <unistd.h>

#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <vector>

#include "coordinator/scheduler/transport.h"
#include "proto/digest.h"
#include "proto/idl/messages.h"
#include "proto/rng.h"

namespace mg::coordinator::testing {

// A pure function of (genome bytes, seed): fitness in [0, 1), invalid for
// genomes hashing to 0 mod 11, steps = 100 + hash mod 50.
inline proto::EvalResult fake_eval(const std::vector<std::uint8_t>& genome, std::uint64_t seed) {
  Digest d;
  d.bytes(genome.data(), genome.size()).u64(seed);
  const Digest128 h = d.finish();
  proto::EvalResult r;
  r.valid = h.low % 11 != 0;
  r.failure = r.valid ? proto::Failure::kNone : proto::Failure::kJointExplosion;
  r.fitness = r.valid ? static_cast<double>(h.high >> 11) / 9007199254740992.0 : 0.0;
  r.steps = static_cast<std::int64_t>(100 + h.low % 50);
  r.bodies = 3;
  r.state_digest = h;
  return r;
}

inline proto::BatchResult fake_answer(const proto::BatchAssignment& b) {
  proto::BatchResult r;
  r.worker_id = b.worker_id;
  r.session = b.session;
  r.batch_id = b.batch_id;
  r.attempt = b.attempt;
  r.ok = true;
  r.stand_in = b.stand_in;
  for (const proto::BatchTournament& t : b.tournaments) {
    for (const proto::BatchCreature& c : t.creatures) r.creatures.push_back({c.item, fake_eval(c.genome, t.env_seed)});
  }
  return r;
}

inline proto::WorkerStatus fake_status(const std::string& id, std::uint32_t capacity) {
  proto::WorkerStatus s;
  s.worker_id = id;
  s.name = id;
  s.processes = capacity;
  s.capacity = capacity;
  s.free_capacity = capacity;
  return s;
}

class FakeTransport : public CoordinatorTransport {
 public:
  explicit FakeTransport(std::uint64_t seed) : rng_(seed), fd_(eventfd(1, EFD_NONBLOCK)) {}
  ~FakeTransport() override { close(fd_); }
  FakeTransport(const FakeTransport&) = delete;
  FakeTransport& operator=(const FakeTransport&) = delete;

  // Always readable: the fake does its work inside take_events().
  int notify_fd() const override { return fd_; }

  void add_worker(const std::string& id, std::uint32_t capacity) {
    workers_[id].status = fake_status(id, capacity);
    events_.push_back(workers_[id].status);
  }
  // The worker vanishes with whatever it holds; the runtime hears of it.
  void kill_worker(const std::string& id) {
    workers_.erase(id);
    events_.push_back(WorkerLost{id});
  }
  std::size_t held(const std::string& id) const {
    auto it = workers_.find(id);
    return it == workers_.end() ? 0 : it->second.pending.size();
  }
  std::uint64_t sent() const { return sent_; }
  std::uint64_t sent_to(const std::string& id) const {
    auto it = sent_to_.find(id);
    return it == sent_to_.end() ? 0 : it->second;
  }
  std::size_t ground_statuses() const { return ground_statuses_; }

  Status take_events(std::vector<TransportEvent>& out) override {
    // Each worker with work answers one of its batches, picked at random.
    for (auto& [id, w] : workers_) {
      if (w.pending.empty() || rng_.below(3) == 0) continue;
      const std::size_t k = static_cast<std::size_t>(rng_.below(w.pending.size()));
      out.push_back(fake_answer(w.pending[k]));
      w.pending.erase(w.pending.begin() + static_cast<std::ptrdiff_t>(k));
    }
    for (auto& e : events_) out.push_back(std::move(e));
    events_.clear();
    return Status::ok();
  }

  Status send_batch(const proto::BatchAssignment& batch) override {
    auto it = workers_.find(batch.worker_id);
    if (it == workers_.end()) return Status::not_found("no worker " + batch.worker_id);
    it->second.pending.push_back(batch);
    ++sent_;
    ++sent_to_[batch.worker_id];
    return Status::ok();
  }

  Status publish_ground_status(const proto::GroundStatus&) override {
    ++ground_statuses_;
    return Status::ok();
  }
  Status publish_promotion(const proto::PromotionEvent& event) override {
    promotions_.push_back(event);
    return Status::ok();
  }
  const std::vector<proto::PromotionEvent>& promotions() const { return promotions_; }

 private:
  struct FakeWorker {
    proto::WorkerStatus status;
    std::deque<proto::BatchAssignment> pending;
  };
  Rng rng_;
  int fd_;
  std::map<std::string, FakeWorker> workers_;
  std::vector<TransportEvent> events_;
  std::uint64_t sent_ = 0;
  std::map<std::string, std::uint64_t> sent_to_;
  std::vector<proto::PromotionEvent> promotions_;
  std::size_t ground_statuses_ = 0;
};

}  // namespace mg::coordinator::testing
