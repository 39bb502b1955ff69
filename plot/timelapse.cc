#include "plot/timelapse.h"

#include <cairo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "plot/cairo_output.h"
#include "web/xml_escape.h"

namespace mg::plot {
namespace {

using Vec3 = std::array<double, 3>;

struct Pt {
  double x = 0.0, y = 0.0;
};

constexpr int kWidth = 1100;
constexpr int kHeight = 600;
constexpr int kMaxPoses = 8;

std::string num(double v, int decimals = 1) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string s = buf;
  if (s == "-0" || s == "-0.0" || s == "-0.00" || s == "-0.000") s.erase(0, 1);
  return s;
}

std::string sig(double v, int digits = 4) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

Vec3 rotate(const std::array<double, 4>& q, const Vec3& v) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  // v + 2 w (u x v) + 2 u x (u x v), u = (x, y, z)
  const Vec3 t{2.0 * (y * v[2] - z * v[1]), 2.0 * (z * v[0] - x * v[2]), 2.0 * (x * v[1] - y * v[0])};
  return {v[0] + w * t[0] + (y * t[2] - z * t[1]), v[1] + w * t[1] + (z * t[0] - x * t[2]),
          v[2] + w * t[2] + (x * t[1] - y * t[0])};
}

std::array<Vec3, 8> corners(const replay::TrajectoryBody& body, const replay::BodyPose& pose) {
  std::array<Vec3, 8> out;
  for (int i = 0; i < 8; ++i) {
    const Vec3 local{(i & 1 ? 0.5 : -0.5) * body.size[0], (i & 2 ? 0.5 : -0.5) * body.size[1],
                     (i & 4 ? 0.5 : -0.5) * body.size[2]};
    const Vec3 r = rotate(pose.q, local);
    out[static_cast<std::size_t>(i)] = {pose.p[0] + r[0], pose.p[1] + r[1], pose.p[2] + r[2]};
  }
  return out;
}

double cross(const Pt& o, const Pt& a, const Pt& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// Andrew's monotone chain; counter-clockwise, no repeated end point.
std::vector<Pt> convex_hull(std::vector<Pt> pts) {
  std::sort(pts.begin(), pts.end(), [](const Pt& a, const Pt& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  if (pts.size() < 3) return pts;
  std::vector<Pt> hull(2 * pts.size());
  std::size_t k = 0;
  for (const Pt& p : pts) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p) <= 0) --k;
    hull[k++] = p;
  }
  for (std::size_t i = pts.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  hull.resize(k - 1);
  return hull;
}

// A view: a projection of world points to the plane of a panel.
struct View {
  Vec3 h{1, 0, 0};  // world direction drawn to the right
  Vec3 v{0, 1, 0};  // world direction drawn upwards
  Vec3 d{0, 0, 1};  // towards the viewer (drawn last when larger)
  Pt project(const Vec3& p) const {
    return {p[0] * h[0] + p[1] * h[1] + p[2] * h[2], p[0] * v[0] + p[1] * v[1] + p[2] * v[2]};
  }
  double depth(const Vec3& p) const { return p[0] * d[0] + p[1] * d[1] + p[2] * d[2]; }
};

// World-to-pixel mapping of one panel with equal scale on both axes.
struct Panel {
  double px = 0, py = 0, pw = 0, ph = 0;  // pixel rectangle
  double min_x = 0, max_x = 1, min_y = 0, max_y = 1;
  double scale = 1.0;                     // pixels per metre
  double ox = 0, oy = 0;                  // pixel of world (0, 0) in view coordinates

  void fit() {
    const double margin = 44.0;  // room for the light's label
    const double w = std::max(max_x - min_x, 0.2), h = std::max(max_y - min_y, 0.2);
    scale = std::min((pw - 2 * margin) / w, (ph - 2 * margin - 30.0) / h);
    const double cx = 0.5 * (min_x + max_x), cy = 0.5 * (min_y + max_y);
    ox = px + 0.5 * pw - cx * scale;
    oy = py + 0.5 * (ph - 30.0) + cy * scale;
  }
  double sx(double x) const { return ox + x * scale; }
  double sy(double y) const { return oy - y * scale; }
  void include(const Pt& p) {
    min_x = std::min(min_x, p.x);
    max_x = std::max(max_x, p.x);
    min_y = std::min(min_y, p.y);
    max_y = std::max(max_y, p.y);
  }
};

std::vector<std::size_t> pose_frames(std::size_t n) {
  std::vector<std::size_t> out;
  if (n == 0) return out;
  const std::size_t k = std::min<std::size_t>(n, kMaxPoses);
  for (std::size_t i = 0; i < k; ++i) {
    out.push_back(k == 1 ? n - 1 : static_cast<std::size_t>(std::llround(static_cast<double>(i) *
                                                                             static_cast<double>(n - 1) /
                                                                             static_cast<double>(k - 1))));
  }
  return out;
}

double nice_length(double max_len) {
  double best = 0.01;
  for (double base = 0.01; base <= 1000.0; base *= 10.0) {
    for (double m : {1.0, 2.0, 5.0}) {
      if (base * m <= max_len) best = base * m;
    }
  }
  return best;
}

std::string metres(double len) { return len >= 1.0 ? sig(len, 3) + " m" : sig(len * 100.0, 3) + " cm"; }

struct Rgb {
  double r = 0.0, g = 0.0, b = 0.0;
};

constexpr Rgb hex(unsigned v) {
  return {static_cast<double>((v >> 16) & 0xFFu) / 255.0, static_cast<double>((v >> 8) & 0xFFu) / 255.0,
          static_cast<double>(v & 0xFFu) / 255.0};
}

constexpr const char* kFont = "DejaVu Sans";
constexpr Rgb kPathColour = hex(0xd62728);
constexpr Rgb kLightRay = hex(0xe6a100);

void set_colour(cairo_t* cr, const Rgb& c, double alpha = 1.0) { cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha); }

