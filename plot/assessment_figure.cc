#include "plot/assessment_figure.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "coordinator/figures/axis_ticks.h"
#include "plot/cairo_output.h"
#include "web/xml_escape.h"

namespace mg::plot {
namespace {

constexpr const char* kFont = "DejaVu Sans";
constexpr double kLeft = 70.0, kRight = 20.0, kTop = 40.0, kBottom = 64.0;

struct Rgb {
  double r, g, b;
};
constexpr Rgb kPoint{0.106, 0.373, 0.659};  // the fitness figure's blue
constexpr Rgb kMean{0.855, 0.408, 0.071};   // and its orange
constexpr Rgb kInk{0.13, 0.13, 0.13};
constexpr Rgb kGrid{0.88, 0.88, 0.88};

void colour(cairo_t* cr, const Rgb& c, double alpha = 1.0) { cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha); }

void font(cairo_t* cr, double size, bool bold = false) {
  cairo_select_font_face(cr, kFont, CAIRO_FONT_SLANT_NORMAL, bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

void text(cairo_t* cr, const std::string& s, double x, double y, double anchor) {
  cairo_text_extents_t ext;
  cairo_text_extents(cr, s.c_str(), &ext);
  cairo_move_to(cr, x - anchor * ext.x_advance, y);
  cairo_show_text(cr, s.c_str());
}

// The y axis over every value and interval end, reaching 0.
coordinator::AxisTicks y_ticks(const AssessmentFigure& f) {
  double lo = 0.0, hi = 0.0;
  for (const auto& c : f.columns) {
    for (double v : c.values) lo = std::min(lo, v), hi = std::max(hi, v);
    for (const auto& v : {c.mean, c.lower, c.upper}) {
      if (v && std::isfinite(*v)) lo = std::min(lo, *v), hi = std::max(hi, *v);
    }
  }
  return coordinator::nice_ticks(lo, hi, 6, true);
}

struct Frame {
  double x0, y0, w, h;
  coordinator::AxisTicks y;
  double py(double v) const { return y0 + h - (v - y.lo) / (y.hi - y.lo) * h; }
};

void draw_axes(cairo_t* cr, const AssessmentFigure& f, const Frame& fr) {
  font(cr, 11.0);
  for (double t : fr.y.values) {
    colour(cr, kGrid);
    cairo_set_line_width(cr, 1.0);
    cairo_move_to(cr, fr.x0, fr.py(t));
    cairo_line_to(cr, fr.x0 + fr.w, fr.py(t));
    cairo_stroke(cr);
    colour(cr, kInk);
    text(cr, coordinator::tick_label(t, fr.y.step), fr.x0 - 6.0, fr.py(t) + 4.0, 1.0);
  }
  colour(cr, kInk);
  cairo_rectangle(cr, fr.x0, fr.y0, fr.w, fr.h);
  cairo_stroke(cr);
  font(cr, 12.0);
  cairo_save(cr);
  cairo_move_to(cr, 16.0, fr.y0 + fr.h / 2.0);
  cairo_rotate(cr, -M_PI / 2.0);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, f.y_label.c_str(), &ext);
  cairo_rel_move_to(cr, -ext.x_advance / 2.0, 0.0);
  cairo_show_text(cr, f.y_label.c_str());
  cairo_restore(cr);
}

// One column: points spread across its middle, the mean bar, the interval.
void draw_column(cairo_t* cr, const AssessmentColumn& c, const Frame& fr, double cx, double cw) {
  const std::size_t n = c.values.size();
  const double spread = std::min(cw * 0.5, 8.0 * static_cast<double>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const double x = n == 1 ? cx : cx - spread / 2.0 + spread * static_cast<double>(i) / static_cast<double>(n - 1);
    colour(cr, kPoint, 0.75);
    cairo_arc(cr, x, fr.py(c.values[i]), 3.5, 0.0, 2.0 * M_PI);
    cairo_fill(cr);
  }
  const double half = std::min(cw * 0.35, 40.0);
  if (c.lower && c.upper) {
    colour(cr, kMean);
    cairo_set_line_width(cr, 1.6);
    cairo_move_to(cr, cx + half + 6.0, fr.py(*c.lower));
    cairo_line_to(cr, cx + half + 6.0, fr.py(*c.upper));
    for (double v : {*c.lower, *c.upper}) {
      cairo_move_to(cr, cx + half + 2.0, fr.py(v));
      cairo_line_to(cr, cx + half + 10.0, fr.py(v));
    }
    cairo_stroke(cr);
  }
  if (c.mean) {
    colour(cr, kMean);
    cairo_set_line_width(cr, 2.4);
    cairo_move_to(cr, cx - half, fr.py(*c.mean));
    cairo_line_to(cr, cx + half, fr.py(*c.mean));
    cairo_stroke(cr);
  }
  colour(cr, kInk);
  font(cr, 11.0, true);
  text(cr, c.name, cx, fr.y0 + fr.h + 16.0, 0.5);
  font(cr, 11.0);
  std::string sub = c.subtitle + (c.subtitle.empty() ? "" : " \u00b7 ") + std::to_string(n) + (n == 1 ? " run" : " runs");
  if (c.missing > 0) sub += ", " + std::to_string(c.missing) + " without";
  text(cr, sub, cx, fr.y0 + fr.h + 31.0, 0.5);
}

void draw_header(cairo_t* cr, const AssessmentFigure& f, double width, double height) {
  cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
  cairo_rectangle(cr, 0.0, 0.0, width, height);
  cairo_fill(cr);
  colour(cr, kInk);
  font(cr, 14.0, true);
  text(cr, f.title, 12.0, 22.0, 0.0);
  font(cr, 11.0);
  colour(cr, kPoint);
  text(cr, "\u25cf run", width - 250.0, 22.0, 0.0);
  colour(cr, kMean);
  text(cr, "\u2014 mean, | interval", width - 190.0, 22.0, 0.0);
}

}  // namespace

int assessment_figure_width(int columns) { return std::max(420, static_cast<int>(kLeft + kRight) + 150 * columns); }

Result<std::string> assessment_figure_svg(const AssessmentFigure& figure, int width, int height) {
  if (figure.columns.empty()) return Status::invalid_argument("the assessment figure has no columns");
  if (width == 0) width = assessment_figure_width(static_cast<int>(figure.columns.size()));
  if (width < 200 || width > 8000 || height < 200 || height > 8000) {
    return Status::invalid_argument("assessment figure: size " + std::to_string(width) + "x" + std::to_string(height) +
                                    " px is out of [200, 8000]");
  }
  const double w = width, h = height;
  Frame fr{kLeft, kTop, w - kLeft - kRight, h - kTop - kBottom, y_ticks(figure)};
  const double cw = fr.w / static_cast<double>(figure.columns.size());
  std::string doc = svg_document_head(width, height, figure.title);
  auto head = render_svg_part(w, h, [&](cairo_t* cr) {
    draw_header(cr, figure, w, h);
    draw_axes(cr, figure, fr);
  });
  MG_RETURN_IF_ERROR(head);
  auto head_body = svg_body(*head, "assessment-axes-");
  MG_RETURN_IF_ERROR(head_body);
  doc += "<g id=\"assessment-plot\">\n<title>" + web::xml_escape(figure.title) + "</title>" + *head_body + "\n";
  for (std::size_t i = 0; i < figure.columns.size(); ++i) {
    const AssessmentColumn& c = figure.columns[i];
    const double cx = fr.x0 + cw * (static_cast<double>(i) + 0.5);
    auto part = render_svg_part(w, h, [&](cairo_t* cr) { draw_column(cr, c, fr, cx, cw); });
    MG_RETURN_IF_ERROR(part);
    auto body = svg_body(*part, "assessment-" + std::to_string(i + 1) + "-");
    MG_RETURN_IF_ERROR(body);
    const std::size_t n = c.values.size();
    doc += "<g class=\"assessment-column\">\n<title>" + web::xml_escape(c.name) + " \u00b7 " + std::to_string(n) +
           (n == 1 ? " run" : " runs") + "</title>" + *body + "</g>\n";
  }
  return doc + "</g>\n</svg>\n";
}

}  // namespace mg::plot
