#include "motion_model.h"

#include <algorithm>
#include <cmath>

namespace marblebot::localization_detail {

OdometryIncrement decomposeOdometry(const Pose2& from, const Pose2& to, double min_translation_m) {
  OdometryIncrement inc;
  const double dx = to.x - from.x, dy = to.y - from.y;
  inc.trans = std::hypot(dx, dy);
  if (inc.trans >= min_translation_m) {
    inc.rot1 = angleDifference(std::atan2(dy, dx), from.theta);
    if (std::abs(inc.rot1) > kPi / 2.0) {  // backwards: turn the other way, drive negative
      inc.rot1 = normalizeAngle(inc.rot1 + kPi);
      inc.trans = -inc.trans;
    }
  }
  inc.rot2 = angleDifference(angleDifference(to.theta, from.theta), inc.rot1);
  return inc;
}

Pose2 sampleOdometryMotion(const Pose2& pose, const OdometryIncrement& inc, const MotionNoise& n,
                           RandomStream& random) {
  const double r1 = inc.rot1 * inc.rot1, r2 = inc.rot2 * inc.rot2, t = inc.trans * inc.trans;
  const double sd_rot1 = std::sqrt(n.alpha1 * r1 + n.alpha2 * t);
  const double sd_trans = std::sqrt(n.alpha3 * t + n.alpha4 * (r1 + r2));
  const double sd_rot2 = std::sqrt(n.alpha1 * r2 + n.alpha2 * t);
  const double rot1 = inc.rot1 - (sd_rot1 > 0.0 ? random.gaussian(0.0, sd_rot1) : 0.0);
  const double trans = inc.trans - (sd_trans > 0.0 ? random.gaussian(0.0, sd_trans) : 0.0);
  const double rot2 = inc.rot2 - (sd_rot2 > 0.0 ? random.gaussian(0.0, sd_rot2) : 0.0);
  const double heading = pose.theta + rot1;
  return {pose.x + trans * std::cos(heading), pose.y + trans * std::sin(heading),
          normalizeAngle(heading + rot2)};
}

}  // namespace marblebot::localization_detail