// Text with its anchor at x (0 left, 0.5 centre, 1 right) on baseline y.
void text_at(cairo_t* cr, const std::string& text, double x, double y, double size, const Rgb& colour,
             double anchor = 0.0, bool bold = false) {
  cairo_select_font_face(cr, kFont, CAIRO_FONT_SLANT_NORMAL, bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, text.c_str(), &ext);
  set_colour(cr, colour);
  cairo_move_to(cr, x - anchor * ext.x_advance, y);
  cairo_show_text(cr, text.c_str());
}

void line(cairo_t* cr, double x1, double y1, double x2, double y2) {
  cairo_move_to(cr, x1, y1);
  cairo_line_to(cr, x2, y2);
}

// From pale blue (old, f = 0) to dark blue (new, f = 1).
Rgb lerp_colour(double f) {
  const Rgb a = hex(0x9ecae1), b = hex(0x08519c);
  return {a.r + (b.r - a.r) * f, a.g + (b.g - a.g) * f, a.b + (b.b - a.b) * f};
}

void clip_to(cairo_t* cr, const Panel& p) {
  cairo_rectangle(cr, p.px, p.py, p.pw, p.ph);
  cairo_clip(cr);
}

// One part of the picture: in SVG, `open` + cairo's rendering of `draw` +
// `close`; in PNG, only `draw`.
struct Layer {
  std::string open;
  DrawFunction draw;
  std::string close;
};

// The picture of one trajectory as layers, back to front.
class Timelapse {
 public:
  explicit Timelapse(const replay::Trajectory& t) : t_(t) {
    layers_.push_back({"<g class=\"mg-background\">", [](cairo_t* cr) {
                         cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
                         cairo_paint(cr);
                       }, "</g>\n"});
    caption();
    const double top = 78.0, w = 525.0, h = kHeight - top - 12.0;
    const View above;  // x right, y up
    const View side = side_view();
    panel(above, Panel{18.0, top, w, h}, "seen from above (x right, y up)", true);
    panel(side, Panel{kWidth - 18.0 - w, top, w, h}, side_title(side), false);
  }

