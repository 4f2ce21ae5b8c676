// Monte Carlo localization: the filter loop (sources and departures in the public header).
#include "marblebot/localization/monte_carlo_localizer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <unordered_map>

#include "likelihood_field.h"
#include "marblebot/core/error.h"
#include "marblebot/core/random.h"
#include "marblebot/map/distance_field.h"
#include "motion_model.h"

namespace marblebot {

using localization_detail::LikelihoodField;
using localization_detail::MotionNoise;
using localization_detail::OdometryIncrement;

namespace {

// Fox (2003), eq. 12: particles needed so that, with probability 1 - delta (z its standard
// normal quantile), the KL divergence between the sample-based and the true posterior over
// `bins` occupied bins stays below epsilon (Wilson-Hilferty approximation of chi-square).
double kldParticleBound(std::size_t bins, double epsilon, double z) {
  if (bins <= 1) return 1.0;
  const double k = static_cast<double>(bins - 1);
  const double a = 2.0 / (9.0 * k);
  const double b = 1.0 - a + std::sqrt(a) * z;
  return k / (2.0 * epsilon) * b * b * b;
}

// The occupied KLD bins of one resampling: an open-addressing hash set of bin keys that keeps
// its table between updates (std::unordered_set allocated a node per bin: 15% of an update).
class BinSet {
 public:
  void reset(std::size_t max_keys) {
    std::size_t capacity = 64;
    while (capacity < 2 * max_keys) capacity *= 2;
    if (slots_.size() != capacity) {
      slots_.assign(capacity, kEmpty);
    } else {
      for (std::size_t i : used_) slots_[i] = kEmpty;
    }
    used_.clear();
  }
  void insert(std::uint64_t key) {
    if (key == kEmpty) key = kEmpty - 1;  // the one key that cannot be stored: merge (harmless)
    const std::size_t mask = slots_.size() - 1;
    std::size_t i = static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ULL) >> 20) & mask;
    while (slots_[i] != kEmpty) {
      if (slots_[i] == key) return;
      i = (i + 1) & mask;
    }
    slots_[i] = key;
    used_.push_back(i);
  }
  std::size_t size() const { return used_.size(); }

 private:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  std::vector<std::uint64_t> slots_;
  std::vector<std::size_t> used_;
};

// Mean and covariance of a weighted set of poses; the heading by its circular mean.
struct WeightedMoments {
  double w = 0.0, x = 0.0, y = 0.0, s = 0.0, c = 0.0;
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

  Impl(const OccupancyGrid& grid, const LocalizationOptions& o, std::uint64_t seed)
      : options(o),
        field(grid, o.sigma_hit_m, o.z_hit, o.z_rand),
        wide_field(grid, o.global_sigma_hit_m, o.z_hit, o.z_rand),
        random(seed, "localization"),
        resolution(grid.resolution()),
        noise{o.alpha1, o.alpha2, o.alpha3, o.alpha4},
        inlier_log_likelihood(static_cast<float>(localization_detail::beamLogLikelihood(
            o.relocalize_inlier_m, o.sigma_hit_m, o.z_hit, o.z_rand))) {
    collectFreeCells(grid);
  }

  // ---- state ----
  LocalizationOptions options;
  LikelihoodField field;
  LikelihoodField wide_field;  ///< global_sigma_hit_m: a wide basin to find candidates in
  RandomStream random;
  double resolution;
  MotionNoise noise;
  float inlier_log_likelihood;  ///< narrow-field score of an endpoint relocalize_inlier_m off
  std::vector<Pose2> free_cell_centres;  ///< cells with the required clearance (sampling)

  std::vector<Pose2> poses, scratch_poses;
  std::vector<double> weights, log_weights, scores, cumulative;
  std::vector<float> beam_x, beam_y;      ///< selected beam endpoints, robot frame (m)
  std::vector<float> coarse_x, coarse_y;  ///< every 4th of them (global search)
  BinSet bins;                            ///< KLD bins of the resampling (kept for its table)

  bool initialised = false;
  bool pending_global = false;   ///< score global candidates on the next usable scan
  bool global_mode = false;      ///< global start or recovery: tempered weights until converged
  bool keep_hypotheses = false;  ///< after a global search until converged: per-cluster resampling
  bool force_update = false;     ///< first scan after initialisation updates regardless of motion
  bool have_odometry = false;
  bool lost = false;
  bool relocalizing = false;       ///< the pending global search keeps the current particles
  int poor_fit_streak = 0;         ///< consecutive updates with a poor beam_inlier_fraction
  double poor_fit_travel_m = 0.0;  ///< odometry travel over that streak (m)
  int converged_streak = 0;        ///< consecutive converged updates in global mode
  Pose2 odometry_now;              ///< latest finite odometry pose (odom frame)
  Pose2 odometry_at_update;        ///< odometry pose the particles correspond to
  double w_slow = 0.0, w_fast = 0.0;
  std::uint64_t average_steps = 0;  ///< for the bias correction of w_slow / w_fast
  double recovery_probability = 0.0;
  LocalizationEstimate estimate;
  LocalizationSummary summary;
  double update_time_total_s = 0.0;
  double particles_total = 0.0;

