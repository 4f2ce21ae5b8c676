// Monte Carlo localization: the update loop (motion, weighting, the likelihood averages,
// recovery, the relocalization watch, mode changes). Sources, departures and which file holds
// what: the public header. The particle-set maths are in particle_set.{h,cpp}, the global
// search in global_search.{h,cpp}, the scan's fit in scan_fit.{h,cpp}.
#include "marblebot/localization/monte_carlo_localizer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <utility>

#include "global_search.h"
#include "marblebot/core/error.h"
#include "marblebot/core/random.h"
#include "motion_model.h"
#include "particle_set.h"
#include "scan_fit.h"

namespace marblebot {

using localization_detail::GlobalSearch;
using localization_detail::MotionNoise;
using localization_detail::OdometryIncrement;
using localization_detail::ParticleSet;
using localization_detail::ScanFit;

namespace {

// What the filter is doing: one value at a time (this replaces eight booleans). "Global mode"
// (tempered weights with global_beam_exponent, at least global_min_particles, until
// global_confirm_updates converged updates in a row) is kRecovering, kKeepingHypotheses and the
// two searches that are due. Two facts stay outside the mode, because they are orthogonal to it:
//  - have_odometry: whether an odometry reading has anchored the motion increments. Odometry
//    arrives before, during and after every mode, and no initialisation resets it.
//  - weights_collapsed: the last update's outcome, every weight 0 (status kLost until an update
//    fits again). A collapse happens in tracking, recovering or hypothesis mode alike and leaves
//    that mode running (the recovery injecting particles), so it is not a mode of its own.
enum class FilterMode {
  /// No initialiseAt / initialiseGlobal yet: scans are counted, nothing else.
  kUninitialised,
  /// initialiseAt: particles around the given pose; the first usable scan updates the filter
  /// whatever the motion since, then kTracking.
  kAwaitingFirstScan,
  /// One hypothesis: beam_exponent, KLD-sampling from min_particles, plain resampling; updates
  /// gated on travel. Augmented MCL injecting particles -> kRecovering; a persistently poor fit
  /// -> kRelocalizationDue.
  kTracking,
  /// Augmented MCL injected random particles while tracking: global mode with plain resampling
  /// (each injected particle would otherwise become a hypothesis of its own). Confirmed ->
  /// kTracking.
  kRecovering,
  /// initialiseGlobal: uniform particles; the next usable scan runs the global search, then
  /// kKeepingHypotheses.
  kGlobalSearchDue,
  /// A persistently poor fit (relocalize_*): the next usable scan applies the motion, then runs
  /// the global search with the current particles kept among the candidates, then
  /// kKeepingHypotheses.
  kRelocalizationDue,
  /// After a global search: global mode, each cluster resampled on its own keeping its weight
  /// (hypothesis_*). Confirmed -> kTracking.
  kKeepingHypotheses,
  /// initialiseGlobal on a map without free space of the required clearance: no particles,
  /// status kLost, scans ignored until the next initialisation.
  kNoFreeSpace,
};

}  // namespace

void validateLocalizationOptions(const LocalizationOptions& o) {
  // Each key's range is declared once, in src/core/config_schema.h; only the rules that tie
  // two keys together are checked here.
  validateConfigSection(o, "localization options");
  if (o.min_particles > o.max_particles) {
    throw InputError("localization.min_particles = " + std::to_string(o.min_particles) +
                     " is above localization.max_particles = " + std::to_string(o.max_particles) +
                     "; expected min <= max");
  }
  if (!(o.z_hit + o.z_rand > 0.0)) {
    throw InputError("localization.z_hit + localization.z_rand = 0; expected a positive sum");
  }
}

PoseCovariance diagonalCovariance(double sx, double sy, double st) {
  return {sx * sx, 0.0, 0.0, 0.0, sy * sy, 0.0, 0.0, 0.0, st * st};
}

const char* toString(LocalizerStatus status) {
  switch (status) {
    case LocalizerStatus::kNotInitialised:
      return "not_initialised";
    case LocalizerStatus::kConverging:
      return "converging";
    case LocalizerStatus::kTracking:
      return "tracking";
    case LocalizerStatus::kLost:
      return "lost";
  }
  return "unknown";
}

struct MonteCarloLocalizer::Impl {
  using Clock = std::chrono::steady_clock;

