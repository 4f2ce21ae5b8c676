#include "marblebot/core/pose.h"

#include <gtest/gtest.h>

namespace marblebot {
namespace {

TEST(Angles, NormalizeWrapsIntoHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(normalizeAngle(kPi), kPi);
  EXPECT_DOUBLE_EQ(normalizeAngle(-kPi), kPi);
  EXPECT_NEAR(normalizeAngle(3 * kPi / 2), -kPi / 2, 1e-12);
  EXPECT_NEAR(normalizeAngle(-7.0), -7.0 + 2 * kPi, 1e-12);
  EXPECT_NEAR(angleDifference(0.1, -0.1 + 2 * kPi), 0.2, 1e-12);
}

TEST(Pose2, ComposeMatchesHandComputation) {
  // A robot at (1, 2) facing north (+y); a point 3 m ahead and 1 m to its left is at
  // (1 - 1, 2 + 3) = (0, 5).
  const Pose2 robot{1.0, 2.0, kPi / 2};
  const Point2 p = robot.transform({3.0, 1.0});
  EXPECT_NEAR(p.x, 0.0, 1e-12);
  EXPECT_NEAR(p.y, 5.0, 1e-12);
  const Pose2 composed = robot.compose({3.0, 1.0, kPi / 2});
  EXPECT_NEAR(composed.x, 0.0, 1e-12);
  EXPECT_NEAR(composed.y, 5.0, 1e-12);
  EXPECT_NEAR(composed.theta, kPi, 1e-12);
}

TEST(Pose2, InverseUndoesCompose) {
  const Pose2 a{2.5, -1.0, 0.7};
  const Pose2 identity = a.compose(a.inverse());
  EXPECT_NEAR(identity.x, 0.0, 1e-12);
  EXPECT_NEAR(identity.y, 0.0, 1e-12);
  EXPECT_NEAR(identity.theta, 0.0, 1e-12);
}

}  // namespace
}  // namespace marblebot