  // ---- set-up ----
  void collectFreeCells(const OccupancyGrid& grid) {
    if (grid.cols() == 0 || grid.rows() == 0) return;
    const DistanceField distance(grid);
    for (int row = 0; row < grid.rows(); ++row)
      for (int col = 0; col < grid.cols(); ++col)
        if (grid.isFree({col, row}) && distance.at({col, row}) >= options.free_space_clearance_m) {
          const Point2 c = grid.cellCentre({col, row});
          free_cell_centres.push_back({c.x, c.y, 0.0});
        }
  }

  Pose2 randomFreePose() {
    const Pose2& cell = free_cell_centres[random.uniformIndex(free_cell_centres.size())];
    const double h = 0.5 * resolution;
    return {cell.x + random.uniform(-h, h), cell.y + random.uniform(-h, h),
            normalizeAngle(random.uniform(-kPi, kPi))};
  }

  void resetFilterState() {
    initialised = true;
    lost = false;
    force_update = true;
    odometry_at_update = odometry_now;
    w_slow = w_fast = 0.0;
    average_steps = 0;
    recovery_probability = 0.0;
    relocalizing = keep_hypotheses = false;
    poor_fit_streak = converged_streak = 0;
    poor_fit_travel_m = 0.0;
  }

  void setUniformWeights() {
    const std::size_t n = poses.size();
    weights.assign(n, n ? 1.0 / static_cast<double>(n) : 0.0);
  }

  // ---- the update ----
  // Selects up to max_beams usable beams, evenly spread over the usable ones, as endpoints in
  // the robot frame. Skipped: NaN, +-inf, <= 0, below range_min, at or beyond range_max.
  int selectBeams(const LaserScan& scan) {
    beam_x.clear();
    beam_y.clear();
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
    const std::size_t wanted = std::min<std::size_t>(usable.size(), options.max_beams);
    for (std::size_t k = 0; k < wanted; ++k) {
      const std::size_t i = usable[k * usable.size() / wanted];
      const Point2 p = scan.endpointInRobotFrame(i);
      beam_x.push_back(static_cast<float>(p.x));
      beam_y.push_back(static_cast<float>(p.y));
    }
    return static_cast<int>(beam_x.size());
  }

  double score(const Pose2& p) const {
    return field.scoreScan(beam_x.data(), beam_y.data(), static_cast<int>(beam_x.size()), p.x, p.y,
                           p.theta);
  }
  double wideScore(const Pose2& p) const {
    return wide_field.scoreScan(beam_x.data(), beam_y.data(), static_cast<int>(beam_x.size()), p.x,
                                p.y, p.theta);
  }

  void applyMotion() {
    const OdometryIncrement inc =
        localization_detail::decomposeOdometry(odometry_at_update, odometry_now);
    for (Pose2& p : poses) p = localization_detail::sampleOdometryMotion(p, inc, noise, random);
  }

