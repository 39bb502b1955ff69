// Nice tick values and their labels.
#include "coordinator/figures/axis_ticks.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace mg::coordinator {
namespace {

void expect_ticks(const AxisTicks& t, const std::vector<double>& want) {
  ASSERT_EQ(t.values.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(t.values[i], want[i], 1e-12) << i;
  EXPECT_NEAR(t.lo, want.front(), 1e-12);
  EXPECT_NEAR(t.hi, want.back(), 1e-12);
}

TEST(AxisTicks, CoverTheDataWithOneTwoOrFiveSteps) {
  expect_ticks(nice_ticks(0.0, 0.93, 5), {0.0, 0.2, 0.4, 0.6, 0.8, 1.0});
  expect_ticks(nice_ticks(0.0, 300.0, 6), {0, 50, 100, 150, 200, 250, 300});
  expect_ticks(nice_ticks(0.0, 24.0, 6), {0, 5, 10, 15, 20, 25});
  expect_ticks(nice_ticks(-1.3, 2.1, 4), {-2, -1, 0, 1, 2, 3});
  expect_ticks(nice_ticks(0.12, 0.18, 3), {0.12, 0.14, 0.16, 0.18});
}

TEST(AxisTicks, ZeroIsIncludedOnRequest) {
  expect_ticks(nice_ticks(3.2, 9.1, 5, true), {0, 2, 4, 6, 8, 10});
  expect_ticks(nice_ticks(-4.0, -1.0, 4, true), {-4, -3, -2, -1, 0});
}

TEST(AxisTicks, DegenerateRangesAreWidened) {
  const AxisTicks flat = nice_ticks(2.0, 2.0, 5);
  EXPECT_LT(flat.lo, 2.0);
  EXPECT_GT(flat.hi, 2.0);
  const AxisTicks zero = nice_ticks(0.0, 0.0, 5);
  EXPECT_LT(zero.lo, 0.0);
  EXPECT_GT(zero.hi, 0.0);
  const AxisTicks nan = nice_ticks(std::nan(""), 1.0, 5);
  EXPECT_EQ(nan.lo, 0.0);
  EXPECT_EQ(nan.hi, 1.0);
  const AxisTicks inf = nice_ticks(0.0, std::numeric_limits<double>::infinity(), 0);
  EXPECT_FALSE(inf.values.empty());
  EXPECT_LT(inf.values.size(), 20u);
}

TEST(AxisTicks, LabelsUseTheDecimalsOfTheStep) {
  EXPECT_EQ(tick_label(0.4, 0.2), "0.4");
  EXPECT_EQ(tick_label(0.25, 0.05), "0.25");
  EXPECT_EQ(tick_label(150.0, 50.0), "150");
  EXPECT_EQ(tick_label(-1.5, 0.5), "-1.5");
  EXPECT_EQ(tick_label(-1e-17, 0.1), "0.0");
  EXPECT_EQ(tick_label(-0.0, 1.0), "0");
}

}  // namespace
}  // namespace mg::coordinator