  const std::vector<Layer>& layers() const { return layers_; }

  std::string title() const {
    return "morphogrid replay: ground " + t_.ground + ", individual " + std::to_string(t_.individual);
  }

 private:
  std::string caption_line2() const {
    std::string line2 = "task " + t_.task + ", vision " + (t_.vision.empty() ? "none" : t_.vision) + ", seed " +
                        std::to_string(t_.seed) + ", fitness ";
    if (t_.valid) {
      line2 += sig(t_.fitness, 5) + (t_.fitness_task == "walk" || t_.fitness_task == "jump" ? " m" : " m/s");
      if (t_.light_off) line2 += " walked with the light off";
    } else {
      line2 += "invalid (" + t_.failure + ")";
    }
    if (t_.stored_fitness && t_.valid) line2 += " (stored " + sig(*t_.stored_fitness, 5) + ")";
    return line2;
  }

  std::string caption_line3() const {
    if (t_.frames.empty()) return "no poses: the creature failed while settling (" + t_.failure + ": " + t_.detail + ")";
    const double span = t_.frames.back().t;
    const std::size_t k = pose_frames(t_.frames.size()).size();
    std::string line3 =
        std::to_string(k) + " poses over " + sig(span, 3) + " s, pale = early, dark = late; red: the path of the root";
    if (t_.light) line3 += "; yellow: the light";
    return line3;
  }

  void caption() {
    const std::string line1 = "Ground " + t_.ground + " (tier " + std::to_string(t_.tier) + ", experiment " +
                              std::to_string(t_.experiment) + " " + t_.experiment_name + "), individual " +
                              std::to_string(t_.individual) + " (#" + std::to_string(t_.number) + ")";
    const std::string line2 = caption_line2();
    const std::string line3 = caption_line3();
    layers_.push_back({"<g class=\"mg-caption\"><title>" + web::xml_escape(line1) + "</title><desc>" +
                           web::xml_escape(line2) + "\n" + web::xml_escape(line3) + "</desc>",
                       [=](cairo_t* cr) {
                         text_at(cr, line1, 18, 26, 17, hex(0x222222), 0.0, true);
                         text_at(cr, line2, 18, 48, 14, hex(0x333333));
                         text_at(cr, line3, 18, 67, 12, hex(0x555555));
                       },
                       "</g>\n"});
  }

  // The side view looks across the direction towards the light (or along
  // the net path without one): that direction is drawn to the right.
  View side_view() const {
    double dx = 1.0, dy = 0.0;
    if (!t_.frames.empty()) {
      const Vec3& a = t_.frames.front().bodies.front().p;
      const Vec3& b = t_.frames.back().bodies.front().p;
      double ux = b[0] - a[0], uy = b[1] - a[1];
      if (t_.light) {
        ux = (*t_.light)[0] - a[0];
        uy = (*t_.light)[1] - a[1];
      }
      const double len = std::hypot(ux, uy);
      if (len > 1e-6) {
        dx = ux / len;
        dy = uy / len;
      }
    }
    View v;
    v.h = {dx, dy, 0.0};
    v.v = {0.0, 0.0, 1.0};
    v.d = {dy, -dx, 0.0};  // h x v points away; the viewer looks from -(h x v)
    return v;
  }

  std::string side_title(const View& v) const {
    const double bearing = std::atan2(v.h[1], v.h[0]) * 180.0 / std::numbers::pi;
    return std::string("seen from the side (") + (t_.light ? "towards the light" : "along the path") + ", bearing " +
           num(bearing, 0) + " deg, z up)";
  }

  std::vector<Vec3> light_positions() const {
    std::vector<Vec3> out;
    if (!t_.light) return out;
    out.push_back(*t_.light);
    for (const replay::LightMove& m : t_.light_moves) out.push_back(m.position);
    return out;
  }

