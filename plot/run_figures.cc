#include "plot/run_figures.h"

#include <algorithm>
#include <filesystem>
#include <optional>

#include "plot/fitness_figure.h"
#include "plot/replay_file.h"

namespace mg::plot {
namespace {

// Next to the database: <stem>-<what>.svg, or <stem>-<experiment>-<what>.svg
// when the run has several experiments.
std::string figure_path(const std::string& db_path, const std::string& experiment, bool several,
                        const std::string& what) {
  const std::filesystem::path db(db_path);
  const std::string name = db.stem().string() + (several ? "-" + experiment : "") + "-" + what + ".svg";
  return (db.parent_path() / name).string();
}

// The creature a run's time-lapse shows: the best valid evaluation of the
// experiment's highest tier (ties: the earlier ground). Empty when no
// ground of that tier has a valid evaluation.
struct BestCreature {
  coordinator::IndividualRef individual;
  int tier = 1;
  std::string ground;
  double fitness = 0.0;
};

Result<std::optional<BestCreature>> best_of_top_tier(const coordinator::Store& store, std::int64_t experiment) {
  auto grounds = store.grounds(experiment);
  MG_RETURN_IF_ERROR(grounds);
  int top = 1;
  for (const coordinator::GroundRow& g : *grounds) top = std::max(top, g.tier);
  std::optional<BestCreature> best;
  for (const coordinator::GroundRow& g : *grounds) {
    if (g.tier != top) continue;
    auto e = store.best_evaluation(g.id);
    MG_RETURN_IF_ERROR(e);
    if (!e->has_value() || (best && (*e)->fitness <= best->fitness)) continue;
    auto ref = store.individual_ref(g.id, (*e)->individual);
    MG_RETURN_IF_ERROR(ref);
    best = BestCreature{*ref, g.tier, g.label, (*e)->fitness};
  }
  return best;
}

}  // namespace

void draw_run_figures(const coordinator::Store& store, std::int64_t id, const std::string& name, bool several,
                      const std::string& db_path, RunFigures& out) {
  const std::string plot = figure_path(db_path, name, several, "fitness");
  const Status drawn = write_fitness_plot(store, id, plot, coordinator::PlotGrouping::kAuto);
  if (drawn.is_ok()) {
    out.written.push_back(plot + "  (fitness against tournaments)");
  } else {
    out.problems.push_back("fitness figure not written: " + drawn.message());
  }
  auto best = best_of_top_tier(store, id);
  if (!best.ok()) {
    out.problems.push_back("time-lapse not drawn: " + best.status().message());
    return;
  }
  if (!best->has_value()) return;
  const BestCreature& b = **best;
  const std::string lapse = figure_path(db_path, name, several, "best-tier" + std::to_string(b.tier));
  const Status replayed = write_replay(store, b.individual.id, lapse, replay::ReplayOptions{});
  if (replayed.is_ok()) {
    out.written.push_back(lapse + "  (time-lapse of the best Tier-" + std::to_string(b.tier) + " creature, individual " +
                      std::to_string(b.individual.id) + " of " + b.ground + ")");
  } else {
    out.problems.push_back("time-lapse not drawn: " + replayed.message());
  }
}

}  // namespace mg::plot
