#pragma once
// Sensor messages: what the robot's sensors deliver to the robot stack. Plain data, no simulator
// types, so the stack could be fed from a real robot.
#include <vector>

#include "marblebot/core/pose.h"

namespace marblebot {

/// One planar lidar scan (ROS LaserScan conventions). Beam i points at
/// angle_min_rad + i * angle_increment_rad in the scanner frame (CCW, 0 = robot forward).
/// A range is +infinity when nothing was returned within [range_min_m, range_max_m].
struct LaserScan {
  double stamp_s = 0.0;
  double angle_min_rad = 0.0;
  double angle_increment_rad = 0.0;
  double range_min_m = 0.0;
  double range_max_m = 0.0;
  Pose2 mount;  ///< scanner pose in the robot frame
  std::vector<double> ranges;

  double beamAngle(std::size_t i) const { return angle_min_rad + angle_increment_rad * i; }
  /// Beam i's endpoint in the robot frame (m), through the mount pose.
  Point2 endpointInRobotFrame(std::size_t i) const {
    const double a = beamAngle(i), r = ranges[i];
    return mount.transform({r * std::cos(a), r * std::sin(a)});
  }
};

/// Wheel odometry: the pose integrated from the wheel encoders with the robot's nominal
/// geometry, in the odometry frame (which starts at (0, 0, 0) where the robot starts).
struct OdometryReading {
  double stamp_s = 0.0;
  Pose2 pose;                    ///< odom frame
  double left_wheel_m = 0.0;     ///< distance the left wheel rolled this tick, as measured
  double right_wheel_m = 0.0;    ///< same, right wheel
  double speed_m_s = 0.0;        ///< measured forward speed this tick
  double turn_rate_rad_s = 0.0;  ///< measured turn rate this tick
};

}  // namespace marblebot
