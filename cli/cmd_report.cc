// `morphogrid report --db FILE [--experiment ID] [--groups NAME,...] [--json]
// [--html FILE] [--level L] [--resamples N] [--seed S]`: the vision study's report
// (docs/cli.md "report"): per light-following ground name a group of runs
// with their counts and summaries, every pair of Tier-2 settings and every
// setting against every Tier-1 baseline compared (cli/report.h). Opens the
// database read-only. Exit 2: a bad option, no such database file, not a
// morphogrid database, an unknown experiment, several experiments without
// --experiment, an experiment without light grounds, a --groups name that
// is none of them. Exit 1: a read
// failure, or the page cannot be written.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include "cli/commands.h"
#include "cli/io.h"
#include "cli/report.h"
#include "cli/report_output.h"
#include "coordinator/figures/fitness_series.h"
#include "plot/assessment_figure.h"
#include "plot/cairo_output.h"
#include "plot/fitness_figure.h"

namespace mg::cli {
namespace {

struct ReportCliOptions {
  std::string db;
  std::int64_t experiment = 0;  // 0: the only one
  bool json = false;
  std::string html;
  double level = 0.95;
  std::int64_t resamples = 10000;
  std::string seed;  // empty: the experiment's seed
  std::vector<std::string> groups;
};

Result<std::optional<std::uint64_t>> parse_seed(const std::string& text) {
  if (text.empty()) return std::optional<std::uint64_t>();
  const Status bad = Status::invalid_argument("--seed: must be an integer in [0, 2^64), got \"" + text + "\"");
  if (text.find_first_not_of("0123456789") != std::string::npos) return bad;
  try {
    return std::optional<std::uint64_t>(static_cast<std::uint64_t>(std::stoull(text)));
  } catch (const std::out_of_range&) {
    return bad;
  }
}

// The page's assessment figure: a column per group with assessed runs.
plot::AssessmentFigure assessment_figure(const report::Report& r) {
  plot::AssessmentFigure f;
  f.title = r.experiment.name + ": held-out assessment mean per run";
  f.y_label = "assessment mean (m/s)";
  for (std::size_t i = 0; i < r.groups.size(); ++i) {
    const report::Group& g = r.groups[i];
    plot::AssessmentColumn c;
    c.name = g.name;
    const std::string vision = g.vision.empty() ? "no vision" : coordinator::format_vision_list(g.vision);
    c.subtitle = g.kind == report::GroupKind::kBaseline ? "tier 1, " + vision : vision;
    const report::RankSample s = report::rank_sample(g, report::Measure::kAssessment);
    c.values = s.values;
    c.missing = r.stats[i].counts.runs - static_cast<int>(s.values.size());
    if (const auto& sum = r.stats[i].assessment.summary) {
      c.mean = sum->mean;
      if (sum->mean_ci) c.lower = sum->mean_ci->lower, c.upper = sum->mean_ci->upper;
    }
    f.columns.push_back(std::move(c));
  }
  return f;
}

Status write_html(const report::Report& r, const coordinator::Store& store, const std::string& path) {
  std::string fitness;
  auto figure = coordinator::load_fitness_figure(store, r.experiment.id, coordinator::PlotGrouping::kAuto);
  if (figure.ok()) {
    auto svg = plot::fitness_figure_svg(*figure);
    MG_RETURN_IF_ERROR(svg);
    fitness = std::move(*svg);
  }
  auto assessment = plot::assessment_figure_svg(assessment_figure(r));
  MG_RETURN_IF_ERROR(assessment);
  return plot::write_text_file(path, report::report_html(r, fitness, *assessment));
}

int run_report(const ReportCliOptions& o) {
  if (!(o.level > 0.0 && o.level < 1.0)) {
    print_error("report", "--level: must be in (0, 1), got " + std::to_string(o.level));
    return kExitBadInput;
  }
  if (o.resamples < 1 || o.resamples > 10000000) {
    print_error("report", "--resamples: must be in [1, 10000000], got " + std::to_string(o.resamples));
    return kExitBadInput;
  }
  auto seed = parse_seed(o.seed);
  if (!seed.ok()) {
    print_error("report", seed.status().message());
    return kExitBadInput;
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(o.db, ec)) {
    print_error("report", "--db: " + o.db + ": no such database file");
    return kExitBadInput;
  }
  auto store = coordinator::Store::open(o.db, coordinator::Store::Mode::kReadOnly);
  if (!store.ok()) {
    print_error("report", store.status().message());
    return exit_for(store.status());
  }
  report::ReportOptions options;
  options.level = o.level;
  options.resamples = static_cast<std::size_t>(o.resamples);
  options.groups = o.groups;
  const auto experiment = o.experiment > 0 ? std::optional(o.experiment) : std::nullopt;
  auto r = report::load_report(**store, experiment, o.db, *seed, options);
  if (!r.ok()) {
    print_error("report", r.status().message());
    return exit_for(r.status());
  }
  if (!o.html.empty()) {
    if (Status s = write_html(*r, **store, o.html); !s.is_ok()) {
      print_error("report", "--html: " + s.message());
      return exit_for(s);
    }
  }
  if (o.json) {
    std::cout << report::report_json(*r).dump(2) << "\n";
  } else {
    std::cout << report::report_text(*r);
    if (!o.html.empty()) std::cout << "\npage " << o.html << "\n";
  }
  return kExitOk;
}

}  // namespace

void add_report_command(CLI::App& app, CommandList& commands) {
  auto opts = std::make_shared<ReportCliOptions>();
  CLI::App* sub = app.add_subcommand("report", "Compare the vision settings of a light-following study");
  sub->add_option("--db", opts->db, "Database file (opened read-only)")->required();
  sub->add_option("--experiment", opts->experiment, "Experiment id (required when the file holds several)")
      ->check(CLI::PositiveNumber);
  sub->add_flag("--json", opts->json, "Print one JSON object (docs/cli.md \"report --json\")");
  sub->add_option("--html", opts->html, "Also write a standalone page with the tables and figures");
  sub->add_option("--level", opts->level, "Confidence level of every interval")->capture_default_str();
  sub->add_option("--resamples", opts->resamples, "Bootstrap resamples per interval")->capture_default_str();
  sub->add_option("--seed", opts->seed, "Bootstrap seed (default: the experiment's seed)");
  sub->add_option("--groups", opts->groups,
                  "Only these light-following ground names, comma separated (default: all); the comparisons "
                  "and Holm's families are among them")
      ->delimiter(',');
  commands.push_back({sub, [opts]() { return run_report(*opts); }});
}

}  // namespace mg::cli
