#include "plot/fitness_figure.h"

#include <cairo.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <vector>

#include "plot/cairo_output.h"
#include "plot/fitness_panel.h"
#include "web/xml_escape.h"

namespace mg::plot {
namespace {

using coordinator::FitnessFigure;

constexpr double kMargin = 16.0;
constexpr int kPanelWidth = 470;
constexpr int kPanelHeight = 340;
constexpr double kMinPanelWidth = 220.0;
constexpr double kMinPanelHeight = 160.0;

int columns_for(int panels) {
  if (panels <= 1) return 1;
  if (panels == 2 || panels == 4) return 2;
  if (panels <= 9) return 3;
  return 4;
}

struct Cell {
  double x, y, w, h;
};

// The panels' boxes: a grid below the header, filled row by row.
std::vector<Cell> layout(int panels, const PlotSize& size) {
  const int cols = columns_for(panels);
  const int rows = (panels + cols - 1) / cols;
  const double cw = (size.width - 2.0 * kMargin) / cols;
  const double ch = (size.height - kHeaderHeight - kMargin) / std::max(rows, 1);
  std::vector<Cell> cells;
  for (int i = 0; i < panels; ++i) {
    cells.push_back({kMargin + (i % cols) * cw, kHeaderHeight + (i / cols) * ch, cw, ch});
  }
  return cells;
}

Status check_size(const PlotSize& size, int panels) {
  for (const auto& [name, value] : {std::pair<const char*, int>{"width", size.width}, {"height", size.height}}) {
    if (value < kMinPlotSide || value > kMaxPlotSide) {
      return Status::invalid_argument(std::string("--") + name + ": must be in [" + std::to_string(kMinPlotSide) +
                                      ", " + std::to_string(kMaxPlotSide) + "] px, got " + std::to_string(value));
    }
  }
  const Cell c = layout(panels, size).front();
  if (c.w < kMinPanelWidth || c.h < kMinPanelHeight) {
    return Status::invalid_argument("--width/--height: " + std::to_string(size.width) + "x" +
                                    std::to_string(size.height) + " px is too small for " + std::to_string(panels) +
                                    " panels (each needs at least 220x160 px)");
  }
  return Status::ok();
}

void draw_panel_at(cairo_t* cr, const FitnessFigure& figure, std::size_t i, const Cell& cell) {
  const auto& panel = figure.panels[i];
  const auto y = shared_y_ticks(figure, std::string(coordinator::fitness_unit(panel.task)));
  draw_fitness_panel(cr, panel, y, cell.w, cell.h);
}

Status write_png(const FitnessFigure& figure, const std::string& path, const PlotSize& size) {
  const auto cells = layout(static_cast<int>(figure.panels.size()), size);
  return write_png_file(size.width, size.height, [&](cairo_t* cr) {
    draw_figure_header(cr, figure, size.width, size.height);
    for (std::size_t i = 0; i < cells.size(); ++i) {
      cairo_save(cr);
      cairo_translate(cr, cells[i].x, cells[i].y);
      draw_panel_at(cr, figure, i, cells[i]);
      cairo_restore(cr);
    }
  }, path);
}

Result<std::string> svg_text(const FitnessFigure& figure, const PlotSize& size) {
  const double w = size.width;
  const double h = size.height;
  std::string doc = svg_document_head(size.width, size.height,
                                      figure.experiment_name + " (experiment " +
                                          std::to_string(figure.experiment_id) + "): fitness against tournaments");
  if (!figure.note.empty()) doc += "<desc id=\"figure-note\">" + web::xml_escape(figure.note) + "</desc>\n";
  auto header = render_svg_part(w, h, [&](cairo_t* cr) { draw_figure_header(cr, figure, w, h); });
  MG_RETURN_IF_ERROR(header);
  auto header_body = svg_body(*header, "header-");
  MG_RETURN_IF_ERROR(header_body);
  doc += "<g id=\"figure-header\">" + *header_body + "</g>\n";

  const auto cells = layout(static_cast<int>(figure.panels.size()), size);
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const Cell& c = cells[i];
    auto part = render_svg_part(c.w, c.h, [&](cairo_t* cr) { draw_panel_at(cr, figure, i, c); });
    MG_RETURN_IF_ERROR(part);
    const std::string id = "panel-" + std::to_string(i + 1);
    auto body = svg_body(*part, id + "-");
    MG_RETURN_IF_ERROR(body);
    char translate[96];
    std::snprintf(translate, sizeof translate, "translate(%.2f %.2f)", c.x, c.y);
    doc += "<g class=\"panel\" id=\"" + id + "\" transform=\"" + translate + "\">\n<title>" +
           web::xml_escape(panel_heading(figure.panels[i])) + "</title>" + *body + "</g>\n";
  }
  doc += "</svg>\n";
  return doc;
}

Status write_svg(const FitnessFigure& figure, const std::string& path, const PlotSize& size) {
  auto doc = svg_text(figure, size);
  MG_RETURN_IF_ERROR(doc);
  return write_text_file(path, *doc);
}

}  // namespace

