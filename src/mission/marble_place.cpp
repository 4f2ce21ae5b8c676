// Whether a marble can stand near its mapped place, by the lidar's free space. See
// marble_place.h.
#include "marble_place.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace marblebot::mission_detail {

namespace {

// One beam as the disc test needs it: where it starts, its direction and where it returned.
struct Beam {
  Point2 from;
  double cos_a = 1.0;
  double sin_a = 0.0;
  double range_m = 0.0;
};

// Whether `beam` passes through the disc of `radius_m` round `centre` and returns more than
// slack_m beyond where it enters it.
bool seesThrough(const Beam& beam, Point2 centre, double radius_m, double slack_m) {
  const double dx = centre.x - beam.from.x, dy = centre.y - beam.from.y;
  const double along = dx * beam.cos_a + dy * beam.sin_a;
  const double across = dx * beam.sin_a - dy * beam.cos_a;
  if (along <= 0.0 || std::abs(across) >= radius_m) return false;
  const double entry = along - std::sqrt(radius_m * radius_m - across * across);
  return beam.range_m > entry + slack_m;
}

// The finite, short-of-maximum beams of `scan` whose lines pass within `reach_m` of `at` ahead of
// the scanner: the only ones that can see through a disc there.
std::vector<Beam> beamsNear(const LaserScan& scan, const Pose2& scanner, Point2 at,
                            double reach_m) {
  std::vector<Beam> beams;
  for (std::size_t k = 0; k < scan.ranges.size(); ++k) {
    const double range = scan.ranges[k];
    if (!std::isfinite(range) || range >= scan.range_max_m) continue;
    const double a = scanner.theta + scan.beamAngle(k);
    const Beam beam{{scanner.x, scanner.y}, std::cos(a), std::sin(a), range};
    const double dx = at.x - scanner.x, dy = at.y - scanner.y;
    const double along = dx * beam.cos_a + dy * beam.sin_a;
    const double across = dx * beam.sin_a - dy * beam.cos_a;
    if (along + reach_m > 0.0 && std::abs(across) < reach_m) beams.push_back(beam);
  }
  return beams;
}

// The lattice points of pitch step_m within radius_m of the origin, nearest first (a true
// marble is usually found near its mapped place, and the search then stops early).
std::vector<Point2> latticeByDistance(double radius_m, double step_m) {
  std::vector<Point2> points;
  const int steps = static_cast<int>(std::floor(radius_m / step_m));
  for (int i = -steps; i <= steps; ++i)
    for (int j = -steps; j <= steps; ++j)
      if (std::hypot(i * step_m, j * step_m) <= radius_m)
        points.push_back({i * step_m, j * step_m});
  std::stable_sort(points.begin(), points.end(),
                   [](Point2 a, Point2 b) { return std::hypot(a.x, a.y) < std::hypot(b.x, b.y); });
  return points;
}

}  // namespace

int beamsSeeingThrough(const LaserScan& scan, const Pose2& scanner, Point2 centre, double radius_m,
                       double slack_m) {
  if (radius_m <= 0.0) return 0;
  int count = 0;
  for (const Beam& beam : beamsNear(scan, scanner, centre, radius_m))
    if (seesThrough(beam, centre, radius_m, slack_m)) ++count;
  return count;
}

bool noMarblePlaceFits(const LaserScan& scan, const Pose2& scanner, Point2 at, double search_m,
                       const MarblePlaceOptions& options) {
  const double radius = options.marble_radius_m - options.edge_m;
  if (!(search_m > 0.0) || !(radius > 0.0) || !(options.step_m > 0.0)) return false;
  const std::vector<Beam> beams = beamsNear(scan, scanner, at, search_m + radius);
  for (const Point2& offset : latticeByDistance(search_m, options.step_m)) {
    const Point2 centre{at.x + offset.x, at.y + offset.y};
    int through = 0;
    for (const Beam& beam : beams)
      if (seesThrough(beam, centre, radius, options.slack_m) && ++through >= options.min_beams)
        break;
    if (through < options.min_beams) return false;  // a marble could stand here
  }
  return true;
}

}  // namespace marblebot::mission_detail