  // The panel's world extent: every drawn pose, the path, the lights (and
  // the ground line from the side), scaled to fit.
  Panel fitted(const View& view, Panel p, bool from_above) const {
    bool any = false;
    p.min_x = p.min_y = std::numeric_limits<double>::infinity();
    p.max_x = p.max_y = -std::numeric_limits<double>::infinity();
    for (std::size_t fi : pose_frames(t_.frames.size())) {
      const replay::TrajectoryFrame& f = t_.frames[fi];
      for (std::size_t b = 0; b < f.bodies.size() && b < t_.bodies.size(); ++b) {
        for (const Vec3& c : corners(t_.bodies[b], f.bodies[b])) p.include(view.project(c));
        any = true;
      }
    }
    for (const replay::TrajectoryFrame& f : t_.frames) {
      if (!f.bodies.empty()) p.include(view.project(f.bodies.front().p));
    }
    for (const Vec3& l : light_positions()) {
      p.include(view.project(l));
      any = true;
    }
    if (!from_above) p.include(Pt{p.min_x, 0.0});  // the ground line is always in view
    if (!any) {
      p.min_x = -1.0;
      p.max_x = 1.0;
      p.min_y = -1.0;
      p.max_y = 1.0;
    }
    p.fit();
    return p;
  }

  void panel(const View& view, Panel box, const std::string& name, bool from_above) {
    const Panel p = fitted(view, box, from_above);
    const double scale_len = nice_length(0.25 * (p.pw - 48.0) / p.scale);
    const bool empty = t_.frames.empty();
    layers_.push_back({"<g class=\"mg-panel\">\n<title>" + web::xml_escape(name) + "</title>\n<g class=\"mg-frame\">",
                       [=](cairo_t* cr) { draw_frame(cr, p, name, from_above, scale_len, empty); }, "</g>\n"});
    const std::vector<std::size_t> poses = pose_frames(t_.frames.size());
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const double f = poses.size() == 1 ? 1.0 : static_cast<double>(i) / static_cast<double>(poses.size() - 1);
      const replay::TrajectoryFrame* frame = &t_.frames[poses[i]];
      layers_.push_back({"<g class=\"mg-pose\" data-t=\"" + num(frame->t, 3) + "\">",
                         [this, view, p, frame, f](cairo_t* cr) { draw_pose(cr, view, p, *frame, f); }, "</g>\n"});
    }
    if (!empty) {
      layers_.push_back({"<g class=\"mg-path\">", [this, view, p](cairo_t* cr) { draw_path(cr, view, p); }, "</g>\n"});
    }
    const std::vector<Vec3> lights = light_positions();
    for (std::size_t i = 0; i < lights.size(); ++i) {
      const Pt q = view.project(lights[i]);
      const std::string label = lights.size() == 1 ? std::string("light") : "light " + std::to_string(i + 1);
      const bool current = i + 1 == lights.size();
      layers_.push_back({"<g class=\"mg-light\" data-index=\"" + std::to_string(i) + "\"><title>" + label + "</title>",
                         [=](cairo_t* cr) { draw_light(cr, p, p.sx(q.x), p.sy(q.y), label, current); }, "</g>\n"});
    }
    layers_.push_back({"<g class=\"mg-scale\"><title>" + metres(scale_len) + "</title>",
                       [=](cairo_t* cr) { draw_scale_bar(cr, p, scale_len); }, "</g>\n</g>\n"});
  }

  static void draw_frame(cairo_t* cr, const Panel& p, const std::string& name, bool from_above, double grid_step,
                         bool empty) {
    cairo_rectangle(cr, p.px, p.py, p.pw, p.ph);
    set_colour(cr, hex(from_above ? 0xf4f1ea : 0xf3f6fa));
    cairo_fill_preserve(cr);
    set_colour(cr, hex(0x999999));
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
    text_at(cr, name, p.px + 8, p.py + 18, 13, hex(0x333333));
    cairo_save(cr);
    clip_to(cr, p);
    if (from_above) {
      draw_grid(cr, p, grid_step);
    } else {
      const double gy = p.sy(0.0);
      cairo_rectangle(cr, p.px, gy, p.pw, std::max(0.0, p.py + p.ph - gy));
      set_colour(cr, hex(0xd9cfbf));
      cairo_fill(cr);
      line(cr, p.px, gy, p.px + p.pw, gy);
      set_colour(cr, hex(0x8c7b63));
      cairo_set_line_width(cr, 1.5);
      cairo_stroke(cr);
    }
    if (empty) text_at(cr, "no poses recorded", p.px + p.pw / 2, p.py + p.ph / 2, 14, hex(0xaa0000), 0.5);
    cairo_restore(cr);
  }

  static void draw_grid(cairo_t* cr, const Panel& p, double step) {
    const double x0 = std::floor((p.px - p.ox) / p.scale / step) * step;
    const double x1 = (p.px + p.pw - p.ox) / p.scale;
    for (double x = x0; x <= x1 && x0 + 200 * step > x; x += step) line(cr, p.sx(x), p.py, p.sx(x), p.py + p.ph);
    const double y0 = std::floor((p.oy - (p.py + p.ph)) / p.scale / step) * step;
    const double y1 = (p.oy - p.py) / p.scale;
    for (double y = y0; y <= y1 && y0 + 200 * step > y; y += step) line(cr, p.px, p.sy(y), p.px + p.pw, p.sy(y));
    set_colour(cr, hex(0xe2dccf));
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
  }

  // The bodies' outlines, farthest first, in the pose's shade.
  void draw_pose(cairo_t* cr, const View& view, const Panel& p, const replay::TrajectoryFrame& frame,
                 double f) const {
    struct Face {
      double depth;
      std::vector<Pt> hull;
    };
    std::vector<Face> faces;
    for (std::size_t b = 0; b < frame.bodies.size() && b < t_.bodies.size(); ++b) {
      std::vector<Pt> pts;
      for (const Vec3& c : corners(t_.bodies[b], frame.bodies[b])) {
        const Pt q = view.project(c);
        pts.push_back({p.sx(q.x), p.sy(q.y)});
      }
      faces.push_back({view.depth(frame.bodies[b].p), convex_hull(std::move(pts))});
    }
    std::stable_sort(faces.begin(), faces.end(), [](const Face& a, const Face& b) { return a.depth < b.depth; });
    cairo_save(cr);
    clip_to(cr, p);
    cairo_set_line_width(cr, 0.8);
    for (const Face& face : faces) {
      if (face.hull.empty()) continue;
      cairo_move_to(cr, face.hull.front().x, face.hull.front().y);
      for (std::size_t i = 1; i < face.hull.size(); ++i) cairo_line_to(cr, face.hull[i].x, face.hull[i].y);
      cairo_close_path(cr);
      set_colour(cr, lerp_colour(f), 0.15 + 0.75 * f);
      cairo_fill_preserve(cr);
      set_colour(cr, hex(0x08306b), 0.25 + 0.65 * f);
      cairo_stroke(cr);
    }
    cairo_restore(cr);
  }

  // The root's path, its start (open circle) and end (filled).
  void draw_path(cairo_t* cr, const View& view, const Panel& p) const {
    cairo_save(cr);
    clip_to(cr, p);
    for (std::size_t i = 0; i < t_.frames.size(); ++i) {
      const Pt q = view.project(t_.frames[i].bodies.front().p);
      if (i == 0) {
        cairo_move_to(cr, p.sx(q.x), p.sy(q.y));
      } else {
        cairo_line_to(cr, p.sx(q.x), p.sy(q.y));
      }
    }
    set_colour(cr, kPathColour);
    cairo_set_line_width(cr, 2.0);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_stroke(cr);
    const Pt a = view.project(t_.frames.front().bodies.front().p);
    const Pt b = view.project(t_.frames.back().bodies.front().p);
    cairo_new_sub_path(cr);
    cairo_arc(cr, p.sx(a.x), p.sy(a.y), 4.0, 0.0, 2.0 * std::numbers::pi);
    cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
    cairo_fill_preserve(cr);
    set_colour(cr, kPathColour);
    cairo_stroke(cr);
    cairo_new_sub_path(cr);
    cairo_arc(cr, p.sx(b.x), p.sy(b.y), 4.0, 0.0, 2.0 * std::numbers::pi);
    cairo_fill(cr);
    cairo_restore(cr);
  }

  // A sun at pixel (x, y) with its label; `current`: where the light is at the end.
  static void draw_light(cairo_t* cr, const Panel& p, double x, double y, const std::string& label, bool current) {
    cairo_save(cr);
    clip_to(cr, p);
    for (int r = 0; r < 8; ++r) {
      const double a = r * std::numbers::pi / 4.0;
      line(cr, x + 9 * std::cos(a), y + 9 * std::sin(a), x + 14 * std::cos(a), y + 14 * std::sin(a));
    }
    set_colour(cr, kLightRay);
    cairo_set_line_width(cr, 2.0);
    cairo_stroke(cr);
    cairo_new_sub_path(cr);
    cairo_arc(cr, x, y, 7.0, 0.0, 2.0 * std::numbers::pi);
    set_colour(cr, hex(current ? 0xffd21f : 0xfff1a8));
    cairo_fill_preserve(cr);
    set_colour(cr, kLightRay);
    cairo_set_line_width(cr, 1.5);
    cairo_stroke(cr);
    const bool left = x > p.px + p.pw - 70.0;  // keep the label inside the panel
    text_at(cr, label, left ? x - 16 : x + 16, y - 10, 12, hex(0x8a6100), left ? 1.0 : 0.0);
    cairo_restore(cr);
  }

  static void draw_scale_bar(cairo_t* cr, const Panel& p, double len) {
    const double x0 = p.px + 16, y0 = p.py + p.ph - 16, x1 = x0 + len * p.scale;
    line(cr, x0, y0, x1, y0);
    line(cr, x0, y0 - 5, x0, y0 + 5);
    line(cr, x1, y0 - 5, x1, y0 + 5);
    set_colour(cr, hex(0x222222));
    cairo_set_line_width(cr, 2.0);
    cairo_stroke(cr);
    text_at(cr, metres(len), x1 + 8, y0 + 4, 12, hex(0x222222));
  }

  const replay::Trajectory& t_;
  std::vector<Layer> layers_;
};