  // Global start (see the header): scores global_candidates uniform free poses on the wide
  // field, keeps the best max_particles and climbs each to its best fit; their narrow-field
  // scores are this update's measurement. The wide field is what makes a candidate 0.3 m /
  // 10 deg off the truth rank above look-alike places, so a few million candidates cover a floor.
  void scoreGlobalCandidates() {
    // A relocalization keeps the current particles beside the candidates, with half the prior
    // weight: a poor fit is as likely to come from the world differing from the map (a crowd of
    // unmapped marbles around the robot) as from a wrong pose. Ranked among the candidates,
    // the current pose, its fit spoilt by the marbles, lost its place to look-alikes that
    // explained more beams, and the robot drove on a pose metres off (issue #5, --vision off).
    std::vector<Pose2> current;
    if (relocalizing) current = poses;
    const std::size_t max_n = static_cast<std::size_t>(options.max_particles);
    const std::size_t keep = max_n > current.size() ? max_n - current.size() : 1;
    // Coarse to fine: every candidate is scored on every global_coarse_stride-th beam, the best
    // global_shortlist_factor * keep of them again on all beams (the coarse score ranks well
    // enough to shortlist, at a quarter of the cost: so 4x the candidates in the same time).
    const auto stride = static_cast<std::size_t>(options.global_coarse_stride);
    coarse_x.clear();
    coarse_y.clear();
    for (std::size_t b = 0; b < beam_x.size(); b += stride) {
      coarse_x.push_back(beam_x[b]);
      coarse_y.push_back(beam_y[b]);
    }
    auto coarseScore = [&](const Pose2& p) {
      return wide_field.scoreScan(coarse_x.data(), coarse_y.data(),
                                  static_cast<int>(coarse_x.size()), p.x, p.y, p.theta);
    };
    const std::size_t shortlist = static_cast<std::size_t>(options.global_shortlist_factor) * keep;
    std::vector<std::pair<double, Pose2>> best;
    best.reserve(2 * shortlist + poses.size() + 1);
    auto by_score = [](const auto& a, const auto& b) { return a.first > b.first; };
    auto trim = [&](std::size_t n) {
      if (best.size() <= n) return;
      std::nth_element(best.begin(), best.begin() + static_cast<std::ptrdiff_t>(n), best.end(),
                       by_score);
      best.resize(n);
    };
    for (int i = 0; i < options.global_candidates; ++i) {
      const Pose2 p = randomFreePose();
      best.emplace_back(coarseScore(p), p);
      if (best.size() >= 2 * shortlist) trim(shortlist);
    }
    trim(shortlist);
    for (auto& candidate : best) candidate.first = wideScore(candidate.second);
    trim(keep);
    // Each survivor climbs to the best fit nearby, so that every place is judged by how well it
    // can explain the scan, not by how near its luckiest random candidate happened to land
    // (with 2M candidates over bigworld the nearest is often 0.2 m / 5 deg off, and the true
    // room lost to a look-alike whose candidate landed closer: issue #5, seeds 29 and 30).
    for (auto& candidate : best) {
      candidate.second = climb(candidate.second);
      candidate.first = score(candidate.second);
    }
    poses.clear();
    scores.clear();
    for (const auto& candidate : best) {
      poses.push_back(candidate.second);
      scores.push_back(candidate.first);
    }
    const double candidate_share = current.empty() ? 1.0 : options.relocalize_candidate_share;
    weights.assign(poses.size(), candidate_share / static_cast<double>(poses.size()));
    for (const Pose2& p : current) {
      poses.push_back(p);
      scores.push_back(score(p));
      weights.push_back((1.0 - candidate_share) / static_cast<double>(current.size()));
    }
  }

  // Coordinate ascent on the scan's fit: climb_levels steps from climb_step_m, each half the
  // one before (defaults: 0.2 .. 0.025 m in x and y and 4 .. 0.5 deg in heading), on the wide
  // field for the coarse steps (its basin reaches 0.3 m) and on the narrow field for the fine
  // ones (up to climb_fine_step_m). Halving is exact in binary floating point.
  Pose2 climb(Pose2 p) const {
    double step = options.climb_step_m;
    for (int level = 0; level < options.climb_levels; ++level, step *= 0.5) {
      const bool fine = step <= options.climb_fine_step_m;
      auto fit = [&](const Pose2& q) { return fine ? score(q) : wideScore(q); };
      double best = fit(p);
      const double turn = step * options.climb_turn_rad_per_m;
      for (int k = 0; k < options.climb_max_moves; ++k) {
        bool moved = false;
        const Pose2 moves[] = {{p.x + step, p.y, p.theta},
                               {p.x - step, p.y, p.theta},
                               {p.x, p.y + step, p.theta},
                               {p.x, p.y - step, p.theta},
                               {p.x, p.y, normalizeAngle(p.theta + turn)},
                               {p.x, p.y, normalizeAngle(p.theta - turn)}};
        for (const Pose2& q : moves) {
          const double f = fit(q);
          if (f > best) best = f, p = q, moved = true;
        }
        if (!moved) break;
      }
    }
    return p;
  }

  // Importance weights from the scores; returns false when every weight is zero (collapse).
  bool weightParticles(int beam_count) {
    const std::size_t n = poses.size();
    log_weights.resize(n);
    double average = 0.0;  // augmented MCL: expected per-beam likelihood under the prior weights
    double max_log = -std::numeric_limits<double>::infinity();
    const double exponent = global_mode ? options.global_beam_exponent : options.beam_exponent;
    for (std::size_t i = 0; i < n; ++i) {
      const double s = scores[i];
      if (std::isfinite(s)) average += weights[i] * std::exp(s / beam_count);
      log_weights[i] = std::log(weights[i]) + exponent * s;
      if (std::isnan(log_weights[i])) log_weights[i] = -std::numeric_limits<double>::infinity();
      max_log = std::max(max_log, log_weights[i]);
    }
    updateLikelihoodAverages(average);
    if (!std::isfinite(max_log)) return false;
    double total = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      weights[i] = std::exp(log_weights[i] - max_log);
      total += weights[i];
    }
    for (double& w : weights) w /= total;  // total >= 1: the best particle has weight 1
    return true;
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

