#include "cli/report.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <tuple>

namespace mg::cli::report {
namespace {

using coordinator::AssessmentRow;
using coordinator::GroundRow;
using coordinator::GroundStage;

Interval interval_of(const analysis::BootstrapInterval& b) { return {b.estimate, b.lower, b.upper}; }

// 2 / C(n1 + n2, n1), capped at 1: no two-sided exact U p-value is smaller.
double min_u_p(std::size_t n1, std::size_t n2) {
  double c = 1.0;
  for (std::size_t k = 1; k <= n1; ++k) c = c * static_cast<double>(n2 + k) / static_cast<double>(k);
  return std::min(1.0, 2.0 / c);
}

MeasureSummary summarise(const Group& g, Measure m, double level) {
  const RankSample s = rank_sample(g, m);
  MeasureSummary out;
  out.values = static_cast<int>(s.values.size());
  if (!s.values.empty()) {
    auto d = analysis::describe(s.values, level);
    if (d.ok()) out.summary = *d;
  }
  return out;
}

analysis::BootstrapOptions bootstrap_options(const ReportOptions& o) {
  analysis::BootstrapOptions b;
  b.resamples = o.resamples;
  b.level = o.level;
  b.seed = o.seed;
  return b;
}

// Mann-Whitney, A12 and their bootstrap intervals of two groups' samples.
Result<IndependentAnalysis> independent(const Group& ga, const Group& gb, Measure m, const ReportOptions& o) {
  IndependentAnalysis r;
  r.x = rank_sample(ga, m);
  r.y = rank_sample(gb, m);
  const std::vector<double> x = r.x.with_losses();
  const std::vector<double> y = r.y.with_losses();
  if (x.empty() || y.empty()) {
    r.notes.push_back("no test: " + std::string(x.empty() ? ga.name : gb.name) + " has no ended run");
    return r;
  }
  auto u = analysis::mann_whitney_u(x, y);
  MG_RETURN_IF_ERROR(u);
  r.mann_whitney = *u;
  r.min_possible_p = min_u_p(x.size(), y.size());
  auto a12 = analysis::vargha_delaney_a12(x, y);
  MG_RETURN_IF_ERROR(a12);
  r.a12 = *a12;
  auto mag = analysis::a12_magnitude(*a12);
  MG_RETURN_IF_ERROR(mag);
  r.magnitude = std::string(analysis::effect_magnitude_name(*mag));
  if (x.size() >= 2 && y.size() >= 2) {
    auto ci = analysis::bootstrap_a12(x, y, bootstrap_options(o));
    MG_RETURN_IF_ERROR(ci);
    r.a12_interval = interval_of(*ci);
  } else {
    r.notes.push_back("no A12 interval: it needs 2 runs per group");
  }
  if (r.x.values.size() >= 2 && r.y.values.size() >= 2) {
    auto ci = analysis::bootstrap_mean_difference(r.x.values, r.y.values, bootstrap_options(o));
    MG_RETURN_IF_ERROR(ci);
    r.mean_difference = interval_of(*ci);
  } else {
    r.notes.push_back("no interval of the difference of means: it needs 2 runs with a value per group");
  }
  return r;
}

// Wilcoxon signed-rank over the replicas where both runs have a value.
Result<PairedAnalysis> paired(const Group& ga, const Group& gb, Measure m, const ReportOptions& o) {
  PairedAnalysis r;
  for (std::size_t i = 0; i < ga.runs.size() && i < gb.runs.size(); ++i) {
    const Run& a = ga.runs[i];
    const Run& b = gb.runs[i];
    std::optional<double> va, vb;
    if (run_outcome(a.stage) == RunOutcome::kFinished) va = run_value(a, m);
    if (run_outcome(b.stage) == RunOutcome::kFinished) vb = run_value(b, m);
    if (!va.has_value() || !vb.has_value()) {
      ++r.dropped;
      continue;
    }
    r.replicas.push_back(a.replica);
    r.x.push_back(va.value());
    r.y.push_back(vb.value());
  }
  if (r.x.empty()) {
    r.notes.push_back("no paired test: no pair in which both runs have a value");
    return r;
  }
  auto w = analysis::wilcoxon_signed_rank(r.x, r.y);
  MG_RETURN_IF_ERROR(w);
  r.wilcoxon = *w;
  r.min_possible_p = std::min(1.0, 2.0 / std::ldexp(1.0, static_cast<int>(r.x.size())));
  if (r.x.size() >= 2) {
    auto ci = analysis::bootstrap_paired_mean_difference(r.x, r.y, bootstrap_options(o));
    MG_RETURN_IF_ERROR(ci);
    r.mean_difference = interval_of(*ci);
  } else {
    r.notes.push_back("no interval of the mean paired difference: it needs 2 pairs");
  }
  return r;
}

Result<Comparison> compare(const std::vector<Group>& groups, std::size_t a, std::size_t b, bool try_paired,
                           const ReportOptions& o) {
  Comparison c;
  c.a = a;
  c.b = b;
  std::tie(c.measure, c.measure_reason) = choose_measure(groups[a], groups[b]);
  auto ind = independent(groups[a], groups[b], c.measure, o);
  MG_RETURN_IF_ERROR(ind);
  c.independent = std::move(*ind);
  if (try_paired && paired_design(groups[a], groups[b])) {
    auto p = paired(groups[a], groups[b], c.measure, o);
    MG_RETURN_IF_ERROR(p);
    c.paired = std::move(*p);
  }
  return c;
}

// Holm across the comparisons' p-values of one test (those computed).
template <typename Get>
Status holm(std::vector<Comparison>& family, Get get) {
  std::vector<double> p;
  std::vector<std::optional<double>*> slots;
  for (Comparison& c : family) {
    auto [raw, adjusted] = get(c);
    if (!raw) continue;
    p.push_back(*raw);
    slots.push_back(adjusted);
  }
  auto adj = analysis::holm_adjust(p);
  MG_RETURN_IF_ERROR(adj);
  for (std::size_t i = 0; i < slots.size(); ++i) *slots[i] = (*adj)[i];
  return Status::ok();
}

Status adjust(std::vector<Comparison>& family) {
  MG_RETURN_IF_ERROR(holm(family, [](Comparison& c) {
    const auto& u = c.independent.mann_whitney;
    return std::pair{u ? std::optional(u->p_value) : std::nullopt, &c.independent.p_holm};
  }));
  return holm(family, [](Comparison& c) {
    std::optional<double> raw;
    std::optional<double>* slot = nullptr;
    if (c.paired) {
      slot = &c.paired->p_holm;
      if (c.paired->wilcoxon) raw = c.paired->wilcoxon->p_value;
    }
    return std::pair{raw, slot};
  });
}

}  // namespace

std::string_view group_kind_name(GroupKind k) { return k == GroupKind::kSetting ? "setting" : "baseline"; }

RunOutcome run_outcome(GroundStage stage) {
  switch (stage) {
    case GroundStage::kFinished: return RunOutcome::kFinished;
    case GroundStage::kFailed:
    case GroundStage::kCancelled: return RunOutcome::kFailed;
    default: return RunOutcome::kUnfinished;
  }
}

std::string group_label(const Group& g) {
  if (g.kind == GroupKind::kBaseline) return g.name + " (tier " + std::to_string(g.tier) + ")";
  return g.name + " (" + (g.vision.empty() ? std::string("no vision") : coordinator::format_vision_list(g.vision)) +
         ")";
}

Result<std::vector<Group>> group_light_grounds(const std::vector<GroundRow>& grounds,
                                               const coordinator::Topology& topology) {
  std::vector<Group> groups;
  std::map<std::string, std::size_t> index;
  for (const GroundRow& g : grounds) {
    if (g.task != "light") continue;
    auto [it, fresh] = index.emplace(g.name, groups.size());
    if (fresh) {
      Group group;
      group.name = g.name;
      group.tier = g.tier;
      group.kind = g.tier >= 2 ? GroupKind::kSetting : GroupKind::kBaseline;
      group.vision = g.vision;
      for (const auto& def : topology.grounds) {
        if (def.name != g.name) continue;
        group.paired = def.paired;
        group.source_pool = def.source_pool;
      }
      groups.push_back(std::move(group));
    }
    Run run;
    run.ground_id = g.id;
    run.label = g.label;
    run.replica = g.replica;
    run.stage = g.status;
    run.error = g.error;
    groups[it->second].runs.push_back(std::move(run));
  }
  if (groups.empty()) return Status::invalid_argument("the experiment has no light-following grounds (task = \"light\")");
  for (Group& group : groups) {
    std::sort(group.runs.begin(), group.runs.end(), [](const Run& a, const Run& b) { return a.replica < b.replica; });
  }
  return groups;
}

std::optional<RunAssessment> select_assessment(std::span<const AssessmentRow> rows, std::int64_t ground_id) {
  const AssessmentRow* best = nullptr;
  int candidates = 0;
  const auto fitness = [](const AssessmentRow& r) {
    return r.tournament_fitness.value_or(-std::numeric_limits<double>::infinity());
  };
  // True when a represents the run better than b (see the header).
  const auto better = [&](const AssessmentRow& a, const AssessmentRow& b) {
    if (a.individual != b.individual) {
      if (fitness(a) != fitness(b)) return fitness(a) > fitness(b);
      return a.individual < b.individual;
    }
    if (a.placements != b.placements) return a.placements > b.placements;
    if (a.assessed_at != b.assessed_at) return a.assessed_at > b.assessed_at;
    return a.seed > b.seed;
  };
  for (const AssessmentRow& r : rows) {
    if (r.ground_id != ground_id) continue;
    ++candidates;
    if (best == nullptr || better(r, *best)) best = &r;
  }
  if (best == nullptr) return std::nullopt;
  RunAssessment a;
  a.individual = best->individual;
  a.placements = best->placements;
  a.valid = best->valid;
  a.seed = best->seed;
  a.mean = best->mean && std::isfinite(*best->mean) ? best->mean : std::nullopt;
  a.assessed_at = best->assessed_at;
  a.candidates = candidates;
  return a;
}

bool paired_design(const Group& a, const Group& b) {
  return a.kind == GroupKind::kSetting && b.kind == GroupKind::kSetting && a.paired && b.paired &&
         !a.source_pool.empty() && a.source_pool == b.source_pool && a.runs.size() == b.runs.size();
}

std::string_view measure_name(Measure m) {
  switch (m) {
    case Measure::kAssessment: return "assessment_mean";
    case Measure::kFinalBest: return "final_best";
    case Measure::kFinalMean: return "final_mean";
  }
  return "?";
}

std::optional<double> run_value(const Run& run, Measure m) {
  switch (m) {
    case Measure::kAssessment: return run.assessment ? run.assessment->mean : std::nullopt;
    case Measure::kFinalBest: return run.final_best;
    case Measure::kFinalMean: return run.final_mean;
  }
  return std::nullopt;
}

std::vector<double> RankSample::with_losses() const {
  std::vector<double> out = values;
  out.insert(out.end(), static_cast<std::size_t>(losses), -std::numeric_limits<double>::infinity());
  return out;
}

RankSample rank_sample(const Group& g, Measure m) {
  RankSample s;
  for (const Run& run : g.runs) {
    const RunOutcome outcome = run_outcome(run.stage);
    if (outcome == RunOutcome::kUnfinished) continue;
    std::optional<double> v;
    if (outcome == RunOutcome::kFinished) v = run_value(run, m);
    if (v.has_value()) {
      s.values.push_back(v.value());
    } else {
      ++s.losses;
    }
  }
  return s;
}

Counts count_runs(const Group& g) {
  Counts c;
  for (const Run& run : g.runs) {
    ++c.runs;
    switch (run_outcome(run.stage)) {
      case RunOutcome::kFinished:
        ++c.finished;
        if (run.assessment) ++c.assessed;
        break;
      case RunOutcome::kFailed: ++c.failed; break;
      case RunOutcome::kUnfinished: ++c.unfinished; break;
    }
  }
  return c;
}

std::pair<Measure, std::string> choose_measure(const Group& a, const Group& b) {
  const Counts ca = count_runs(a);
  const Counts cb = count_runs(b);
  if (ca.finished > 0 && cb.finished > 0 && ca.assessed == ca.finished && cb.assessed == cb.finished) {
    return {Measure::kAssessment, "every finished run of both groups is assessed"};
  }
  const Group& short_of = ca.finished == 0 || ca.assessed < ca.finished ? a : b;
  const Counts& c = &short_of == &a ? ca : cb;
  if (c.finished == 0) return {Measure::kFinalBest, short_of.name + ": no finished run"};
  return {Measure::kFinalBest, short_of.name + ": " + std::to_string(c.assessed) + " of " +
                                   std::to_string(c.finished) + " finished runs assessed"};
}

Result<Report> compute_report(coordinator::ExperimentRow experiment, std::string database, std::vector<Group> groups,
                              const ReportOptions& options) {
  if (!(options.level > 0.0 && options.level < 1.0)) {
    return Status::invalid_argument("--level: must be in (0, 1), got " + std::to_string(options.level));
  }
  if (options.resamples < 1) return Status::invalid_argument("--resamples: must be at least 1");
  Report r;
  r.experiment = std::move(experiment);
  r.database = std::move(database);
  r.options = options;
  r.groups = std::move(groups);
  for (const Group& g : r.groups) {
    r.stats.push_back({count_runs(g), summarise(g, Measure::kFinalBest, options.level),
                       summarise(g, Measure::kFinalMean, options.level),
                       summarise(g, Measure::kAssessment, options.level)});
  }
  const auto n = r.groups.size();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      if (r.groups[i].kind != GroupKind::kSetting || r.groups[j].kind != GroupKind::kSetting) continue;
      auto c = compare(r.groups, i, j, true, options);
      MG_RETURN_IF_ERROR(c);
      r.setting_pairs.push_back(std::move(*c));
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (r.groups[i].kind != GroupKind::kSetting) continue;
    for (std::size_t j = 0; j < n; ++j) {
      if (r.groups[j].kind != GroupKind::kBaseline) continue;
      auto c = compare(r.groups, i, j, false, options);
      MG_RETURN_IF_ERROR(c);
      r.baseline_comparisons.push_back(std::move(*c));
    }
  }
  MG_RETURN_IF_ERROR(adjust(r.setting_pairs));
  MG_RETURN_IF_ERROR(adjust(r.baseline_comparisons));
  return r;
}

