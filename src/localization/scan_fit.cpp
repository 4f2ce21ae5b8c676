// How well a pose explains the current scan (see scan_fit.h).
#include "scan_fit.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

namespace marblebot::localization_detail {

ScanFit::ScanFit(const OccupancyGrid& grid, const DistanceField& field,
                 const LocalizationOptions& o)
    : ScanFit(grid, signedCentreDistances(grid, field), o) {}

ScanFit::ScanFit(const OccupancyGrid& grid, const std::vector<double>& signed_centre,
                 const LocalizationOptions& o)
    : max_beams_(o.max_beams),
      field_(grid, signed_centre, o.sigma_hit_m, o.z_hit, o.z_rand),
      wide_field_(grid, signed_centre, o.global_sigma_hit_m, o.z_hit, o.z_rand),
      inlier_log_likelihood_(static_cast<float>(
          beamLogLikelihood(o.relocalize_inlier_m, o.sigma_hit_m, o.z_hit, o.z_rand))) {}

int ScanFit::selectBeams(const LaserScan& scan) {
  beam_x_.clear();
  beam_y_.clear();
  std::vector<std::size_t> usable;
  usable.reserve(scan.ranges.size());
  const double max_range = std::isfinite(scan.range_max_m) && scan.range_max_m > 0.0
                               ? scan.range_max_m
                               : std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double r = scan.ranges[i];
    if (!std::isfinite(r) || r <= 0.0 || r < scan.range_min_m || r >= max_range) continue;
    if (!std::isfinite(scan.beamAngle(i))) continue;
    usable.push_back(i);
  }
  if (!scan.mount.isFinite()) return 0;
  const std::size_t wanted = std::min<std::size_t>(usable.size(), max_beams_);
  for (std::size_t k = 0; k < wanted; ++k) {
    const std::size_t i = usable[k * usable.size() / wanted];
    const Point2 p = scan.endpointInRobotFrame(i);
    beam_x_.push_back(static_cast<float>(p.x));
    beam_y_.push_back(static_cast<float>(p.y));
  }
  return beamCount();
}

double ScanFit::inlierFraction(const Pose2& p) const {
  const int count = beamCount();
  return static_cast<double>(field_.countAbove(beam_x_.data(), beam_y_.data(), count, p.x, p.y,
                                               p.theta, inlier_log_likelihood_)) /
         count;
}

}  // namespace marblebot::localization_detail
