#include "plot/fitness_panel.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

namespace mg::plot {
namespace {

using coordinator::AxisTicks;
using coordinator::Envelope;
using coordinator::FitnessMeasure;
using coordinator::FitnessPanel;
using coordinator::FitnessRun;

constexpr const char* kFont = "DejaVu Sans";
constexpr double kTitleSize = 13.0;
constexpr double kLabelSize = 12.0;
constexpr double kTickSize = 11.0;

struct Rgb {
  double r, g, b;
};
constexpr Rgb kBestColour{0.106, 0.373, 0.659};  // blue
constexpr Rgb kMeanColour{0.855, 0.408, 0.071};  // orange
constexpr Rgb kInk{0.13, 0.13, 0.13};
constexpr Rgb kGrid{0.88, 0.88, 0.88};

// " · 3 runs": the end of a panel's heading.
std::string run_count_suffix(const FitnessPanel& panel) {
  const int runs = coordinator::runs_with_points(panel);
  return " \u00b7 " + std::to_string(runs) + (runs == 1 ? " run" : " runs");
}

const Rgb& colour_of(FitnessMeasure m) { return m == FitnessMeasure::kBest ? kBestColour : kMeanColour; }

void set_colour(cairo_t* cr, const Rgb& c, double alpha = 1.0) { cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha); }

void set_font(cairo_t* cr, double size, bool bold = false) {
  cairo_select_font_face(cr, kFont, CAIRO_FONT_SLANT_NORMAL, bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

// Text with its anchor at x (0 left, 0.5 centre, 1 right) on baseline y.
void text_at(cairo_t* cr, const std::string& text, double x, double y, double anchor = 0.0) {
  cairo_text_extents_t ext;
  cairo_text_extents(cr, text.c_str(), &ext);
  cairo_move_to(cr, x - anchor * ext.x_advance, y);
  cairo_show_text(cr, text.c_str());
}

double text_width(cairo_t* cr, const std::string& text) {
  cairo_text_extents_t ext;
  cairo_text_extents(cr, text.c_str(), &ext);
  return ext.x_advance;
}

// A panel's title + suffix in bold at kTitleSize, or smaller down to
// kTickSize, or with the title cut short by an ellipsis (the suffix, the
// run count, is kept), so that it stays within max_width.
void fit_title(cairo_t* cr, const std::string& title, const std::string& suffix, double x, double y,
               double max_width) {
  for (double size = kTitleSize; size >= kTickSize; size -= 1.0) {
    set_font(cr, size, true);
    if (text_width(cr, title + suffix) <= max_width) {
      text_at(cr, title + suffix, x, y);
      return;
    }
  }
  std::string cut = title;
  while (!cut.empty() && text_width(cr, cut + "\u2026" + suffix) > max_width) {
    // Drop the last UTF-8 character: its continuation bytes, then its lead.
    while (!cut.empty() && (static_cast<unsigned char>(cut.back()) & 0xC0) == 0x80) cut.pop_back();
    if (!cut.empty()) cut.pop_back();
  }
  text_at(cr, cut + "\u2026" + suffix, x, y);
}

// Maps data to the plot area.
struct Frame {
  double left, top, right, bottom;
  double x_lo, x_hi, y_lo, y_hi;
  double px(double x) const { return left + (x - x_lo) / (x_hi - x_lo) * (right - left); }
  double py(double y) const { return bottom - (y - y_lo) / (y_hi - y_lo) * (bottom - top); }
};

// Polylines through (t, v), broken where v is missing.
void stroke_series(cairo_t* cr, const Frame& f, const std::vector<std::int64_t>& t,
                   const std::vector<std::optional<double>>& v, const Rgb& colour, double alpha, double width) {
  bool open = false;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!v[i]) {
      open = false;
      continue;
    }
    const double x = f.px(static_cast<double>(t[i]));
    const double y = f.py(*v[i]);
    if (open) {
      cairo_line_to(cr, x, y);
    } else {
      cairo_new_sub_path(cr);
      cairo_move_to(cr, x, y);
      // A lone point still shows: a zero-length segment with round caps.
      cairo_line_to(cr, x, y);
      open = true;
    }
  }
  set_colour(cr, colour, alpha);
  cairo_set_line_width(cr, width);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_stroke(cr);
}

// The min..max band of an envelope, one polygon per stretch of grid points
// where some run has a value.
void fill_band(cairo_t* cr, const Frame& f, const Envelope& e, const Rgb& colour) {
  std::size_t i = 0;
  const std::size_t n = e.tournaments.size();
  while (i < n) {
    if (e.runs[i] == 0) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j + 1 < n && e.runs[j + 1] > 0) ++j;
    cairo_new_sub_path(cr);
    for (std::size_t k = i; k <= j; ++k) cairo_line_to(cr, f.px(static_cast<double>(e.tournaments[k])), f.py(e.max[k]));
    for (std::size_t k = j + 1; k-- > i;) cairo_line_to(cr, f.px(static_cast<double>(e.tournaments[k])), f.py(e.min[k]));
    cairo_close_path(cr);
    i = j + 1;
  }
  set_colour(cr, colour, 0.20);
  cairo_fill(cr);
}

