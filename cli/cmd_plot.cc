// `morphogrid plot --db FILE [--experiment ID] --out FILE.svg|FILE.png
// [--by vision|ground] [--width PX] [--height PX]`: the study's fitness
// figure (docs/cli.md "plot"): one panel per setting, per run the best- and
// mean-of-population fitness against the tournament count, per measure the
// envelope over runs shaded and the mean over runs as a thick line.
// Opens the database read-only. Exit 2: an output name that is neither .svg
// nor .png, no such database file, not a morphogrid database or another
// schema version, an unknown experiment id, nothing to plot, a size out of
// range. Exit 1: the figure cannot be written.
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "cli/io.h"
#include "coordinator/figures/fitness_series.h"
#include "coordinator/store/store.h"
#include "plot/fitness_figure.h"

namespace mg::cli {
namespace {

struct PlotOptions {
  std::string db;
  std::int64_t experiment = 0;  // 0: the latest
  std::string out;
  std::string by;  // "", "vision", "ground"
  int width = 0;
  int height = 0;
};

int run_plot(const PlotOptions& o) {
  if (auto format = plot::plot_format(o.out); !format.ok()) {
    print_error("plot", format.status().message());
    return kExitBadInput;
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(o.db, ec)) {
    print_error("plot", "--db: " + o.db + ": no such database file");
    return kExitBadInput;
  }
  auto store = coordinator::Store::open(o.db, coordinator::Store::Mode::kReadOnly);
  if (!store.ok()) {
    print_error("plot", store.status().message());
    return exit_for(store.status());
  }
  const coordinator::PlotGrouping by = o.by == "vision"   ? coordinator::PlotGrouping::kVision
                                       : o.by == "ground" ? coordinator::PlotGrouping::kGround
                                                          : coordinator::PlotGrouping::kAuto;
  const std::optional<std::int64_t> experiment = o.experiment > 0 ? std::optional(o.experiment) : std::nullopt;
  auto figure = coordinator::load_fitness_figure(**store, experiment, by);
  if (!figure.ok()) {
    print_error("plot", figure.status().message());
    return exit_for(figure.status());
  }
  const plot::PlotSize size = plot::resolved_plot_size({o.width, o.height}, static_cast<int>(figure->panels.size()));
  if (Status s = plot::draw_fitness_figure(*figure, o.out, size); !s.is_ok()) {
    print_error("plot", s.message());
    return exit_for(s);
  }
  std::cout << "plot: wrote " << o.out << " (experiment " << figure->experiment_id << " \""
            << figure->experiment_name << "\", " << figure->panels.size() << " panel"
            << (figure->panels.size() == 1 ? "" : "s") << " by " << coordinator::grouping_name(figure->grouping)
            << ", " << size.width << "x" << size.height << " px)\n";
  return kExitOk;
}

}  // namespace

void add_plot_command(CLI::App& app, CommandList& commands) {
  auto opts = std::make_shared<PlotOptions>();
  CLI::App* sub = app.add_subcommand("plot", "Draw the fitness figure of an experiment (SVG or PNG)");
  sub->add_option("--db", opts->db, "Database file (opened read-only)")->required();
  sub->add_option("--experiment", opts->experiment, "Experiment id (default: the latest in the file)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--out", opts->out, "Output file: FILE.svg or FILE.png")->required();
  sub->add_option("--by", opts->by,
                  "Panels: one per Tier-2 vision setting (default when there is a Tier-2 ground) or per ground")
      ->check(CLI::IsMember({"vision", "ground"}));
  sub->add_option("--width", opts->width, "Figure width in px (default: from the number of panels)")
      ->check(CLI::Range(plot::kMinPlotSide, plot::kMaxPlotSide));
  sub->add_option("--height", opts->height, "Figure height in px (default: from the number of panels)")
      ->check(CLI::Range(plot::kMinPlotSide, plot::kMaxPlotSide));
  commands.push_back({sub, [opts]() { return run_plot(*opts); }});
}

}  // namespace mg::cli
