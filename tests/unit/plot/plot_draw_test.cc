// The cairo drawing of the fitness figure (plot/fitness_figure.h) on hand-made
// figures: SVG panel groups and PNG size for any panel count, panels with
// no values or non-finite ones, size and extension errors. A study-sized
// figure of synthetic curves (4 settings x 115 runs x 301 points) is kept
// as a test artifact to show how the real one reads. A figure's note (a
// stand-in run) is drawn in red in the header.
#include "plot/fitness_figure.h"
#include "plot/fitness_panel.h"

#include <cairo.h>

#include <cmath>
#include <cstring>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <gtest/gtest.h>

namespace mg::plot {
namespace {

namespace fs = std::filesystem;
using coordinator::CurvePoint;
using coordinator::FitnessFigure;
using coordinator::FitnessPanel;
using coordinator::FitnessRun;

std::string out_dir() {
  const char* env = std::getenv("MG_ARTIFACT_DIR");
  const std::string dir = env != nullptr && *env != '\0' ? env : std::string(MG_BINARY_DIR) + "/test-artifacts";
  fs::create_directories(dir);
  return dir;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

std::uint32_t be32(const std::string& s, std::size_t at) {
  std::uint32_t v = 0;
  for (std::size_t k = 0; k < 4; ++k) v = (v << 8) | static_cast<unsigned char>(s[at + k]);
  return v;
}

// A deterministic hand-made run: best rising, mean below it.
FitnessRun made_run(std::int64_t id, int points, double rate) {
  FitnessRun run{id, "g#" + std::to_string(id), {}};
  for (int t = 0; t < points; ++t) {
    CurvePoint p;
    p.tournaments = t;
    p.best = 0.05 + rate * t + 0.01 * std::sin(0.7 * t + static_cast<double>(id));
    p.mean = 0.5 * *p.best + 0.01 * std::cos(0.3 * t * static_cast<double>(id));
    run.points.push_back(p);
  }
  return run;
}

FitnessFigure made_figure(int panels, int runs, int points) {
  FitnessFigure fig;
  fig.experiment_id = 7;
  fig.experiment_name = "hand-made";
  fig.grouping = coordinator::PlotGrouping::kGround;
  std::int64_t id = 1;
  for (int p = 0; p < panels; ++p) {
    FitnessPanel panel{"g" + std::to_string(p), "ground " + std::to_string(p), p % 2 == 0 ? "light" : "walk",
                       points, {}};
    for (int r = 0; r < runs; ++r) panel.runs.push_back(made_run(id++, points, 0.001 * (1 + r % 5)));
    fig.panels.push_back(std::move(panel));
  }
  return fig;
}

TEST(PlotDraw, SvgHasOnePanelGroupPerPanelAndPngTheDefaultSize) {
  const std::string dir = out_dir();
  for (int panels : {1, 3, 4, 10}) {
    const FitnessFigure fig = made_figure(panels, 3, 20);
    const std::string svg_path = dir + "/plot_draw_" + std::to_string(panels) + ".svg";
    ASSERT_TRUE(draw_fitness_figure(fig, svg_path).is_ok()) << panels;
    EXPECT_EQ(count(slurp(svg_path), "<g class=\"panel\""), panels);
    const std::string png_path = dir + "/plot_draw_" + std::to_string(panels) + ".png";
    ASSERT_TRUE(draw_fitness_figure(fig, png_path).is_ok()) << panels;
    const std::string png = slurp(png_path);
    ASSERT_GT(png.size(), 24u);
    const PlotSize want = default_plot_size(panels);
    EXPECT_EQ(be32(png, 16), static_cast<std::uint32_t>(want.width));
    EXPECT_EQ(be32(png, 20), static_cast<std::uint32_t>(want.height));
  }
  // Columns: 1, 3, 2 and 4 wide.
  EXPECT_LT(default_plot_size(1).width, default_plot_size(4).width);
  EXPECT_LT(default_plot_size(4).width, default_plot_size(3).width);
  EXPECT_LT(default_plot_size(3).width, default_plot_size(10).width);
  EXPECT_LT(default_plot_size(3).height, default_plot_size(4).height);
}

TEST(PlotDraw, PanelsWithoutValuesOrWithNonFiniteOnesStillDraw) {
  FitnessFigure fig = made_figure(2, 2, 10);
  fig.panels[0].runs[0].points.clear();  // a ground still waiting
  for (CurvePoint& p : fig.panels[0].runs[1].points) p.best = p.mean = std::nullopt;
  fig.panels[1].runs[0].points[3].best = std::numeric_limits<double>::quiet_NaN();
  fig.panels[1].runs[1].points[4].mean = std::numeric_limits<double>::infinity();
  const std::string dir = out_dir();
  const Status svg = draw_fitness_figure(fig, dir + "/plot_draw_empty.svg");
  EXPECT_TRUE(svg.is_ok()) << svg.message();
  const std::string text = slurp(dir + "/plot_draw_empty.svg");
  EXPECT_NE(text.find("<title>ground 0 \u00b7 1 run</title>"), std::string::npos);
  EXPECT_EQ(text.find("nan"), std::string::npos);
  const Status png = draw_fitness_figure(fig, dir + "/plot_draw_empty.png");
  EXPECT_TRUE(png.is_ok()) << png.message();
}

// Pixels of the PNG's header band (above the panels) that are strong red.
int red_header_pixels(const std::string& png_path) {
  cairo_surface_t* img = cairo_image_surface_create_from_png(png_path.c_str());
  EXPECT_EQ(cairo_surface_status(img), CAIRO_STATUS_SUCCESS);
  cairo_surface_flush(img);
  const int stride = cairo_image_surface_get_stride(img);
  const unsigned char* data = cairo_image_surface_get_data(img);
  const int width = cairo_image_surface_get_width(img);
  int red = 0;
  for (int y = 0; data != nullptr && y < static_cast<int>(kHeaderHeight); ++y) {
    for (int x = 0; x < width; ++x) {
      std::uint32_t px = 0;
      std::memcpy(&px, data + y * stride + 4 * x, 4);  // native-endian ARGB32
      const unsigned r = (px >> 16) & 0xFF, g = (px >> 8) & 0xFF, b = px & 0xFF;
      if (r > 150 && g < 60 && b < 60) ++red;
    }
  }
  cairo_surface_destroy(img);
  return red;
}

TEST(PlotDraw, AFigureNoteIsDrawnInRedInTheHeaderAndKeptInTheSvg) {
  const std::string dir = out_dir();
  FitnessFigure fig = made_figure(2, 2, 10);
  ASSERT_TRUE(draw_fitness_figure(fig, dir + "/plot_draw_no_note.png").is_ok());
  ASSERT_TRUE(draw_fitness_figure(fig, dir + "/plot_draw_no_note.svg").is_ok());
  EXPECT_EQ(red_header_pixels(dir + "/plot_draw_no_note.png"), 0);
  EXPECT_EQ(slurp(dir + "/plot_draw_no_note.svg").find("figure-note"), std::string::npos);

  fig.evaluation = coordinator::EvaluationMode::kStandIn;
  fig.note = std::string(coordinator::kStandInNote);
  ASSERT_TRUE(draw_fitness_figure(fig, dir + "/plot_draw_note.png").is_ok());
  ASSERT_TRUE(draw_fitness_figure(fig, dir + "/plot_draw_note.svg").is_ok());
  EXPECT_GT(red_header_pixels(dir + "/plot_draw_note.png"), 100);
  EXPECT_NE(slurp(dir + "/plot_draw_note.svg")
                .find("<desc id=\"figure-note\">" + std::string(coordinator::kStandInNote) + "</desc>"),
            std::string::npos);
  // Too narrow for the whole note: its first words still show.
  FitnessFigure narrow = made_figure(1, 2, 10);
  narrow.note = fig.note;
  const Status drawn = draw_fitness_figure(narrow, dir + "/plot_draw_note_narrow.png", PlotSize{260, 300});
  ASSERT_TRUE(drawn.is_ok()) << drawn.message();
  EXPECT_GT(red_header_pixels(dir + "/plot_draw_note_narrow.png"), 50);
}

TEST(PlotDraw, BadNamesAndSizesAreInputErrors) {
  const FitnessFigure fig = made_figure(4, 2, 10);
  const std::string dir = out_dir();
  EXPECT_EQ(plot_format("a/b.SVG").value(), PlotFormat::kSvg);
  EXPECT_EQ(plot_format("b.png").value(), PlotFormat::kPng);
  EXPECT_FALSE(plot_format("a.svg/b").ok());
  EXPECT_FALSE(plot_format("b.jpg").ok());
  const Status ext = draw_fitness_figure(fig, dir + "/x.jpg");
  EXPECT_EQ(ext.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(ext.message().find(".jpg"), std::string::npos) << ext.message();
  const Status narrow = draw_fitness_figure(fig, dir + "/x.png", {300, 800});
  EXPECT_EQ(narrow.code(), Status::Code::kInvalidArgument);
  const Status huge = draw_fitness_figure(fig, dir + "/x.png", {9000, 800});
  EXPECT_EQ(huge.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(huge.message().find("9000"), std::string::npos) << huge.message();
  EXPECT_FALSE(fs::exists(dir + "/x.png"));
  FitnessFigure empty = fig;
  empty.panels.clear();
  EXPECT_EQ(draw_fitness_figure(empty, dir + "/x.svg").code(), Status::Code::kInvalidArgument);
}

TEST(PlotDraw, StudySizedSyntheticFigure) {
  // The shape of docs/model.md, "The vision study": four vision settings,
  // 115 runs, 300 tournaments. Synthetic curves, labelled as such.
  FitnessFigure fig;
  fig.experiment_id = 0;
  fig.experiment_name = "synthetic curves, study-sized";
  fig.grouping = coordinator::PlotGrouping::kVision;
  const char* settings[] = {"svd,sva", "sva,svaz", "svd,svaz", "svd,sva,svaz"};
  std::int64_t id = 1;
  for (int s = 0; s < 4; ++s) {
    FitnessPanel panel{settings[s], coordinator::vision_title(*coordinator::parse_vision_list(settings[s])), "light",
                       300, {}};
    for (int r = 0; r < 115; ++r) panel.runs.push_back(made_run(id++, 301, 0.0002 * (1 + s) * (1 + r % 7)));
    fig.panels.push_back(std::move(panel));
  }
  const std::string dir = out_dir();
  ASSERT_TRUE(draw_fitness_figure(fig, dir + "/fitness_synthetic_study.png").is_ok());
  ASSERT_TRUE(draw_fitness_figure(fig, dir + "/fitness_synthetic_study.svg").is_ok());
  EXPECT_EQ(count(slurp(dir + "/fitness_synthetic_study.svg"), "<g class=\"panel\""), 4);
}

}  // namespace
}  // namespace mg::plot
