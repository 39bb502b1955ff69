// plot/assessment_figure.h on hand-made columns: a well-formed SVG with one
// titled column group per column, the same bytes for the same figure, and
// refusals of an empty figure and of sizes out of range.
#include "plot/assessment_figure.h"

#include <gtest/gtest.h>

#include "tests/support/xml_check.h"

namespace mg::plot {
namespace {

AssessmentFigure figure() {
  AssessmentFigure f;
  f.title = "study: held-out assessment mean per run";
  f.y_label = "assessment mean (m/s)";
  f.columns.push_back({"follow-svd-sva", "sva,svd", {0.1, 0.2, 0.35}, 0.2167, 0.02, 0.41, 0});
  f.columns.push_back({"follow-sva-svaz", "sva,svaz", {-0.05}, -0.05, std::nullopt, std::nullopt, 2});
  f.columns.push_back({"light-direct", "tier 1", {}, std::nullopt, std::nullopt, std::nullopt, 3});
  return f;
}

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

TEST(AssessmentFigure, OneTitledGroupPerColumnInAWellFormedDocument) {
  auto svg = assessment_figure_svg(figure());
  ASSERT_TRUE(svg.ok()) << svg.status().message();
  EXPECT_EQ(testing::xml_wellformedness_error(*svg), "");
  EXPECT_EQ(count(*svg, "<g class=\"assessment-column\">"), 3);
  EXPECT_NE(svg->find("<title>follow-svd-sva \u00b7 3 runs</title>"), std::string::npos);
  EXPECT_NE(svg->find("<title>follow-sva-svaz \u00b7 1 run</title>"), std::string::npos);
  EXPECT_NE(svg->find("id=\"assessment-plot\""), std::string::npos);
  EXPECT_NE(svg->find("width=\"540px\""), std::string::npos);  // 70 + 20 + 3 x 150
  EXPECT_EQ(*svg, *assessment_figure_svg(figure()));
}

TEST(AssessmentFigure, EmptyFiguresAndBadSizesAreRefused) {
  EXPECT_FALSE(assessment_figure_svg(AssessmentFigure{}).ok());
  EXPECT_FALSE(assessment_figure_svg(figure(), 100).ok());
  EXPECT_FALSE(assessment_figure_svg(figure(), 600, 9000).ok());
}

}  // namespace
}  // namespace mg::plot
