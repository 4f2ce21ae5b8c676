#pragma once
// How well a pose explains the current scan: the scan's selected beams (robot frame) scored on
// the narrow likelihood field (sigma_hit_m: the measurement model) and on the wide one
// (global_sigma_hit_m: a basin that candidates 0.3 m off still fall into, for the global
// search), and the share of beams that fit (relocalization). Internal to the localization
// module.
#include <vector>

#include "likelihood_field.h"
#include "marblebot/core/pose.h"
#include "marblebot/core/sensors.h"
#include "marblebot/localization/monte_carlo_localizer.h"

namespace marblebot::localization_detail {

class ScanFit {
 public:
  /// `field`: the map's distance field.
  ScanFit(const OccupancyGrid& grid, const DistanceField& field,
          const LocalizationOptions& options);
  ScanFit(const OccupancyGrid& grid, const std::vector<double>& signed_centre,
          const LocalizationOptions& options);

  /// Selects up to max_beams usable beams, evenly spread over the usable ones, as endpoints in
  /// the robot frame; returns their number. Skipped: NaN, +-inf, <= 0, below range_min, at or
  /// beyond range_max; no beam at all when the scanner's mount pose is not finite.
  int selectBeams(const LaserScan& scan);
  int beamCount() const { return static_cast<int>(beam_x_.size()); }
  const std::vector<float>& beamX() const { return beam_x_; }
  const std::vector<float>& beamY() const { return beam_y_; }

  /// Log-likelihood of the selected beams seen from `p` (map frame), narrow field.
  double score(const Pose2& p) const {
    return field_.scoreScan(beam_x_.data(), beam_y_.data(), beamCount(), p.x, p.y, p.theta);
  }
  /// The same on the wide field.
  double wideScore(const Pose2& p) const {
    return wide_field_.scoreScan(beam_x_.data(), beam_y_.data(), beamCount(), p.x, p.y, p.theta);
  }
  /// Wide-field log-likelihood of another set of endpoints (x, y: robot frame, m).
  double wideScore(const std::vector<float>& x, const std::vector<float>& y, const Pose2& p) const {
    return wide_field_.scoreScan(x.data(), y.data(), static_cast<int>(x.size()), p.x, p.y, p.theta);
  }
  /// Share of the selected beams whose endpoint, seen from `p`, lies within
  /// relocalize_inlier_m of a wall, [0, 1] (NaN without beams).
  double inlierFraction(const Pose2& p) const;
  /// The same share among the beams that fit or do not end short of the map: a beam that does
  /// not fit and ends more than `short_gate_m` before the first wall of `map` along it (seen
  /// from `p`; a return where the map has no wall within range counts as short) is taken for an
  /// unmapped obstacle and left out (likelihood-field models explain such readings by z_short;
  /// Thrun et al., Probabilistic Robotics, section 6.3). When under a quarter of the beams are
  /// left, or under half with a quarter of them short beyond 1 m (only obstacles close by can
  /// hide most of the view: a kidnapped robot's wrong pose leaves beams short at any range), or
  /// over `long_share` (relocalize_long_share) end beyond the map's wall by short_gate_m (what a
  /// wrong pose gives, and an unmapped obstacle never), inlierFraction(p).
  double inlierFractionOfMapBeams(const Pose2& p, const OccupancyGrid& map, double short_gate_m,
                                  double long_share) const;

 private:
  int max_beams_;
  LikelihoodField field_;
  LikelihoodField wide_field_;   ///< global_sigma_hit_m: a wide basin to find candidates in
  float inlier_log_likelihood_;  ///< narrow-field score of an endpoint relocalize_inlier_m off
  std::vector<float> beam_x_, beam_y_;           ///< selected beam endpoints, robot frame (m)
  std::vector<double> beam_angle_, beam_range_;  ///< the same beams: scanner frame (rad), m
  Pose2 mount_;                                  ///< the scanner in the robot frame
  double range_max_m_ = 0.0;
};

}  // namespace marblebot::localization_detail
