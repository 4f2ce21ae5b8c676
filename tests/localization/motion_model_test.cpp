// Odometry motion model (Probabilistic Robotics table 5.6) against hand-computed truth.
#include "motion_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "marblebot/core/config.h"

namespace marblebot::localization_detail {
namespace {

const double kMinMove = LocalizationConfig{}.motion_min_translation_m;

// Without noise, applying the increment must reproduce the odometry's relative motion
// composed onto the particle: particle * (from^-1 * to).
TEST(MotionModel, NoiselessIncrementEqualsRelativeTransform) {
  RandomStream random(7);
  const MotionNoise none{};
  const Pose2 from{1.0, 2.0, 0.3}, particle{-4.0, 0.5, -2.0};
  for (const Pose2& to :
       {Pose2{1.5, 2.4, 0.9}, Pose2{0.6, 1.7, 0.2}, Pose2{1.0, 2.0, -1.0}, Pose2{1.0, 2.3, 3.0}}) {
    const Pose2 expected = particle.compose(from.inverse().compose(to));
    const Pose2 moved =
        sampleOdometryMotion(particle, decomposeOdometry(from, to, kMinMove), none, random);
    EXPECT_NEAR(moved.x, expected.x, 1e-9);
    EXPECT_NEAR(moved.y, expected.y, 1e-9);
    EXPECT_NEAR(angleDifference(moved.theta, expected.theta), 0.0, 1e-9);
  }
}

TEST(MotionModel, BackwardMoveIsNegativeTranslation) {
  const OdometryIncrement inc = decomposeOdometry({0, 0, 0}, {-0.5, 0.0, 0.0}, kMinMove);
  EXPECT_NEAR(inc.trans, -0.5, 1e-12);
  EXPECT_NEAR(inc.rot1, 0.0, 1e-12);
  EXPECT_NEAR(inc.rot2, 0.0, 1e-12);
}

// Straight move of 1 m: sd(trans) = sqrt(alpha3) and each rotation has variance alpha2, so the
// heading variance is 2 alpha2 and the along-track variance alpha3 (to first order).
TEST(MotionModel, NoiseVariancesFollowAlphas) {
  RandomStream random(11);
  const MotionNoise noise{0.0, 0.0004, 0.0009, 0.0};
  const OdometryIncrement inc = decomposeOdometry({0, 0, 0}, {1.0, 0.0, 0.0}, kMinMove);
  const int n = 40000;
  double sum_t = 0, sum_t2 = 0, sum_h2 = 0;
  for (int i = 0; i < n; ++i) {
    const Pose2 p = sampleOdometryMotion({0, 0, 0}, inc, noise, random);
    const double along = std::hypot(p.x, p.y);
    sum_t += along;
    sum_t2 += along * along;
    sum_h2 += p.theta * p.theta;
  }
  const double mean_t = sum_t / n;
  EXPECT_NEAR(mean_t, 1.0, 0.002);
  EXPECT_NEAR(sum_t2 / n - mean_t * mean_t, 0.0009, 0.0009 * 0.05);
  EXPECT_NEAR(sum_h2 / n, 2 * 0.0004, 2 * 0.0004 * 0.05);
}

// Turning on the spot by 1 rad: rot1 = 0 (too short to have a direction), rot2 = 1 rad with
// variance alpha1.
TEST(MotionModel, RotationNoiseOnTheSpot) {
  RandomStream random(13);
  const MotionNoise noise{0.01, 0.0, 0.0, 0.0};
  const OdometryIncrement inc = decomposeOdometry({0, 0, 0}, {0.0, 0.0, 1.0}, kMinMove);
  EXPECT_DOUBLE_EQ(inc.rot1, 0.0);
  const int n = 40000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double h = sampleOdometryMotion({0, 0, 0}, inc, noise, random).theta;
    sum += h;
    sum2 += h * h;
  }
  EXPECT_NEAR(sum / n, 1.0, 0.003);
  EXPECT_NEAR(sum2 / n - (sum / n) * (sum / n), 0.01, 0.01 * 0.05);
}

}  // namespace
}  // namespace marblebot::localization_detail