  Impl(const OccupancyGrid& grid, const DistanceField& field, const LocalizationOptions& o,
       std::uint64_t seed)
      : options(o),
        map(grid),
        fit(grid, field, options),
        search(map, field, options, fit),
        random(seed, "localization"),
        noise{o.alpha1, o.alpha2, o.alpha3, o.alpha4},
        particles(options) {}

  // ---- state ----
  LocalizationOptions options;
  OccupancyGrid map;    ///< the map, for the expected ranges of the relocalization's gate
  ScanFit fit;          ///< the current scan's beams and the likelihood fields
  GlobalSearch search;  ///< free space, global candidates, recovery poses
  RandomStream random;  ///< the filter's one stream (the order of its draws is behaviour)
  MotionNoise noise;
  ParticleSet particles;

  FilterMode mode = FilterMode::kUninitialised;
  bool have_odometry = false;      ///< orthogonal to the mode (see FilterMode)
  bool weights_collapsed = false;  ///< orthogonal to the mode (see FilterMode)
  int poor_fit_streak = 0;         ///< consecutive updates with a poor beam_inlier_fraction
  /// Consecutive updates whose fit is poor also among the beams that do not end short of the
  /// map (relocalize_short_gate_m), and the travel during them: what starts a relocalization.
  int unexplained_fit_streak = 0;
  double unexplained_fit_travel_m = 0.0;
  int converged_streak = 0;  ///< consecutive converged updates in global mode
  /// Tracking from a given start pose, no global search since (relocalize_known_start_updates).
  bool from_known_start = false;
  Pose2 odometry_now;        ///< latest finite odometry pose (odom frame)
  Pose2 odometry_at_update;  ///< odometry pose the particles correspond to
  double w_slow = 0.0, w_fast = 0.0;
  std::uint64_t average_steps = 0;  ///< for the bias correction of w_slow / w_fast
  double recovery_probability = 0.0;
  LocalizationEstimate estimate;  ///< its status kept current by refreshStatus
  LocalizationSummary summary;    ///< its status kept current by refreshStatus
  double update_time_total_s = 0.0;
  double particles_total = 0.0;

  // ---- modes ----
  bool globalSearchDue() const {
    return mode == FilterMode::kGlobalSearchDue || mode == FilterMode::kRelocalizationDue;
  }
  bool inGlobalMode() const {
    return mode == FilterMode::kRecovering || mode == FilterMode::kKeepingHypotheses ||
           globalSearchDue();
  }

  void resetFilterState(FilterMode new_mode) {
    mode = new_mode;
    weights_collapsed = false;
    odometry_at_update = odometry_now;
    w_slow = w_fast = 0.0;
    average_steps = 0;
    recovery_probability = 0.0;
    poor_fit_streak = converged_streak = unexplained_fit_streak = 0;
    unexplained_fit_travel_m = 0.0;
  }

  LocalizerStatus currentStatus() const {
    if (mode == FilterMode::kUninitialised) return LocalizerStatus::kNotInitialised;
    if (weights_collapsed || particles.empty()) return LocalizerStatus::kLost;
    const double spread = std::sqrt(estimate.covariance[0] + estimate.covariance[4]);
    const double heading_spread = std::sqrt(estimate.covariance[8]);
    if (!inGlobalMode() && estimate.cluster_weight > options.tracking_cluster_weight &&
        spread < options.tracking_spread_m && heading_spread < options.tracking_heading_spread_rad)
      return LocalizerStatus::kTracking;
    return LocalizerStatus::kConverging;
  }

  // Called after every change of the mode, the set or the estimate, so that the const accessors
  // only read.
  void refreshStatus() { estimate.status = summary.status = currentStatus(); }

  // ---- the update ----
  bool updateDue(const OdometryIncrement& moved) const {
    if (mode == FilterMode::kAwaitingFirstScan || globalSearchDue()) return true;
    const double turned = std::abs(angleDifference(odometry_now.theta, odometry_at_update.theta));
    return std::abs(moved.trans) >= options.update_min_distance_m ||
           turned >= degToRad(options.update_min_angle_deg);
  }

  void applyMotion(const OdometryIncrement& moved) {
    for (Pose2& p : particles.poses)
      p = localization_detail::sampleOdometryMotion(p, moved, noise, random);
  }

