#pragma once
// Scans for the mission's tests, cast by hand on a world the test makes: the map module's grid
// ray caster (not the code under test) and exact ray-circle hits for round things (people,
// drums, marbles) the grid does not hold. The default lidar: 200 beams over 270 degrees, the
// scanner 0.1 m ahead of the robot's centre, 10 m range.
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "marblebot/core/pose.h"
#include "marblebot/core/sensors.h"
#include "marblebot/map/occupancy_grid.h"
#include "marblebot/map/raster.h"

namespace marblebot::test_scans {

struct Disc {
  Point2 centre;
  double radius_m = 0.0;
};

/// Distance along a ray from `from` at `angle` (rad) to the near side of a disc, if it hits it.
inline std::optional<double> rayToDisc(Point2 from, double angle, const Disc& disc) {
  const double dx = std::cos(angle), dy = std::sin(angle);
  const double fx = from.x - disc.centre.x, fy = from.y - disc.centre.y;
  const double b = fx * dx + fy * dy, c = fx * fx + fy * fy - disc.radius_m * disc.radius_m;
  const double disc_sq = b * b - c;
  if (disc_sq < 0.0) return std::nullopt;
  const double t = -b - std::sqrt(disc_sq);
  if (t < 0.0) return std::nullopt;
  return t;
}

/// The default lidar's scan of `world` and the discs from a robot at `robot` (world m, rad);
/// no return: infinity.
inline LaserScan scanOf(const OccupancyGrid& world, const Pose2& robot,
                        const std::vector<Disc>& discs = {}) {
  LaserScan scan;
  scan.angle_min_rad = -degToRad(135.0);
  scan.angle_increment_rad = degToRad(270.0) / 199.0;
  scan.range_min_m = 0.08;
  scan.range_max_m = 10.0;
  scan.mount = {0.1, 0.0, 0.0};
  const Pose2 scanner = robot.compose(scan.mount);
  for (int i = 0; i < 200; ++i) {
    const double angle = scanner.theta + scan.beamAngle(i);
    std::optional<double> r = castRayOnGrid(world, {scanner.x, scanner.y}, angle, 10.0);
    for (const Disc& d : discs)
      if (const std::optional<double> t = rayToDisc({scanner.x, scanner.y}, angle, d))
        if (!r || *t < *r) r = t;
    scan.ranges.push_back(r ? *r : std::numeric_limits<double>::infinity());
  }
  return scan;
}

}  // namespace marblebot::test_scans