namespace {

Result<coordinator::ExperimentRow> pick_experiment(const coordinator::Store& store,
                                                   std::optional<std::int64_t> experiment) {
  if (experiment) {
    auto row = store.experiment(*experiment);
    if (!row.ok()) return Status::not_found("--experiment " + std::to_string(*experiment) + ": no such experiment");
    return row;
  }
  auto rows = store.experiments();
  MG_RETURN_IF_ERROR(rows);
  if (rows->empty()) return Status::invalid_argument("the database holds no experiment");
  if (rows->size() > 1) {
    std::string ids;
    for (const auto& e : *rows) ids += (ids.empty() ? "" : ", ") + std::to_string(e.id);
    return Status::invalid_argument("the database holds " + std::to_string(rows->size()) +
                                    " experiments (ids " + ids + "): choose one with --experiment");
  }
  return rows->front();
}

}  // namespace

Result<std::vector<Group>> select_groups(std::vector<Group> groups, const std::vector<std::string>& names) {
  if (names.empty()) return groups;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (std::find(names.begin(), names.begin() + static_cast<std::ptrdiff_t>(i), names[i]) !=
        names.begin() + static_cast<std::ptrdiff_t>(i)) {
      return Status::invalid_argument("--groups: \"" + names[i] + "\" is given twice");
    }
    const bool known = std::any_of(groups.begin(), groups.end(), [&](const Group& g) { return g.name == names[i]; });
    if (!known) {
      std::string all;
      for (const Group& g : groups) all += (all.empty() ? "" : ", ") + g.name;
      return Status::invalid_argument("--groups: no light-following ground named \"" + names[i] + "\" (there are: " +
                                      all + ")");
    }
  }
  std::vector<Group> kept;
  for (Group& g : groups) {
    if (std::find(names.begin(), names.end(), g.name) != names.end()) kept.push_back(std::move(g));
  }
  return kept;
}