// Only frames with a root pose can be drawn (a replay's frames always have every body).
replay::Trajectory drawable(const replay::Trajectory& trajectory) {
  replay::Trajectory t = trajectory;
  std::erase_if(t.frames, [](const replay::TrajectoryFrame& f) { return f.bodies.empty(); });
  return t;
}

}  // namespace

Result<std::string> timelapse_svg(const replay::Trajectory& trajectory) {
  const replay::Trajectory t = drawable(trajectory);
  const Timelapse picture(t);
  std::string doc = svg_document_head(kWidth, kHeight, picture.title());
  int index = 0;
  for (const Layer& layer : picture.layers()) {
    auto part = render_svg_part(kWidth, kHeight, layer.draw);
    MG_RETURN_IF_ERROR(part);
    auto body = svg_body(*part, "l" + std::to_string(++index) + "-");
    MG_RETURN_IF_ERROR(body);
    doc += layer.open + *body + layer.close;
  }
  doc += "</svg>\n";
  return doc;
}

Status write_timelapse(const replay::Trajectory& trajectory, const std::string& out_path, PlotFormat format) {
  if (format == PlotFormat::kSvg) {
    auto svg = timelapse_svg(trajectory);
    MG_RETURN_IF_ERROR(svg);
    return write_text_file(out_path, *svg);
  }
  const replay::Trajectory t = drawable(trajectory);
  const Timelapse picture(t);
  return write_png_file(kWidth, kHeight, [&](cairo_t* cr) {
    for (const Layer& layer : picture.layers()) layer.draw(cr);
  }, out_path);
}

}  // namespace mg::plot
