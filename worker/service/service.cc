#include "worker/service/service.h"

#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>

#include "worker/service/stand_in.h"

namespace mg::worker {
namespace {

std::int64_t ns_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

std::string make_worker_id(const std::string& name, const std::string& host) {
  std::random_device source;
  const std::uint64_t nonce = (static_cast<std::uint64_t>(source()) << 32) ^ source();
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(nonce));
  return name + "." + host + "." + std::to_string(getpid()) + "." + hex;
}

WorkerService::WorkerService(WorkerTransport& transport, ProcessPool* pool, WorkerSettings settings)
    : transport_(transport), pool_(pool), settings_(std::move(settings)), rejections_(settings_.log) {
  MG_ASSERT(settings_.stand_in || pool_ != nullptr, "WorkerService: no evaluator processes");
  if (pool_ != nullptr) running_.resize(static_cast<std::size_t>(pool_->size()));
  if (settings_.capacity == 0) {
    settings_.capacity = static_cast<std::uint32_t>(pool_ != nullptr ? pool_->size() + 1 : 4);
  }
}

void WorkerService::log(const std::string& line) const {
  if (settings_.log) settings_.log(line);
}

proto::WorkerStatus WorkerService::status() const {
  proto::WorkerStatus s;
  s.worker_id = settings_.worker_id;
  s.name = settings_.name;
  s.host = settings_.host;
  s.pid = static_cast<std::uint32_t>(getpid());
  s.version = settings_.version;
  s.state = draining_ ? proto::WorkerState::kDraining : proto::WorkerState::kServing;
  s.stand_in = settings_.stand_in;
  s.processes = static_cast<std::uint32_t>(pool_ != nullptr ? pool_->alive() : 0);
  s.capacity = settings_.capacity;
  const auto in_hand = static_cast<std::uint32_t>(held_.size());
  s.free_capacity = in_hand < s.capacity ? s.capacity - in_hand : 0;
  for (const Held& h : held_) s.in_hand.push_back(h.batch.batch_id);
  s.batches_done = counters_.batches_done;
  s.creatures_done = counters_.creatures_done;
  return s;
}

Status WorkerService::publish(proto::BatchResult result) {
  result.worker_id = settings_.worker_id;
  ++counters_.batches_done;
  status_dirty_ = true;
  MG_RETURN_IF_ERROR(transport_.publish_result(result));
  if (settings_.log_batches) {
    log("published batch " + std::to_string(result.batch_id) + " attempt " + std::to_string(result.attempt) +
        (result.ok ? "" : " (error: " + result.error + ")"));
  }
  return Status::ok();
}

Status WorkerService::accept(IncomingBatch in) {
  using proto::Refusal;
  proto::BatchAssignment& b = in.batch;
  std::string problem;
  Refusal kind = Refusal::kMalformed;
  if (!in.problem.is_ok()) {
    problem = in.problem.message();
    if (b.protocol != proto::kRuntimeProtocol) {
      kind = Refusal::kProtocol;
    } else if (in.problem.code() == Status::Code::kOverBudget) {
      kind = Refusal::kOversized;
    }
  } else if (b.worker_id != settings_.worker_id) {
    kind = Refusal::kWrongWorker;
    problem = "worker_id: batch is for \"" + b.worker_id + "\", this is \"" + settings_.worker_id + "\"";
  } else if (b.stand_in != settings_.stand_in) {
    kind = Refusal::kModeMismatch;
    problem = b.stand_in ? "stand_in: a benchmark stand-in batch sent to a real worker"
                         : "stand_in: a real batch sent to a benchmark stand-in worker";
  }
  if (!problem.empty()) {
    ++counters_.batches_rejected;
    rejections_.refuse(proto::Incoming::kBatch, kind,
                       "batch " + std::to_string(b.batch_id) + " attempt " + std::to_string(b.attempt) + ": " + problem);
    return publish(proto::error_result(b, settings_.worker_id, problem));
  }
  if (draining_) {
    ++counters_.batches_dropped;
    return Status::ok();
  }
  if (settings_.stand_in) {
    proto::BatchResult r;
    r.session = b.session;
    r.batch_id = b.batch_id;
    r.attempt = b.attempt;
    r.ok = true;
    r.stand_in = true;
    for (const proto::BatchTournament& t : b.tournaments) {
      for (const proto::BatchCreature& c : t.creatures) {
        r.creatures.push_back({c.item, stand_in_result(c.genome, t.env_seed)});
      }
    }
    counters_.creatures_done += r.creatures.size();
    return publish(std::move(r));
  }
  Held& h = held_.emplace_back();
  h.received = Clock::now();
  for (std::size_t t = 0; t < b.tournaments.size(); ++t) {
    for (std::size_t c = 0; c < b.tournaments[t].creatures.size(); ++c) h.slots.push_back({t, c});
  }
  h.results.resize(h.slots.size());
  h.batch = std::move(b);
  status_dirty_ = true;
  if (settings_.log_batches) {
    log("accepted batch " + std::to_string(h.batch.batch_id) + " attempt " + std::to_string(h.batch.attempt) +
        " (" + std::to_string(h.slots.size()) + " creatures)");
  }
  return Status::ok();
}

void WorkerService::start_work() {
  for (int p = 0; p < pool_->size(); ++p) {
    if (!pool_->is_alive(p) || pool_->is_busy(p)) continue;
    Held* next = nullptr;
    for (Held& h : held_) {
      if (h.error.empty() && h.next < h.slots.size()) {
        next = &h;
        break;
      }
    }
    if (next == nullptr) return;
    const std::size_t slot = next->next++;
    const Slot& s = next->slots[slot];
    const proto::BatchTournament& t = next->batch.tournaments[s.tournament];
    const proto::BatchCreature& c = t.creatures[s.creature];
    EvalJob job{next->batch.settings, t.env_seed, c.genome};
    const Status st = pool_->submit(p, job);
    if (!st.is_ok()) {
      next->error = st.message();
      log(st.message());
      continue;
    }
    ++next->running;
    running_[static_cast<std::size_t>(p)] = {next, slot, Clock::now()};
  }
}

Status WorkerService::collect(int p) {
  Running& run = running_[static_cast<std::size_t>(p)];
  Held& h = *run.held;
  auto r = pool_->collect(p);
  --h.running;
  h.eval_ns += ns_since(run.started);
  if (!r.ok()) {
    const std::string what = r.status().message() + " (batch " + std::to_string(h.batch.batch_id) +
                             ", item " + std::to_string(h.batch.tournaments[h.slots[run.slot].tournament]
                                                            .creatures[h.slots[run.slot].creature].item) + ")";
    log(what);
    if (h.error.empty()) h.error = what;
  } else {
    const Slot& s = h.slots[run.slot];
    proto::EvalResult er = std::move(r).value();
    er.detail = proto::truncate_detail(er.detail);
    h.results[run.slot] = {h.batch.tournaments[s.tournament].creatures[s.creature].item, std::move(er)};
    ++h.finished;
  }
  run = {};
  return Status::ok();
}

Status WorkerService::finish_ready() {
  for (auto it = held_.begin(); it != held_.end();) {
    Held& h = *it;
    const bool complete = h.error.empty() ? h.finished == h.slots.size() : h.running == 0;
    if (!complete) {
      ++it;
      continue;
    }
    proto::BatchResult r;
    if (h.error.empty()) {
      r.session = h.batch.session;
      r.batch_id = h.batch.batch_id;
      r.attempt = h.batch.attempt;
      r.ok = true;
      r.creatures = std::move(h.results);
      counters_.creatures_done += r.creatures.size();
    } else {
      r = proto::error_result(h.batch, settings_.worker_id, h.error);
      ++counters_.batches_failed;
    }
    r.wall_ns = ns_since(h.received);
    r.eval_ns = h.eval_ns;
    it = held_.erase(it);
    MG_RETURN_IF_ERROR(publish(std::move(r)));
  }
  return Status::ok();
}

Status WorkerService::run(int stop_fd) {
  Clock::time_point drain_deadline{};
  std::vector<IncomingBatch> incoming;
  std::vector<pollfd> fds;
  for (;;) {
    if (status_dirty_) {
      MG_RETURN_IF_ERROR(transport_.publish_status(status()));
      status_dirty_ = false;
    }
    if (draining_ && held_.empty()) break;
    int timeout_ms = 1000;
    if (draining_) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(drain_deadline - Clock::now()).count();
      if (left <= 0) {
        log("drain timeout: abandoning " + std::to_string(held_.size()) + " batches");
        break;
      }
      timeout_ms = static_cast<int>(std::min<long long>(left, timeout_ms));
    }
    fds.clear();
    fds.push_back({transport_.notify_fd(), POLLIN, 0});
    fds.push_back({stop_fd, POLLIN, 0});
    const std::size_t first_proc = fds.size();
    if (pool_ != nullptr) {
      for (int p = 0; p < pool_->size(); ++p) {
        fds.push_back({pool_->is_alive(p) && pool_->is_busy(p) ? pool_->fd(p) : -1, POLLIN, 0});
      }
    }
    if (poll(fds.data(), fds.size(), timeout_ms) < 0 && errno != EINTR) {
      return Status::internal(std::string("poll: ") + std::strerror(errno));
    }
    if ((fds[1].revents & (POLLIN | POLLHUP)) != 0) {
      char sink[1024];
      (void)!read(stop_fd, sink, sizeof sink);
      if (draining_) {
        log("second stop request: abandoning " + std::to_string(held_.size()) + " batches");
        break;
      }
      draining_ = true;
      status_dirty_ = true;
      drain_deadline = Clock::now() + std::chrono::milliseconds(static_cast<long long>(settings_.drain_timeout_s * 1000.0));
      log("stop requested: draining " + std::to_string(held_.size()) + " batches");
    }
    if (pool_ != nullptr) {
      for (int p = 0; p < pool_->size(); ++p) {
        const pollfd& f = fds[first_proc + static_cast<std::size_t>(p)];
        if (f.fd >= 0 && (f.revents & (POLLIN | POLLHUP | POLLERR)) != 0) MG_RETURN_IF_ERROR(collect(p));
      }
    }
    incoming.clear();
    MG_RETURN_IF_ERROR(transport_.take_batches(incoming));
    for (IncomingBatch& in : incoming) MG_RETURN_IF_ERROR(accept(std::move(in)));
    if (pool_ != nullptr) {
      start_work();
      MG_RETURN_IF_ERROR(finish_ready());
      if (pool_->alive() == 0) {
        (void)transport_.withdraw_status(status());
        return Status::internal("every evaluator process has died");
      }
    }
  }
  counters_.batches_dropped += held_.size();
  held_.clear();
  draining_ = true;
  return transport_.withdraw_status(status());
}

}  // namespace mg::worker