Result<PlotFormat> plot_format(const std::string& out_path) {
  const std::size_t dot = out_path.rfind('.');
  const std::size_t slash = out_path.rfind('/');
  std::string ext;
  if (dot != std::string::npos && (slash == std::string::npos || dot > slash)) ext = out_path.substr(dot);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".svg") return PlotFormat::kSvg;
  if (ext == ".png") return PlotFormat::kPng;
  return Status::invalid_argument("--out: \"" + out_path + "\" must end in .svg or .png" +
                                  (ext.empty() ? std::string(" (it has no extension)") : ", not " + ext));
}

PlotSize default_plot_size(int panels) {
  const int n = std::max(panels, 1);
  const int cols = columns_for(n);
  const int rows = (n + cols - 1) / cols;
  return {static_cast<int>(2.0 * kMargin) + cols * kPanelWidth,
          static_cast<int>(kHeaderHeight + kMargin) + rows * kPanelHeight};
}

PlotSize resolved_plot_size(PlotSize requested, int panels) {
  const PlotSize chosen = default_plot_size(panels);
  if (requested.width == 0) requested.width = chosen.width;
  if (requested.height == 0) requested.height = chosen.height;
  return requested;
}

Status draw_fitness_figure(const FitnessFigure& figure, const std::string& out_path, PlotSize size) {
  MG_ASSERT(figure.grouping != coordinator::PlotGrouping::kAuto, "draw_fitness_figure: unresolved grouping");
  auto format = plot_format(out_path);
  MG_RETURN_IF_ERROR(format);
  if (figure.panels.empty()) return Status::invalid_argument("the figure has no panels");
  const int panels = static_cast<int>(figure.panels.size());
  size = resolved_plot_size(size, panels);
  MG_RETURN_IF_ERROR(check_size(size, panels));
  return *format == PlotFormat::kSvg ? write_svg(figure, out_path, size) : write_png(figure, out_path, size);
}

Result<std::string> fitness_figure_svg(const FitnessFigure& figure, PlotSize size) {
  MG_ASSERT(figure.grouping != coordinator::PlotGrouping::kAuto, "fitness_figure_svg: unresolved grouping");
  if (figure.panels.empty()) return Status::invalid_argument("the figure has no panels");
  const int panels = static_cast<int>(figure.panels.size());
  size = resolved_plot_size(size, panels);
  MG_RETURN_IF_ERROR(check_size(size, panels));
  return svg_text(figure, size);
}

Status write_fitness_plot(const coordinator::Store& store, std::optional<std::int64_t> experiment,
                          const std::string& out_path, coordinator::PlotGrouping by, PlotSize size) {
  MG_RETURN_IF_ERROR(plot_format(out_path));
  auto figure = coordinator::load_fitness_figure(store, experiment, by);
  MG_RETURN_IF_ERROR(figure);
  return draw_fitness_figure(*figure, out_path, size);
}

}  // namespace mg::plot
