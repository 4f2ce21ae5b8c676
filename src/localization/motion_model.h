#pragma once
// Odometry motion model, sampling form (Thrun, Burgard, Fox, Probabilistic Robotics, ch. 5.4,
// table 5.6). The relative motion between two odometry poses is decomposed into a rotation
// rot1, a translation trans and a rotation rot2; each is perturbed by zero-mean Gaussian noise
// with standard deviation
//   sd(rot1)  = sqrt(alpha1 rot1^2 + alpha2 trans^2)
//   sd(trans) = sqrt(alpha3 trans^2 + alpha4 (rot1^2 + rot2^2))
//   sd(rot2)  = sqrt(alpha1 rot2^2 + alpha2 trans^2)
// (the standard-deviation form ROS AMCL uses). As in AMCL, a backward move is modelled as a
// negative translation (rot1 within +-pi/2), and rot1 is 0 for moves shorter than
// motion_min_translation_m (1 cm), whose direction odometry cannot resolve. Internal to the
// localization module.
#include "marblebot/core/pose.h"
#include "marblebot/core/random.h"

namespace marblebot::localization_detail {

struct OdometryIncrement {
  double rot1 = 0.0;   ///< rad
  double trans = 0.0;  ///< m, negative when driving backwards
  double rot2 = 0.0;   ///< rad
};

struct MotionNoise {
  double alpha1 = 0.0, alpha2 = 0.0, alpha3 = 0.0, alpha4 = 0.0;
};

/// Decomposes the move from odometry pose `from` to `to` (odom frame); a move shorter than
/// `min_translation_m` has no direction (rot1 = 0, all of the turn in rot2).
OdometryIncrement decomposeOdometry(const Pose2& from, const Pose2& to, double min_translation_m);
/// Applies the increment to `pose` (map frame) with noise drawn from `random`.
Pose2 sampleOdometryMotion(const Pose2& pose, const OdometryIncrement& increment,
                           const MotionNoise& noise, RandomStream& random);

}  // namespace marblebot::localization_detail
