#pragma once
// The particle set and its maths (sources in include/marblebot/localization/
// monte_carlo_localizer.h): importance weights from the scan scores, the effective sample size,
// KLD-sampling (Fox 2003) with the low-variance sampler (Thrun et al. table 4.4), resampling per
// hypothesis after a global search (Vermaak et al. 2003), clusters of particles, and the
// estimate from the dominant cluster. Randomness comes from the caller's stream, in a fixed
// order: the KLD draws, then the low-variance draws, then the injected poses.
// Internal to the localization module.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "marblebot/core/pose.h"
#include "marblebot/core/random.h"
#include "marblebot/localization/monte_carlo_localizer.h"

namespace marblebot::localization_detail {

/// Fox (2003), eq. 12: particles needed so that, with probability 1 - delta (z its standard
/// normal quantile), the KL divergence between the sample-based and the true posterior over
/// `bins` occupied bins stays below epsilon (Wilson-Hilferty approximation of chi-square).
double kldParticleBound(std::size_t bins, double epsilon, double z);

/// The occupied KLD bins of one resampling: an open-addressing hash set of bin keys that keeps
/// its table between updates (std::unordered_set allocated a node per bin: 15% of an update).
class BinSet {
 public:
  void reset(std::size_t max_keys);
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

/// The outcome of weighting one scan.
struct Weighting {
  /// Expected per-beam likelihood under the prior weights (augmented MCL's w_avg).
  double average_likelihood = 0.0;
  /// Every particle explained the scan with probability 0; the weights were left as they were.
  bool collapsed = false;
};

/// How one resampling runs; the caller's mode decides it.
struct ResamplePlan {
  double injection_probability = 0.0;  ///< augmented MCL: a draw is a random pose this often
  std::size_t min_particles = 1;       ///< KLD lower bound in force (<= max_particles)
  bool per_hypothesis = false;         ///< resample each cluster on its own (after a global search)
};

class ParticleSet {
 public:
  explicit ParticleSet(const LocalizationOptions& options) : options_(options) {}

  std::vector<Pose2> poses;     ///< map frame
  std::vector<double> weights;  ///< normalised, sum 1 (uniform right after a plain resampling)
  std::vector<double> scores;   ///< this update's scan log-likelihood per particle

  std::size_t size() const { return poses.size(); }
  bool empty() const { return poses.empty(); }
  void clear();
  void setUniformWeights();
  /// Replaces the set by `n` poses drawn from a Gaussian around `mean` with covariance `cov`
  /// (map frame), uniform weights. Throws InputError, the set unchanged, when `cov` is not
  /// positive semi-definite.
  void drawGaussian(const Pose2& mean, const PoseCovariance& cov, std::size_t n,
                    RandomStream& random);

  /// Importance weights from `scores`: w_i <- w_i exp(exponent s_i), normalised. `beam_count`
  /// turns a score into a per-beam likelihood for the average.
  Weighting weigh(int beam_count, double exponent);
  double effectiveSampleSize() const;

  /// KLD-sampling fixes the size of the new set, the low-variance sampler draws it; each
  /// injected particle (with plan.injection_probability per draw) comes from `random_pose`,
  /// after all posterior draws. Returns the number of injected particles.
  std::size_t resample(const ResamplePlan& plan, RandomStream& random,
                       const std::function<Pose2()>& random_pose);

  /// Mean (circular for the heading) and covariance of the cluster holding the most weight,
  /// into estimate.pose / covariance / cluster_weight / clusters; the estimate is left as it was
  /// when the set is empty or the cluster's moments are not finite.
  void estimateFromDominantCluster(LocalizationEstimate& estimate);

 private:
  std::uint64_t binKey(const Pose2& p) const;
  std::size_t drawIndex(double u) const;
  std::size_t kldSampleCount(const ResamplePlan& plan, double total, RandomStream& random,
                             std::size_t& random_count);
  template <class IndexAt>
  void drawLowVariance(IndexAt index_at, std::size_t count, double total, std::size_t m,
                       RandomStream& random);
  void resampleKeepingHypotheses(std::size_t posterior_count, std::size_t random_count,
                                 RandomStream& random, const std::function<Pose2()>& random_pose);
  std::vector<std::size_t> hypothesisCounts(std::size_t posterior_count, double& kept_weight) const;
  void clusterParticles();

  const LocalizationOptions& options_;
  std::vector<double> log_weights_, cumulative_;
  std::vector<Pose2> scratch_poses_;
  BinSet bins_;  ///< KLD bins of the resampling (kept for its table)
  // Clusters: 8-connected groups of occupied x-y bins (kld_bin_m).
  std::vector<int> particle_cluster_;   ///< one label per particle
  std::vector<double> cluster_weight_;  ///< total weight per label
};

}  // namespace marblebot::localization_detail