std::vector<std::optional<double>> envelope_means(const Envelope& e) {
  std::vector<std::optional<double>> out(e.tournaments.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (e.runs[i] > 0) out[i] = e.mean[i];
  }
  return out;
}

// A run's own line; fainter the more runs share the panel, so that the
// envelope and the mean stay readable with a study's hundred runs.
void stroke_run(cairo_t* cr, const Frame& f, const FitnessRun& run, FitnessMeasure m, std::size_t runs) {
  std::vector<std::int64_t> t;
  std::vector<std::optional<double>> v;
  for (const auto& p : run.points) {
    t.push_back(p.tournaments);
    v.push_back(coordinator::stored_value(p, m));
  }
  const double alpha = std::clamp(0.9 / std::sqrt(static_cast<double>(std::max<std::size_t>(runs, 1))), 0.08, 0.5);
  stroke_series(cr, f, t, v, colour_of(m), alpha, 0.8);
}

void draw_axes(cairo_t* cr, const Frame& f, const AxisTicks& x, const AxisTicks& y, const std::string& y_label) {
  // Horizontal grid lines at the y ticks, the zero line a little darker.
  cairo_set_line_width(cr, 1.0);
  for (double v : y.values) {
    const double py = std::round(f.py(v)) + 0.5;
    set_colour(cr, v == 0.0 && y.lo < 0.0 ? Rgb{0.70, 0.70, 0.70} : kGrid);
    cairo_move_to(cr, f.left, py);
    cairo_line_to(cr, f.right, py);
    cairo_stroke(cr);
  }
  // The frame: left and bottom axes in ink, with outward ticks.
  set_colour(cr, kInk);
  const double ax = std::round(f.left) - 0.5;
  const double ay = std::round(f.bottom) + 0.5;
  cairo_move_to(cr, ax, f.top);
  cairo_line_to(cr, ax, ay);
  cairo_line_to(cr, f.right, ay);
  cairo_stroke(cr);
  set_font(cr, kTickSize);
  for (double v : y.values) {
    const double py = std::round(f.py(v)) + 0.5;
    cairo_move_to(cr, ax - 4.0, py);
    cairo_line_to(cr, ax, py);
    cairo_stroke(cr);
    text_at(cr, coordinator::tick_label(v, y.step), ax - 7.0, py + 4.0, 1.0);
  }
  for (double v : x.values) {
    if (v > f.x_hi + 1e-9) continue;
    const double px = std::round(f.px(v)) + 0.5;
    cairo_move_to(cr, px, ay);
    cairo_line_to(cr, px, ay + 4.0);
    cairo_stroke(cr);
    text_at(cr, coordinator::tick_label(v, x.step), px, ay + 17.0, 0.5);
  }
  set_font(cr, kLabelSize);
  text_at(cr, "tournaments", (f.left + f.right) / 2.0, ay + 35.0, 0.5);
  cairo_save(cr);
  cairo_translate(cr, f.left - 48.0, (f.top + f.bottom) / 2.0);
  cairo_rotate(cr, -std::numbers::pi / 2.0);
  text_at(cr, y_label, 0.0, 0.0, 0.5);
  cairo_restore(cr);
}

