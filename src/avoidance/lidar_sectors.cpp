#include "marblebot/avoidance/lidar_sectors.h"

#include <algorithm>
#include <cmath>

namespace marblebot {
namespace {

double sanitise(double range_m, double max_range_m) {
  if (std::isnan(range_m) || range_m > max_range_m) return max_range_m;  // +inf: no return
  return std::max(range_m, 0.0);
}

}  // namespace

SectorRanges extractSectors(const LaserScan& scan, double centre_fraction, double max_range_m) {
  SectorRanges s{max_range_m, max_range_m, max_range_m};
  const std::size_t n = scan.ranges.size();
  if (n == 0) return s;
  const double fov = std::abs(scan.angle_increment_rad) * static_cast<double>(n - 1);
  const double half_centre = centre_fraction * fov / 2.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double angle = scan.beamAngle(i);
    const double r = sanitise(scan.ranges[i], max_range_m);
    double& sector =
        angle > half_centre ? s.left_m : (angle < -half_centre ? s.right_m : s.centre_m);
    sector = std::min(sector, r);
  }
  return s;
}

double mostOpenBearing(const LaserScan& scan, int half_window_beams) {
  const std::size_t n = scan.ranges.size(), w = static_cast<std::size_t>(half_window_beams);
  double best = -1.0, bearing = 0.0;
  for (std::size_t i = w; i + w < n; ++i) {
    double sum = 0.0;
    for (std::size_t k = i - w; k <= i + w; ++k)
      sum += std::isfinite(scan.ranges[k]) ? scan.ranges[k] : scan.range_max_m;
    if (sum > best) best = sum, bearing = scan.beamAngle(i) + scan.mount.theta;
  }
  return bearing;
}

}  // namespace marblebot
