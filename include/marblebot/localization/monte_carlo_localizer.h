#pragma once
// Monte Carlo localization on an occupancy grid, in the style of ROS AMCL.
//
// Sources: Thrun, Burgard, Fox, "Probabilistic Robotics" (2005): the odometry motion model
// (ch. 5.4, table 5.6, noise parameters alpha1..alpha4), the likelihood-field range model
// (ch. 6.4, z_hit / z_rand, max-range readings skipped), low-variance resampling (table 4.4)
// and augmented MCL (ch. 8.3.5, table 8.3: short- and long-term averages of the measurement
// likelihood, alpha_fast / alpha_slow, random particles injected when the fit collapses);
// Fox, "Adapting the sample size in particle filters through KLD-sampling" (IJRR 2003) for the
// number of particles. The seed report's filter (section 4.2, journal A3: 500 particles scored
// on one beam, half discarded each step) is what this replaces.
//
// Departures from the textbook, each for a measured reason:
//  - The likelihood field scores endpoints inside walls by their depth and is interpolated
//    bilinearly from cell corners (src/localization/likelihood_field.h): tracking RMSE on
//    bigworld 0.064 -> 0.006 m.
//  - Each beam's log-likelihood is scaled by beam_exponent (< 1): neighbouring beams are far
//    from independent, and the plain product makes the posterior overconfident.
//  - While localizing globally or recovering, beams are scaled by global_beam_exponent
//    (tempering), and after a global search each cluster of particles (a hypothesis: a room, a
//    corridor) holding at least hypothesis_min_weight (0.01%) of the weight is resampled on
//    its own, keeping its share of the weight and at least hypothesis_min_particles (50)
//    particles, so look-alike rooms keep their particles until the robot has seen enough to
//    tell them apart (the mixture filter of Vermaak et al., ICCV 2003); global mode ends
//    when one tight cluster has held > global_confirm_weight (95%) of the weight, within
//    global_confirm_spread_m and global_confirm_heading_deg, for global_confirm_updates updates.
//  - A global start scores `global_candidates` uniform poses against the first scan on a wide
//    likelihood field (global_sigma_hit_m: a basin a candidate 0.3 m off still falls into),
//    keeps the best `max_particles` and lets each climb to its best fit nearby (coordinate
//    ascent: climb_levels x-y steps from climb_step_m, halving), an approximation of sampling from
//    the measurement model, so a large map needs no million-particle filter. Without the climb the
//    true room often lost to a look-alike whose nearest random candidate had landed closer (issue
//    #5: global 24/30 -> 29/30 seeds).
//  - An injected (recovery) particle is the best-fitting of `recovery_candidates` uniform poses,
//    climbed to its best fit nearby, and particles are injected only when
//    w_fast < recovery_threshold * w_slow (the textbook's threshold is 1, which injects on every
//    dip of the fit and makes the estimate jump between look-alike corridors); the averages are
//    bias-corrected for their start at 0.
//  - Relocalization: when fewer than relocalize_fraction of the beams end within
//    relocalize_inlier_m of a wall, seen from the estimate, for relocalize_updates updates in a
//    row while driving relocalize_travel_m (or relocalize_turning_factor times as many updates
//    without), the next scan runs the global search again (the current particles among the
//    candidates, with 1 - relocalize_candidate_share, half, of the prior weight). w_fast /
//    w_slow alone missed kidnappings into look-alike rooms (issue #5: kidnapped 4/10 -> 9/10, no
//    relocalization in 100 sim-minutes of tracking). Beams that end well short of the map's
//    wall (relocalize_short_gate_m) are left out of that share as unmapped obstacles, and the
//    share among the rest can be held to its own threshold (relocalize_map_fraction); an
//    update that fits can take relocalize_streak_leak off the streak instead of ending it (a
//    wrong pose in a look-alike office fits now and then: issue #19, config/robust.yaml).
//    relocalize_local_candidates adds poses near the current particles to the uniform
//    candidates: a robot that slipped against an obstacle is most likely near where it thought,
//    and a look-alike room far away otherwise wins as often as its true pose. The global
//    search is coarse to fine (every global_coarse_stride-th beam, 4th, then all beams on the
//    best global_shortlist_factor x max_particles, 4x), and global mode ends after
//    global_confirm_updates converged updates in a row.
//
// Where it is (src/localization/):
//  - monte_carlo_localizer.cpp: the update loop (motion, weighting, the likelihood averages,
//    recovery, the relocalization watch) and the filter's mode: one FilterMode (uninitialised,
//    awaiting the first scan, tracking, recovering, global search due, relocalization due,
//    keeping hypotheses, no free space), each value documented there with what leaves it;
//  - particle_set.{h,cpp}: the particle-set maths: weights, ESS, KLD bound and bins,
//    low-variance resampling, per-hypothesis resampling, clusters, the estimate from the
//    dominant cluster;
//  - global_search.{h,cpp}: random free poses, candidate scoring coarse to fine, the climb,
//    the recovery's injected pose;
//  - scan_fit.{h,cpp}: the scan's selected beams scored on the narrow and the wide likelihood
//    field, and the inlier fraction relocalization watches;
//  - likelihood_field.h, motion_model.h: the two models (each with its own essay).
// Status (LocalizerStatus): tracking when not in global mode and the dominant cluster holds
// more than tracking_cluster_weight (90%) within tracking_spread_m and
// tracking_heading_spread_rad. Every number that steers the filter is a key of
// LocalizationConfig, its range declared once in src/core/config_schema.h.
//
// Frames: the map (world) frame for particles and estimates; the odometry frame of
// OdometryReading::pose for motion increments; the scanner's mount pose from LaserScan.
// Robot stack: this library sees only the map and sensor messages, never ground truth.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "marblebot/core/config.h"
#include "marblebot/core/pose.h"
#include "marblebot/core/sensors.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/map/occupancy_grid.h"

