#include "coordinator/experiment/runner.h"

#include <algorithm>
#include <atomic>
#include <limits>
#include <sstream>
#include <system_error>
#include <thread>

#include "coordinator/evolution/vision_list.h"
#include "coordinator/experiment/pools.h"

namespace mg::coordinator {
namespace {

bool ended(GroundStage s) {
  return s == GroundStage::kFinished || s == GroundStage::kFailed || s == GroundStage::kCancelled;
}

Status corrupt(const std::string& path, std::string_view table, std::int64_t row, const std::string& message) {
  return Status::corruption(path + ": " + std::string(table) + " row " + std::to_string(row) + ": " + message);
}

// Ground::create of each spec, on up to one thread per core.
std::vector<Result<Ground>> create_grounds(const std::vector<GroundSpec>& specs) {
  std::vector<std::optional<Result<Ground>>> made(specs.size());
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t i = next++; i < specs.size(); i = next++) made[i].emplace(Ground::create(specs[i]));
  };
  const std::size_t threads = std::min<std::size_t>(specs.size(), std::max(1U, std::thread::hardware_concurrency()));
  std::vector<std::thread> helpers;
  for (std::size_t t = 1; t < threads; ++t) {
    try {
      helpers.emplace_back(work);
    } catch (const std::system_error&) {
      break;  // no more threads: the ones running do the rest
    }
  }
  work();
  for (std::thread& t : helpers) t.join();
  std::vector<Result<Ground>> out;
  out.reserve(specs.size());
  for (auto& m : made) out.push_back(std::move(*m));
  return out;
}

}  // namespace

struct Runner::Active {
  GroundInstance inst;
  std::size_t index = 0;                 // position in Experiment::grounds
  GroundRow row;
  std::optional<std::int64_t> source_pool;
  std::optional<std::int64_t> promotion_pool;
  std::optional<Ground> ground;
  std::optional<RoundPlan> plan;         // in flight
  std::uint64_t key = 0;
  int failures = 0;                      // failed batches of the current step
  std::int64_t assigned = 0;             // evaluations committed + in flight

  const GroundDef& def(const Topology& t) const { return t.grounds[static_cast<std::size_t>(inst.ground)]; }
  bool runnable() const {
    return row.status == GroundStage::kRunning && ground && !plan && !ground->finished();
  }
};

struct Runner::Experiment {
  ExperimentRow row;
  Topology topology;
  std::vector<Active> grounds;  // instance order
  std::int64_t assigned = 0;
  std::int64_t committed_here = 0;
  bool dirty = true;            // a ground ended or the experiment was loaded: look for ready grounds
  bool capped = false;          // a ground could not start for max_running_grounds
  bool running() const { return row.status == ExperimentStage::kRunning; }
};

struct Runner::Pending {
  std::uint64_t seq = 0;         // StepWriter sequence number
  Experiment* experiment = nullptr;
  std::size_t ground = 0;        // in Experiment::grounds
  std::int64_t tournaments = 0;  // done after the step
  std::int64_t evaluations = 0;
  PopulationStats stats;         // after the step
  bool finished = false;
  std::string finish_message;    // kGroundFinished
};

Runner::Runner(Store& store, EvalBackend& backend, RunnerOptions options)
    : store_(store), backend_(backend), options_(std::move(options)), writer_(store, options_.commit_queue) {}

Runner::~Runner() = default;

Result<std::int64_t> Runner::submit(const Topology& topology) {
  auto id = store_.create_experiment(topology, backend_.evaluation());
  MG_RETURN_IF_ERROR(id);
  MG_RETURN_IF_ERROR(attach(*id));
  return *id;
}

