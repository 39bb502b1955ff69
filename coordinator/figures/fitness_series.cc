#include "coordinator/figures/fitness_series.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

namespace mg::coordinator {
namespace {

// The study's order of the vision neurons in panel titles ("signed
// distance + alpha", "alpha + beta", ...).
constexpr VisionNeuron kStudyOrder[] = {VisionNeuron::kSvd, VisionNeuron::kSva, VisionNeuron::kSvaz};

}  // namespace

std::string_view grouping_name(PlotGrouping g) {
  switch (g) {
    case PlotGrouping::kAuto: return "auto";
    case PlotGrouping::kVision: return "vision";
    case PlotGrouping::kGround: return "ground";
  }
  return "?";
}

PlotGrouping resolve_grouping(const std::vector<GroundRow>& grounds, PlotGrouping requested) {
  if (requested != PlotGrouping::kAuto) return requested;
  const bool tier2 = std::any_of(grounds.begin(), grounds.end(), [](const GroundRow& g) { return g.tier >= 2; });
  return tier2 ? PlotGrouping::kVision : PlotGrouping::kGround;
}

std::string vision_title(const VisionList& vision) {
  if (vision.empty()) return "no vision";
  std::string out;
  for (VisionNeuron v : kStudyOrder) {
    if (!has_vision_neuron(vision, v)) continue;
    if (!out.empty()) out += " + ";
    out += vision_neuron_word(v);
  }
  return out;
}

std::string_view fitness_unit(std::string_view task) {
  if (task == "walk" || task == "jump") return "m";
  if (task == "light") return "m/s";
  return "";
}

Result<std::vector<FitnessPanel>> group_grounds(const std::vector<GroundRow>& grounds, PlotGrouping by) {
  MG_ASSERT(by != PlotGrouping::kAuto, "group_grounds: resolve kAuto first");
  if (grounds.empty()) return Status::invalid_argument("the experiment has no grounds to plot");
  // Tier-2 tasks, to name the task in a vision panel's title only when the
  // experiment's Tier-2 grounds have more than one.
  std::vector<std::string> tier2_tasks;
  for (const GroundRow& g : grounds) {
    if (g.tier >= 2 && std::find(tier2_tasks.begin(), tier2_tasks.end(), g.task) == tier2_tasks.end()) {
      tier2_tasks.push_back(g.task);
    }
  }
  if (by == PlotGrouping::kVision && tier2_tasks.empty()) {
    return Status::invalid_argument("--by vision: the experiment has no Tier-2 grounds (use --by ground)");
  }
  std::vector<FitnessPanel> panels;
  std::map<std::string, std::size_t> index;  // key -> panels[i]
  for (const GroundRow& g : grounds) {
    if (by == PlotGrouping::kVision && g.tier < 2) continue;
    const std::string key = by == PlotGrouping::kVision ? g.task + "|" + format_vision_list(g.vision) : g.name;
    auto [it, fresh] = index.emplace(key, panels.size());
    if (fresh) {
      FitnessPanel p;
      p.key = key;
      p.task = g.task;
      if (by == PlotGrouping::kVision) {
        p.title = vision_title(g.vision);
        if (tier2_tasks.size() > 1) p.title += " (" + g.task + ")";
      } else {
        p.title = g.name + " (tier " + std::to_string(g.tier) + ", " + g.task + ")";
      }
      panels.push_back(std::move(p));
    }
    FitnessPanel& panel = panels[it->second];
    panel.tournaments_total = std::max(panel.tournaments_total, g.tournaments_total);
    panel.runs.push_back(FitnessRun{g.id, g.label, {}});
  }
  return panels;
}

std::optional<double> stored_value(const CurvePoint& p, FitnessMeasure measure) {
  const std::optional<double>& v = measure == FitnessMeasure::kBest ? p.best : p.mean;
  if (!v || !std::isfinite(*v)) return std::nullopt;
  return v;
}

std::optional<double> value_at(const FitnessRun& run, FitnessMeasure measure, std::int64_t t) {
  const auto& pts = run.points;
  if (pts.empty() || t < pts.front().tournaments || t > pts.back().tournaments) return std::nullopt;
  // The last point with tournaments <= t.
  auto after = std::upper_bound(pts.begin(), pts.end(), t,
                                [](std::int64_t v, const CurvePoint& p) { return v < p.tournaments; });
  return stored_value(*(after - 1), measure);
}

std::vector<std::int64_t> common_grid(const std::vector<FitnessRun>& runs) {
  std::vector<std::int64_t> grid;
  for (const FitnessRun& r : runs) {
    for (const CurvePoint& p : r.points) grid.push_back(p.tournaments);
  }
  std::sort(grid.begin(), grid.end());
  grid.erase(std::unique(grid.begin(), grid.end()), grid.end());
  return grid;
}

Envelope envelope(const std::vector<FitnessRun>& runs, FitnessMeasure measure) {
  Envelope e;
  e.tournaments = common_grid(runs);
  const std::size_t n = e.tournaments.size();
  e.runs.assign(n, 0);
  e.min.assign(n, 0.0);
  e.max.assign(n, 0.0);
  e.mean.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    double sum = 0.0;
    for (const FitnessRun& r : runs) {
      const auto v = value_at(r, measure, e.tournaments[i]);
      if (!v) continue;
      if (e.runs[i] == 0) {
        e.min[i] = *v;
        e.max[i] = *v;
      } else {
        e.min[i] = std::min(e.min[i], *v);
        e.max[i] = std::max(e.max[i], *v);
      }
      sum += *v;
      ++e.runs[i];
    }
    if (e.runs[i] > 0) e.mean[i] = sum / static_cast<double>(e.runs[i]);
  }
  return e;
}