  // The prediction and the measurement: the motion and each particle's score, or the global
  // search that is due (which scores its own candidates).
  void predictAndScore(const OdometryIncrement& moved) {
    if (globalSearchDue()) {
      const bool relocalizing = mode == FilterMode::kRelocalizationDue;
      if (relocalizing) applyMotion(moved);
      search.search(particles, relocalizing, random);
      mode = FilterMode::kKeepingHypotheses;
      from_known_start = false;
      return;
    }
    applyMotion(moved);
    particles.scores.resize(particles.size());
    for (std::size_t i = 0; i < particles.size(); ++i)
      particles.scores[i] = fit.score(particles.poses[i]);
    if (mode == FilterMode::kAwaitingFirstScan) mode = FilterMode::kTracking;
  }

  // Importance weights from the scores (tempered in global mode); false on a collapse.
  bool weightParticles(int beam_count) {
    const double exponent = inGlobalMode() ? options.global_beam_exponent : options.beam_exponent;
    const localization_detail::Weighting weighting = particles.weigh(beam_count, exponent);
    updateLikelihoodAverages(weighting.average_likelihood);
    return !weighting.collapsed;
  }

  // Thrun et al. table 8.3, with the averages' start-up bias removed (they start at 0 and would
  // otherwise need ~1/alpha_slow updates before a collapse can be told from the start-up).
  void updateLikelihoodAverages(double average) {
    ++average_steps;
    w_slow += options.alpha_slow * (average - w_slow);
    w_fast += options.alpha_fast * (average - w_fast);
    const double steps = static_cast<double>(average_steps);
    const double slow = w_slow / (1.0 - std::pow(1.0 - options.alpha_slow, steps));
    const double fast = w_fast / (1.0 - std::pow(1.0 - options.alpha_fast, steps));
    const double ratio = fast / (slow * options.recovery_threshold);
    recovery_probability =
        (slow > 0.0 && std::isfinite(ratio)) ? std::clamp(1.0 - ratio, 0.0, 1.0) : 0.0;
    if (options.alpha_slow == 0.0 || options.alpha_fast == 0.0) recovery_probability = 0.0;
  }

  // Weights, then recovery (injections start global mode) and resampling when the weights
  // have degenerated or particles are to be injected.
  void weighAndResample(int beam_count) {
    if (!weightParticles(beam_count)) {
      // Every particle explains the scan with probability 0: keep the set, forget the weights,
      // and let recovery inject particles (the fit has collapsed by definition).
      ++summary.weight_collapses;
      weights_collapsed = true;
      particles.setUniformWeights();
      if (search.hasFreeSpace())
        recovery_probability =
            std::max(recovery_probability, options.collapse_recovery_probability);
    } else {
      weights_collapsed = false;
    }
    if (!search.hasFreeSpace()) recovery_probability = 0.0;
    if (recovery_probability > 0.0 && mode == FilterMode::kTracking) mode = FilterMode::kRecovering;
    if (recovery_probability > 0.0 ||
        particles.effectiveSampleSize() <
            options.resample_ess_fraction * static_cast<double>(particles.size()))
      resample();
  }

  // Global mode keeps at least global_min_particles: KLD-sampling would shrink the set to the
  // few bins of the leading hypotheses, and the lighter look-alikes (often the true one) die
  // out by resampling drift before the robot has seen what tells them apart.
  void resample() {
    const std::size_t max_n = static_cast<std::size_t>(options.max_particles);
    localization_detail::ResamplePlan plan;
    plan.injection_probability = recovery_probability;
    plan.min_particles = std::min(
        max_n, static_cast<std::size_t>(
                   inGlobalMode() ? std::max(options.min_particles, options.global_min_particles)
                                  : options.min_particles));
    plan.per_hypothesis = mode == FilterMode::kKeepingHypotheses;
    const std::size_t injected =
        particles.resample(plan, random, [this] { return search.bestOfRandomPoses(random); });
    countResampling(injected);
  }

  void countResampling(std::size_t random_count) {
    ++summary.resamples;
    if (random_count > 0) {
      ++summary.recoveries;
      summary.injected_particles += random_count;
    }
  }

