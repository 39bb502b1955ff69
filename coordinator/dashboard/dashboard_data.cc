// The dashboard's JSON documents (dashboard_data.h).
#include "coordinator/dashboard/dashboard_data.h"

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "coordinator/dashboard/ground_groups.h"
#include "coordinator/status/status.h"

namespace mg::coordinator {
namespace {

nlohmann::json optional_number(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

// The user-facing id of (ground, GA number), or null when the store has no
// such row.
nlohmann::json individual_id(const Store& store, std::int64_t ground_id, std::uint64_t number) {
  auto ref = store.individual_ref(ground_id, number);
  return ref.ok() ? nlohmann::json(ref->id) : nlohmann::json(nullptr);
}

// What names an experiment in every document: as /api/status has it, with
// the stand-in note.
nlohmann::json experiment_header(const ExperimentStatus& e) {
  const bool stand_in = e.evaluation == EvaluationMode::kStandIn;
  return {{"id", e.id},
          {"name", e.name},
          {"status", e.status},
          {"seed", e.seed ? nlohmann::json(*e.seed) : nlohmann::json(nullptr)},
          {"evaluation", e.evaluation ? nlohmann::json(std::string(evaluation_mode_name(*e.evaluation)))
                                      : nlohmann::json(nullptr)},
          {"note", stand_in ? nlohmann::json(std::string(kStandInNote)) : nlohmann::json(nullptr)}};
}

// A ground as /api/status has it, "best_individual" included.
Result<nlohmann::json> ground_with_best(const Store& store, const GroundStatusRow& g) {
  nlohmann::json j = ground_status_json(g);
  j["best_individual"] = nullptr;
  if (!g.id) return j;
  auto best = store.best_evaluation(*g.id);
  if (!best.ok()) return best.status();
  if (*best) j["best_individual"] = individual_id(store, *g.id, (*best)->individual);
  return j;
}

Result<nlohmann::json> group_json(const Store& store, const ExperimentStatus& e, const GroundGroup& group) {
  nlohmann::json states = nlohmann::json::object();
  for (const auto& [state, count] : group.states) states[state] = count;
  nlohmann::json j = {{"name", group.name},
                      {"tier", group.tier ? nlohmann::json(*group.tier) : nlohmann::json(nullptr)},
                      {"task", group.task ? nlohmann::json(*group.task) : nlohmann::json(nullptr)},
                      {"vision", vision_status_json(group.vision)},
                      {"source_pool", group.source_pool ? nlohmann::json(*group.source_pool) : nlohmann::json(nullptr)},
                      {"promotion_pool",
                       group.promotion_pool ? nlohmann::json(*group.promotion_pool) : nlohmann::json(nullptr)},
                      {"instances", group.members.size()},
                      {"states", std::move(states)},
                      {"state", group_state(group)},
                      {"tournaments_done", group.tournaments_done},
                      {"tournaments_total", group.tournaments_total},
                      {"evaluations", group.evaluations},
                      {"with_best", group.with_best},
                      {"best", optional_number(group.best)},
                      {"median", optional_number(group.median)},
                      {"best_label", group.best_label},
                      {"seeded", group.seeded},
                      {"promotions", group.promotions},
                      {"ground", nullptr}};
  if (group.members.size() == 1) {
    auto ground = ground_with_best(store, e.grounds[group.members.front()]);
    if (!ground.ok()) return ground.status();
    j["ground"] = std::move(ground).value();
  }
  return j;
}

// One experiment's group of ground name `name`, with the experiment it
// indexes into.
struct FoundGroup {
  ExperimentStatus experiment;
  GroundGroup group;
};

Result<FoundGroup> find_group(const Store& store, std::int64_t experiment, const std::string& name) {
  auto report = status_from_store(store, experiment);
  if (!report.ok()) return report.status();
  ExperimentStatus& e = report->experiments.at(0);
  for (GroundGroup& group : group_grounds(e)) {
    if (group.name == name) return FoundGroup{std::move(e), std::move(group)};
  }
  return Status::not_found(store.path() + ": experiment " + std::to_string(experiment) + " has no ground named \"" +
                           name + "\"");
}

}  // namespace

Result<nlohmann::json> dashboard_groups_json(const Store& store, std::optional<std::int64_t> experiment) {
  auto report = status_from_store(store, experiment);
  if (!report.ok()) return report.status();
  nlohmann::json experiments = nlohmann::json::array();
  for (const ExperimentStatus& e : report->experiments) {
    nlohmann::json j = experiment_header(e);
    j["grounds"] = e.grounds.size();
    nlohmann::json groups = nlohmann::json::array();
    for (const GroundGroup& group : group_grounds(e)) {
      auto g = group_json(store, e, group);
      if (!g.ok()) return g.status();
      groups.push_back(std::move(g).value());
    }
    j["groups"] = std::move(groups);
    nlohmann::json pools = nlohmann::json::array();
    for (const PoolStatus& p : e.pools) pools.push_back(pool_status_json(p));
    j["pools"] = std::move(pools);
    experiments.push_back(std::move(j));
  }
  return nlohmann::json{{"source", report->source},
                        {"database", report->database ? nlohmann::json(*report->database) : nlohmann::json(nullptr)},
                        {"experiments", std::move(experiments)},
                        {"workers", workers_status_json(report->workers)}};
}

Result<nlohmann::json> dashboard_group_json(const Store& store, std::int64_t experiment, const std::string& name) {
  auto found = find_group(store, experiment, name);
  if (!found.ok()) return found.status();
  const ExperimentStatus& e = found->experiment;
  auto group = group_json(store, e, found->group);
  if (!group.ok()) return group.status();
  nlohmann::json replicas = nlohmann::json::array();
  for (std::size_t i : found->group.members) {
    auto g = ground_with_best(store, e.grounds[i]);
    if (!g.ok()) return g.status();
    replicas.push_back(std::move(g).value());
  }
  return nlohmann::json{{"experiment", experiment},
                        {"name", name},
                        {"group", std::move(group).value()},
                        {"replicas", std::move(replicas)}};
}

Result<nlohmann::json> dashboard_group_curve_json(const Store& store, std::int64_t experiment,
                                                  const std::string& name) {
  auto found = find_group(store, experiment, name);
  if (!found.ok()) return found.status();
  std::vector<std::vector<CurvePoint>> curves;
  std::int64_t total = 0;
  for (std::size_t i : found->group.members) {
    const GroundStatusRow& g = found->experiment.grounds[i];
    total = std::max(total, g.tournaments_total);
    if (!g.id) continue;
    auto curve = store.fitness_curve(*g.id);
    if (!curve.ok()) return curve.status();
    curves.push_back(std::move(curve).value());
  }
  nlohmann::json points = nlohmann::json::array();
  for (const GroupCurvePoint& p : group_curve(curves)) {
    points.push_back({{"tournaments", p.tournaments},
                      {"replicas", p.replicas},
                      {"valid", p.valid},
                      {"best_min", optional_number(p.best_min)},
                      {"best_median", optional_number(p.best_median)},
                      {"best_max", optional_number(p.best_max)},
                      {"mean_median", optional_number(p.mean_median)}});
  }
  return nlohmann::json{{"experiment", experiment},
                        {"name", name},
                        {"instances", found->group.members.size()},
                        {"tournaments_total", total},
                        {"points", std::move(points)}};
}

Result<nlohmann::json> dashboard_status_json(const Store& store, std::optional<std::int64_t> experiment) {
  auto report = status_from_store(store, experiment);
  if (!report.ok()) return report.status();
  nlohmann::json j = status_json(*report);
  for (nlohmann::json& e : j["experiments"]) {
    const bool stand_in = e["evaluation"].is_string() &&
                          e["evaluation"].get<std::string>() == evaluation_mode_name(EvaluationMode::kStandIn);
    e["note"] = stand_in ? nlohmann::json(std::string(kStandInNote)) : nlohmann::json(nullptr);
    for (nlohmann::json& g : e["grounds"]) {
      if (!g.contains("id") || !g["id"].is_number_integer()) continue;
      const std::int64_t ground_id = g["id"].get<std::int64_t>();
      auto best = store.best_evaluation(ground_id);
      if (!best.ok()) return best.status();
      g["best_individual"] = *best ? individual_id(store, ground_id, (*best)->individual) : nlohmann::json(nullptr);
    }
  }
  return j;
}

Result<nlohmann::json> dashboard_curve_json(const Store& store, std::int64_t ground_id) {
  auto experiments = store.experiments();
  if (!experiments.ok()) return experiments.status();
  std::optional<GroundRow> ground;
  for (const ExperimentRow& e : *experiments) {
    auto grounds = store.grounds(e.id);
    if (!grounds.ok()) return grounds.status();
    for (const GroundRow& g : *grounds) {
      if (g.id == ground_id) ground = g;
    }
    if (ground) break;
  }
  if (!ground) return Status::not_found(store.path() + ": no ground with id " + std::to_string(ground_id));
  auto curve = store.fitness_curve(ground_id);
  if (!curve.ok()) return curve.status();
  nlohmann::json points = nlohmann::json::array();
  for (const CurvePoint& p : *curve) {
    points.push_back({{"tournaments", p.tournaments},
                      {"evaluated", p.evaluated},
                      {"valid", p.valid},
                      {"best", optional_number(p.best)},
                      {"mean", optional_number(p.mean)}});
  }
  return nlohmann::json{{"ground", ground_id},
                        {"label", ground->label},
                        {"tournaments_total", ground->tournaments_total},
                        {"points", std::move(points)}};
}

}  // namespace mg::coordinator
