// The dashboard's JSON documents (dashboard_data.h).
#include "coordinator/dashboard/dashboard_data.h"

#include <string>
#include <utility>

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

}  // namespace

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
