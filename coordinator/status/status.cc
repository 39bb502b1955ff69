#include "coordinator/status/status.h"

#include <cstdio>
#include <ctime>
#include <map>

namespace mg::coordinator {

namespace {

template <typename T>
nlohmann::json or_null(const std::optional<T>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

// A vision list as an array of names in canonical order; null when unknown.
nlohmann::json vision_json(const std::optional<VisionList>& vision) {
  if (!vision) return nullptr;
  nlohmann::json names = nlohmann::json::array();
  for (VisionNeuron v : *vision) names.push_back(std::string(vision_neuron_name(v)));
  return names;
}

// Label and pool name lookups of one experiment.
struct Names {
  std::map<std::int64_t, std::string> ground_label;  // grounds row id -> label
  std::map<std::int64_t, std::string> pool_name;     // pools row id -> name

  std::string ground(std::int64_t id) const {
    auto it = ground_label.find(id);
    return it == ground_label.end() ? "#" + std::to_string(id) : it->second;
  }
  std::optional<std::string> pool(std::optional<std::int64_t> id) const {
    if (!id) return std::nullopt;
    auto it = pool_name.find(*id);
    return it == pool_name.end() ? std::optional<std::string>("#" + std::to_string(*id)) : it->second;
  }
};

using SummaryByLabel = std::map<std::string, const GroundSummary*, std::less<>>;

// A ground's row without its seed individual.
GroundStatusRow ground_status_row(const GroundRow& g, const Names& names, const SummaryByLabel& summary_of) {
  GroundStatusRow r;
  r.id = g.id;
  r.name = g.name;
  r.label = g.label;
  r.replica = g.replica;
  r.tier = g.tier;
  r.task = g.task;
  r.vision = g.vision;
  r.state = std::string(status_name(g.status));
  r.message = g.error;
  r.tournaments_done = g.tournaments_done;
  r.tournaments_total = g.tournaments_total;
  r.evaluations = g.evaluations;
  if (auto it = summary_of.find(g.label); it != summary_of.end()) {
    r.best = it->second->best;
    r.mean = it->second->mean;
  }
  r.source_pool = names.pool(g.source_pool_id);
  r.promotion_pool = names.pool(g.promotion_pool_id);
  return r;
}

Result<ExperimentStatus> experiment_status(const Store& store, const ExperimentRow& row) {
  ExperimentStatus e;
  e.id = row.id;
  e.name = row.name;
  e.status = std::string(status_name(row.status));
  e.seed = row.seed;
  e.evaluation = row.evaluation;

  auto grounds = store.grounds(row.id);
  MG_RETURN_IF_ERROR(grounds);
  auto pools = store.pools(row.id);
  MG_RETURN_IF_ERROR(pools);
  auto promotions = store.promotions(row.id);
  MG_RETURN_IF_ERROR(promotions);
  auto summary = store.summary(row.id);
  MG_RETURN_IF_ERROR(summary);

  Names names;
  for (const GroundRow& g : *grounds) names.ground_label[g.id] = g.label;
  for (const PoolRow& p : *pools) names.pool_name[p.id] = p.name;
  SummaryByLabel summary_of;
  for (const GroundSummary& s : *summary) summary_of[s.label] = &s;

  // Promotions, with the user-facing ids; by promotions row id for the
  // Tier-2 seeds.
  std::map<std::int64_t, std::size_t> promotion_index;
  for (const PromotionRow& p : *promotions) {
    PromotionStatus ps;
    ps.individual = p.individual_id;
    ps.number = p.individual;
    ps.from_ground = names.ground(p.ground_id);
    ps.pool = names.pool(p.pool_id).value_or("");
    ps.rank = p.rank;
    ps.fitness = p.fitness;
    promotion_index[p.id] = e.promotions.size();
    e.promotions.push_back(std::move(ps));
  }

  for (const PoolRow& p : *pools) {
    PoolStatus pool;
    pool.name = p.name;
    for (const PromotionStatus& ps : e.promotions) {
      if (ps.pool == p.name) pool.members.push_back({ps.individual, ps.from_ground, ps.rank, ps.fitness});
    }
    e.pools.push_back(std::move(pool));
  }

  for (const GroundRow& g : *grounds) {
    GroundStatusRow r = ground_status_row(g, names, summary_of);
    if (g.seed_promotion) {
      auto it = promotion_index.find(*g.seed_promotion);
      if (it == promotion_index.end()) {
        return Status::corruption("grounds row " + std::to_string(g.id) + ": seed_promotion_id " +
                                  std::to_string(*g.seed_promotion) + " is not a promotion of experiment " +
                                  std::to_string(row.id));
      }
      const PromotionStatus& seed = e.promotions[it->second];
      r.seed_individual = SeedIndividual{seed.individual, seed.from_ground, seed.pool};
    }
    e.grounds.push_back(std::move(r));
  }
  return e;
}

// "2026-12-13T11:19:24.806Z" -> seconds since the epoch.
std::optional<double> parse_utc(const std::string& text) {
  int y = 0, mo = 0, d = 0, h = 0, mi = 0;
  double s = 0.0;
  if (std::sscanf(text.c_str(), "%4d-%2d-%2dT%2d:%2d:%lfZ", &y, &mo, &d, &h, &mi, &s) != 6) return std::nullopt;
  if (mo < 1 || mo > 12 || d < 1 || d > 31 || h > 23 || mi > 59 || s < 0.0 || s >= 61.0) return std::nullopt;
  std::tm tm{};
  tm.tm_year = y - 1900;
  tm.tm_mon = mo - 1;
  tm.tm_mday = d;
  tm.tm_hour = h;
  tm.tm_min = mi;
  const std::time_t t = timegm(&tm);
  if (t == static_cast<std::time_t>(-1)) return std::nullopt;
  return static_cast<double>(t) + s;
}

}  // namespace

std::optional<double> seconds_between(const std::string& from, const std::string& to) {
  const auto a = parse_utc(from);
  const auto b = parse_utc(to);
  if (!a || !b) return std::nullopt;
  return *b - *a;
}

Result<StatusReport> status_from_store(const Store& store, std::optional<std::int64_t> experiment) {
  StatusReport report;
  report.source = "database";
  report.database = store.path();
  std::vector<ExperimentRow> rows;
  if (experiment) {
    auto row = store.experiment(*experiment);
    if (!row.ok()) {
      if (row.status().code() == Status::Code::kNotFound) {
        return Status::not_found(store.path() + ": no experiment with id " + std::to_string(*experiment));
      }
      return row.status();
    }
    rows.push_back(std::move(row).value());
  } else {
    auto all = store.experiments();
    MG_RETURN_IF_ERROR(all);
    rows = std::move(all).value();
  }
  for (const ExperimentRow& row : rows) {
    auto e = experiment_status(store, row);
    MG_RETURN_IF_ERROR(e);
    report.experiments.push_back(std::move(e).value());
  }

  auto workers = store.workers();
  MG_RETURN_IF_ERROR(workers);
  for (const WorkerRow& w : *workers) {
    WorkerStatusRow r;
    r.name = w.name;
    r.evaluations = w.evaluations;
    r.last_seen = w.last_seen;
    // The average over the time the coordinator saw it work.
    const auto span = seconds_between(w.first_seen, w.last_seen);
    if (span && *span > 0.0) r.evaluations_per_s = static_cast<double>(w.evaluations) / *span;
    report.workers.push_back(std::move(r));
  }
  return report;
}

Result<std::vector<std::string>> digest_notes(const Store& store, std::optional<std::int64_t> experiment) {
  std::vector<ExperimentRow> rows;
  if (experiment) {
    auto row = store.experiment(*experiment);
    MG_RETURN_IF_ERROR(row);
    rows.push_back(std::move(row).value());
  } else {
    auto all = store.experiments();
    MG_RETURN_IF_ERROR(all);
    rows = std::move(all).value();
  }
  std::vector<std::string> notes;
  for (const ExperimentRow& r : rows) {
    if (r.evaluation != EvaluationMode::kStandIn) continue;
    notes.push_back("experiment " + std::to_string(r.id) + " \"" + r.name + "\": " + std::string(kStandInNote));
  }
  return notes;
}

bool all_ended(const StatusReport& report) {
  if (report.experiments.empty()) return false;
  for (const ExperimentStatus& e : report.experiments) {
    if (e.status == "running") return false;
  }
  return true;
}

nlohmann::json ground_status_json(const GroundStatusRow& g) {
  using nlohmann::json;
  json seed = nullptr;
  if (g.seed_individual) {
    seed = {{"individual", g.seed_individual->individual},
            {"ground", g.seed_individual->ground},
            {"pool", g.seed_individual->pool}};
  }
  return {{"id", or_null(g.id)},
          {"name", g.name},
          {"label", g.label},
          {"replica", g.replica},
          {"tier", or_null(g.tier)},
          {"task", or_null(g.task)},
          {"vision", vision_json(g.vision)},
          {"state", g.state},
          {"message", g.message},
          {"tournaments_done", g.tournaments_done},
          {"tournaments_total", g.tournaments_total},
          {"evaluations", or_null(g.evaluations)},
          {"best", or_null(g.best)},
          {"mean", or_null(g.mean)},
          {"seed_individual", seed},
          {"source_pool", or_null(g.source_pool)},
          {"promotion_pool", or_null(g.promotion_pool)}};
}

nlohmann::json pool_status_json(const PoolStatus& p) {
  using nlohmann::json;
  json members = json::array();
  for (const PoolMember& m : p.members) {
    members.push_back({{"individual", m.individual}, {"ground", m.ground}, {"rank", m.rank}, {"fitness", m.fitness}});
  }
  return {{"name", p.name}, {"members", members}};
}

nlohmann::json workers_status_json(const std::vector<WorkerStatusRow>& workers) {
  using nlohmann::json;
  json out = json::array();
  for (const WorkerStatusRow& w : workers) {
    out.push_back({{"name", w.name},
                   {"id", or_null(w.id)},
                   {"alive", or_null(w.alive)},
                   {"busy", or_null(w.busy)},
                   {"evaluations", w.evaluations},
                   {"evaluations_per_s", or_null(w.evaluations_per_s)},
                   {"last_seen", w.last_seen}});
  }
  return out;
}

nlohmann::json vision_status_json(const std::optional<VisionList>& vision) { return vision_json(vision); }

nlohmann::json rejections_json(const std::vector<proto::RejectionCount>& counts) {
  nlohmann::json out = nlohmann::json::array();
  for (const proto::RejectionCount& r : counts) {
    out.push_back({{"message", r.message}, {"kind", r.kind}, {"count", r.count}});
  }
  return out;
}

nlohmann::json status_json(const StatusReport& report) {
  using nlohmann::json;
  json experiments = json::array();
  for (const ExperimentStatus& e : report.experiments) {
    json grounds = json::array();
    for (const GroundStatusRow& g : e.grounds) grounds.push_back(ground_status_json(g));
    json pools = json::array();
    for (const PoolStatus& p : e.pools) pools.push_back(pool_status_json(p));
    json promotions = json::array();
    for (const PromotionStatus& p : e.promotions) {
      promotions.push_back({{"individual", p.individual},
                            {"number", or_null(p.number)},
                            {"from_ground", p.from_ground},
                            {"pool", p.pool},
                            {"rank", p.rank},
                            {"fitness", p.fitness}});
    }
    experiments.push_back({{"id", e.id},
                           {"name", e.name},
                           {"status", e.status},
                           {"seed", or_null(e.seed)},
                           {"evaluation", e.evaluation ? json(std::string(evaluation_mode_name(*e.evaluation))) : json(nullptr)},
                           {"grounds", grounds},
                           {"pools", pools},
                           {"promotions", promotions}});
  }
  json workers = workers_status_json(report.workers);
  json coordinators = json::array();
  for (const CoordinatorStatusRow& c : report.coordinators) {
    coordinators.push_back({{"host", c.host},
                            {"pid", c.pid},
                            {"session", c.session},
                            {"version", c.version},
                            {"secured", c.secured},
                            {"participants_refused", c.participants_refused},
                            {"workers_seen", c.workers_seen},
                            {"workers_lost", c.workers_lost},
                            {"batches_completed", c.batches_completed},
                            {"batches_reissued", c.batches_reissued},
                            {"results_ignored", c.results_ignored},
                            {"transport_problems", c.transport_problems},
                            {"evaluations", c.evaluations},
                            {"rejected", rejections_json(c.rejected)}});
  }
  return {{"source", report.source},
          {"database", or_null(report.database)},
          {"experiments", experiments},
          {"workers", workers},
          {"coordinators", coordinators}};
}

}  // namespace mg::coordinator