Status Runner::attach(std::int64_t id) {
  for (const auto& e : experiments_) {
    if (e->row.id == id) return Status::ok();
  }
  auto row = store_.experiment(id);
  MG_RETURN_IF_ERROR(row);
  if (row->evaluation != backend_.evaluation()) {
    return Status::invalid_argument(
        "experiment " + std::to_string(id) + " (" + row->name + ") is evaluated in " +
        std::string(evaluation_mode_name(row->evaluation)) + " mode and this coordinator evaluates in " +
        std::string(evaluation_mode_name(backend_.evaluation())) +
        " mode; an experiment is only continued in its own mode (--bench-stand-in)");
  }
  auto e = std::make_unique<Experiment>();
  e->row = std::move(row).value();
  auto topology = parse_topology(e->row.topology, e->row.topology_file);
  if (!topology.ok()) return corrupt(store_.path(), "experiments", id, "topology: " + topology.status().message());
  e->topology = std::move(topology).value();

  auto pools = store_.pools(id);
  MG_RETURN_IF_ERROR(pools);
  if (pools->size() != e->topology.pools.size()) {
    return corrupt(store_.path(), "experiments", id, "has " + std::to_string(pools->size()) + " pools, its topology " +
                                          std::to_string(e->topology.pools.size()));
  }
  auto pool_id = [&](const std::string& name) -> std::optional<std::int64_t> {
    for (const PoolRow& p : *pools) {
      if (p.name == name) return p.id;
    }
    return std::nullopt;
  };
  auto rows = store_.grounds(id);
  MG_RETURN_IF_ERROR(rows);
  const std::vector<GroundInstance> instances = expand_instances(e->topology);
  if (rows->size() != instances.size()) {
    return corrupt(store_.path(), "experiments", id, "has " + std::to_string(rows->size()) + " grounds, its topology " +
                                          std::to_string(instances.size()) + " ground instances");
  }
  for (std::size_t i = 0; i < instances.size(); ++i) {
    const GroundRow& r = (*rows)[i];
    const GroundInstance& inst = instances[i];
    if (r.ground_index != inst.ground || r.replica != inst.replica || r.seed != inst.seed) {
      return corrupt(store_.path(), "grounds", r.id, "ground " + std::to_string(r.ground_index) + " replica " +
                                          std::to_string(r.replica) + " does not match the topology's instance " +
                                          inst.label);
    }
    Active g;
    g.inst = inst;
    g.index = i;
    g.row = r;
    g.assigned = r.evaluations;
    const GroundDef& def = g.def(e->topology);
    if (!def.source_pool.empty()) g.source_pool = pool_id(def.source_pool);
    if (!def.promotion.pool.empty()) g.promotion_pool = pool_id(def.promotion.pool);
    if ((!def.source_pool.empty() && !g.source_pool) || (!def.promotion.pool.empty() && !g.promotion_pool)) {
      return corrupt(store_.path(), "grounds", r.id, "refers to a pool the experiment does not have");
    }
    e->assigned += g.assigned;
    e->grounds.push_back(std::move(g));
  }
  if (e->running()) {
    for (Active& g : e->grounds) {
      if (g.row.status == GroundStage::kRunning) MG_RETURN_IF_ERROR(resume_ground(*e, g));
    }
  }
  experiments_.push_back(std::move(e));
  return end_if_done(*experiments_.back());
}

Status Runner::resume_ground(Experiment& e, Active& g) {
  auto stored = store_.ground_state(g.row.id);
  MG_RETURN_IF_ERROR(stored);
  if (!*stored) return corrupt(store_.path(), "grounds", g.row.id, "running, but ground_states has no row for it");
  if ((*stored)->step != g.row.steps) {
    return corrupt(store_.path(), "ground_states", g.row.id, "step " + std::to_string((*stored)->step) + ", the ground row says " +
                                                  std::to_string(g.row.steps));
  }
  auto ground = Ground::resume(instance_spec(e.topology, g.inst), std::move((*stored)->state));
  if (!ground.ok()) return corrupt(store_.path(), "ground_states", g.row.id, ground.status().message());
  if (ground->finished()) return corrupt(store_.path(), "grounds", g.row.id, "running, but its stored state is finished");
  g.ground.emplace(std::move(ground).value());
  return Status::ok();
}

// A ground made and not yet stored (start_waiting).
struct Runner::Made {
  Active* active = nullptr;
  Ground ground;
  std::optional<std::int64_t> seed_promotion;
  std::string how;  // kGroundStarted's message
};

