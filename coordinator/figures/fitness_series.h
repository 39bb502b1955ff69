// The study's fitness figure as data (docs/model.md, "The vision study"): the
// grounds of one experiment grouped into panels, each panel's runs (one ground
// instance = one run) with their best- and mean-of-population curves, and per
// measure the envelope (min..max over runs) and the mean over runs on a common
// grid of tournament counts. Pure: no drawing here (plot/fitness_figure.h
// draws it).
//
// Grouping (docs/cli.md "plot"):
//   kVision: one panel per Tier-2 (task, vision) setting; its runs are the
//            replicas of every Tier-2 ground with that setting. Tier 1 is
//            left out (it has no vision setting; `--by ground` shows it).
//   kGround: one panel per ground name (every tier); its runs are the
//            ground's replicas.
//   kAuto:   kVision when the experiment has a Tier-2 ground, else kGround.
// Panels are in the order their first ground appears in the store
// (ground_index, replica); runs within a panel likewise.
//
// Common grid: the sorted union of every run's stored tournament counts.
// A run's value at grid point t is step-wise: the value of its last stored
// point at or before t, for t from its first to its last stored point;
// outside that range (a ground still running, or not started) it has no
// value and takes no part in the envelope and mean at t. A point whose
// population had no valid individual has no value either, nor has a stored
// value that is not finite (so a damaged row cannot break a figure).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "coordinator/store/store.h"
#include "proto/status.h"

namespace mg::coordinator {

enum class PlotGrouping : std::uint8_t { kAuto, kVision, kGround };
std::string_view grouping_name(PlotGrouping g);  // "auto", "vision", "ground"

enum class FitnessMeasure : std::uint8_t { kBest, kMean };

// One run: one ground instance and its stored fitness curve.
struct FitnessRun {
  std::int64_t ground_id = 0;
  std::string label;  // the ground's label, e.g. "follow#2"
  std::vector<CurvePoint> points;  // by tournaments, ascending
};

struct FitnessPanel {
  std::string key;    // vision: "<task>|<vision>"; ground: the ground name
  std::string title;  // e.g. "signed distance + alpha", "walk (tier 1)"
  std::string task;   // "walk", "jump", "light"
  std::int64_t tournaments_total = 0;  // the largest target of its grounds
  std::vector<FitnessRun> runs;
};

struct FitnessFigure {
  std::int64_t experiment_id = 0;
  std::string experiment_name;
  PlotGrouping grouping = PlotGrouping::kVision;  // never kAuto once resolved
  EvaluationMode evaluation = EvaluationMode::kPhysics;  // the experiment's (experiments.evaluation)
  // A warning the figure shows in its header, "" for none: kStandInNote
  // for a stand-in experiment.
  std::string note;
  std::vector<FitnessPanel> panels;
};

// kAuto resolved against the grounds (kVision iff any has tier >= 2).
PlotGrouping resolve_grouping(const std::vector<GroundRow>& grounds, PlotGrouping requested);

// Panels for the grounds (runs without points). kInvalidArgument when there
// is nothing to plot: no grounds, or kVision and no Tier-2 ground.
// REQUIRES: by != kAuto.
Result<std::vector<FitnessPanel>> group_grounds(const std::vector<GroundRow>& grounds, PlotGrouping by);

// "signed distance + alpha" for {sva, svd}: the words in the study's order
// (signed distance, alpha, beta); "no vision" for an empty list.
std::string vision_title(const VisionList& vision);

// The task's fitness unit: walk and jump "m", light "m/s", else "".
std::string_view fitness_unit(std::string_view task);

// A stored point's value of one measure: empty when absent or not finite.
std::optional<double> stored_value(const CurvePoint& p, FitnessMeasure measure);

// One run's value at tournament count t, step-wise (see the top).
std::optional<double> value_at(const FitnessRun& run, FitnessMeasure measure, std::int64_t t);

// The sorted union of the runs' tournament counts.
std::vector<std::int64_t> common_grid(const std::vector<FitnessRun>& runs);

// Per grid point: how many runs have a value there and, when any does, the
// min, max and mean (sum in run order divided by the count) of them.
struct Envelope {
  std::vector<std::int64_t> tournaments;  // the common grid
  std::vector<int> runs;                  // runs with a value at each point
  std::vector<double> min, max, mean;     // meaningful where runs[i] > 0 (else 0)
};
Envelope envelope(const std::vector<FitnessRun>& runs, FitnessMeasure measure);

// The range of every stored value of both measures over the panels whose
// task has the given unit (the figure shares it between those panels);
// empty when none has a value.
struct ValueRange {
  double lo = 0.0;
  double hi = 0.0;
};
std::optional<ValueRange> value_range(const std::vector<FitnessPanel>& panels, std::string_view unit);

// Runs that have at least one stored point (what a panel's title counts).
int runs_with_points(const FitnessPanel& panel);

// Loads the figure of one experiment from a store (read-only use), with
// its evaluation mode and note.
// experiment: the id, or empty for the experiment with the largest id.
// Errors: kNotFound for an unknown id or a file without experiments;
// kInvalidArgument when nothing can be plotted (see group_grounds); store
// errors as the store reports them.
Result<FitnessFigure> load_fitness_figure(const Store& store, std::optional<std::int64_t> experiment,
                                          PlotGrouping by);

}  // namespace mg::coordinator