Result<Report> load_report(const coordinator::Store& store, std::optional<std::int64_t> experiment,
                           const std::string& database, std::optional<std::uint64_t> seed,
                           const ReportOptions& options) {
  auto row = pick_experiment(store, experiment);
  MG_RETURN_IF_ERROR(row);
  const std::string context = "experiment " + std::to_string(row->id) + " \"" + row->name + "\"";
  auto topology = coordinator::parse_topology(row->topology, row->topology_file);
  if (!topology.ok()) return topology.status().with_context(context + ": stored topology");
  auto grounds = store.grounds(row->id);
  MG_RETURN_IF_ERROR(grounds);
  auto groups = group_light_grounds(*grounds, *topology);
  if (!groups.ok()) return groups.status().with_context(context);
  groups = select_groups(std::move(groups).value(), options.groups);
  if (!groups.ok()) return groups.status().with_context(context);
  auto assessments = store.assessments(row->id);
  MG_RETURN_IF_ERROR(assessments);
  for (Group& g : *groups) {
    for (Run& run : g.runs) {
      auto curve = store.fitness_curve(run.ground_id);
      MG_RETURN_IF_ERROR(curve);
      if (!curve->empty()) {
        const coordinator::CurvePoint& last = curve->back();
        run.final_tournaments = last.tournaments;
        if (last.best && std::isfinite(*last.best)) run.final_best = last.best;
        if (last.mean && std::isfinite(*last.mean)) run.final_mean = last.mean;
      }
      run.assessment = select_assessment(*assessments, run.ground_id);
    }
  }
  ReportOptions o = options;
  o.seed = seed.value_or(row->seed);
  return compute_report(std::move(*row), database, std::move(*groups), o);
}

}  // namespace mg::cli::report