Result<std::optional<Runner::Made>> Runner::make_tier2(Experiment& e, Active& g) {
  const GroundDef& def = g.def(e.topology);
  auto promotions = store_.promotions(e.row.id);
  MG_RETURN_IF_ERROR(promotions);
  std::vector<PoolFiller> fillers;
  for (const Active& f : e.grounds) {
    if (f.promotion_pool != g.source_pool) continue;
    PoolFiller pf;
    pf.ended = ended(f.row.status);
    for (const PromotionRow& p : *promotions) {
      if (p.ground_id == f.row.id && p.pool_id == *g.source_pool) pf.members.push_back(p);
    }
    fillers.push_back(std::move(pf));
  }
  const PoolReadiness ready = pool_readiness(*e.topology.find_pool(def.source_pool), fillers);
  if (!ready.ready) return std::optional<Made>();
  if (ready.members.empty()) {
    MG_RETURN_IF_ERROR(fail(e, g, "pool \"" + def.source_pool + "\" is empty: the grounds filling it promoted nobody"));
    return std::optional<Made>();
  }
  const PromotionRow& member = ready.members[choose_seed_member(seed_draw_seed(e.topology, g.inst), ready.members.size())];
  auto seed = store_.genome(member.ground_id, member.individual);
  MG_RETURN_IF_ERROR(seed);
  std::string source_label;
  for (const Active& f : e.grounds) {
    if (f.row.id == member.ground_id) source_label = f.inst.label;
  }
  auto made = Ground::create_from_seed(instance_spec(e.topology, g.inst), *seed);
  if (!made.ok()) {
    MG_RETURN_IF_ERROR(fail(e, g, made.status().message()));
    return std::optional<Made>();
  }
  // The user-facing id, as status and the summary print it.
  std::string how = "tier 2, seed #" + std::to_string(member.individual_id) + " of " + source_label + " (rank " +
                    std::to_string(member.rank) + ") from pool " + def.source_pool;
  if (const auto& infusion = made->infusion(); infusion && !infusion->neurons.empty()) {
    how += ", vision " + format_vision_list(made->spec().vision) + ": " + std::to_string(infusion->links) +
           " links, " + std::to_string(infusion->linked_children.size()) + " children linked, " +
           std::to_string(infusion->skipped_children.size()) + " left out";
  }
  return std::optional<Made>(Made{&g, std::move(made).value(), member.id, std::move(how)});
}

std::size_t Runner::running_grounds() const {
  std::size_t n = 0;
  for (const auto& e : experiments_) {
    for (const Active& g : e->grounds) n += g.ground ? 1 : 0;
  }
  return n;
}

std::size_t Runner::start_room() const {
  const std::size_t cap = options_.max_running_grounds;
  if (cap == 0) return std::numeric_limits<std::size_t>::max();
  const std::size_t running = running_grounds();
  return running < cap ? cap - running : 0;
}

bool Runner::wants_start(const Experiment& e) const {
  return e.running() && (e.dirty || (e.capped && start_room() > 0));
}

std::vector<Runner::Active*> Runner::start_order(Experiment& e, std::size_t room) const {
  std::vector<Active*> waiting;
  for (Active& g : e.grounds) {
    if (g.row.status == GroundStage::kWaiting) waiting.push_back(&g);
  }
  if (waiting.size() > room) {
    std::stable_partition(waiting.begin(), waiting.end(),
                          [&](const Active* g) { return !g->def(e.topology).promotion.pool.empty(); });
  }
  return waiting;
}

Status Runner::start_waiting(Experiment& e) {
  e.dirty = false;
  e.capped = false;
  std::size_t room = start_room();
  const std::vector<Active*> waiting = start_order(e, room);
  // Tier-1 grounds depend on their spec alone: they are made together, on
  // the machine's cores (each the same as when made alone).
  std::vector<Active*> tier1;
  std::vector<GroundSpec> specs;
  for (Active* g : waiting) {
    if (g->def(e.topology).tier == 1 && tier1.size() < room) {
      tier1.push_back(g);
      specs.push_back(instance_spec(e.topology, g->inst));
    }
  }
  std::vector<Result<Ground>> tier1_made = create_grounds(specs);
  room -= tier1.size();
  std::vector<Made> made;
  for (Active* w : waiting) {
    Active& g = *w;
    if (!e.running()) break;
    if (g.row.status != GroundStage::kWaiting) continue;
    if (g.def(e.topology).tier == 1) {
      const auto at = static_cast<std::size_t>(std::find(tier1.begin(), tier1.end(), &g) - tier1.begin());
      if (at == tier1.size()) {
        e.capped = true;
        continue;
      }
      Result<Ground>& r = tier1_made[at];
      if (!r.ok()) {
        MG_RETURN_IF_ERROR(fail(e, g, r.status().message()));
        continue;
      }
      made.push_back(Made{&g, std::move(r).value(), std::nullopt, "tier 1, random genotypes"});
    } else if (room == 0) {
      e.capped = true;
    } else {
      auto m = make_tier2(e, g);
      MG_RETURN_IF_ERROR(m);
      if (*m) {
        made.push_back(std::move(**m));
        --room;
      }
    }
  }
  if (made.empty()) return Status::ok();
  // One transaction for all of them.
  std::vector<GroundStart> starts;
  starts.reserve(made.size());
  for (const Made& m : made) {
    starts.push_back({m.active->row.id, &m.ground.state(), m.seed_promotion, m.ground.encoded_population()});
  }
  MG_RETURN_IF_ERROR(store_.start_grounds(starts));
  for (Made& m : made) {
    Active& g = *m.active;
    g.row.status = GroundStage::kRunning;
    g.row.seed_promotion = m.seed_promotion;
    g.ground.emplace(std::move(m.ground));
    emit(e, &g, RunnerEvent::Kind::kGroundStarted, m.how);
  }
  return Status::ok();
}