// The legend box's size, and where it covers the fewest data points.
void draw_legend(cairo_t* cr, const Frame& f, const FitnessPanel& panel) {
  set_font(cr, kTickSize);
  const std::array<std::string, 2> labels = {"best of population", "mean of population"};
  const double swatch = 24.0;
  const double line_h = 16.0;
  const double w = 8.0 + swatch + 6.0 + std::max(text_width(cr, labels[0]), text_width(cr, labels[1])) + 8.0;
  const double h = 6.0 + 2.0 * line_h + 2.0;
  const double pad = 6.0;
  const std::array<std::array<double, 2>, 4> corners = {{{f.left + pad, f.top + pad},
                                                         {f.right - pad - w, f.top + pad},
                                                         {f.right - pad - w, f.bottom - pad - h},
                                                         {f.left + pad, f.bottom - pad - h}}};
  std::size_t best_corner = 0;
  int fewest = std::numeric_limits<int>::max();
  for (std::size_t c = 0; c < corners.size(); ++c) {
    int covered = 0;
    for (const FitnessRun& run : panel.runs) {
      for (const auto& p : run.points) {
        const double x = f.px(static_cast<double>(p.tournaments));
        for (const auto& v : {coordinator::stored_value(p, FitnessMeasure::kBest),
                              coordinator::stored_value(p, FitnessMeasure::kMean)}) {
          if (!v) continue;
          const double y = f.py(*v);
          if (x >= corners[c][0] && x <= corners[c][0] + w && y >= corners[c][1] && y <= corners[c][1] + h) {
            ++covered;
          }
        }
      }
    }
    if (covered < fewest) {
      fewest = covered;
      best_corner = c;
    }
  }
  const double x0 = corners[best_corner][0];
  const double y0 = corners[best_corner][1];
  cairo_rectangle(cr, x0, y0, w, h);
  cairo_set_source_rgba(cr, 1.0, 1.0, 1.0, 0.88);
  cairo_fill_preserve(cr);
  set_colour(cr, Rgb{0.75, 0.75, 0.75});
  cairo_set_line_width(cr, 0.8);
  cairo_stroke(cr);
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const FitnessMeasure m = i == 0 ? FitnessMeasure::kBest : FitnessMeasure::kMean;
    const double cy = y0 + 4.0 + line_h * (static_cast<double>(i) + 0.5);
    cairo_rectangle(cr, x0 + 8.0, cy - 5.0, swatch, 10.0);
    set_colour(cr, colour_of(m), 0.20);
    cairo_fill(cr);
    cairo_move_to(cr, x0 + 8.0, cy);
    cairo_line_to(cr, x0 + 8.0 + swatch, cy);
    set_colour(cr, colour_of(m));
    cairo_set_line_width(cr, 2.4);
    cairo_stroke(cr);
    set_colour(cr, kInk);
    text_at(cr, labels[i], x0 + 8.0 + swatch + 6.0, cy + 4.0);
  }
}

}  // namespace

coordinator::AxisTicks shared_y_ticks(const coordinator::FitnessFigure& figure, const std::string& unit) {
  const auto range = coordinator::value_range(figure.panels, unit);
  if (!range) return coordinator::nice_ticks(0.0, 1.0, 5);
  return coordinator::nice_ticks(range->lo, range->hi, 5, range->lo >= 0.0);
}

std::string panel_heading(const FitnessPanel& panel) { return panel.title + run_count_suffix(panel); }

