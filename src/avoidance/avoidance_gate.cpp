// Which lidar returns the map does not explain. See include/marblebot/avoidance/avoidance_gate.h.
#include "marblebot/avoidance/avoidance_gate.h"

#include <cmath>
#include <limits>
#include <optional>

#include "marblebot/map/raster.h"

namespace marblebot {

void maskReturnsNear(LaserScan& scan, const Pose2& robot, const std::vector<Point2>& positions,
                     double radius_m) {
  if (positions.empty()) return;
  const Pose2 scanner = robot.compose(scan.mount);
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double r = scan.ranges[i];
    if (!std::isfinite(r)) continue;
    const double a = scanner.theta + scan.beamAngle(i);
    const Point2 hit{scanner.x + r * std::cos(a), scanner.y + r * std::sin(a)};
    for (const Point2& p : positions)
      if (distance(hit, p) < radius_m) {
        scan.ranges[i] = std::numeric_limits<double>::infinity();
        break;
      }
  }
}

namespace {

// options.min_beams 2: a neighbour's return this close in range backs a return (m; an obstacle
// face at a slant, within the lidar's noise).
constexpr double kNeighbourRangeM = 0.1;

// Whether return i's endpoint (robot frame) lies in the corridor of the robot's path ahead.
bool inCorridor(const LaserScan& scan, std::size_t i, const AvoidanceGateOptions& options) {
  if (options.corridor_half_width_m <= 0.0) return false;
  const Point2 end = scan.endpointInRobotFrame(i);
  return end.x > 0.0 && end.x < options.corridor_length_m &&
         std::abs(end.y) < options.corridor_half_width_m;
}

}  // namespace

bool backedByNeighbour(const LaserScan& scan, std::size_t i) {
  for (const std::size_t j : {i - 1, i + 1}) {
    if (j >= scan.ranges.size()) continue;  // i - 1 wraps round for i = 0
    if (std::isfinite(scan.ranges[j]) &&
        std::abs(scan.ranges[j] - scan.ranges[i]) <= kNeighbourRangeM)
      return true;
  }
  return false;
}

void dropLoneReturns(LaserScan& scan) {
  // Judged on the scan as it came: dropping one return must not unback its neighbour.
  std::vector<std::size_t> lone;
  for (std::size_t i = 0; i < scan.ranges.size(); ++i)
    if (std::isfinite(scan.ranges[i]) && !backedByNeighbour(scan, i)) lone.push_back(i);
  for (const std::size_t i : lone) scan.ranges[i] = std::numeric_limits<double>::infinity();
}

bool hasReturnAboutToTouch(const LaserScan& scan, const AvoidanceGateOptions& options) {
  if (options.contact_half_width_m <= 0.0) return false;
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    if (!std::isfinite(scan.ranges[i])) continue;
    const Point2 end = scan.endpointInRobotFrame(i);
    if (end.x > 0.0 && end.x < options.contact_length_m &&
        std::abs(end.y) < options.contact_half_width_m &&
        (options.min_beams < 2 || backedByNeighbour(scan, i)))
      return true;
  }
  return false;
}

namespace {

// Whether return i (range r) of `scan`, from the scanner at `scanner` (world pose), is shorter
// than the map's ray along its beam by more than the unexplained margin, or the ray hits nothing.
bool unexplainedReturn(const OccupancyGrid& grid, const LaserScan& scan, const Pose2& scanner,
                       std::size_t i, double r, const AvoidanceGateOptions& options) {
  const std::optional<double> expected = castRayOnGrid(
      grid, {scanner.x, scanner.y}, scanner.theta + scan.beamAngle(i), scan.range_max_m);
  return !expected || r < *expected - options.unexplained_margin_m;
}

// A neighbouring beam that ends close to return i and is unexplained too: something solid, not
// a lone spurious return.
bool backedByUnexplainedNeighbour(const OccupancyGrid& grid, const LaserScan& scan,
                                  const Pose2& scanner, std::size_t i, double r,
                                  const AvoidanceGateOptions& options) {
  for (const std::size_t j : {i - 1, i + 1}) {
    if (j >= scan.ranges.size()) continue;  // i - 1 wraps round for i = 0
    const double rj = scan.ranges[j];
    if (std::isfinite(rj) && std::abs(rj - r) <= kNeighbourRangeM &&
        unexplainedReturn(grid, scan, scanner, j, rj, options))
      return true;
  }
  return false;
}

}  // namespace

bool hasUnexplainedReturnAhead(const OccupancyGrid& grid, const LaserScan& scan, const Pose2& robot,
                               double goal_range_m, const AvoidanceGateOptions& options) {
  const double half_centre =
      0.5 * options.centre_fraction * (scan.angle_increment_rad * (scan.ranges.size() - 1));
  const Pose2 scanner = robot.compose(scan.mount);
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double angle = std::abs(normalizeAngle(scan.beamAngle(i) + scan.mount.theta));
    const double r = scan.ranges[i];
    if (!std::isfinite(r) || r > goal_range_m) continue;
    const bool centre = angle <= half_centre && r < options.engage_range_m;
    if ((centre || inCorridor(scan, i, options)) &&
        unexplainedReturn(grid, scan, scanner, i, r, options) &&
        (options.min_beams < 2 || backedByUnexplainedNeighbour(grid, scan, scanner, i, r, options)))
      return true;
  }
  return false;
}

std::optional<double> nearestUnexplainedAhead(const OccupancyGrid& grid, const LaserScan& scan,
                                              const Pose2& robot, double half_width_m,
                                              double max_ahead_m,
                                              const AvoidanceGateOptions& options) {
  const Pose2 scanner = robot.compose(scan.mount);
  std::optional<double> nearest;
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double r = scan.ranges[i];
    if (!std::isfinite(r)) continue;
    const Point2 end = scan.endpointInRobotFrame(i);
    if (!(end.x > 0.0 && end.x <= max_ahead_m && std::abs(end.y) < half_width_m)) continue;
    if (nearest && end.x >= *nearest) continue;
    if (unexplainedReturn(grid, scan, scanner, i, r, options) &&
        (options.min_beams < 2 || backedByUnexplainedNeighbour(grid, scan, scanner, i, r, options)))
      nearest = end.x;
  }
  return nearest;
}

AvoidanceGate::AvoidanceGate(const OccupancyGrid& grid, const AvoidanceGateOptions& options)
    : grid_(grid), options_(options) {}

bool AvoidanceGate::engage(const LaserScan& scan, const Pose2& robot,
                           const std::vector<Point2>& masked_positions, double goal_range_m) {
  masked_ = scan;
  maskReturnsNear(masked_, robot, masked_positions, options_.mask_radius_m);
  return hasUnexplainedReturnAhead(grid_, masked_, robot, goal_range_m, options_) ||
         hasReturnAboutToTouch(masked_, options_);
}

std::optional<double> AvoidanceGate::nearestUnexplainedAhead(const Pose2& robot,
                                                             double half_width_m,
                                                             double max_ahead_m) const {
  return marblebot::nearestUnexplainedAhead(grid_, masked_, robot, half_width_m, max_ahead_m,
                                            options_);
}

}  // namespace marblebot
