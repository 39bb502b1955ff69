// analysis/distributions.h against closed forms, printed tables and scipy.
#include "analysis/distributions.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace mg::analysis {
namespace {

constexpr double kPi = std::numbers::pi;

// I_x(a, b) has closed forms for small integer or half-integer arguments:
// I_x(1, 1) = x, I_x(a, 1) = x^a, I_x(1, b) = 1 - (1 - x)^b,
// I_x(2, 2) = x^2 (3 - 2x), I_x(1/2, 1/2) = (2 / pi) asin(sqrt(x)), and
// I_{1/2}(a, a) = 1/2 by symmetry.
TEST(IncompleteBeta, MatchesClosedForms) {
  for (double x : {0.0, 1e-8, 0.1, 0.37, 0.5, 0.8, 0.999, 1.0}) {
    EXPECT_NEAR(regularized_incomplete_beta(1, 1, x), x, 1e-15) << x;
    EXPECT_NEAR(regularized_incomplete_beta(3.5, 1, x), std::pow(x, 3.5), 1e-14) << x;
    EXPECT_NEAR(regularized_incomplete_beta(1, 7, x), 1 - std::pow(1 - x, 7), 1e-14) << x;
    EXPECT_NEAR(regularized_incomplete_beta(2, 2, x), x * x * (3 - 2 * x), 1e-14) << x;
    EXPECT_NEAR(regularized_incomplete_beta(0.5, 0.5, x), 2 / kPi * std::asin(std::sqrt(x)), 1e-14) << x;
  }
  for (double a : {0.3, 1.0, 4.5, 60.0, 1000.0}) EXPECT_NEAR(regularized_incomplete_beta(a, a, 0.5), 0.5, 1e-13) << a;
}

// Reference values: scipy.special.betainc(a, b, x) (scipy 1.17).
TEST(IncompleteBeta, MatchesScipy) {
  EXPECT_NEAR(regularized_incomplete_beta(2.5, 3.5, 0.3), 0.29675298929566646, 1e-14);
  EXPECT_NEAR(regularized_incomplete_beta(50, 60, 0.45), 0.4642352914306031, 1e-13);
  EXPECT_NEAR(regularized_incomplete_beta(200, 3, 0.99), 0.6712381710383889, 1e-13);
  EXPECT_NEAR(regularized_incomplete_beta(3, 200, 0.01), 0.32876182896161066, 1e-13);
  EXPECT_NEAR(regularized_incomplete_beta(5, 0.5, 0.999999), 0.9975390657812117, 1e-13);
}

TEST(IncompleteBeta, OutsideItsDomainIsNaN) {
  EXPECT_TRUE(std::isnan(regularized_incomplete_beta(0, 1, 0.5)));
  EXPECT_TRUE(std::isnan(regularized_incomplete_beta(1, -1, 0.5)));
  EXPECT_TRUE(std::isnan(regularized_incomplete_beta(1, 1, 1.5)));
  EXPECT_TRUE(std::isnan(regularized_incomplete_beta(1, 1, NAN)));
}

// Student's t with 1 degree of freedom is the Cauchy distribution,
// F(t) = 1/2 + atan(t) / pi, quantile tan(pi (p - 1/2)); with 2 degrees,
// F(t) = 1/2 + t / (2 sqrt(2 + t^2)), quantile (2p - 1) / sqrt(2 p (1 - p)).
TEST(StudentT, MatchesClosedFormsForOneAndTwoDegrees) {
  for (double t : {-40.0, -3.0, -0.5, 0.0, 1e-5, 0.7, 2.0, 25.0}) {
    EXPECT_NEAR(student_t_cdf(t, 1), 0.5 + std::atan(t) / kPi, 1e-15) << t;
    EXPECT_NEAR(student_t_cdf(t, 2), 0.5 + t / (2 * std::sqrt(2 + t * t)), 1e-15) << t;
    EXPECT_NEAR(student_t_sf(t, 2), 0.5 - t / (2 * std::sqrt(2 + t * t)), 1e-15) << t;
  }
  for (double p : {0.001, 0.025, 0.3, 0.5, 0.8, 0.975, 0.9995}) {
    const double cauchy = std::tan(kPi * (p - 0.5));
    EXPECT_NEAR(student_t_quantile(p, 1), cauchy, 1e-12 * std::max(1.0, std::fabs(cauchy))) << p;
    const double two = (2 * p - 1) / std::sqrt(2 * p * (1 - p));
    EXPECT_NEAR(student_t_quantile(p, 2), two, 1e-12 * std::max(1.0, std::fabs(two))) << p;
  }
}

// The two-sided 95 % and 99 % critical values of the t tables printed in
// statistics textbooks (to 3 decimals: 12.706, 2.776, 2.228, 2.042, 1.980,
// 4.032), here to full precision from scipy.stats.t.ppf(p, df).
TEST(StudentT, QuantilesMatchTablesAndScipy) {
  EXPECT_NEAR(student_t_quantile(0.975, 1), 12.706204736174694, 1e-11);
  EXPECT_NEAR(student_t_quantile(0.975, 4), 2.7764451051977934, 1e-13);
  EXPECT_NEAR(student_t_quantile(0.975, 10), 2.228138851986274, 1e-13);
  EXPECT_NEAR(student_t_quantile(0.975, 30), 2.0422724563012378, 1e-13);
  EXPECT_NEAR(student_t_quantile(0.975, 120), 1.9799304050824402, 1e-13);
  EXPECT_NEAR(student_t_quantile(0.995, 5), 4.032142983555228, 1e-13);
  EXPECT_NEAR(student_t_quantile(0.9, 3.5), 1.5765766051364052, 1e-13);
  EXPECT_NEAR(student_t_quantile(0.6, 7), 0.2631668613520229, 1e-13);
  EXPECT_NEAR(student_t_quantile(1e-10, 3), -2225.769284683093, 1e-8);
  // The study's 115 runs per setting.
  EXPECT_NEAR(student_t_quantile(0.975, 114), 1.9809922979758567, 1e-13);
  // Many degrees of freedom: close to the normal 1.959963984540054, not
  // equal (the continued fraction loses about df * 1e-17 relative here).
  EXPECT_NEAR(student_t_quantile(0.975, 1e6), 1.959966356814107, 1e-10);
}

// scipy.stats.t.sf(t, df) and scipy.stats.t.cdf(t, df).
TEST(StudentT, TailsMatchScipy) {
  EXPECT_NEAR(student_t_sf(50, 3) / 8.808576020635984e-06, 1.0, 1e-12);
  EXPECT_NEAR(student_t_sf(2.0, 5), 0.050969739414929174, 1e-15);
  EXPECT_NEAR(student_t_cdf(-1.5, 9), 0.08392532802853753, 1e-15);
  EXPECT_NEAR(student_t_sf(1e-6, 4), 0.499999625, 1e-15);
  EXPECT_NEAR(student_t_sf(300, 1) / 0.0010610290242204857, 1.0, 1e-12);
}

TEST(StudentT, QuantileInvertsTheDistribution) {
  for (double df : {1.0, 2.5, 9.0, 114.0}) {
    for (double p : {1e-6, 0.01, 0.2, 0.5, 0.77, 0.99}) {
      EXPECT_NEAR(student_t_cdf(student_t_quantile(p, df), df), p, 1e-14 + 1e-12 * p) << df << " " << p;
    }
  }
}

TEST(StudentT, OutsideItsDomainIsNaN) {
  EXPECT_TRUE(std::isnan(student_t_quantile(0.0, 3)));
  EXPECT_TRUE(std::isnan(student_t_quantile(1.0, 3)));
  EXPECT_TRUE(std::isnan(student_t_quantile(0.5, 0)));
  EXPECT_TRUE(std::isnan(student_t_quantile(NAN, 3)));
  EXPECT_TRUE(std::isnan(student_t_cdf(1.0, -2)));
  EXPECT_TRUE(std::isnan(student_t_cdf(NAN, 2)));
}

// Phi(1.959963984540054) = 0.975 (scipy.stats.norm.ppf(0.975)); the upper
// tail stays accurate far out: P(Z > 30) = 4.906713927147908e-198 (scipy.stats.norm.sf(30)).
TEST(Normal, MatchesKnownValues) {
  EXPECT_NEAR(normal_cdf(1.959963984540054), 0.975, 1e-15);
  EXPECT_NEAR(normal_cdf(0.0), 0.5, 1e-16);
  EXPECT_NEAR(normal_sf(-1.959963984540054), 0.975, 1e-15);
  EXPECT_NEAR(normal_sf(30.0) / 4.906713927147908e-198, 1.0, 1e-12);
}

}  // namespace
}  // namespace mg::analysis
