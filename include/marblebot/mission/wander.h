#pragma once
// The placeholder behaviour of `marblebot run` until the mission lands (issue 8): drive ahead
// and, when the lidar shows something in the corridor the robot is about to sweep, turn on the
// spot towards the more open side until the way is clear. Robot stack: sees only the scan.
#include "marblebot/core/config.h"
#include "marblebot/core/pose.h"
#include "marblebot/core/random.h"
#include "marblebot/core/sensors.h"

namespace marblebot {

/// Closest obstacles seen in a scan, in the robot frame (m; +infinity if none).
struct ScanClearance {
  double ahead_m;  ///< along the corridor swept by driving straight (|y| < half width)
  double left_m;   ///< closest return on the left half (y > 0)
  double right_m;  ///< closest return on the right half (y < 0)
};

/// Measures the scan in the robot frame; `half_width_m` is the half width of the swept corridor.
ScanClearance measureClearance(const LaserScan& scan, double half_width_m);

class ReactiveWander {
 public:
  /// `random` seeds the extra turn taken after the way is clear, so the robot explores instead
  /// of tracing one room's walls forever.
  ReactiveWander(const WanderConfig& wander, const RobotConfig& robot, RandomStream random);
  /// The command for this scan (robot frame; CCW turn rate positive).
  VelocityCommand decide(const LaserScan& scan);

 private:
  WanderConfig wander_;
  RobotConfig robot_;
  RandomStream random_;
  int turn_direction_ = 0;    ///< +1 left, -1 right while turning away; 0 when driving
  int extra_turn_scans_ = 0;  ///< scans still to turn after the way is clear
};

}  // namespace marblebot