  // Relocalization: the share of beams the estimate explains (within relocalize_inlier_m of a
  // wall) is independent of the beam count and of the weights' scale, unlike w_fast / w_slow,
  // which a converged but wrong hypothesis in a look-alike room keeps steady. When it stays
  // below relocalize_fraction for relocalize_updates updates in a row while the robot drives
  // relocalize_travel_m (or for relocalize_turning_factor x the updates: a robot turning on the
  // spot), the next scan starts a global search that also keeps the current particles. The
  // travel is what tells a wrong pose from a crowd of unmapped marbles: the robot that meets
  // one usually stops and turns in front of it, and every false relocalization in 10 --vision
  // off missions came from such a stop (issue #5); a kidnapped robot drives on under a poor fit.
  void watchFit(double travelled_m) {
    estimate.beam_inlier_fraction = fit.inlierFraction(estimate.pose);
    const bool watching =
        options.relocalize_fraction > 0.0 && options.z_hit > 0.0 && search.hasFreeSpace();
    if (!watching) return;
    const bool poor = estimate.beam_inlier_fraction < options.relocalize_fraction;
    poor_fit_streak = poor ? poor_fit_streak + 1 : 0;
    // Beams stopped short by unmapped obstacles (a box the robot drives around, people) are no
    // evidence of a wrong pose: the decision counts the fit among the other beams (issue #19).
    const double map_fraction = options.relocalize_map_fraction > 0.0
                                    ? options.relocalize_map_fraction
                                    : options.relocalize_fraction;
    const bool unexplained =
        poor && fit.inlierFractionOfMapBeams(estimate.pose, map, options.relocalize_short_gate_m,
                                             options.relocalize_long_share) < map_fraction;
    if (unexplained) {
      ++unexplained_fit_streak;
      unexplained_fit_travel_m += travelled_m;
    } else {  // an update that fits ends the streak, or takes relocalize_streak_leak off it
      const int leak = options.relocalize_streak_leak;
      unexplained_fit_streak = leak > 0 ? std::max(0, unexplained_fit_streak - leak) : 0;
      if (unexplained_fit_streak == 0) unexplained_fit_travel_m = 0.0;
    }
    const int updates = from_known_start && options.relocalize_known_start_updates > 0
                            ? options.relocalize_known_start_updates
                            : options.relocalize_updates;
    const bool driven = unexplained_fit_streak >= updates &&
                        unexplained_fit_travel_m >= options.relocalize_travel_m;
    if (!driven && unexplained_fit_streak < options.relocalize_turning_factor * updates) return;
    poor_fit_streak = 0;
    unexplained_fit_streak = 0;
    unexplained_fit_travel_m = 0.0;
    mode = FilterMode::kRelocalizationDue;
    w_slow = w_fast = 0.0;
    average_steps = 0;
    ++summary.relocalizations;
  }

  // Tempered weighting (global_beam_exponent) keeps look-alike hypotheses alive while the
  // robot drives and sees more; it ends once one tight cluster has held nearly all the weight
  // (global_confirm_weight, _spread_m, _heading_deg), and fitted the scan, for
  // global_confirm_updates updates in a row (one update's winner is often a look-alike place).
  void confirmGlobalMode() {
    const double spread = options.global_confirm_spread_m;
    const double heading = degToRad(options.global_confirm_heading_deg);
    const bool converged =
        recovery_probability == 0.0 && estimate.cluster_weight > options.global_confirm_weight &&
        estimate.covariance[0] + estimate.covariance[4] < spread * spread &&
        estimate.covariance[8] < heading * heading && poor_fit_streak == 0 && !globalSearchDue();
    converged_streak = inGlobalMode() && converged ? converged_streak + 1 : 0;
    if (inGlobalMode() && converged_streak >= options.global_confirm_updates)
      mode = FilterMode::kTracking;
  }

  void recordUpdate(Clock::time_point start) {
    const double dt = std::chrono::duration<double>(Clock::now() - start).count();
    ++summary.updates;
    update_time_total_s += dt;
    summary.update_time_max_s = std::max(summary.update_time_max_s, dt);
    summary.update_time_mean_s = update_time_total_s / static_cast<double>(summary.updates);
    const std::size_t n = particles.size();
    summary.particles_min = summary.updates == 1 ? n : std::min(summary.particles_min, n);
    summary.particles_max = std::max(summary.particles_max, n);
    particles_total += static_cast<double>(n);
    summary.particles_mean = particles_total / static_cast<double>(summary.updates);
  }

