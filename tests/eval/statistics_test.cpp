// Statistics over seeds against hand computations and published t tables.
#include "marblebot/eval/statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace marblebot::eval {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(Statistics, IncompleteBetaOfClosedForms) {
  // I_x(1, 1) = x; I_x(a, 1) = x^a; I_x(1, b) = 1 - (1 - x)^b; I_0.5(a, a) = 0.5.
  EXPECT_NEAR(regularizedIncompleteBeta(1, 1, 0.3), 0.3, 1e-12);
  EXPECT_NEAR(regularizedIncompleteBeta(3, 1, 0.6), 0.216, 1e-12);
  EXPECT_NEAR(regularizedIncompleteBeta(1, 4, 0.2), 1 - std::pow(0.8, 4), 1e-12);
  EXPECT_NEAR(regularizedIncompleteBeta(7.5, 7.5, 0.5), 0.5, 1e-12);
  EXPECT_EQ(regularizedIncompleteBeta(2, 3, 0.0), 0.0);
  EXPECT_EQ(regularizedIncompleteBeta(2, 3, 1.0), 1.0);
}

TEST(Statistics, StudentTCdfOfClosedForms) {
  // dof 1 is Cauchy: 1/2 + atan(t)/pi; dof 2: 1/2 + t / (2 sqrt(2 + t^2)).
  for (double t : {-3.0, -0.5, 0.0, 0.7, 4.0}) {
    EXPECT_NEAR(studentTCdf(t, 1), 0.5 + std::atan(t) / M_PI, 1e-12) << t;
    EXPECT_NEAR(studentTCdf(t, 2), 0.5 + t / (2 * std::sqrt(2 + t * t)), 1e-12) << t;
  }
}

TEST(Statistics, StudentTQuantilesMatchTheTables) {
  // Two-sided 95% (p = 0.975) and one-sided 95% values from the standard t table.
  EXPECT_NEAR(studentTQuantile(0.975, 1), 12.706204736, 1e-7);
  EXPECT_NEAR(studentTQuantile(0.975, 2), 4.302652730, 1e-8);
  EXPECT_NEAR(studentTQuantile(0.975, 4), 2.776445105, 1e-8);
  EXPECT_NEAR(studentTQuantile(0.975, 9), 2.262157163, 1e-8);
  EXPECT_NEAR(studentTQuantile(0.975, 29), 2.045229642, 1e-8);
  EXPECT_NEAR(studentTQuantile(0.95, 10), 1.812461123, 1e-8);
  EXPECT_NEAR(studentTQuantile(0.975, 1e7), 1.959963985, 1e-6);  // the normal's
  EXPECT_NEAR(studentTQuantile(0.025, 9), -2.262157163, 1e-8);   // symmetric
  EXPECT_NEAR(studentTQuantile(0.5, 3), 0.0, 1e-10);
}

TEST(Statistics, MeanSdAndIntervalOfAHandSample) {
  // {2, 4, 4, 4, 5, 5, 7, 9}: mean 5, squares 9+1+1+1+0+0+4+16 = 32, sd sqrt(32/7);
  // half width t(0.975, 7) = 2.364624252 times sd / sqrt(8).
  const SampleStatistics s = describeSample({2, 4, 4, 4, 5, 5, 7, 9});
  EXPECT_EQ(s.n, 8u);
  EXPECT_DOUBLE_EQ(s.mean, 5.0);
  EXPECT_NEAR(s.sd, std::sqrt(32.0 / 7.0), 1e-12);
  EXPECT_NEAR(s.ci_low, 3.2125120818, 1e-8);
  EXPECT_NEAR(s.ci_high, 6.7874879182, 1e-8);
  EXPECT_NEAR(s.halfWidth(), 1.7874879182, 1e-8);
}

TEST(Statistics, NonFiniteValuesAreLeftOutAndSmallSamplesHaveNoInterval) {
  const SampleStatistics s = describeSample({1.0, kNaN, 3.0});
  EXPECT_EQ(s.n, 2u);
  EXPECT_DOUBLE_EQ(s.mean, 2.0);
  EXPECT_NEAR(s.sd, std::sqrt(2.0), 1e-12);
  const SampleStatistics one = describeSample({4.0});
  EXPECT_EQ(one.n, 1u);
  EXPECT_DOUBLE_EQ(one.mean, 4.0);
  EXPECT_TRUE(std::isnan(one.sd));
  EXPECT_TRUE(std::isnan(one.ci_low));
  EXPECT_TRUE(std::isnan(describeSample({}).mean));
}

TEST(Statistics, PairedDifferenceOfAHandSample) {
  // a - b = {2, 1, 0, 3} (the NaN pair dropped): mean 1.5, sd sqrt(5/3), half width
  // t(0.975, 3) = 3.182446305 times sd / 2.
  const SampleStatistics d = pairedDifference({10, 12, 9, 11, 5}, {8, 11, 9, 8, kNaN});
  EXPECT_EQ(d.n, 4u);
  EXPECT_DOUBLE_EQ(d.mean, 1.5);
  EXPECT_NEAR(d.sd, std::sqrt(5.0 / 3.0), 1e-12);
  EXPECT_NEAR(d.ci_low, -0.5542602568, 1e-8);
  EXPECT_NEAR(d.ci_high, 3.5542602568, 1e-8);
}

TEST(Statistics, PairingNarrowsTheIntervalWhenSeedsShareTheirLuck) {
  // Each pair shares a large seed effect; the difference is a steady +1.
  const std::vector<double> b{10, 20, 30, 40, 50}, a{11.2, 20.9, 31.1, 40.8, 51.0};
  const SampleStatistics paired = pairedDifference(a, b);
  EXPECT_NEAR(paired.mean, 1.0, 1e-12);
  EXPECT_LT(paired.halfWidth(), 0.5);
  EXPECT_GT(describeSample(a).halfWidth(), 10.0);
}

}  // namespace
}  // namespace marblebot::eval
