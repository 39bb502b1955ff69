#include "cli/timelapse_svg.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "cli/io.h"

namespace mg::cli {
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

std::array<Vec3, 8> corners(const TrajectoryBody& body, const BodyPose& pose) {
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

std::string lerp_colour(double f) {
  // From pale blue (old) to dark blue (new).
  const std::array<int, 3> a{158, 202, 225}, b{8, 81, 156};
  char buf[16];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", static_cast<int>(std::lround(a[0] + (b[0] - a[0]) * f)),
                static_cast<int>(std::lround(a[1] + (b[1] - a[1]) * f)),
                static_cast<int>(std::lround(a[2] + (b[2] - a[2]) * f)));
  return buf;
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

class Drawer {
 public:
  explicit Drawer(const Trajectory& t) : t_(t) {}

  std::string draw() {
    out_ += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    out_ += "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" + std::to_string(kWidth) +
            "\" height=\"" + std::to_string(kHeight) + "\" viewBox=\"0 0 " + std::to_string(kWidth) + " " +
            std::to_string(kHeight) + "\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\">\n";
    out_ += "<title>" + xml_escape(title()) + "</title>\n";
    out_ += "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n";
    caption();
    const double top = 78.0, w = 525.0, h = kHeight - top - 12.0;
    View above;  // x right, y up
    View side = side_view();
    panel(above, Panel{18.0, top, w, h}, "seen from above (x right, y up)", true);
    panel(side, Panel{kWidth - 18.0 - w, top, w, h}, side_title(side), false);
    out_ += "</svg>\n";
    return out_;
  }

 private:
  std::string title() const {
    return "morphogrid replay: ground " + t_.ground + ", individual " + std::to_string(t_.individual);
  }

  void caption() {
    std::string line1 = "Ground " + t_.ground + " (tier " + std::to_string(t_.tier) + ", experiment " +
                        std::to_string(t_.experiment) + " " + t_.experiment_name + "), individual " +
                        std::to_string(t_.individual) + " (#" + std::to_string(t_.number) + ")";
    std::string line2 = "task " + t_.task + ", vision " + (t_.vision.empty() ? "none" : t_.vision) +
                        ", seed " + std::to_string(t_.seed) + ", fitness ";
    if (t_.valid) {
      line2 += sig(t_.fitness, 5) + (t_.fitness_task == "walk" || t_.fitness_task == "jump" ? " m" : " m/s");
      if (t_.light_off) line2 += " walked with the light off";
    } else {
      line2 += "invalid (" + t_.failure + ")";
    }
    if (t_.stored_fitness && t_.valid) line2 += " (stored " + sig(*t_.stored_fitness, 5) + ")";
    std::string line3;
    if (t_.frames.empty()) {
      line3 = "no poses: the creature failed while settling (" + t_.failure + ": " + t_.detail + ")";
    } else {
      const double span = t_.frames.back().t;
      const std::size_t k = pose_frames(t_.frames.size()).size();
      line3 = std::to_string(k) + " poses over " + sig(span, 3) + " s, pale = early, dark = late; red: the path of the root";
      if (t_.light) line3 += "; yellow: the light";
    }
    out_ += "<text x=\"18\" y=\"26\" font-size=\"17\" font-weight=\"bold\" fill=\"#222\">" + xml_escape(line1) +
            "</text>\n";
    out_ += "<text x=\"18\" y=\"48\" font-size=\"14\" fill=\"#333\">" + xml_escape(line2) + "</text>\n";
    out_ += "<text x=\"18\" y=\"67\" font-size=\"12\" fill=\"#555\">" + xml_escape(line3) + "</text>\n";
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
    const double bearing = std::atan2(v.h[1], v.h[0]) * 180.0 / 3.14159265358979323846;
    return std::string("seen from the side (") + (t_.light ? "towards the light" : "along the path") +
           ", bearing " + num(bearing, 0) + " deg, z up)";
  }

  void panel(const View& view, Panel p, const std::string& name, bool from_above) {
    out_ += "<g class=\"mg-panel\">\n";
    out_ += "<rect x=\"" + num(p.px) + "\" y=\"" + num(p.py) + "\" width=\"" + num(p.pw) + "\" height=\"" +
            num(p.ph) + "\" fill=\"" + (from_above ? "#f4f1ea" : "#f3f6fa") +
            "\" stroke=\"#999\" stroke-width=\"1\"/>\n";
    out_ += "<text x=\"" + num(p.px + 8) + "\" y=\"" + num(p.py + 18) + "\" font-size=\"13\" fill=\"#333\">" +
            xml_escape(name) + "</text>\n";

    const std::vector<std::size_t> poses = pose_frames(t_.frames.size());
    bool any = false;
    p.min_x = p.min_y = std::numeric_limits<double>::infinity();
    p.max_x = p.max_y = -std::numeric_limits<double>::infinity();
    for (std::size_t fi : poses) {
      const TrajectoryFrame& f = t_.frames[fi];
      for (std::size_t b = 0; b < f.bodies.size() && b < t_.bodies.size(); ++b) {
        for (const Vec3& c : corners(t_.bodies[b], f.bodies[b])) p.include(view.project(c));
        any = true;
      }
    }
    for (const TrajectoryFrame& f : t_.frames) {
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
    const double scale_len = nice_length(0.25 * (p.pw - 48.0) / p.scale);

    out_ += "<clipPath id=\"clip-" + std::string(from_above ? "above" : "side") + "\"><rect x=\"" + num(p.px) +
            "\" y=\"" + num(p.py) + "\" width=\"" + num(p.pw) + "\" height=\"" + num(p.ph) +
            "\"/></clipPath>\n";
    out_ += "<g clip-path=\"url(#clip-" + std::string(from_above ? "above" : "side") + ")\">\n";
    if (from_above) {
      grid(p, scale_len);
    } else {
      const double gy = p.sy(0.0);
      out_ += "<rect class=\"mg-ground\" x=\"" + num(p.px) + "\" y=\"" + num(gy) + "\" width=\"" + num(p.pw) +
              "\" height=\"" + num(std::max(0.0, p.py + p.ph - gy)) + "\" fill=\"#d9cfbf\"/>\n";
      out_ += "<line x1=\"" + num(p.px) + "\" y1=\"" + num(gy) + "\" x2=\"" + num(p.px + p.pw) + "\" y2=\"" +
              num(gy) + "\" stroke=\"#8c7b63\" stroke-width=\"1.5\"/>\n";
    }
    if (t_.frames.empty()) {
      out_ += "<text x=\"" + num(p.px + p.pw / 2) + "\" y=\"" + num(p.py + p.ph / 2) +
              "\" font-size=\"14\" text-anchor=\"middle\" fill=\"#a00\">no poses recorded</text>\n";
    }
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const double f = poses.size() == 1 ? 1.0 : static_cast<double>(i) / static_cast<double>(poses.size() - 1);
      draw_pose(view, p, t_.frames[poses[i]], f);
    }
    draw_path(view, p);
    draw_light(view, p);
    out_ += "</g>\n";
    scale_bar(p, scale_len);
    out_ += "</g>\n";
  }

  std::vector<Vec3> light_positions() const {
    std::vector<Vec3> out;
    if (!t_.light) return out;
    out.push_back(*t_.light);
    for (const LightMove& m : t_.light_moves) out.push_back(m.position);
    return out;
  }

  void grid(const Panel& p, double step) {
    out_ += "<g class=\"mg-grid\" stroke=\"#e2dccf\" stroke-width=\"1\">\n";
    const double x0 = std::floor((p.px - p.ox) / p.scale / step) * step;
    const double x1 = (p.px + p.pw - p.ox) / p.scale;
    for (double x = x0; x <= x1 && x0 + 200 * step > x; x += step) {
      out_ += "<line x1=\"" + num(p.sx(x)) + "\" y1=\"" + num(p.py) + "\" x2=\"" + num(p.sx(x)) + "\" y2=\"" +
              num(p.py + p.ph) + "\"/>\n";
    }
    const double y0 = std::floor((p.oy - (p.py + p.ph)) / p.scale / step) * step;
    const double y1 = (p.oy - p.py) / p.scale;
    for (double y = y0; y <= y1 && y0 + 200 * step > y; y += step) {
      out_ += "<line x1=\"" + num(p.px) + "\" y1=\"" + num(p.sy(y)) + "\" x2=\"" + num(p.px + p.pw) + "\" y2=\"" +
              num(p.sy(y)) + "\"/>\n";
    }
    out_ += "</g>\n";
  }

  void draw_pose(const View& view, const Panel& p, const TrajectoryFrame& frame, double f) {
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
    const std::string colour = lerp_colour(f);
    out_ += "<g class=\"mg-pose\" data-t=\"" + num(frame.t, 3) + "\" fill=\"" + colour + "\" fill-opacity=\"" +
            num(0.15 + 0.75 * f, 2) + "\" stroke=\"#08306b\" stroke-opacity=\"" + num(0.25 + 0.65 * f, 2) +
            "\" stroke-width=\"0.8\">\n";
    for (const Face& face : faces) {
      out_ += "<polygon points=\"";
      for (std::size_t i = 0; i < face.hull.size(); ++i) {
        if (i) out_ += ' ';
        out_ += num(face.hull[i].x) + "," + num(face.hull[i].y);
      }
      out_ += "\"/>\n";
    }
    out_ += "</g>\n";
  }

  void draw_path(const View& view, const Panel& p) {
    if (t_.frames.empty()) return;
    out_ += "<polyline class=\"mg-path\" fill=\"none\" stroke=\"#d62728\" stroke-width=\"2\" "
            "stroke-linejoin=\"round\" points=\"";
    for (std::size_t i = 0; i < t_.frames.size(); ++i) {
      const Pt q = view.project(t_.frames[i].bodies.front().p);
      if (i) out_ += ' ';
      out_ += num(p.sx(q.x)) + "," + num(p.sy(q.y));
    }
    out_ += "\"/>\n";
    const Pt a = view.project(t_.frames.front().bodies.front().p);
    const Pt b = view.project(t_.frames.back().bodies.front().p);
    out_ += "<circle class=\"mg-start\" cx=\"" + num(p.sx(a.x)) + "\" cy=\"" + num(p.sy(a.y)) +
            "\" r=\"4\" fill=\"#ffffff\" stroke=\"#d62728\" stroke-width=\"2\"/>\n";
    out_ += "<circle class=\"mg-end\" cx=\"" + num(p.sx(b.x)) + "\" cy=\"" + num(p.sy(b.y)) +
            "\" r=\"4\" fill=\"#d62728\"/>\n";
  }

  void draw_light(const View& view, const Panel& p) {
    const std::vector<Vec3> lights = light_positions();
    for (std::size_t i = 0; i < lights.size(); ++i) {
      const Pt q = view.project(lights[i]);
      const double x = p.sx(q.x), y = p.sy(q.y);
      const bool current = i + 1 == lights.size();
      out_ += "<g class=\"mg-light\" data-index=\"" + std::to_string(i) + "\">\n";
      for (int r = 0; r < 8; ++r) {
        const double a = r * 3.14159265358979323846 / 4.0;
        out_ += "<line x1=\"" + num(x + 9 * std::cos(a)) + "\" y1=\"" + num(y + 9 * std::sin(a)) + "\" x2=\"" +
                num(x + 14 * std::cos(a)) + "\" y2=\"" + num(y + 14 * std::sin(a)) +
                "\" stroke=\"#e6a100\" stroke-width=\"2\"/>\n";
      }
      out_ += "<circle cx=\"" + num(x) + "\" cy=\"" + num(y) + "\" r=\"7\" fill=\"" +
              (current ? "#ffd21f" : "#fff1a8") + "\" stroke=\"#e6a100\" stroke-width=\"1.5\"/>\n";
      const bool left = x > p.px + p.pw - 70.0;  // keep the label inside the panel
      out_ += "<text x=\"" + num(left ? x - 16 : x + 16) + "\" y=\"" + num(y - 10) + "\" font-size=\"12\"" +
              (left ? " text-anchor=\"end\"" : "") + " fill=\"#8a6100\">" +
              (lights.size() == 1 ? std::string("light") : "light " + std::to_string(i + 1)) + "</text>\n";
      out_ += "</g>\n";
    }
  }

  void scale_bar(const Panel& p, double len) {
    const double x0 = p.px + 16, y0 = p.py + p.ph - 16, x1 = x0 + len * p.scale;
    out_ += "<g class=\"mg-scale\" stroke=\"#222\" stroke-width=\"2\">\n";
    out_ += "<line x1=\"" + num(x0) + "\" y1=\"" + num(y0) + "\" x2=\"" + num(x1) + "\" y2=\"" + num(y0) + "\"/>\n";
    out_ += "<line x1=\"" + num(x0) + "\" y1=\"" + num(y0 - 5) + "\" x2=\"" + num(x0) + "\" y2=\"" + num(y0 + 5) +
            "\"/>\n";
    out_ += "<line x1=\"" + num(x1) + "\" y1=\"" + num(y0 - 5) + "\" x2=\"" + num(x1) + "\" y2=\"" + num(y0 + 5) +
            "\"/>\n";
    out_ += "<text x=\"" + num(x1 + 8) + "\" y=\"" + num(y0 + 4) + "\" font-size=\"12\" stroke=\"none\" fill=\"#222\">" +
            metres(len) + "</text>\n";
    out_ += "</g>\n";
  }

  const Trajectory& t_;
  std::string out_;
};

}  // namespace

std::string timelapse_svg(const Trajectory& trajectory) {
  // Only frames with a root pose can be drawn (a replay's frames always have every body).
  Trajectory drawable = trajectory;
  std::erase_if(drawable.frames, [](const TrajectoryFrame& f) { return f.bodies.empty(); });
  return Drawer(drawable).draw();
}

}  // namespace mg::cli