namespace marblebot {

/// The filter's parameters (config section `localization`; defaults and units in
/// include/marblebot/core/config.h). Validated by validateLocalizationOptions.
using LocalizationOptions = LocalizationConfig;

/// Throws InputError naming the key, the value and the expected range: each key's range as
/// src/core/config_schema.h declares it (validateConfigSection, worded as loadConfig's errors,
/// source "localization options"), then the cross-field checks min_particles <= max_particles
/// and z_hit + z_rand > 0.
void validateLocalizationOptions(const LocalizationOptions& options);

/// 3x3 covariance of (x m, y m, theta rad), row-major.
using PoseCovariance = std::array<double, 9>;
PoseCovariance diagonalCovariance(double stddev_x_m, double stddev_y_m, double stddev_theta_rad);

enum class LocalizerStatus {
  kNotInitialised,  ///< no initialiseAt / initialiseGlobal yet
  kConverging,      ///< particles still spread (dominant cluster wide or light)
  kTracking,        ///< one tight dominant cluster
  kLost,            ///< weights collapsed or nothing to localize on (no free space)
};
const char* toString(LocalizerStatus status);

struct LocalizationEstimate {
  Pose2 pose;                   ///< mean of the dominant cluster (map frame)
  PoseCovariance covariance{};  ///< of the dominant cluster
  double cluster_weight = 0.0;  ///< share of the total weight in the dominant cluster, [0, 1]
  int clusters = 0;             ///< number of clusters found
  /// Share of the update's beams whose endpoint, seen from `pose`, lies within
  /// relocalize_inlier_m of a wall, [0, 1]: a fit measure independent of the beam count and of
  /// the weights' scale (relocalization watches it).
  double beam_inlier_fraction = 0.0;
  LocalizerStatus status = LocalizerStatus::kNotInitialised;
};

/// What a run of the filter did (the Ceres-style summary). Time fields are wall clock.
struct LocalizationSummary {
  std::uint64_t odometry_readings = 0;
  std::uint64_t scans = 0;
  std::uint64_t updates = 0;  ///< sensor updates (gated on travel)
  std::uint64_t resamples = 0;
  std::uint64_t recoveries = 0;  ///< resamples that injected random particles
  std::uint64_t injected_particles = 0;
  std::uint64_t relocalizations = 0;    ///< global searches started on a persistently poor fit
  std::uint64_t weight_collapses = 0;   ///< updates where no particle had a non-zero weight
  std::uint64_t rejected_readings = 0;  ///< non-finite odometry or scans with no usable beam
  std::size_t particles_min = 0;
  std::size_t particles_max = 0;
  double particles_mean = 0.0;      ///< mean over updates
  double update_time_mean_s = 0.0;  ///< wall clock per update
  double update_time_max_s = 0.0;
  LocalizerStatus status = LocalizerStatus::kNotInitialised;
};

struct Particle {
  Pose2 pose;           ///< map frame
  double weight = 0.0;  ///< normalised, sums to 1 over the set
};

class MonteCarloLocalizer {
 public:
  /// Precomputes the likelihood field of `grid` (copied; no reference kept). `seed` seeds the
  /// filter's own random stream. Throws InputError on invalid options.
  MonteCarloLocalizer(const OccupancyGrid& grid, const LocalizationOptions& options,
                      std::uint64_t seed);
  /// Same, with the map's distance field already computed (`field` of `grid`).
  MonteCarloLocalizer(const OccupancyGrid& grid, const DistanceField& field,
                      const LocalizationOptions& options, std::uint64_t seed);
  ~MonteCarloLocalizer();
  MonteCarloLocalizer(const MonteCarloLocalizer&) = delete;
  MonteCarloLocalizer& operator=(const MonteCarloLocalizer&) = delete;

  /// Particles drawn from a Gaussian around `pose` (map frame) with `covariance` (positive
  /// semi-definite; an invalid one throws InputError), max(min_particles, 1000 capped to
  /// max_particles) of them.
  void initialiseAt(const Pose2& pose, const PoseCovariance& covariance);
  /// Uniform over free space with clearance >= free_space_clearance_m; the first scan then
  /// scores global_candidates such poses and keeps the best max_particles. Status kLost if the
  /// map has no such free space.
  void initialiseGlobal();

  /// Wheel odometry, every tick. Consecutive poses give the motion increments; a non-finite
  /// pose is rejected (counted) and the next finite one continues from the last good one.
  void addOdometry(const OdometryReading& odometry);
  /// A scan: triggers a filter update when the robot has moved update_min_distance_m or turned
  /// update_min_angle_deg since the last one (or on the first scan after initialisation).
  /// Returns true when an update ran. NaN, non-positive, below-minimum and max-range / +inf
  /// beams are skipped.
  bool addScan(const LaserScan& scan);

  /// The pose estimate now: the dominant cluster's mean at the last update, carried forward
  /// by the odometry since. Always finite (the last good estimate if the filter is lost).
  Pose2 estimate() const;
  /// The estimate with its covariance, as of the last update (not carried forward), and the
  /// status now. The accessors change no state.
  const LocalizationEstimate& lastEstimate() const;
  LocalizerStatus status() const;
  const LocalizationSummary& summary() const;
  std::size_t particleCount() const;
  /// A copy of the particle set (tests, plots).
  std::vector<Particle> particles() const;
  /// Injection probability of augmented MCL at the last update,
  /// max(0, 1 - w_fast / (recovery_threshold * w_slow)).
  double recoveryProbability() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace marblebot
