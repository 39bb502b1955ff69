// Drawing the fitness figure (coordinator/figures/fitness_series.h) with
// cairo, as SVG or PNG (docs/cli.md "plot"). One drawing routine renders a
// panel and the figure's header into any cairo context: an image surface
// written as PNG, or one SVG surface per part composed into one document
// in which every panel is a `<g class="panel" id="panel-N">` with a
// `<title>` naming its setting and run count.
//
// Sizes are in pixels (SVG user units = px); text is DejaVu Sans, at least
// 11 px. Errors: kInvalidArgument for an output name that ends neither in
// .svg nor .png or a size out of range (the message names it); kIoError
// when the file cannot be written; kInternal for a cairo failure (its
// message kept).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "coordinator/figures/fitness_series.h"
#include "coordinator/store/store.h"
#include "proto/status.h"

namespace mg::plot {

enum class PlotFormat : std::uint8_t { kSvg, kPng };

// From the file name's extension, case-insensitive: ".svg" or ".png".
Result<PlotFormat> plot_format(const std::string& out_path);

// The figure's size in px; 0: chosen from the panel count
// (default_plot_size). Each side in [kMinPlotSide, kMaxPlotSide].
struct PlotSize {
  int width = 0;
  int height = 0;
};
inline constexpr int kMinPlotSide = 200;
inline constexpr int kMaxPlotSide = 8000;
// About 470 x 340 px per panel, in a grid of 1-4 columns, plus the header.
PlotSize default_plot_size(int panels);
// `requested` with each 0 side taken from default_plot_size(panels).
PlotSize resolved_plot_size(PlotSize requested, int panels);

// Draws `figure` into out_path, the format from its extension.
// REQUIRES: figure.grouping is resolved (not kAuto).
Status draw_fitness_figure(const coordinator::FitnessFigure& figure, const std::string& out_path,
                           PlotSize size = {});

// The SVG document draw_fitness_figure writes for a .svg name, as text
// (for pages that inline it, e.g. `report --html`).
// REQUIRES: figure.grouping is resolved (not kAuto).
Result<std::string> fitness_figure_svg(const coordinator::FitnessFigure& figure, PlotSize size = {});

// The library entry for `plot`, `run`'s summary and demo.sh: loads the
// experiment's figure from the store (load_fitness_figure: experiment
// empty = the latest experiment; by kAuto = vision when there is a Tier-2
// ground) and draws it. The format is checked before the store is read.
Status write_fitness_plot(const coordinator::Store& store, std::optional<std::int64_t> experiment,
                          const std::string& out_path, coordinator::PlotGrouping by, PlotSize size = {});

}  // namespace mg::plot