Status Runner::fill_backend() {
  while (backend_.free_slots() > 0) {
    Experiment* best_e = nullptr;
    Active* best_g = nullptr;
    for (const auto& e : experiments_) {
      if (!e->running()) continue;
      if (best_e != nullptr && e->assigned >= best_e->assigned) continue;
      Active* pick = nullptr;
      for (Active& g : e->grounds) {
        if (g.runnable() && (pick == nullptr || g.assigned < pick->assigned)) pick = &g;
      }
      if (pick != nullptr) {
        best_e = e.get();
        best_g = pick;
      }
    }
    if (best_g == nullptr) return Status::ok();
    RoundPlan plan = best_g->ground->plan();
    const std::uint64_t key = next_key_++;
    MG_RETURN_IF_ERROR(backend_.submit(key, plan));
    const auto n = static_cast<std::int64_t>(plan.slots.size());
    best_g->plan = std::move(plan);
    best_g->key = key;
    best_g->assigned += n;
    best_e->assigned += n;
    in_flight_[key] = {best_e, best_g->index};
  }
  return Status::ok();
}

Status Runner::handle(BatchDone& done) {
  auto it = in_flight_.find(done.key);
  if (it == in_flight_.end()) return Status::ok();  // discarded
  Experiment& e = *it->second.first;
  Active& g = e.grounds[it->second.second];
  in_flight_.erase(it);
  const auto n = static_cast<std::int64_t>(g.plan->slots.size());
  std::string problem;
  if (!done.results.ok()) {
    problem = done.results.status().message();
  } else if (done.results->size() != g.plan->slots.size()) {
    problem = "the backend returned " + std::to_string(done.results->size()) + " results for " +
              std::to_string(n) + " evaluations";
  }
  if (problem.empty()) return commit(e, g, std::move(done.results).value(), std::move(done.workers));
  g.plan.reset();
  g.assigned -= n;
  e.assigned -= n;
  if (++g.failures > options_.max_batch_retries) {
    return fail(e, g, "step " + std::to_string(g.row.steps + 1) + " could not be evaluated (" +
                          std::to_string(g.failures) + " attempts): " + problem);
  }
  return Status::ok();  // planned and submitted again by the next fill_backend()
}

Status Runner::commit(Experiment& e, Active& g, std::vector<proto::EvalResult> results,
                      std::vector<std::string> workers) {
  RoundPlan plan = std::move(*g.plan);
  g.plan.reset();
  auto outcome = g.ground->apply(plan, results);
  if (!outcome.ok()) return fail(e, g, "applying step " + std::to_string(g.row.steps + 1) + ": " +
                                           outcome.status().message());
  const GroundDef& def = g.def(e.topology);
  Pending p;
  p.seq = writer_.pushed();
  p.experiment = &e;
  p.ground = g.index;
  p.tournaments = g.ground->state().tournaments;
  p.evaluations = static_cast<std::int64_t>(results.size());
  p.stats = outcome->stats;
  p.finished = g.ground->finished();
  auto rec = step_record(g.row.id, g.row.steps + 1, *g.ground, std::move(plan), std::move(results),
                         std::move(outcome).value());
  if (!rec.ok()) {
    forget(e);  // the ground in memory is a step ahead of the database
    return rec.status();
  }
  rec->workers = std::move(workers);
  if (p.finished) {
    std::ostringstream msg;
    if (g.promotion_pool) {
      rec->promotions = select_promotions(g.ground->state(), def.promotion, *g.promotion_pool);
      msg << rec->promotions.size() << " promoted into pool " << def.promotion.pool;
      if (!rec->promotions.empty()) msg << " (best " << rec->promotions.front().fitness << ")";
    } else {
      msg << "no promotion rule";
    }
    p.finish_message = msg.str();
  }
  // The ground in memory moves on now; its events wait for the commit.
  g.failures = 0;
  g.row.steps = rec->step;
  g.row.tournaments_done = p.tournaments;
  g.row.evaluations += p.evaluations;
  pending_.push_back(std::move(p));
  return forget_dropped(writer_.push(std::move(rec).value()));
}

