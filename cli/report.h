// The study report of `morphogrid report` (docs/cli.md "report",
// docs/statistics.md "How report uses the library"): the light-following
// grounds of one experiment grouped by ground name (Tier 2: a vision
// setting; Tier 1: a direct-evolution baseline), per group the counts of
// runs and the summaries of each run's final best and mean of population
// and of its held-out assessment, and the comparisons of every pair of
// settings and of every setting with every baseline (analysis/).
//
// The grouping, the choice of a run's assessment, the paired design and
// the statistics are pure functions of store rows, so they are tested
// without a database; load_report() reads the rows.
//
// Failed runs (ground failed or cancelled), and finished runs without a
// value of the measure, are losses: they enter the rank tests and A12 as
// -inf (below every real value) and are left out of every mean, median
// and interval, with their count shown. Runs still waiting or running are
// no outcome yet: counted, left out of every statistic.
//
// Thread rules: pure functions and plain values.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/bootstrap.h"
#include "analysis/rank_tests.h"
#include "analysis/statistics.h"
#include "coordinator/store/store.h"
#include "coordinator/topology/topology.h"
#include "proto/status.h"

namespace mg::cli::report {

enum class GroupKind : std::uint8_t { kSetting, kBaseline };  // Tier 2 / Tier 1
std::string_view group_kind_name(GroupKind k);                // "setting", "baseline"

// What a run's ground state means for the statistics.
enum class RunOutcome : std::uint8_t { kFinished, kFailed, kUnfinished };
RunOutcome run_outcome(coordinator::GroundStage stage);  // failed and cancelled: kFailed

// The assessment a run is represented by (select_assessment).
struct RunAssessment {
  std::uint64_t individual = 0;
  int placements = 0;
  int valid = 0;
  std::uint64_t seed = 0;
  std::optional<double> mean;  // none when no placement was valid
  std::string assessed_at;
  int candidates = 0;  // assessments of this ground it was chosen from
};

// One run: one ground instance.
struct Run {
  std::int64_t ground_id = 0;
  std::string label;
  int replica = 0;
  coordinator::GroundStage stage = coordinator::GroundStage::kWaiting;
  std::string error;
  std::optional<std::int64_t> final_tournaments;  // of the last curve point
  std::optional<double> final_best;               // last curve point's best (finite only)
  std::optional<double> final_mean;
  std::optional<RunAssessment> assessment;
};

struct Group {
  std::string name;  // the ground name
  GroupKind kind = GroupKind::kSetting;
  int tier = 2;
  coordinator::VisionList vision;
  bool paired = false;      // source.paired
  std::string source_pool;  // Tier 2
  std::vector<Run> runs;    // by replica
};

// "follow-svd-sva (sva,svd)"; a baseline "light1 (tier 1)".
std::string group_label(const Group& g);

// Groups the experiment's light-task grounds by name, in file order; runs
// without curve or assessment (load_report fills them). `topology` gives
// source.paired. Errors: no light-task ground (kInvalidArgument).
Result<std::vector<Group>> group_light_grounds(const std::vector<coordinator::GroundRow>& grounds,
                                               const coordinator::Topology& topology);

// The groups named in `names` (ground names, any order), kept in file
// order; every group when `names` is empty. So the families the report
// adjusts with Holm are the comparisons asked about (a study file's main
// settings without its ablations, or one ablation with its setting).
// Errors: a name that is no light-following ground of the experiment
// (kInvalidArgument naming it and the experiment's), a name given twice.
Result<std::vector<Group>> select_groups(std::vector<Group> groups, const std::vector<std::string>& names);

// The assessment that represents a ground's run, from all of the
// experiment's assessments: of the ground's assessed individuals the one
// with the highest tournament fitness (the final best `assess` evaluates;
// ties: the lower number), and of its assessments the one with the most
// placements, then the latest assessed_at, then the higher seed. Empty
// when the ground has none.
std::optional<RunAssessment> select_assessment(std::span<const coordinator::AssessmentRow> rows,
                                               std::int64_t ground_id);

// Paired design: both groups paired settings on the same pool with the
// same number of replicas (replica i of both started from one seed).
bool paired_design(const Group& a, const Group& b);

enum class Measure : std::uint8_t { kAssessment, kFinalBest, kFinalMean };
std::string_view measure_name(Measure m);  // "assessment_mean", "final_best", "final_mean"

// A run's value of a measure: empty when it has none.
std::optional<double> run_value(const Run& run, Measure m);

// The sample a rank test sees: the values of finished runs that have one,
// in replica order, and `losses` runs (failed, or finished without a
// value) entering as -inf. Unfinished runs are not in it.
struct RankSample {
  std::vector<double> values;  // finite
  int losses = 0;
  std::vector<double> with_losses() const;  // values then `losses` x -inf
};
RankSample rank_sample(const Group& g, Measure m);

struct Counts {
  int runs = 0;
  int finished = 0;
  int failed = 0;      // failed or cancelled
  int unfinished = 0;  // waiting or running
  int assessed = 0;    // finished runs with an assessment
};
Counts count_runs(const Group& g);

// describe() of the finished runs' values of a measure (empty when none).
struct MeasureSummary {
  int values = 0;
  std::optional<analysis::Summary> summary;
};

struct GroupStats {
  Counts counts;
  MeasureSummary final_best, final_mean, assessment;
};

struct Interval {
  double estimate = 0.0;
  double lower = 0.0;
  double upper = 0.0;
};

struct IndependentAnalysis {
  RankSample x, y;
  std::optional<analysis::MannWhitneyResult> mann_whitney;
  std::optional<double> min_possible_p;  // 2 / C(n1 + n2, n1): the exact test's smallest p
  std::optional<double> p_holm;
  std::optional<double> a12;
  std::string magnitude;                  // a12_magnitude's name
  std::optional<Interval> a12_interval;   // bootstrap, with the losses
  std::optional<Interval> mean_difference;  // bootstrap, finished values only
  std::vector<std::string> notes;         // what could not be computed and why
};

struct PairedAnalysis {
  std::vector<int> replicas;  // the pairs kept, by replica
  std::vector<double> x, y;   // their values
  int dropped = 0;            // pairs left out: a run of the pair without a value
  std::optional<analysis::WilcoxonResult> wilcoxon;
  std::optional<double> min_possible_p;  // 2 / 2^n
  std::optional<double> p_holm;
  std::optional<Interval> mean_difference;
  std::vector<std::string> notes;
};

struct Comparison {
  std::size_t a = 0, b = 0;  // indices into Report::groups
  Measure measure = Measure::kFinalBest;
  std::string measure_reason;
  IndependentAnalysis independent;
  std::optional<PairedAnalysis> paired;
};

struct ReportOptions {
  double level = 0.95;
  std::size_t resamples = 10000;
  std::uint64_t seed = 0;  // the bootstrap seed of every interval
  std::vector<std::string> groups;  // select_groups(); empty: every light-following ground
};

struct Report {
  coordinator::ExperimentRow experiment;
  std::string database;
  ReportOptions options;
  std::vector<Group> groups;
  std::vector<GroupStats> stats;                 // per group
  std::vector<Comparison> setting_pairs;         // every pair of settings, in group order
  std::vector<Comparison> baseline_comparisons;  // every setting against every baseline
};

// The measure of a comparison: assessment means when every finished run
// of both groups is assessed (and each has one), else final best; with
// the reason in words.
std::pair<Measure, std::string> choose_measure(const Group& a, const Group& b);

// Statistics of the groups (with runs filled), Holm across each family.
// Errors: a statistic's own error (bad level or resamples).
Result<Report> compute_report(coordinator::ExperimentRow experiment, std::string database,
                              std::vector<Group> groups, const ReportOptions& options);

// Reads the experiment's grounds, curves, assessments and topology and
// computes the report. experiment: the id, or empty for the file's only
// experiment. Errors (kInvalidArgument, or kNotFound for an unknown id):
// no experiments, several without an id, no light grounds.
Result<Report> load_report(const coordinator::Store& store, std::optional<std::int64_t> experiment,
                           const std::string& database, std::optional<std::uint64_t> seed,
                           const ReportOptions& options);

}  // namespace mg::cli::report