  double effectiveSampleSize() const {
    double sum_sq = 0.0;
    for (double w : weights) sum_sq += w * w;
    return sum_sq > 0.0 ? 1.0 / sum_sq : 0.0;
  }

  std::uint64_t binKey(const Pose2& p) const {
    const auto ix = static_cast<std::int64_t>(std::floor(p.x / options.kld_bin_m));
    const auto iy = static_cast<std::int64_t>(std::floor(p.y / options.kld_bin_m));
    const auto it =
        static_cast<std::int64_t>(std::floor((p.theta + kPi) / degToRad(options.kld_bin_deg)));
    return (static_cast<std::uint64_t>(ix & 0x1FFFFF) << 42) |
           (static_cast<std::uint64_t>(iy & 0x1FFFFF) << 21) |
           static_cast<std::uint64_t>(it & 0x1FFFFF);
  }

  std::size_t drawIndex(double u) const {
    const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), u);
    return std::min<std::size_t>(static_cast<std::size_t>(it - cumulative.begin()),
                                 poses.size() - 1);
  }

  // KLD-sampling fixes the size of the new set: draws from the posterior (and, with the
  // augmented-MCL probability, random poses, each counted as a new bin) until the count passes
  // Fox's bound for the bins occupied so far. The new set itself is then drawn by the
  // low-variance sampler (Thrun et al. table 4.4) for the posterior part, plus the random part.
  void resample() {
    const std::size_t n_old = poses.size();
    cumulative.resize(n_old);
    std::partial_sum(weights.begin(), weights.end(), cumulative.begin());
    const double total = cumulative.back();
    // Global mode keeps at least global_min_particles: KLD-sampling would shrink the set to the
    // few bins of the leading hypotheses, and the lighter look-alikes (often the true one) die
    // out by resampling drift before the robot has seen what tells them apart.
    const std::size_t max_n = static_cast<std::size_t>(options.max_particles);
    const std::size_t min_n = std::min(
        max_n, static_cast<std::size_t>(
                   global_mode ? std::max(options.min_particles, options.global_min_particles)
                               : options.min_particles));
    bins.reset(max_n);
    std::size_t count = 0, random_count = 0, random_bins = 0;
    while (count < max_n) {
      if (recovery_probability > 0.0 && random.uniform01() < recovery_probability) {
        ++random_count;
        ++random_bins;
      } else {
        bins.insert(binKey(poses[drawIndex(random.uniform01() * total)]));
      }
      ++count;
      const double bound =
          kldParticleBound(bins.size() + random_bins, options.kld_epsilon, options.kld_z);
      if (count >= min_n && static_cast<double>(count) >= bound) break;
    }
    const std::size_t posterior_count = count - random_count;
    if (keep_hypotheses) {
      resampleKeepingHypotheses(posterior_count, random_count, max_n);
      return;
    }
    scratch_poses.clear();
    if (posterior_count > 0)
      drawLowVariance([](std::size_t k) { return k; }, n_old, total, posterior_count);
    for (std::size_t m = 0; m < random_count; ++m) scratch_poses.push_back(bestOfRandomPoses());
    poses.swap(scratch_poses);
    setUniformWeights();
    countResampling(random_count);
  }

  // Low-variance sampler (Thrun et al. table 4.4): appends `m` draws to scratch_poses from the
  // particles index_at(0) .. index_at(count - 1), whose weights sum to `total`.
  template <class IndexAt>
  void drawLowVariance(IndexAt index_at, std::size_t count, double total, std::size_t m) {
    const double step = total / static_cast<double>(m);
    double u = random.uniform01() * step, cum = weights[index_at(0)];
    std::size_t k = 0;
    for (std::size_t j = 0; j < m; ++j) {
      while (k + 1 < count && u > cum) cum += weights[index_at(++k)];
      scratch_poses.push_back(poses[index_at(k)]);
      u += step;
    }
  }

  void countResampling(std::size_t random_count) {
    ++summary.resamples;
    if (random_count > 0) {
      ++summary.recoveries;
      summary.injected_particles += random_count;
    }
  }

  // After a global search (a global start or a relocalization) and until global mode ends,
  // resampling treats each cluster (a hypothesis) on its own and keeps its share of the
  // weight in the particles' weights, with at least hypothesis_min_particles particles per
  // cluster holding hypothesis_min_weight of the weight or more (and their floors together at
  // most hypothesis_floor_share of max_particles). Plain resampling gave a look-alike room
  // holding 2% of the weight some 20 particles, which resampling drift wiped out within seconds
  // (often the true room: issue #5, seed 29), before the robot had seen what tells the rooms
  // apart. The weights stay a faithful posterior; only the particle counts are evened out
  // (the mixture particle filter of Vermaak, Doucet, Perez, ICCV 2003, in its simplest form).
  // Not after augmented-MCL injections while tracking: there every injected particle would
  // become a hypothesis of its own, and unmapped marbles near the robot (which dip the fit)
  // spread the estimate over metres.
  void resampleKeepingHypotheses(std::size_t posterior_count, std::size_t random_count,
                                 std::size_t max_n) {
    const auto min_particles = static_cast<std::size_t>(options.hypothesis_min_particles);
    const double min_weight = options.hypothesis_min_weight;
    clusterParticles();
    const std::size_t clusters = cluster_weight.size();
    double kept_weight = 0.0;
    std::size_t kept = 0;
    for (double w : cluster_weight)
      if (w >= min_weight) kept_weight += w, ++kept;
    // Particles of each cluster, grouped by label (counting sort, stable).
    std::vector<std::size_t> start(clusters + 1, 0), order(poses.size());
    for (int c : particle_cluster) ++start[static_cast<std::size_t>(c) + 1];
    std::partial_sum(start.begin(), start.end(), start.begin());
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < poses.size(); ++i)
      order[fill[static_cast<std::size_t>(particle_cluster[i])]++] = i;
    // share * max_n / kept, truncated: with the default share 0.5 exactly max_n / (2 kept).
    const auto floor_cap =
        static_cast<std::size_t>(options.hypothesis_floor_share * static_cast<double>(max_n) /
                                 static_cast<double>(std::max<std::size_t>(kept, 1)));
    const std::size_t floor_n = std::max<std::size_t>(1, std::min(min_particles, floor_cap));
    std::vector<std::size_t> share_n(clusters, 0);
    std::size_t planned = 0;
    for (std::size_t c = 0; c < clusters; ++c) {
      if (cluster_weight[c] < min_weight) continue;
      const double share = cluster_weight[c] / kept_weight;
      share_n[c] = std::max(
          floor_n,
          static_cast<std::size_t>(std::llround(share * static_cast<double>(posterior_count))));
      planned += share_n[c];
    }
    const double shrink =
        planned + random_count > max_n
            ? static_cast<double>(max_n - random_count) / static_cast<double>(planned)
            : 1.0;
    const double random_share =
        static_cast<double>(random_count) / static_cast<double>(posterior_count + random_count);
    scratch_poses.clear();
    std::vector<double> new_weights;
    for (std::size_t c = 0; c < clusters; ++c) {
      if (share_n[c] == 0) continue;
      const std::size_t m = std::max<std::size_t>(
          1, static_cast<std::size_t>(std::floor(shrink * static_cast<double>(share_n[c]))));
      const double w_each =
          (1.0 - random_share) * cluster_weight[c] / kept_weight / static_cast<double>(m);
      const std::size_t first = start[c];
      drawLowVariance([&](std::size_t k) { return order[first + k]; }, start[c + 1] - first,
                      cluster_weight[c], m);
      new_weights.resize(scratch_poses.size(), w_each);
    }
    for (std::size_t j = 0; j < random_count; ++j) {
      scratch_poses.push_back(bestOfRandomPoses());
      new_weights.push_back(random_share / static_cast<double>(random_count));
    }
    poses.swap(scratch_poses);
    weights.swap(new_weights);
    const double total = std::accumulate(weights.begin(), weights.end(), 0.0);
    for (double& w : weights) w /= total;
    countResampling(random_count);
  }

  Pose2 bestOfRandomPoses() {
    Pose2 best = randomFreePose();
    double best_score = wideScore(best);
    for (int k = 1; k < options.recovery_candidates; ++k) {
      const Pose2 p = randomFreePose();
      const double s = wideScore(p);
      if (s > best_score) {
        best = p;
        best_score = s;
      }
    }
    return climb(best);  // weighed on the narrow field next: it must sit on its local best fit
  }

  // ---- clusters ----
  // Clusters are 8-connected groups of occupied x-y bins (kld_bin_m). Fills particle_cluster
  // (one label per particle) and cluster_weight (total weight per label).
  std::vector<int> particle_cluster;
  std::vector<double> cluster_weight;
  void clusterParticles() {
    const std::size_t n = poses.size();
    const double bin = options.kld_bin_m;
    auto key = [](std::int64_t ix, std::int64_t iy) {
      return (static_cast<std::uint64_t>(ix & 0xFFFFFFFF) << 32) |
             static_cast<std::uint64_t>(iy & 0xFFFFFFFF);
    };
    std::unordered_map<std::uint64_t, int> bin_index;
    std::vector<std::pair<std::int64_t, std::int64_t>> bin_cells;
    std::vector<double> bin_weight;
    std::vector<int> particle_bin(n);
    for (std::size_t i = 0; i < n; ++i) {
      const auto ix = static_cast<std::int64_t>(std::floor(poses[i].x / bin));
      const auto iy = static_cast<std::int64_t>(std::floor(poses[i].y / bin));
      auto [it, inserted] = bin_index.try_emplace(key(ix, iy), static_cast<int>(bin_cells.size()));
      if (inserted) {
        bin_cells.emplace_back(ix, iy);
        bin_weight.push_back(0.0);
      }
      bin_weight[it->second] += weights[i];
      particle_bin[i] = it->second;
    }
    std::vector<int> label(bin_cells.size(), -1);
    cluster_weight.clear();
    std::vector<int> stack;
    for (std::size_t b = 0; b < bin_cells.size(); ++b) {
      if (label[b] >= 0) continue;
      const int id = static_cast<int>(cluster_weight.size());
      cluster_weight.push_back(0.0);
      stack.assign(1, static_cast<int>(b));
      label[b] = id;
      while (!stack.empty()) {
        const int cur = stack.back();
        stack.pop_back();
        cluster_weight[id] += bin_weight[cur];
        for (int dx = -1; dx <= 1; ++dx)
          for (int dy = -1; dy <= 1; ++dy) {
            const auto found =
                bin_index.find(key(bin_cells[cur].first + dx, bin_cells[cur].second + dy));
            if (found != bin_index.end() && label[found->second] < 0) {
              label[found->second] = id;
              stack.push_back(found->second);
            }
          }
      }
    }
    particle_cluster.resize(n);
    for (std::size_t i = 0; i < n; ++i) particle_cluster[i] = label[particle_bin[i]];
  }

  // ---- the estimate: the dominant cluster ----
  // The cluster holding the most weight gives the mean (circular for the heading) and covariance.
  void computeEstimate() {
    const std::size_t n = poses.size();
    if (n == 0) return;
    clusterParticles();
    const int best = static_cast<int>(
        std::max_element(cluster_weight.begin(), cluster_weight.end()) - cluster_weight.begin());
    WeightedMoments m;
    for (std::size_t i = 0; i < n; ++i) {
      if (particle_cluster[i] != best) continue;
      const double w = weights[i];
      m.w += w;
      m.x += w * poses[i].x;
      m.y += w * poses[i].y;
      m.s += w * std::sin(poses[i].theta);
      m.c += w * std::cos(poses[i].theta);
    }
    if (!(m.w > 0.0) || !std::isfinite(m.x) || !std::isfinite(m.y)) return;  // keep the last
    const Pose2 mean{m.x / m.w, m.y / m.w, std::atan2(m.s, m.c)};
    PoseCovariance cov{};
    for (std::size_t i = 0; i < n; ++i) {
      if (particle_cluster[i] != best) continue;
      const double w = weights[i] / m.w;
      const double d[3] = {poses[i].x - mean.x, poses[i].y - mean.y,
                           angleDifference(poses[i].theta, mean.theta)};
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) cov[r * 3 + c] += w * d[r] * d[c];
    }
    estimate.pose = mean;
    estimate.covariance = cov;
    estimate.cluster_weight = std::min(1.0, m.w);
    estimate.clusters = static_cast<int>(cluster_weight.size());
  }

  LocalizerStatus currentStatus() const {
    if (!initialised) return LocalizerStatus::kNotInitialised;
    if (lost || poses.empty()) return LocalizerStatus::kLost;
    const double spread = std::sqrt(estimate.covariance[0] + estimate.covariance[4]);
    const double heading_spread = std::sqrt(estimate.covariance[8]);
    if (!pending_global && !global_mode &&
        estimate.cluster_weight > options.tracking_cluster_weight &&
        spread < options.tracking_spread_m && heading_spread < options.tracking_heading_spread_rad)
      return LocalizerStatus::kTracking;
    return LocalizerStatus::kConverging;
  }

  // Relocalization: the share of beams the estimate explains (within relocalize_inlier_m of a
  // wall) is independent of the beam count and of the weights' scale, unlike w_fast / w_slow,
  // which a converged but wrong hypothesis in a look-alike room keeps steady. When it stays
  // below relocalize_fraction for relocalize_updates updates in a row while the robot drives
  // relocalize_travel_m (or for relocalize_turning_factor x the updates: a robot turning on the
  // spot), the next scan
  // starts a global search that also keeps the current particles. The travel is what tells a
  // wrong pose from a crowd of unmapped marbles: the robot that meets one usually stops and
  // turns in front of it, and every false relocalization in 10 --vision off missions came
  // from such a stop (issue #5); a kidnapped robot drives on under a poor fit.
  void watchFit(int beam_count, double travelled_m) {
    const Pose2& p = estimate.pose;
    estimate.beam_inlier_fraction =
        static_cast<double>(field.countAbove(beam_x.data(), beam_y.data(), beam_count, p.x, p.y,
                                             p.theta, inlier_log_likelihood)) /
        beam_count;
    const bool watching =
        options.relocalize_fraction > 0.0 && options.z_hit > 0.0 && !free_cell_centres.empty();
    if (!watching) return;
    if (estimate.beam_inlier_fraction < options.relocalize_fraction) {
      ++poor_fit_streak;
      poor_fit_travel_m += travelled_m;
    } else {
      poor_fit_streak = 0;
      poor_fit_travel_m = 0.0;
    }
    const bool driven = poor_fit_streak >= options.relocalize_updates &&
                        poor_fit_travel_m >= options.relocalize_travel_m;
    if (!driven && poor_fit_streak < options.relocalize_turning_factor * options.relocalize_updates)
      return;
    poor_fit_streak = 0;
    poor_fit_travel_m = 0.0;
    pending_global = relocalizing = global_mode = true;
    w_slow = w_fast = 0.0;
    average_steps = 0;
    ++summary.relocalizations;
  }

  void recordUpdate(Clock::time_point start) {
    const double dt = std::chrono::duration<double>(Clock::now() - start).count();
    ++summary.updates;
    update_time_total_s += dt;
    summary.update_time_max_s = std::max(summary.update_time_max_s, dt);
    summary.update_time_mean_s = update_time_total_s / static_cast<double>(summary.updates);
    const std::size_t n = poses.size();
    summary.particles_min = summary.updates == 1 ? n : std::min(summary.particles_min, n);
    summary.particles_max = std::max(summary.particles_max, n);
    particles_total += static_cast<double>(n);
    summary.particles_mean = particles_total / static_cast<double>(summary.updates);
  }

  bool update(const LaserScan& scan) {
    ++summary.scans;
    if (!initialised || poses.empty()) return false;
    const OdometryIncrement moved =
        localization_detail::decomposeOdometry(odometry_at_update, odometry_now);
    const double turned = std::abs(angleDifference(odometry_now.theta, odometry_at_update.theta));
    const bool due = force_update || pending_global ||
                     std::abs(moved.trans) >= options.update_min_distance_m ||
                     turned >= degToRad(options.update_min_angle_deg);
    if (!due) return false;
    const int beam_count = selectBeams(scan);
    if (beam_count == 0) {
      ++summary.rejected_readings;
      return false;
    }
    const Clock::time_point start = Clock::now();
    if (pending_global) {
      if (relocalizing) applyMotion();
      scoreGlobalCandidates();
      keep_hypotheses = true;
      pending_global = false;
      relocalizing = false;
    } else {
      applyMotion();
      scores.resize(poses.size());
      for (std::size_t i = 0; i < poses.size(); ++i) scores[i] = score(poses[i]);
    }
    odometry_at_update = odometry_now;
    force_update = false;
    if (!weightParticles(beam_count)) {
      // Every particle explains the scan with probability 0: keep the set, forget the weights,
      // and let recovery inject particles (the fit has collapsed by definition).
      ++summary.weight_collapses;
      lost = true;
      setUniformWeights();
      if (!free_cell_centres.empty())
        recovery_probability =
            std::max(recovery_probability, options.collapse_recovery_probability);
    } else {
      lost = false;
    }
    if (free_cell_centres.empty()) recovery_probability = 0.0;
    if (recovery_probability > 0.0) global_mode = true;
    if (recovery_probability > 0.0 ||
        effectiveSampleSize() < options.resample_ess_fraction * static_cast<double>(poses.size()))
      resample();
    computeEstimate();
    watchFit(beam_count, std::abs(moved.trans));
    // Tempered weighting (global_beam_exponent) keeps look-alike hypotheses alive while the
    // robot drives and sees more; it ends once one tight cluster has held nearly all the weight,
    // and fitted the scan, for global_confirm_updates updates in a row (one update's winner is
    // often a look-alike place).
    const double spread = options.global_confirm_spread_m;
    const double heading = degToRad(options.global_confirm_heading_deg);
    const bool converged =
        recovery_probability == 0.0 && estimate.cluster_weight > options.global_confirm_weight &&
        estimate.covariance[0] + estimate.covariance[4] < spread * spread &&
        estimate.covariance[8] < heading * heading && poor_fit_streak == 0 && !pending_global;
    converged_streak = global_mode && converged ? converged_streak + 1 : 0;
    if (global_mode && converged_streak >= options.global_confirm_updates)
      global_mode = keep_hypotheses = false;
    recordUpdate(start);
    return true;
  }
};