std::optional<ValueRange> value_range(const std::vector<FitnessPanel>& panels, std::string_view unit) {
  std::optional<ValueRange> range;
  auto take = [&range](const std::optional<double>& v) {
    if (!v) return;
    if (!range) {
      range = ValueRange{*v, *v};
    } else {
      range->lo = std::min(range->lo, *v);
      range->hi = std::max(range->hi, *v);
    }
  };
  for (const FitnessPanel& panel : panels) {
    if (fitness_unit(panel.task) != unit) continue;
    for (const FitnessRun& r : panel.runs) {
      for (const CurvePoint& p : r.points) {
        take(stored_value(p, FitnessMeasure::kBest));
        take(stored_value(p, FitnessMeasure::kMean));
      }
    }
  }
  return range;
}

int runs_with_points(const FitnessPanel& panel) {
  return static_cast<int>(
      std::count_if(panel.runs.begin(), panel.runs.end(), [](const FitnessRun& r) { return !r.points.empty(); }));
}

Result<FitnessFigure> load_fitness_figure(const Store& store, std::optional<std::int64_t> experiment,
                                          PlotGrouping by) {
  ExperimentRow row;
  if (experiment) {
    auto one = store.experiment(*experiment);
    MG_RETURN_IF_ERROR(one);
    row = std::move(one).value();
  } else {
    auto rows = store.experiments();
    MG_RETURN_IF_ERROR(rows);
    if (rows->empty()) return Status::not_found(store.path() + ": the database holds no experiments");
    const auto latest = std::max_element(rows->begin(), rows->end(),
                                          [](const ExperimentRow& a, const ExperimentRow& b) { return a.id < b.id; });
    row = std::move(*latest);
  }
  FitnessFigure fig;
  fig.experiment_id = row.id;
  fig.experiment_name = row.name;
  fig.evaluation = row.evaluation;
  if (row.evaluation == EvaluationMode::kStandIn) fig.note = std::string(kStandInNote);
  auto grounds = store.grounds(fig.experiment_id);
  MG_RETURN_IF_ERROR(grounds);
  fig.grouping = resolve_grouping(*grounds, by);
  auto panels = group_grounds(*grounds, fig.grouping);
  if (!panels.ok()) {
    return panels.status().with_context("experiment " + std::to_string(fig.experiment_id));
  }
  fig.panels = std::move(*panels);
  for (FitnessPanel& panel : fig.panels) {
    for (FitnessRun& run : panel.runs) {
      auto curve = store.fitness_curve(run.ground_id);
      MG_RETURN_IF_ERROR(curve);
      run.points = std::move(*curve);
    }
  }
  return fig;
}

}  // namespace mg::coordinator