void draw_figure_header(cairo_t* cr, const coordinator::FitnessFigure& figure, double width, double height) {
  cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
  cairo_rectangle(cr, 0.0, 0.0, width, height);
  cairo_fill(cr);
  set_colour(cr, kInk);
  set_font(cr, 15.0, true);
  const std::string by = figure.grouping == coordinator::PlotGrouping::kVision ? "vision setting" : "ground";
  text_at(cr, figure.experiment_name + " (experiment " + std::to_string(figure.experiment_id) + "): fitness by " + by,
          16.0, 22.0);
  set_font(cr, kTickSize);
  set_colour(cr, Rgb{0.35, 0.35, 0.35});
  // The long form when it fits the width, else the short one.
  const std::string key =
      "thin lines: each run \u00b7 shaded: min\u2013max over runs \u00b7 thick line: mean over runs";
  const std::string detail = key + " (at each tournament count, over the runs that have reached it)";
  if (!figure.note.empty()) {
    // A warning in red in place of the key, cut at its first ':' when the
    // whole does not fit.
    set_font(cr, kTickSize, true);
    set_colour(cr, Rgb{0.8, 0.0, 0.0});
    const std::string brief = figure.note.substr(0, figure.note.find(':'));
    text_at(cr, text_width(cr, figure.note) <= width - 32.0 ? figure.note : brief, 16.0, 40.0);
    return;
  }
  text_at(cr, text_width(cr, detail) <= width - 32.0 ? detail : key, 16.0, 40.0);
}

void draw_fitness_panel(cairo_t* cr, const FitnessPanel& panel, const AxisTicks& y, double width, double height) {
  cairo_save(cr);
  set_colour(cr, kInk);
  fit_title(cr, panel.title, run_count_suffix(panel), 64.0, 18.0, width - 64.0 - 8.0);

  const std::vector<std::int64_t> grid = coordinator::common_grid(panel.runs);
  const double x_max = std::max<double>({1.0, static_cast<double>(panel.tournaments_total),
                                         grid.empty() ? 0.0 : static_cast<double>(grid.back())});
  const AxisTicks x = coordinator::nice_ticks(0.0, x_max, std::max(2, static_cast<int>(width / 80.0)));
  const Frame f{64.0, 30.0, width - 16.0, height - 46.0, 0.0, x_max, y.lo, y.hi};
  draw_axes(cr, f, x, y, std::string("fitness (") + std::string(coordinator::fitness_unit(panel.task)) + ")");

  cairo_save(cr);
  cairo_rectangle(cr, f.left, f.top - 2.0, f.right - f.left + 2.0, f.bottom - f.top + 4.0);
  cairo_clip(cr);
  const std::array<FitnessMeasure, 2> measures = {FitnessMeasure::kMean, FitnessMeasure::kBest};
  std::array<Envelope, 2> envelopes = {coordinator::envelope(panel.runs, measures[0]),
                                       coordinator::envelope(panel.runs, measures[1])};
  for (std::size_t i = 0; i < measures.size(); ++i) fill_band(cr, f, envelopes[i], colour_of(measures[i]));
  for (FitnessMeasure m : measures) {
    for (const FitnessRun& run : panel.runs) stroke_run(cr, f, run, m, panel.runs.size());
  }
  for (std::size_t i = 0; i < measures.size(); ++i) {
    stroke_series(cr, f, envelopes[i].tournaments, envelope_means(envelopes[i]), colour_of(measures[i]), 1.0, 2.4);
  }
  cairo_restore(cr);

  const bool any_value = std::any_of(envelopes.begin(), envelopes.end(), [](const Envelope& e) {
    return std::any_of(e.runs.begin(), e.runs.end(), [](int n) { return n > 0; });
  });
  if (any_value) {
    draw_legend(cr, f, panel);
  } else {
    set_colour(cr, Rgb{0.45, 0.45, 0.45});
    set_font(cr, kLabelSize);
    text_at(cr, "no valid fitness stored yet", (f.left + f.right) / 2.0, (f.top + f.bottom) / 2.0, 0.5);
  }
  cairo_restore(cr);
}

}  // namespace mg::plot