Status Runner::forget_dropped(Status failure) {
  if (failure.is_ok()) return failure;
  // Every experiment with a dropped step is a step (or more) ahead of the
  // database: forget it, so that attach() reloads it from its last commit.
  std::vector<const Experiment*> dropped;
  for (const Pending& p : pending_) {
    if (p.seq >= writer_.dropped_from() &&
        std::find(dropped.begin(), dropped.end(), p.experiment) == dropped.end()) {
      dropped.push_back(p.experiment);
    }
  }
  for (const Experiment* e : dropped) forget(*e);
  return failure;
}

void Runner::forget(const Experiment& e) {
  for (auto k = in_flight_.begin(); k != in_flight_.end();) {
    if (k->second.first == &e) {
      backend_.discard(k->first);
      k = in_flight_.erase(k);
    } else {
      ++k;
    }
  }
  pending_.erase(std::remove_if(pending_.begin(), pending_.end(), [&](const Pending& p) { return p.experiment == &e; }),
                 pending_.end());
  for (auto x = experiments_.begin(); x != experiments_.end(); ++x) {
    if (x->get() == &e) {
      experiments_.erase(x);
      break;
    }
  }
}

Status Runner::settle() {
  const Status failure = forget_dropped(writer_.take_failure());
  const std::uint64_t committed = writer_.committed();
  while (!pending_.empty() && pending_.front().seq < committed) {
    const Pending p = std::move(pending_.front());
    pending_.pop_front();
    Experiment& e = *p.experiment;
    Active& g = e.grounds[p.ground];
    e.committed_here += p.evaluations;
    emit(e, &g, RunnerEvent::Kind::kStepCommitted, {}, &p);
    if (!p.finished) continue;
    g.row.status = GroundStage::kFinished;
    emit(e, &g, RunnerEvent::Kind::kGroundFinished, p.finish_message, &p);
    g.ground.reset();  // its state lives in the store now
    e.dirty = true;
    MG_RETURN_IF_ERROR(end_if_done(e));
  }
  return failure;
}

Status Runner::sync_writes() {
  const Status drained = forget_dropped(writer_.drain());
  const Status settled = settle();
  return drained.is_ok() ? settled : drained;
}

Status Runner::fail(Experiment& e, Active& g, const std::string& why) {
  // The ground's earlier steps are committed first (a failed ground takes
  // no more steps).
  MG_RETURN_IF_ERROR(sync_writes());
  if (g.plan) {
    backend_.discard(g.key);
    in_flight_.erase(g.key);
    g.plan.reset();
  }
  MG_RETURN_IF_ERROR(store_.fail_ground(g.row.id, why));
  g.row.status = GroundStage::kFailed;
  g.row.error = why;
  g.ground.reset();
  e.dirty = true;
  emit(e, &g, RunnerEvent::Kind::kGroundFailed, why);
  return end_if_done(e);
}

Status Runner::end_if_done(Experiment& e) {
  if (!e.running()) return Status::ok();
  int failed = 0;
  std::string first_error;
  for (const Active& g : e.grounds) {
    if (!ended(g.row.status)) return Status::ok();
    if (g.row.status == GroundStage::kFailed) {
      if (failed++ == 0) first_error = g.inst.label + ": " + g.row.error;
    }
  }
  const ExperimentStage stage = failed > 0 ? ExperimentStage::kFailed : ExperimentStage::kFinished;
  const std::string error = failed > 0 ? std::to_string(failed) + " ground(s) failed; first: " + first_error : "";
  MG_RETURN_IF_ERROR(store_.set_experiment_status(e.row.id, stage, error));
  e.row.status = stage;
  e.row.error = error;
  emit(e, nullptr, RunnerEvent::Kind::kExperimentFinished, std::string(status_name(stage)));
  return Status::ok();
}