MonteCarloLocalizer::MonteCarloLocalizer(const OccupancyGrid& grid,
                                         const LocalizationOptions& options, std::uint64_t seed) {
  validateLocalizationOptions(options);
  impl_ = std::make_unique<Impl>(grid, options, seed);
}

MonteCarloLocalizer::~MonteCarloLocalizer() = default;

void MonteCarloLocalizer::initialiseAt(const Pose2& pose, const PoseCovariance& cov) {
  if (!pose.isFinite()) throw InputError("localization: initial pose is not finite");
  // Cholesky factor L of the covariance (3x3, by hand); a tiny negative pivot (rounding) is 0.
  double l[3][3] = {};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c <= r; ++c) {
      double sum = cov[r * 3 + c];
      for (int k = 0; k < c; ++k) sum -= l[r][k] * l[c][k];
      if (r == c) {
        if (!std::isfinite(sum) || sum < -1e-12)
          throw InputError("localization: initial covariance is not positive semi-definite");
        l[r][r] = std::sqrt(std::max(0.0, sum));
      } else {
        l[r][c] = l[c][c] > 0.0 ? sum / l[c][c] : 0.0;
      }
    }
  }
  Impl& m = *impl_;
  const std::size_t n = static_cast<std::size_t>(std::min(
      m.options.max_particles, std::max(m.options.min_particles, m.options.initial_particles)));
  m.poses.resize(n);
  for (Pose2& p : m.poses) {
    const double g[3] = {m.random.gaussian(0, 1), m.random.gaussian(0, 1), m.random.gaussian(0, 1)};
    p = {pose.x + l[0][0] * g[0], pose.y + l[1][0] * g[0] + l[1][1] * g[1],
         normalizeAngle(pose.theta + l[2][0] * g[0] + l[2][1] * g[1] + l[2][2] * g[2])};
  }
  m.setUniformWeights();
  m.resetFilterState();
  m.pending_global = false;
  m.global_mode = false;
  m.estimate = {};
  m.estimate.pose = pose;
  m.estimate.covariance = cov;
  m.estimate.cluster_weight = 1.0;
  m.estimate.clusters = 1;
}

