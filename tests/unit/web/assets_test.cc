// The web assets built into the binary are the files' exact bytes.
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "web/assets.h"

namespace mg::web {
namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

TEST(WebAssets, ThreeJsIsTheDebianFileByteForByte) {
  const auto three = asset("three.min.js");
  ASSERT_TRUE(three.has_value());
  const std::string file = read_file(MG_THREE_JS);
  ASSERT_FALSE(file.empty());
  EXPECT_EQ(*three, file);
}

TEST(WebAssets, ChartJsIsBuiltIn) {
  const auto chart = asset("chart.min.js");
  ASSERT_TRUE(chart.has_value());
  EXPECT_GT(chart->size(), 10000u);
}

TEST(WebAssets, UnknownNamesHaveNoAsset) {
  EXPECT_FALSE(asset("no-such-file.js").has_value());
  EXPECT_FALSE(asset("").has_value());
  for (std::string_view name : asset_names()) EXPECT_TRUE(asset(name).has_value()) << name;
}

}  // namespace
}  // namespace mg::web
