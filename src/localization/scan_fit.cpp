// How well a pose explains the current scan (see scan_fit.h).
#include "scan_fit.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "marblebot/map/raster.h"

namespace marblebot::localization_detail {
namespace {

// Unmapped obstacles that hide most of the lidar's view must stand this close (m): a box or a
// person a metre away hides a sector of some 30 degrees.
constexpr double kNearObstacleM = 1.0;

}  // namespace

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
  beam_angle_.clear();
  beam_range_.clear();
  mount_ = scan.mount;
  range_max_m_ = scan.range_max_m;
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
    beam_angle_.push_back(scan.beamAngle(i));
    beam_range_.push_back(scan.ranges[i]);
  }
  return beamCount();
}

double ScanFit::inlierFraction(const Pose2& p) const {
  const int count = beamCount();
  return static_cast<double>(field_.countAbove(beam_x_.data(), beam_y_.data(), count, p.x, p.y,
                                               p.theta, inlier_log_likelihood_)) /
         count;
}

double ScanFit::inlierFractionOfMapBeams(const Pose2& p, const OccupancyGrid& map,
                                         double short_gate_m, double long_share) const {
  const int count = beamCount();
  if (short_gate_m <= 0.0 || count == 0) return inlierFraction(p);
  const Pose2 scanner = p.compose(mount_);
  const double reach = std::isfinite(range_max_m_) ? range_max_m_ : 1e3;
  int inliers = 0, judged = 0, long_beams = 0, far_short = 0;
  for (int b = 0; b < count; ++b) {
    const Point2 end = p.transform({beam_x_[b], beam_y_[b]});
    if (field_.logLikelihoodAt(end.x, end.y) > inlier_log_likelihood_) {
      ++inliers, ++judged;
      continue;
    }
    const double expected =
        castRayOnGrid(map, {scanner.x, scanner.y}, scanner.theta + beam_angle_[b], reach)
            .value_or(std::numeric_limits<double>::infinity());
    if (beam_range_[b] < expected - short_gate_m) {  // an unmapped obstacle
      far_short += beam_range_[b] > kNearObstacleM;
      continue;
    }
    long_beams += beam_range_[b] > expected + short_gate_m;
    ++judged;
  }
  // Returns from behind the map's walls are what a wrong pose gives and an unmapped obstacle
  // never does: with many of them, or under a quarter of the beams left to judge, every beam
  // counts. Obstacles can hide most of the view only from close by: under half of the beams
  // left with a quarter short beyond kNearObstacleM is a wrong pose too (without it, 5 of 10
  // kidnapped robots on a realistic office_1 scan never noticed).
  if (4 * judged < count || long_beams > long_share * count ||
      (2 * judged < count && 4 * far_short > count))
    return inlierFraction(p);
  return static_cast<double>(inliers) / judged;
}

}  // namespace marblebot::localization_detail
