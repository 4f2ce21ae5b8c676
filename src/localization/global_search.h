#pragma once
// The global search (see the departures in include/marblebot/localization/
// monte_carlo_localizer.h): uniform poses over free space scored against the scan, coarse to
// fine, the best climbing to their best fit nearby (coordinate ascent); and the recovery's
// injected particle, the best-fitting of recovery_candidates random poses, climbed the same
// way. Randomness comes from the caller's stream. Internal to the localization module.
#include <cstdint>
#include <optional>
#include <vector>

#include "marblebot/core/pose.h"
#include "marblebot/core/random.h"
#include "marblebot/localization/monte_carlo_localizer.h"
#include "particle_set.h"
#include "scan_fit.h"

namespace marblebot::localization_detail {

class GlobalSearch {
 public:
  /// Collects the centres of the cells of `grid` with free_space_clearance_m clearance.
  /// `grid` and `fit` (the scan the search scores against) must outlive this object.
  GlobalSearch(const OccupancyGrid& grid, const DistanceField& field,
               const LocalizationOptions& options, const ScanFit& fit);

  /// False on a map without free space of the required clearance (nothing to sample).
  bool hasFreeSpace() const { return !free_cells_.empty(); }
  /// A uniform pose over that free space (a random cell, a point in it, a heading).
  Pose2 randomFreePose(RandomStream& random) const;

  /// Replaces the set by the global search's survivors for the current scan, with their
  /// narrow-field scores as this update's measurement and uniform prior weights; with
  /// `keep_current` (a relocalization) the current particles stay beside them, scored too, with
  /// 1 - relocalize_candidate_share of the prior weight.
  void search(ParticleSet& set, bool keep_current, RandomStream& random);

  /// The recovery's injected particle: the best of recovery_candidates random poses on the wide
  /// field, climbed to its best fit nearby.
  Pose2 bestOfRandomPoses(RandomStream& random) const;

  /// Coordinate ascent on the scan's fit from `p` (see the definition for the steps).
  Pose2 climb(Pose2 p) const;

 private:
  using Candidate = std::pair<double, Pose2>;  ///< score, pose
  std::vector<Candidate> shortlistCandidates(std::size_t keep, std::size_t reserve_extra,
                                             const std::vector<Pose2>& near, RandomStream& random);
  std::optional<Pose2> poseNear(const std::vector<Pose2>& near, RandomStream& random) const;
  bool inSampledFreeSpace(Point2 p) const;
  void selectCoarseBeams();

  const OccupancyGrid& grid_;  ///< the filter's map: cells of the candidates
  const LocalizationOptions& options_;
  const ScanFit& fit_;
  Point2 cellCentre(std::uint32_t index) const;

  int cols_ = 0;  ///< grid_.cols(), the stride of free_cells_' row-major indices
  /// Row-major indices of the cells with the required clearance (sampling): 4 bytes a cell
  /// rather than a centre's 24 (a 1680 x 1120 map has over a million).
  std::vector<std::uint32_t> free_cells_;
  std::vector<float> coarse_x_, coarse_y_;  ///< every global_coarse_stride-th beam
};

}  // namespace marblebot::localization_detail
