#pragma once
// The placeholder behaviour of `marblebot run` until the mission lands (issue 8): drive ahead
// and, when the lidar shows something in the corridor the robot is about to sweep, turn on the
// spot towards the more open side until the way is clear. Robot stack: sees only the scan.
#include <cstdint>
#include <unordered_map>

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
  /// `random` draws the exploration times, the side opening taken, the extra turn after the
  /// way is clear and the turn direction when both sides are equally open, so the robot
  /// explores instead of tracing one room's walls or one corridor forever. Throws InputError
  /// when wander.explore_max_s < wander.explore_min_s.
  ReactiveWander(const WanderConfig& wander, const RobotConfig& robot, RandomStream random);
  /// The command for this scan (robot frame; CCW turn rate positive). Time is the scan's stamp
  /// (sim s), so the behaviour is deterministic for a given seed.
  VelocityCommand decide(const LaserScan& scan);

 private:
  enum class Mode { kDrive, kEscape, kTurnToGap };
  /// A bearing (rad, robot frame) inside a side opening of the scan, if there is one: the
  /// one nearest the preferred direction when that is better aligned than straight ahead,
  /// or, when `may_pick_random` and with probability explore_random_share, a random one.
  bool pickSideOpening(const LaserScan& scan, bool may_pick_random, double& bearing_rad);
  /// The preferred direction relative to the dead-reckoned heading (rad, robot frame).
  double preferredBearing() const;
  /// Cost of heading off along `bearing_rad` (robot frame): how much the places ahead that
  /// way were already visited (in passes), plus a little for straying from the preferred
  /// direction.
  double explorationCost(double bearing_rad) const;
  int visitsAt(double x_m, double y_m) const;
  void trackHeading(double now_s);
  VelocityCommand choose(const LaserScan& scan, double now_s);
  int tieBreak(const ScanClearance& c);
  /// Escape from a blocked way ahead: the bearing (rad, robot frame, non-zero) whose straight
  /// corridor of half width `half_width_m` is free the longest, or, when none is free for
  /// `wanted_m`, the edge of the field of view on the tie-break's side.
  double bestEscapeBearing(const LaserScan& scan, double half_width_m, double wanted_m,
                           const ScanClearance& c);
  void scheduleExploration(double now_s);

  WanderConfig wander_;
  RobotConfig robot_;
  RandomStream random_;
  Mode mode_ = Mode::kDrive;
  int turn_direction_ = 0;               ///< +1 left, -1 right while turning; 0 when driving
  double turn_until_s_ = 0.0;            ///< kTurnToGap / kEscape: end of the turn (stamp, s)
  double next_explore_s_ = -1.0;         ///< next look for a side opening (s); < 0: not yet set
  double heading_rad_ = 0.0;             ///< dead-reckoned from the turn commands (start frame)
  double preferred_rad_ = 0.0;           ///< preferred direction (start frame)
  double next_heading_change_s_ = -1.0;  ///< when preferred_rad_ is redrawn (s)
  double last_stamp_s_ = -1.0;           ///< previous scan's stamp (s)
  double last_turn_rate_ = 0.0;          ///< turn rate commanded since then (rad/s)
  double last_speed_ = 0.0;              ///< speed commanded since then (m/s)
  double x_m_ = 0.0, y_m_ = 0.0;         ///< dead-reckoned position (start frame, m)
  /// Scans spent per kVisitCellM square of the dead-reckoned plane: the novelty memory.
  std::unordered_map<std::int64_t, int> visits_;
  bool scheduled_look_ = true;  ///< next look is a scheduled one (not a retry)
};

}  // namespace marblebot