Status Runner::cancel(std::int64_t id) {
  MG_RETURN_IF_ERROR(sync_writes());
  auto row = store_.experiment(id);
  MG_RETURN_IF_ERROR(row);
  if (row->status != ExperimentStage::kRunning) {
    return Status::invalid_argument("experiment " + std::to_string(id) + " has already ended (" +
                                    std::string(status_name(row->status)) + ")");
  }
  for (auto k = in_flight_.begin(); k != in_flight_.end();) {
    if (k->second.first->row.id == id) {
      Active& g = k->second.first->grounds[k->second.second];
      backend_.discard(k->first);
      g.plan.reset();
      k = in_flight_.erase(k);
    } else {
      ++k;
    }
  }
  MG_RETURN_IF_ERROR(store_.cancel_experiment(id));
  for (const auto& e : experiments_) {
    if (e->row.id != id || !e->running()) continue;
    e->row.status = ExperimentStage::kCancelled;
    for (Active& g : e->grounds) {
      if (!ended(g.row.status)) g.row.status = GroundStage::kCancelled;
      g.ground.reset();
    }
    emit(*e, nullptr, RunnerEvent::Kind::kExperimentFinished, "cancelled");
  }
  return Status::ok();
}

Result<bool> Runner::poll() {
  MG_RETURN_IF_ERROR(settle());
  for (std::size_t i = 0; i < experiments_.size(); ++i) {
    Experiment& e = *experiments_[i];
    if (wants_start(e)) MG_RETURN_IF_ERROR(start_waiting(e));
  }
  MG_RETURN_IF_ERROR(fill_backend());
  if (in_flight_.empty()) {
    if (!has_work()) return false;
    if (!pending_.empty()) {  // only commits to wait for
      writer_.wait_for_commit(pending_.front().seq, options_.collect_wait);
      MG_RETURN_IF_ERROR(settle());
      return has_work();
    }
    bool runnable = false;  // but the backend has no free slot yet: wait in collect()
    for (const auto& e : experiments_) {
      if (e->dirty || wants_start(*e)) return true;  // something ended just now: look again next pass
      for (const Active& g : e->grounds) runnable = runnable || (e->running() && g.runnable());
    }
    if (!runnable) return Status::internal("runner: experiments are running but no ground can advance");
  }
  auto done = backend_.collect(options_.collect_wait);
  MG_RETURN_IF_ERROR(done);
  for (BatchDone& d : *done) MG_RETURN_IF_ERROR(handle(d));
  MG_RETURN_IF_ERROR(settle());
  return has_work();
}

Status Runner::run(const std::function<bool()>& stop) {
  for (;;) {
    auto more = poll();
    MG_RETURN_IF_ERROR(more);
    if (!*more || (stop && stop())) return sync_writes();
  }
}

bool Runner::has_work() const {
  for (const auto& e : experiments_) {
    if (e->running()) return true;
  }
  return false;
}

std::int64_t Runner::evaluations_committed(std::int64_t experiment) const {
  for (const auto& e : experiments_) {
    if (e->row.id == experiment) return e->committed_here;
  }
  return 0;
}

void Runner::emit(const Experiment& e, const Active* g, RunnerEvent::Kind kind, std::string message,
                  const Pending* step) const {
  if (!options_.on_event) return;
  RunnerEvent ev;
  ev.kind = kind;
  ev.experiment = e.row.id;
  ev.experiment_name = e.row.name;
  if (g != nullptr) {
    ev.ground = g->inst.label;
    ev.total_tournaments = g->def(e.topology).spec.tournaments;
    if (step != nullptr) {
      ev.tournaments = step->tournaments;
      ev.stats = step->stats;
    } else {
      ev.tournaments = g->row.tournaments_done;
      if (g->ground) ev.stats = population_stats(g->ground->state());
    }
  }
  ev.message = std::move(message);
  options_.on_event(ev);
}

}  // namespace mg::coordinator
