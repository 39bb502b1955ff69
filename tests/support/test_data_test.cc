// tests/data/ files and fill_test_data(): every placeholder filled, and a
// placeholder without a value or a value without a placeholder refused.
#include "tests/support/test_data.h"

#include <map>
#include <string>

#include <gtest/gtest.h>
#include <gtest/gtest-spi.h>

namespace mg::testing {
namespace {

std::map<std::string, std::string> two_tier_values() {
  return {{"name", "n"},
          {"seed", "3"},
          {"walk", "population = 8"},
          {"more_grounds", ""},
          {"vision", "\"svd\""},
          {"follow", "population = 6"},
          {"light", "start_distance = 5.0, sensing_radius = 10.0"}};
}

TEST(TestData, FillsEveryPlaceholderOfATemplate) {
  const std::string text = fill_test_data("two_tier.toml", two_tier_values());
  EXPECT_EQ(text.find("{{"), std::string::npos) << text;
  EXPECT_NE(text.find("\nname = \"n\"\nseed = 3\n"), std::string::npos) << text;
  EXPECT_NE(text.find("task = \"walk\"\npopulation = 8\npromotion"), std::string::npos) << text;
  EXPECT_NE(text.find("vision = [\"svd\"]\npopulation = 6\nlight = { start_distance = 5.0, sensing_radius = 10.0 }\n"),
            std::string::npos)
      << text;
}

TEST(TestData, RefusesAPlaceholderWithoutAValueAndAValueWithoutAPlaceholder) {
  auto missing = two_tier_values();
  missing.erase("vision");
  std::string text = "unchanged";
  EXPECT_NONFATAL_FAILURE(text = fill_test_data("two_tier.toml", missing), "no value for {{vision}}");
  EXPECT_EQ(text, "");
  auto extra = two_tier_values();
  extra["replicas"] = "2";
  EXPECT_NONFATAL_FAILURE(text = fill_test_data("two_tier.toml", extra), "replicas");
  EXPECT_NONFATAL_FAILURE(text = fill_test_data("no-such-file.toml", {}), "no-such-file.toml: cannot read");
}

TEST(TestData, PathsAreInTheSourceTree) {
  EXPECT_EQ(test_data_path("x.toml"), source_dir() + "/tests/data/x.toml");
  EXPECT_FALSE(read_file(source_dir() + "/experiments/smoke.toml").empty());
  EXPECT_EQ(read_file(source_dir() + "/no-such-file"), "");
}

}  // namespace
}  // namespace mg::testing