  bool update(const LaserScan& scan) {
    ++summary.scans;
    if (mode == FilterMode::kUninitialised || particles.empty()) return false;
    const OdometryIncrement moved = localization_detail::decomposeOdometry(
        odometry_at_update, odometry_now, options.motion_min_translation_m);
    if (!updateDue(moved)) return false;
    const int beam_count = fit.selectBeams(scan);
    if (beam_count == 0) {
      ++summary.rejected_readings;
      return false;
    }
    const Clock::time_point start = Clock::now();
    predictAndScore(moved);
    odometry_at_update = odometry_now;
    weighAndResample(beam_count);
    particles.estimateFromDominantCluster(estimate);
    watchFit(std::abs(moved.trans));
    confirmGlobalMode();
    recordUpdate(start);
    refreshStatus();
    return true;
  }
};

MonteCarloLocalizer::MonteCarloLocalizer(const OccupancyGrid& grid,
                                         const LocalizationOptions& options, std::uint64_t seed)
    : MonteCarloLocalizer(grid, DistanceField(grid), options, seed) {}

MonteCarloLocalizer::MonteCarloLocalizer(const OccupancyGrid& grid, const DistanceField& field,
                                         const LocalizationOptions& options, std::uint64_t seed) {
  validateLocalizationOptions(options);
  impl_ = std::make_unique<Impl>(grid, field, options, seed);
}

MonteCarloLocalizer::~MonteCarloLocalizer() = default;

void MonteCarloLocalizer::initialiseAt(const Pose2& pose, const PoseCovariance& cov) {
  if (!pose.isFinite()) throw InputError("localization: initial pose is not finite");
  Impl& m = *impl_;
  const std::size_t n = static_cast<std::size_t>(std::min(
      m.options.max_particles, std::max(m.options.min_particles, m.options.initial_particles)));
  m.particles.drawGaussian(pose, cov, n, m.random);
  m.resetFilterState(FilterMode::kAwaitingFirstScan);
  m.from_known_start = true;
  m.estimate = {};
  m.estimate.pose = pose;
  m.estimate.covariance = cov;
  m.estimate.cluster_weight = 1.0;
  m.estimate.clusters = 1;
  m.refreshStatus();
}

void MonteCarloLocalizer::initialiseGlobal() {
  Impl& m = *impl_;
  m.estimate = {};
  m.particles.clear();
  if (!m.search.hasFreeSpace()) {
    m.resetFilterState(FilterMode::kNoFreeSpace);
    m.refreshStatus();
    return;
  }
  m.resetFilterState(FilterMode::kGlobalSearchDue);
  m.from_known_start = false;
  m.particles.poses.resize(static_cast<std::size_t>(m.options.max_particles));
  for (Pose2& p : m.particles.poses) p = m.search.randomFreePose(m.random);
  m.particles.setUniformWeights();
  m.particles.estimateFromDominantCluster(m.estimate);
  m.refreshStatus();
}

void MonteCarloLocalizer::addOdometry(const OdometryReading& odometry) {
  Impl& m = *impl_;
  ++m.summary.odometry_readings;
  if (!odometry.pose.isFinite()) {
    ++m.summary.rejected_readings;
    return;
  }
  if (!m.have_odometry) {
    // The first reading defines where the particles are in odometry terms.
    m.odometry_at_update = odometry.pose;
    m.have_odometry = true;
  }
  m.odometry_now = odometry.pose;
}

bool MonteCarloLocalizer::addScan(const LaserScan& scan) {
  return impl_->update(scan);
}

Pose2 MonteCarloLocalizer::estimate() const {
  const Impl& m = *impl_;
  const Pose2 since = m.odometry_at_update.inverse().compose(m.odometry_now);
  const Pose2 carried = m.estimate.pose.compose(since);
  return carried.isFinite() ? carried : m.estimate.pose;
}

// The const accessors read through a const Impl: they change no state (the statuses they
// return are kept current by Impl::refreshStatus).
const LocalizationEstimate& MonteCarloLocalizer::lastEstimate() const {
  const Impl& m = *impl_;
  return m.estimate;
}

LocalizerStatus MonteCarloLocalizer::status() const {
  const Impl& m = *impl_;
  return m.currentStatus();
}

const LocalizationSummary& MonteCarloLocalizer::summary() const {
  const Impl& m = *impl_;
  return m.summary;
}

std::size_t MonteCarloLocalizer::particleCount() const {
  const Impl& m = *impl_;
  return m.particles.size();
}

std::vector<Particle> MonteCarloLocalizer::particles() const {
  const ParticleSet& set = std::as_const(*impl_).particles;
  std::vector<Particle> out;
  out.reserve(set.size());
  for (std::size_t i = 0; i < set.size(); ++i) out.push_back({set.poses[i], set.weights[i]});
  return out;
}

double MonteCarloLocalizer::recoveryProbability() const {
  const Impl& m = *impl_;
  return m.recovery_probability;
}

}  // namespace marblebot
