#pragma once
// Scans for the mission's tests, cast by hand on a world the test makes: the map module's grid
// ray caster (not the code under test) and exact ray hits for round things (people, drums,
// marbles) and boxes the grid does not hold. The default lidar: 200 beams over 270 degrees, the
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

/// A box standing on the floor: its centre, half sides along and across `yaw_rad` (m, rad).
struct Box {
  Point2 centre;
  double half_length_m = 0.0;
  double half_width_m = 0.0;
  double yaw_rad = 0.0;
};

/// Distance along a ray from `from` at `angle` (rad) to the nearest side of a box, if it hits
/// it: the ray against each side as a segment (exact, no grid).
inline std::optional<double> rayToBox(Point2 from, double angle, const Box& box) {
  const double c = std::cos(box.yaw_rad), s = std::sin(box.yaw_rad);
  const auto corner = [&](double u, double v) {
    return Point2{box.centre.x + u * c - v * s, box.centre.y + u * s + v * c};
  };
  const double l = box.half_length_m, w = box.half_width_m;
  const Point2 corners[4] = {corner(l, w), corner(-l, w), corner(-l, -w), corner(l, -w)};
  const double dx = std::cos(angle), dy = std::sin(angle);
  std::optional<double> nearest;
  for (int k = 0; k < 4; ++k) {
    const Point2 a = corners[k], b = corners[(k + 1) % 4];
    const double ex = b.x - a.x, ey = b.y - a.y;
    const double denom = dx * ey - dy * ex;
    if (std::abs(denom) < 1e-12) continue;  // parallel to the side
    const double ax = a.x - from.x, ay = a.y - from.y;
    const double t = (ax * ey - ay * ex) / denom;  // along the ray
    const double u = (ax * dy - ay * dx) / denom;  // along the side, 0..1
    if (t >= 0.0 && u >= 0.0 && u <= 1.0 && (!nearest || t < *nearest)) nearest = t;
  }
  return nearest;
}

/// The default lidar's scan of `world`, the discs and the boxes from a robot at `robot`
/// (world m, rad); no return: infinity.
inline LaserScan scanOf(const OccupancyGrid& world, const Pose2& robot,
                        const std::vector<Disc>& discs = {}, const std::vector<Box>& boxes = {}) {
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
    for (const Box& b : boxes)
      if (const std::optional<double> t = rayToBox({scanner.x, scanner.y}, angle, b))
        if (!r || *t < *r) r = t;
    scan.ranges.push_back(r ? *r : std::numeric_limits<double>::infinity());
  }
  return scan;
}

}  // namespace marblebot::test_scans
