#include "marblebot/core/random.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

namespace marblebot {
namespace {

TEST(RandomStream, SameSeedSameSequence) {
  RandomStream a(42), b(42);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.nextU64(), b.nextU64());
}

TEST(RandomStream, DerivedStreamsDifferByNameAndSeed) {
  EXPECT_NE(deriveSeed(1, "lidar"), deriveSeed(1, "odometry"));
  EXPECT_NE(deriveSeed(1, "lidar"), deriveSeed(2, "lidar"));
  EXPECT_EQ(deriveSeed(7, "marbles"), deriveSeed(7, "marbles"));
}

TEST(RandomStream, UniformIsInRangeAndHasTheRightMean) {
  RandomStream r(3);
  double sum = 0.0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform01();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  // Mean 1/2, standard error sqrt(1/12 / n) = 0.00065: allow 5 standard errors.
  EXPECT_NEAR(sum / n, 0.5, 5 * std::sqrt(1.0 / 12.0 / n));
}

TEST(RandomStream, GaussianMomentsMatchTheDistribution) {
  RandomStream r(5);
  const int n = 200000;
  double sum = 0.0, sum_sq = 0.0;
  for (int i = 0; i < n; ++i) {
    const double g = r.gaussian(2.0, 3.0);
    sum += g;
    sum_sq += g * g;
  }
  const double mean = sum / n;
  const double variance = sum_sq / n - mean * mean;
  EXPECT_NEAR(mean, 2.0, 5 * 3.0 / std::sqrt(n));
  // Standard error of the sample variance is sigma^2 sqrt(2 / n).
  EXPECT_NEAR(variance, 9.0, 5 * 9.0 * std::sqrt(2.0 / n));
}

TEST(RandomStream, UniformIndexCoversEveryValueEvenly) {
  RandomStream r(9);
  std::vector<int> counts(7, 0);
  const int n = 70000;
  for (int i = 0; i < n; ++i) {
    const auto k = r.uniformIndex(7);
    ASSERT_LT(k, 7u);
    ++counts[k];
  }
  // Binomial(n, 1/7): standard deviation sqrt(n p (1-p)) = 92.6; allow 5 of them.
  for (int c : counts) EXPECT_NEAR(c, n / 7.0, 5 * 92.6);
}

}  // namespace
}  // namespace marblebot
