#include "proto/idl/wire.h"

#include <cmath>
#include <cstring>
#include <string>
#include <string_view>

#include "proto/utf8.h"
#include "proto/worker_name.h"

namespace mg::proto::wire {
namespace {

// The IDL mirrors these structs field for field (batch.idl). A field added
// to one of them must be added to batch.idl and to the conversions below;
// these checks make the build say so.
static_assert(sizeof(SettleSpec) == 5 * sizeof(double), "SettleSpec changed: update batch.idl and wire.cc");
static_assert(sizeof(LightSpec) == 6 * sizeof(double), "LightSpec changed: update batch.idl and wire.cc");
static_assert(sizeof(TaskSpec) == 2 * sizeof(double) + sizeof(SettleSpec) + sizeof(LightSpec),
              "TaskSpec changed: update batch.idl and wire.cc");
static_assert(sizeof(PhysicsSettings) == 120, "PhysicsSettings changed: update batch.idl and wire.cc");
static_assert(sizeof(GenomeBudget) == 8 * sizeof(int), "GenomeBudget changed: update batch.idl and wire.cc");

char* c_str(const std::string& s) { return const_cast<char*>(s.c_str()); }
std::string str(const char* s) { return s != nullptr ? std::string(s) : std::string(); }

template <typename Seq>
bool seq_ok(const Seq& seq) {
  return seq._length == 0 || seq._buffer != nullptr;
}

Status corrupt(const std::string& field, const std::string& what) {
  return Status::corruption(field + ": " + what);
}

// `text` of a received sample is well-formed UTF-8 (proto/utf8.h): what is
// not would break every text and JSON form that shows it.
Status check_text(const std::string& field, std::string_view text) {
  if (const auto at = first_invalid_utf8(text)) {
    return corrupt(field, "not UTF-8 (byte " + std::to_string(*at) + " of " + std::to_string(text.size()) + ")");
  }
  return Status::ok();
}

// A string field of a received sample: copied, and checked by check_text.
Status read_text(const char* s, const std::string& field, std::string& out) {
  out = str(s);
  return check_text(field, out);
}

mg_idl_TaskSpec task_to_wire(const TaskSpec& t) {
  mg_idl_TaskSpec w{};
  w.kind = static_cast<std::uint8_t>(t.kind);
  w.eval_seconds = t.eval_seconds;
  w.settle = {t.settle.min_s, t.settle.max_s, t.settle.rest_speed, t.settle.rest_angular_speed,
              t.settle.rest_time_s};
  w.light = {t.light.start_distance_m, t.light.height_m, t.light.sensing_radius_m,
             t.light.angles_beyond_radius, t.light.relocation_period_s};
  return w;
}

// The LightSpec fields past the @final LightSpec of batch.idl.
mg_idl_LightOptions light_options_to_wire(const LightSpec& l) {
  mg_idl_LightOptions w{};
  w.trials = l.trials;
  w.distance = static_cast<std::uint8_t>(l.distance);
  w.alpha_range = static_cast<std::uint8_t>(l.alpha_range);
  w.beta_signed = l.beta_signed;
  return w;
}

Status light_options_from_wire(const mg_idl_LightOptions& w, LightSpec& l) {
  if (w.trials < 1 || w.trials > kMaxLightTrials) {
    return Status::invalid_argument("task.light.trials: must lie in [1, " + std::to_string(kMaxLightTrials) +
                                    "], got " + std::to_string(w.trials));
  }
  if (w.distance > static_cast<std::uint8_t>(DistanceReading::kInverse)) {
    return corrupt("task.light.distance", "unknown distance reading " + std::to_string(w.distance));
  }
  if (w.alpha_range > static_cast<std::uint8_t>(AlphaRange::kFull)) {
    return corrupt("task.light.alpha_range", "unknown alpha range " + std::to_string(w.alpha_range));
  }
  l.trials = w.trials;
  l.distance = static_cast<DistanceReading>(w.distance);
  l.alpha_range = static_cast<AlphaRange>(w.alpha_range);
  l.beta_signed = w.beta_signed;
  return Status::ok();
}

mg_idl_PhysicsSettings physics_to_wire(const PhysicsSettings& p) {
  mg_idl_PhysicsSettings w{};
  w.dt_s = p.dt_s;
  w.control_period_steps = p.control_period_steps;
  w.gravity = p.gravity;
  w.density = p.density;
  w.friction = p.friction;
  w.max_motor_speed = p.max_motor_speed;
  w.torque_scale = p.torque_scale;
  w.stepper = static_cast<std::uint8_t>(p.stepper);
  w.auto_quickstep_bodies = p.auto_quickstep_bodies;
  w.quickstep_iterations = p.quickstep_iterations;
  w.erp = p.erp;
  w.cfm = p.cfm;
  w.spawn_clearance_m = p.spawn_clearance_m;
  w.max_body_speed = p.max_body_speed;
  w.max_body_angular_speed = p.max_body_angular_speed;
  w.max_anchor_separation_m = p.max_anchor_separation_m;
  return w;
}

mg_idl_GenomeBudget budget_to_wire(const GenomeBudget& b) {
  return {b.max_nodes,           b.max_links_per_node,      b.max_recursion,
          b.max_parts,           b.max_neurons_per_node,    b.max_global_neurons,
          b.max_links_per_subnetwork, b.max_total_neurons};
}

Result<TaskSpec> task_from_wire(const mg_idl_TaskSpec& w, const mg_idl_LightOptions& options) {
  if (w.kind > static_cast<std::uint8_t>(TaskKind::kLight)) {
    return corrupt("task.kind", "unknown task " + std::to_string(w.kind));
  }
  TaskSpec t;
  t.kind = static_cast<TaskKind>(w.kind);
  t.eval_seconds = w.eval_seconds;
  t.settle = {w.settle.min_s, w.settle.max_s, w.settle.rest_speed, w.settle.rest_angular_speed,
              w.settle.rest_time_s};
  t.light.start_distance_m = w.light.start_distance_m;
  t.light.height_m = w.light.height_m;
  t.light.sensing_radius_m = w.light.sensing_radius_m;
  t.light.angles_beyond_radius = w.light.angles_beyond_radius;
  t.light.relocation_period_s = w.light.relocation_period_s;
  MG_RETURN_IF_ERROR(light_options_from_wire(options, t.light));
  return t;
}

Result<PhysicsSettings> physics_from_wire(const mg_idl_PhysicsSettings& w) {
  if (w.stepper > static_cast<std::uint8_t>(Stepper::kQuickStep)) {
    return corrupt("physics.stepper", "unknown stepper " + std::to_string(w.stepper));
  }
  PhysicsSettings p;
  p.dt_s = w.dt_s;
  p.control_period_steps = w.control_period_steps;
  p.gravity = w.gravity;
  p.density = w.density;
  p.friction = w.friction;
  p.max_motor_speed = w.max_motor_speed;
  p.torque_scale = w.torque_scale;
  p.stepper = static_cast<Stepper>(w.stepper);
  p.auto_quickstep_bodies = w.auto_quickstep_bodies;
  p.quickstep_iterations = w.quickstep_iterations;
  p.erp = w.erp;
  p.cfm = w.cfm;
  p.spawn_clearance_m = w.spawn_clearance_m;
  p.max_body_speed = w.max_body_speed;
  p.max_body_angular_speed = w.max_body_angular_speed;
  p.max_anchor_separation_m = w.max_anchor_separation_m;
  return p;
}

GenomeBudget budget_from_wire(const mg_idl_GenomeBudget& w) {
  GenomeBudget b;
  b.max_nodes = w.max_nodes;
  b.max_links_per_node = w.max_links_per_node;
  b.max_recursion = w.max_recursion;
  b.max_parts = w.max_parts;
  b.max_neurons_per_node = w.max_neurons_per_node;
  b.max_global_neurons = w.max_global_neurons;
  b.max_links_per_subnetwork = w.max_links_per_subnetwork;
  b.max_total_neurons = w.max_total_neurons;
  return b;
}

Status check_protocol(std::uint32_t protocol) {
  if (protocol != kRuntimeProtocol) {
    return Status::invalid_argument("protocol: version " + std::to_string(protocol) +
                                    ", this build speaks " + std::to_string(kRuntimeProtocol));
  }
  return Status::ok();
}

}  // namespace

WorkerStatusView::WorkerStatusView(const WorkerStatus& s) {
  sample_.worker_id = c_str(s.worker_id);
  sample_.name = c_str(s.name);
  sample_.host = c_str(s.host);
  sample_.pid = s.pid;
  sample_.version = c_str(s.version);
  sample_.protocol = s.protocol;
  sample_.state = static_cast<std::uint8_t>(s.state);
  sample_.stand_in = s.stand_in;
  sample_.processes = s.processes;
  sample_.capacity = s.capacity;
  sample_.free_capacity = s.free_capacity;
  sample_.in_hand._length = static_cast<std::uint32_t>(s.in_hand.size());
  sample_.in_hand._maximum = sample_.in_hand._length;
  sample_.in_hand._buffer = const_cast<std::uint64_t*>(s.in_hand.data());
  sample_.in_hand._release = false;
  sample_.batches_done = s.batches_done;
  sample_.creatures_done = s.creatures_done;
}

BatchView::BatchView(const BatchAssignment& b) {
  sample_.worker_id = c_str(b.worker_id);
  sample_.protocol = b.protocol;
  sample_.session = b.session;
  sample_.batch_id = b.batch_id;
  sample_.attempt = b.attempt;
  sample_.ground = b.ground;
  sample_.round = b.round;
  sample_.census = b.census;
  sample_.stand_in = b.stand_in;
  sample_.task = task_to_wire(b.settings.task);
  sample_.light_options = light_options_to_wire(b.settings.task.light);
  sample_.physics = physics_to_wire(b.settings.physics);
  sample_.budget = budget_to_wire(b.settings.budget);
  creatures_.reserve(creature_count(b));
  tournaments_.reserve(b.tournaments.size());
  for (const BatchTournament& t : b.tournaments) {
    mg_idl_Tournament wt{};
    wt.index = t.index;
    wt.env_seed = t.env_seed;
    const std::size_t first = creatures_.size();
    for (const BatchCreature& c : t.creatures) {
      mg_idl_Creature wc{};
      wc.item = c.item;
      wc.genome._length = static_cast<std::uint32_t>(c.genome.size());
      wc.genome._maximum = wc.genome._length;
      wc.genome._buffer = const_cast<std::uint8_t*>(c.genome.data());
      wc.genome._release = false;
      creatures_.push_back(wc);
    }
    wt.creatures._length = static_cast<std::uint32_t>(t.creatures.size());
    wt.creatures._maximum = wt.creatures._length;
    wt.creatures._buffer = creatures_.data() + first;  // reserved above: no reallocation
    wt.creatures._release = false;
    tournaments_.push_back(wt);
  }
  sample_.tournaments._length = static_cast<std::uint32_t>(tournaments_.size());
  sample_.tournaments._maximum = sample_.tournaments._length;
  sample_.tournaments._buffer = tournaments_.data();
  sample_.tournaments._release = false;
}

BatchResultView::BatchResultView(const BatchResult& r) {
  sample_.worker_id = c_str(r.worker_id);
  sample_.protocol = r.protocol;
  sample_.session = r.session;
  sample_.batch_id = r.batch_id;
  sample_.attempt = r.attempt;
  sample_.ok = r.ok;
  sample_.error = c_str(r.error);
  sample_.stand_in = r.stand_in;
  sample_.wall_ns = r.wall_ns;
  sample_.eval_ns = r.eval_ns;
  creatures_.reserve(r.creatures.size());
  for (const CreatureResult& c : r.creatures) {
    mg_idl_CreatureResult w{};
    w.item = c.item;
    w.fitness = c.result.fitness;
    w.valid = c.result.valid;
    w.failure = static_cast<std::uint8_t>(c.result.failure);
    w.detail = c_str(c.result.detail);
    w.steps = c.result.steps;
    w.settle_steps = c.result.settle_steps;
    w.bodies = c.result.bodies;
    w.state_digest_high = c.result.state_digest.high;
    w.state_digest_low = c.result.state_digest.low;
    creatures_.push_back(w);
  }
  sample_.creatures._length = static_cast<std::uint32_t>(creatures_.size());
  sample_.creatures._maximum = sample_.creatures._length;
  sample_.creatures._buffer = creatures_.data();
  sample_.creatures._release = false;
}

GroundStatusView::GroundStatusView(const GroundStatus& s) {
  sample_.experiment = s.experiment;
  sample_.ground = c_str(s.ground);
  sample_.experiment_name = c_str(s.experiment_name);
  sample_.state = static_cast<std::uint8_t>(s.state);
  sample_.tournaments = s.tournaments;
  sample_.tournaments_total = s.tournaments_total;
  sample_.evaluated = s.evaluated;
  sample_.valid = s.valid;
  sample_.best = s.best;
  sample_.mean = s.mean;
  sample_.message = c_str(s.message);
}

PromotionEventView::PromotionEventView(const PromotionEvent& e) {
  sample_.experiment = e.experiment;
  sample_.pool = c_str(e.pool);
  sample_.ground = c_str(e.ground);
  creatures_.reserve(e.creatures.size());
  for (const PromotedCreature& c : e.creatures) {
    mg_idl_PromotedCreature w{};
    w.id = c.id;
    w.fitness = c.fitness;
    w.genome._length = static_cast<std::uint32_t>(c.genome.size());
    w.genome._maximum = w.genome._length;
    w.genome._buffer = const_cast<std::uint8_t*>(c.genome.data());
    w.genome._release = false;
    creatures_.push_back(w);
  }
  sample_.creatures._length = static_cast<std::uint32_t>(creatures_.size());
  sample_.creatures._maximum = sample_.creatures._length;
  sample_.creatures._buffer = creatures_.data();
  sample_.creatures._release = false;
}

Result<WorkerStatus> from_wire(const mg_idl_WorkerStatus& w) {
  if (w.state > static_cast<std::uint8_t>(WorkerState::kDraining)) {
    return corrupt("state", "unknown worker state " + std::to_string(w.state));
  }
  if (!seq_ok(w.in_hand)) return corrupt("in_hand", "null buffer");
  WorkerStatus s;
  MG_RETURN_IF_ERROR(read_text(w.worker_id, "worker_id", s.worker_id));
  MG_RETURN_IF_ERROR(check_worker_id("worker_id", s.worker_id));
  MG_RETURN_IF_ERROR(read_text(w.name, "name", s.name));
  MG_RETURN_IF_ERROR(check_worker_name("name", s.name));
  MG_RETURN_IF_ERROR(read_text(w.host, "host", s.host));
  s.pid = w.pid;
  MG_RETURN_IF_ERROR(read_text(w.version, "version", s.version));
  s.protocol = w.protocol;
  s.state = static_cast<WorkerState>(w.state);
  s.stand_in = w.stand_in;
  s.processes = w.processes;
  s.capacity = w.capacity;
  s.free_capacity = w.free_capacity;
  s.in_hand.assign(w.in_hand._buffer, w.in_hand._buffer + w.in_hand._length);
  s.batches_done = w.batches_done;
  s.creatures_done = w.creatures_done;
  return s;
}

BatchAssignment batch_header(const mg_idl_Batch& w) {
  BatchAssignment b;
  b.worker_id = str(w.worker_id);
  b.protocol = w.protocol;
  b.session = w.session;
  b.batch_id = w.batch_id;
  b.attempt = w.attempt;
  b.ground = w.ground;
  b.round = w.round;
  b.census = w.census;
  b.stand_in = w.stand_in;
  return b;
}

Result<BatchAssignment> from_wire(const mg_idl_Batch& w) {
  BatchAssignment b = batch_header(w);
  MG_RETURN_IF_ERROR(check_protocol(w.protocol));
  MG_RETURN_IF_ERROR(check_text("worker_id", b.worker_id));
  auto task = task_from_wire(w.task, w.light_options);
  if (!task.ok()) return task.status();
  auto physics = physics_from_wire(w.physics);
  if (!physics.ok()) return physics.status();
  b.settings = {*task, *physics, budget_from_wire(w.budget)};
  if (!seq_ok(w.tournaments)) return corrupt("tournaments", "null buffer");
  if (w.tournaments._length == 0) return Status::invalid_argument("tournaments: empty batch");
  std::size_t creatures = 0;
  b.tournaments.reserve(w.tournaments._length);
  for (std::uint32_t i = 0; i < w.tournaments._length; ++i) {
    const mg_idl_Tournament& wt = w.tournaments._buffer[i];
    const std::string path = "tournaments[" + std::to_string(i) + "]";
    if (!seq_ok(wt.creatures)) return corrupt(path + ".creatures", "null buffer");
    if (wt.creatures._length == 0) return Status::invalid_argument(path + ".creatures: empty tournament");
    creatures += wt.creatures._length;
    if (creatures > kMaxBatchCreatures) {
      return Status::over_budget("tournaments: more than " + std::to_string(kMaxBatchCreatures) +
                                      " creatures in one batch");
    }
    BatchTournament t;
    t.index = wt.index;
    t.env_seed = wt.env_seed;
    t.creatures.reserve(wt.creatures._length);
    for (std::uint32_t j = 0; j < wt.creatures._length; ++j) {
      const mg_idl_Creature& wc = wt.creatures._buffer[j];
      const std::string cpath = path + ".creatures[" + std::to_string(j) + "].genome";
      if (!seq_ok(wc.genome)) return corrupt(cpath, "null buffer");
      if (wc.genome._length > kMaxWireGenomeBytes) {
        return Status::over_budget(cpath + ": " + std::to_string(wc.genome._length) +
                                        " bytes, more than " + std::to_string(kMaxWireGenomeBytes));
      }
      t.creatures.push_back({wc.item, std::vector<std::uint8_t>(wc.genome._buffer,
                                                                wc.genome._buffer + wc.genome._length)});
    }
    b.tournaments.push_back(std::move(t));
  }
  return b;
}

Result<BatchResult> from_wire(const mg_idl_BatchResult& w) {
  MG_RETURN_IF_ERROR(check_protocol(w.protocol));
  if (!seq_ok(w.creatures)) return corrupt("creatures", "null buffer");
  if (w.creatures._length > kMaxBatchCreatures) {
    return Status::over_budget("creatures: " + std::to_string(w.creatures._length) +
                                    " results, more than " + std::to_string(kMaxBatchCreatures));
  }
  BatchResult r;
  MG_RETURN_IF_ERROR(read_text(w.worker_id, "worker_id", r.worker_id));
  MG_RETURN_IF_ERROR(check_worker_id("worker_id", r.worker_id));
  r.protocol = w.protocol;
  r.session = w.session;
  r.batch_id = w.batch_id;
  r.attempt = w.attempt;
  r.ok = w.ok;
  MG_RETURN_IF_ERROR(read_text(w.error, "error", r.error));
  r.stand_in = w.stand_in;
  r.wall_ns = w.wall_ns;
  r.eval_ns = w.eval_ns;
  r.creatures.reserve(w.creatures._length);
  for (std::uint32_t i = 0; i < w.creatures._length; ++i) {
    const mg_idl_CreatureResult& c = w.creatures._buffer[i];
    const auto failure = static_cast<Failure>(c.failure);
    if (parse_failure(failure_name(failure)) != failure) {
      return corrupt("creatures[" + std::to_string(i) + "].failure",
                     "unknown failure " + std::to_string(c.failure));
    }
    // A fitness that is not a number would poison every comparison of
    // the GA and the store's statistics: the whole result is refused.
    if (!std::isfinite(c.fitness)) {
      return corrupt("creatures[" + std::to_string(i) + "].fitness", "not finite");
    }
    const std::string_view detail = c.detail != nullptr ? std::string_view(c.detail) : std::string_view();
    MG_RETURN_IF_ERROR(check_text("creatures[" + std::to_string(i) + "].detail", detail));
    CreatureResult cr;
    cr.item = c.item;
    cr.result.fitness = c.fitness;
    cr.result.valid = c.valid;
    cr.result.failure = failure;
    cr.result.detail = truncate_detail(detail);
    cr.result.steps = c.steps;
    cr.result.settle_steps = c.settle_steps;
    cr.result.bodies = c.bodies;
    cr.result.state_digest = {c.state_digest_high, c.state_digest_low};
    r.creatures.push_back(std::move(cr));
  }
  return r;
}

Result<GroundStatus> from_wire(const mg_idl_GroundStatus& w) {
  if (w.state > static_cast<std::uint8_t>(GroundState::kFailed)) {
    return corrupt("state", "unknown ground state " + std::to_string(w.state));
  }
  GroundStatus s;
  s.experiment = w.experiment;
  MG_RETURN_IF_ERROR(read_text(w.ground, "ground", s.ground));
  MG_RETURN_IF_ERROR(read_text(w.experiment_name, "experiment_name", s.experiment_name));
  s.state = static_cast<GroundState>(w.state);
  s.tournaments = w.tournaments;
  s.tournaments_total = w.tournaments_total;
  s.evaluated = w.evaluated;
  s.valid = w.valid;
  s.best = w.best;
  s.mean = w.mean;
  MG_RETURN_IF_ERROR(read_text(w.message, "message", s.message));
  return s;
}

CoordinatorStatusView::CoordinatorStatusView(const CoordinatorStatus& s) {
  mg_idl_CoordinatorStatus& w = sample_;
  w.session = s.session;
  w.host = c_str(s.host);
  w.pid = s.pid;
  w.version = c_str(s.version);
  w.protocol = s.protocol;
  w.secured = s.secured;
  w.participants_refused = s.participants_refused;
  w.workers_seen = s.workers_seen;
  w.workers_lost = s.workers_lost;
  w.batches_created = s.batches_created;
  w.batches_completed = s.batches_completed;
  w.batches_reissued = s.batches_reissued;
  w.results_foreign = s.results_foreign;
  w.results_duplicate = s.results_duplicate;
  w.results_late = s.results_late;
  w.results_malformed = s.results_malformed;
  w.transport_problems = s.transport_problems;
  w.evaluations = s.evaluations;
  rejected_.reserve(s.rejected.size());
  for (const RejectionCount& r : s.rejected) rejected_.push_back({c_str(r.message), c_str(r.kind), r.count});
  w.rejected._length = static_cast<std::uint32_t>(rejected_.size());
  w.rejected._maximum = w.rejected._length;
  w.rejected._buffer = rejected_.data();
  w.rejected._release = false;
}

Result<CoordinatorStatus> from_wire(const mg_idl_CoordinatorStatus& w) {
  CoordinatorStatus s;
  s.session = w.session;
  MG_RETURN_IF_ERROR(read_text(w.host, "host", s.host));
  if (s.host.empty()) return corrupt("host", "empty");
  s.pid = w.pid;
  MG_RETURN_IF_ERROR(read_text(w.version, "version", s.version));
  s.protocol = w.protocol;
  s.secured = w.secured;
  s.participants_refused = w.participants_refused;
  s.workers_seen = w.workers_seen;
  s.workers_lost = w.workers_lost;
  s.batches_created = w.batches_created;
  s.batches_completed = w.batches_completed;
  s.batches_reissued = w.batches_reissued;
  s.results_foreign = w.results_foreign;
  s.results_duplicate = w.results_duplicate;
  s.results_late = w.results_late;
  s.results_malformed = w.results_malformed;
  s.transport_problems = w.transport_problems;
  s.evaluations = w.evaluations;
  if (!seq_ok(w.rejected)) return corrupt("rejected", "null buffer");
  if (w.rejected._length > kMaxRejectionKinds) {
    return Status::over_budget("rejected: " + std::to_string(w.rejected._length) + " counts, more than " +
                               std::to_string(kMaxRejectionKinds));
  }
  s.rejected.reserve(w.rejected._length);
  for (std::uint32_t i = 0; i < w.rejected._length; ++i) {
    const mg_idl_RejectionCount& r = w.rejected._buffer[i];
    const std::string path = "rejected[" + std::to_string(i) + "]";
    RejectionCount& out = s.rejected.emplace_back();
    MG_RETURN_IF_ERROR(read_text(r.message, path + ".message", out.message));
    MG_RETURN_IF_ERROR(read_text(r.kind, path + ".kind", out.kind));
    if (out.message.empty() || out.kind.empty()) return corrupt(path, "empty message type or kind");
    out.count = r.count;
  }
  return s;
}

Result<PromotionEvent> from_wire(const mg_idl_PromotionEvent& w) {
  PromotionEvent e;
  e.experiment = w.experiment;
  MG_RETURN_IF_ERROR(read_text(w.pool, "pool", e.pool));
  if (e.pool.empty()) return corrupt("pool", "empty");
  MG_RETURN_IF_ERROR(read_text(w.ground, "ground", e.ground));
  if (e.ground.empty()) return corrupt("ground", "empty");
  if (!seq_ok(w.creatures)) return corrupt("creatures", "null buffer");
  if (w.creatures._length > kMaxPromotedCreatures) {
    return Status::over_budget("creatures: " + std::to_string(w.creatures._length) +
                                    " creatures, more than " + std::to_string(kMaxPromotedCreatures));
  }
  e.creatures.reserve(w.creatures._length);
  for (std::uint32_t i = 0; i < w.creatures._length; ++i) {
    const mg_idl_PromotedCreature& c = w.creatures._buffer[i];
    const std::string path = "creatures[" + std::to_string(i) + "]";
    if (!std::isfinite(c.fitness)) return corrupt(path + ".fitness", "not finite");
    if (!seq_ok(c.genome)) return corrupt(path + ".genome", "null buffer");
    if (c.genome._length == 0) return corrupt(path + ".genome", "empty");
    if (c.genome._length > kMaxWireGenomeBytes) {
      return Status::over_budget(path + ".genome: " + std::to_string(c.genome._length) +
                                      " bytes, more than " + std::to_string(kMaxWireGenomeBytes));
    }
    e.creatures.push_back({c.id, c.fitness, std::vector<std::uint8_t>(c.genome._buffer, c.genome._buffer + c.genome._length)});
  }
  return e;
}

}  // namespace mg::proto::wire
