#pragma once
// When fuzzy avoidance takes over from a path follower: only for lidar returns the map does not
// explain. A planned path already keeps its clearance from the mapped walls, so walls and
// mapped clutter the path passes must not make the robot swerve (measured in issue #8:
// swerving near mapped clutter caused more contacts than it avoided). The gate engages when a
// return in the centre sector is closer than the engage range, no farther than the goal (what
// lies beyond the end of the path is not in the way) and shorter, by the margin, than the ray
// cast on the map along the same beam (or the map's ray hits nothing). Returns near given
// positions (the mapped marbles still to fetch: targets, and touching one collects it) are
// masked first, and the fuzzy controller is then fed the masked scan.
#include <optional>
#include <vector>

#include "marblebot/core/pose.h"
#include "marblebot/core/sensors.h"
#include "marblebot/map/occupancy_grid.h"

namespace marblebot {

struct AvoidanceGateOptions {
  double centre_fraction = 0.2;       ///< share of the lidar's field of view looked at (-)
  double engage_range_m = 0.45;       ///< returns closer than this may engage (m, from scanner)
  double unexplained_margin_m = 0.3;  ///< shorter than the map's ray by this: unexplained (m)
  double mask_radius_m = 0.7;         ///< returns this close to a masked position are dropped (m)
  /// The robot's path ahead: a return the map does not explain whose endpoint (robot frame)
  /// lies within corridor_half_width_m of the heading line and 0 < x < corridor_length_m
  /// engages too. 0 half width: off.
  double corridor_half_width_m = 0.0;
  double corridor_length_m = 0.0;
  /// 2: a return engages only when a neighbouring beam's return is unexplained too and within
  /// 0.1 m of it in range (a lone spurious return does not; issue #19). 1: any return.
  int min_beams = 1;
  /// About to touch: any return, explained by the map or not, whose endpoint (robot frame)
  /// lies within contact_half_width_m of the heading line and 0 < x < contact_length_m engages
  /// too: a mapped wall or desk edge the robot's tracking error has brought it against (its
  /// path keeps only a few centimetres more than its radius in tight places). 0 half width: off.
  double contact_half_width_m = 0.0;
  double contact_length_m = 0.0;
};

/// Whether a neighbouring beam of return i (i - 1 or i + 1) has a finite return within 0.1 m of
/// it in range: an obstacle's face at a slant, within the lidar's noise. A spurious return
/// (issue #19's realistic lidar) is almost always alone.
bool backedByNeighbour(const LaserScan& scan, std::size_t i);

/// Sets to +infinity (no return) every finite return of `scan` that no neighbour backs.
void dropLoneReturns(LaserScan& scan);

/// Sets to +infinity (no return) every finite return of `scan`, taken from a robot at `robot`
/// (world pose; the scanner at scan.mount), whose endpoint lies closer than radius_m to one of
/// `positions` (world m).
void maskReturnsNear(LaserScan& scan, const Pose2& robot, const std::vector<Point2>& positions,
                     double radius_m);

/// Whether `scan` (masked or not) from a robot at `robot` has a return the map does not
/// explain in the centre sector: |beam bearing| <= centre_fraction * fov / 2, range below
/// engage_range_m and at most goal_range_m, and the ray cast on `grid` along the beam (up to
/// scan.range_max_m) hits nothing or hits farther than range + unexplained_margin_m; or such
/// an unexplained return in the corridor of the robot's path (options.corridor_*).
bool hasUnexplainedReturnAhead(const OccupancyGrid& grid, const LaserScan& scan, const Pose2& robot,
                               double goal_range_m, const AvoidanceGateOptions& options);

/// The nearest return of `scan` (masked or not) from a robot at `robot` that the map does not
/// explain (as above, backed by a neighbour with min_beams 2) and whose endpoint (robot frame)
/// lies ahead, 0 < x <= max_ahead_m, and within half_width_m of the heading line: its x (m,
/// from the robot's centre). None: no such return.
std::optional<double> nearestUnexplainedAhead(const OccupancyGrid& grid, const LaserScan& scan,
                                              const Pose2& robot, double half_width_m,
                                              double max_ahead_m,
                                              const AvoidanceGateOptions& options);

/// Whether a return of `scan` (masked or not) is about to touch the robot: in the strip ahead
/// of the robot options.contact_* describe (with min_beams 2, backed by a neighbouring beam's
/// return within 0.1 m in range). False when contact_half_width_m is 0.
bool hasReturnAboutToTouch(const LaserScan& scan, const AvoidanceGateOptions& options);

/// Both steps, once per scan; keeps the masked scan for the avoidance controller.
class AvoidanceGate {
 public:
  /// Keeps a reference to `grid` (it must outlive the gate).
  AvoidanceGate(const OccupancyGrid& grid, const AvoidanceGateOptions& options);

  /// Masks the returns near `masked_positions` (world m) and says whether avoidance should
  /// shape the command: a return ahead within goal_range_m (m, e.g. the path left plus the
  /// robot radius) that the map does not explain, or one about to touch the robot.
  bool engage(const LaserScan& scan, const Pose2& robot,
              const std::vector<Point2>& masked_positions, double goal_range_m);
  /// nearestUnexplainedAhead on the scan of the last engage() call, its masked returns removed.
  std::optional<double> nearestUnexplainedAhead(const Pose2& robot, double half_width_m,
                                                double max_ahead_m) const;
  /// The scan of the last engage() call with the masked returns removed.
  const LaserScan& maskedScan() const { return masked_; }
  const AvoidanceGateOptions& options() const { return options_; }

 private:
  const OccupancyGrid& grid_;
  AvoidanceGateOptions options_;
  LaserScan masked_;
};

}  // namespace marblebot
