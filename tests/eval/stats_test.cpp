#include "eval/stats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace tudp::eval {
namespace {

// P(0 < T < q) for Student's t with n degrees of freedom, by Simpson's rule over the density
double t_mass(double q, int n) {
  const double c = std::exp(std::lgamma((n + 1) / 2.0) - std::lgamma(n / 2.0)) / std::sqrt(n * M_PI);
  auto pdf = [&](double x) { return c * std::pow(1 + x * x / n, -(n + 1) / 2.0); };
  const int m = 20000;
  const double h = q / m;
  double s = pdf(0) + pdf(q);
  for (int i = 1; i < m; ++i) s += (i % 2 ? 4 : 2) * pdf(i * h);
  return s * h / 3;
}

TEST(StatsTest, MeanAndSampleStd) {
  const std::vector<double> v = {75, 100};
  EXPECT_DOUBLE_EQ(mean(v), 87.5);
  EXPECT_NEAR(sample_std(v), 17.677669529663689, 1e-12);
  EXPECT_DOUBLE_EQ(sample_std(std::vector<double>{42}), 0.0);
  EXPECT_DOUBLE_EQ(mean(std::vector<double>{}), 0.0);
}

TEST(StatsTest, TQuantileTableMatchesTheIntegratedDensity) {
  for (int df = 1; df <= 30; ++df) {
    // the table's quantile leaves 2.5 % in the upper tail: 47.5 % between 0 and q
    EXPECT_NEAR(t_mass(t_quantile_975(df), df), 0.475, df == 1 ? 2e-5 : 1e-5) << "df " << df;
  }
  EXPECT_NEAR(t_quantile_975(1), 12.706, 1e-3);
  EXPECT_NEAR(t_quantile_975(30), 2.042, 1e-3);
  EXPECT_NEAR(t_quantile_975(31), 1.960, 1e-3);
  EXPECT_NEAR(t_quantile_975(1000), 1.960, 1e-3);
}

TEST(StatsTest, ConfidenceIntervalUsesStudentT) {
  const std::vector<double> v = {75, 100};
  const auto ci = ci95_of_mean(v);
  ASSERT_TRUE(ci);
  const double half = 12.7062 * 17.677669529663689 / std::sqrt(2.0);
  EXPECT_NEAR(ci->low, 87.5 - half, 1e-9);
  EXPECT_NEAR(ci->high, 87.5 + half, 1e-9);
  const std::vector<double> four = {80, 84, 88, 92};
  const auto ci4 = ci95_of_mean(four);
  EXPECT_NEAR(ci4->high - 86, 3.1824 * sample_std(four) / 2, 1e-9);
  EXPECT_FALSE(ci95_of_mean(std::vector<double>{50}));
}

// Wilson's score interval: the textbook values (2 of 4: 0.150 to 0.850; 0 of 10: 0 to 0.278)
TEST(StatsTest, WilsonIntervalOfEpisodes) {
  const Interval half = wilson_ci95(2, 4);
  EXPECT_NEAR(half.low, 0.1500, 1e-4);
  EXPECT_NEAR(half.high, 0.8500, 1e-4);
  const Interval none = wilson_ci95(0, 10);
  EXPECT_DOUBLE_EQ(none.low, 0.0);
  EXPECT_NEAR(none.high, 0.2775, 1e-4);
  const Interval all = wilson_ci95(10, 10);
  EXPECT_NEAR(all.low, 0.7225, 1e-4);
  EXPECT_DOUBLE_EQ(all.high, 1.0);
  EXPECT_DOUBLE_EQ(wilson_ci95(0, 0).high, 1.0);
}

TEST(StatsTest, TiesShareTheMeanRank) {
  EXPECT_EQ(fractional_ranks(std::vector<double>{9, 9, 5}), (std::vector<double>{1.5, 1.5, 3}));
  EXPECT_EQ(fractional_ranks(std::vector<double>{1, 2, 3, 3}), (std::vector<double>{4, 3, 1.5, 1.5}));
  EXPECT_EQ(fractional_ranks(std::vector<double>{7, 7, 7}), (std::vector<double>{2, 2, 2}));
  EXPECT_EQ(competition_places(std::vector<double>{9, 9, 5}), (std::vector<int>{1, 1, 3}));
  EXPECT_EQ(competition_places(std::vector<double>{5, 9, 7}), (std::vector<int>{3, 1, 2}));
}

TEST(StatsTest, FisherExactTest) {
  // the lady tasting tea: 3 of 4 against 1 of 4, p = 34/70
  EXPECT_NEAR(fisher_exact_p(3, 4, 1, 4), 34.0 / 70.0, 1e-12);
  // values from exact rational enumeration
  EXPECT_NEAR(fisher_exact_p(90, 100, 70, 100), 0.000650410707603421, 1e-12);
  EXPECT_NEAR(fisher_exact_p(9, 10, 2, 10), 0.005477494641581329, 1e-12);
  EXPECT_NEAR(fisher_exact_p(2, 10, 9, 10), 0.005477494641581329, 1e-12);
  EXPECT_DOUBLE_EQ(fisher_exact_p(0, 25, 0, 25), 1.0);
  EXPECT_DOUBLE_EQ(fisher_exact_p(10, 25, 10, 25), 1.0);
  EXPECT_DOUBLE_EQ(fisher_exact_p(0, 0, 3, 5), 1.0);
}

TEST(StatsTest, CochranMantelHaenszel) {
  const std::vector<Stratum> drop = {{90, 100, 70, 100}, {80, 100, 80, 100}, {95, 100, 95, 100}};
  EXPECT_NEAR(cmh_p(drop), 0.027059560243662392, 1e-12);
  EXPECT_NEAR(cmh_p(std::vector<Stratum>{{9, 10, 2, 10}}), 0.008575858263318057, 1e-12);
  const std::vector<Stratum> small = {{90, 100, 88, 100}, {80, 100, 80, 100}, {95, 100, 95, 100}};
  EXPECT_NEAR(cmh_p(small), 0.8984396357175116, 1e-12);
  // no information: everything succeeded
  EXPECT_DOUBLE_EQ(cmh_p(std::vector<Stratum>{{25, 25, 25, 25}}), 1.0);
}

}  // namespace
}  // namespace tudp::eval