void MonteCarloLocalizer::initialiseGlobal() {
  Impl& m = *impl_;
  m.resetFilterState();
  m.estimate = {};
  m.poses.clear();
  if (m.free_cell_centres.empty()) {
    m.lost = true;
    m.pending_global = false;
    m.weights.clear();
    return;
  }
  m.poses.resize(static_cast<std::size_t>(m.options.max_particles));
  for (Pose2& p : m.poses) p = m.randomFreePose();
  m.setUniformWeights();
  m.pending_global = true;
  m.global_mode = true;
  m.computeEstimate();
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

const LocalizationEstimate& MonteCarloLocalizer::lastEstimate() const {
  impl_->estimate.status = impl_->currentStatus();
  return impl_->estimate;
}

LocalizerStatus MonteCarloLocalizer::status() const {
  return impl_->currentStatus();
}

const LocalizationSummary& MonteCarloLocalizer::summary() const {
  impl_->summary.status = impl_->currentStatus();
  return impl_->summary;
}

std::size_t MonteCarloLocalizer::particleCount() const {
  return impl_->poses.size();
}

std::vector<Particle> MonteCarloLocalizer::particles() const {
  std::vector<Particle> out;
  out.reserve(impl_->poses.size());
  for (std::size_t i = 0; i < impl_->poses.size(); ++i)
    out.push_back({impl_->poses[i], impl_->weights[i]});
  return out;
}

double MonteCarloLocalizer::recoveryProbability() const {
  return impl_->recovery_probability;
}

}  // namespace marblebot
