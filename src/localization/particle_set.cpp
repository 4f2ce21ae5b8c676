// The particle set's maths (see particle_set.h; sources in monte_carlo_localizer.h).
#include "particle_set.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <unordered_map>
#include <utility>

#include "marblebot/core/error.h"

namespace marblebot::localization_detail {

namespace {

// Cholesky factor L of a 3x3 covariance (by hand); a tiny negative pivot (rounding) is 0.
std::array<std::array<double, 3>, 3> choleskyFactor(const PoseCovariance& cov) {
  std::array<std::array<double, 3>, 3> l{};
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
  return l;
}

// Mean and covariance of a weighted set of poses; the heading by its circular mean.
struct WeightedMoments {
  double w = 0.0, x = 0.0, y = 0.0, s = 0.0, c = 0.0;
};

}  // namespace

double kldParticleBound(std::size_t bins, double epsilon, double z) {
  if (bins <= 1) return 1.0;
  const double k = static_cast<double>(bins - 1);
  const double a = 2.0 / (9.0 * k);
  const double b = 1.0 - a + std::sqrt(a) * z;
  return k / (2.0 * epsilon) * b * b * b;
}

void BinSet::reset(std::size_t max_keys) {
  std::size_t capacity = 64;
  while (capacity < 2 * max_keys) capacity *= 2;
  if (slots_.size() != capacity) {
    slots_.assign(capacity, kEmpty);
  } else {
    for (std::size_t i : used_) slots_[i] = kEmpty;
  }
  used_.clear();
}

void ParticleSet::clear() {
  poses.clear();
  weights.clear();
}

void ParticleSet::setUniformWeights() {
  const std::size_t n = poses.size();
  weights.assign(n, n ? 1.0 / static_cast<double>(n) : 0.0);
}

void ParticleSet::drawGaussian(const Pose2& mean, const PoseCovariance& cov, std::size_t n,
                               RandomStream& random) {
  const auto l = choleskyFactor(cov);
  poses.resize(n);
  for (Pose2& p : poses) {
    const double g[3] = {random.gaussian(0, 1), random.gaussian(0, 1), random.gaussian(0, 1)};
    p = {mean.x + l[0][0] * g[0], mean.y + l[1][0] * g[0] + l[1][1] * g[1],
         normalizeAngle(mean.theta + l[2][0] * g[0] + l[2][1] * g[1] + l[2][2] * g[2])};
  }
  setUniformWeights();
}

// ---- weights ----
Weighting ParticleSet::weigh(int beam_count, double exponent) {
  const std::size_t n = poses.size();
  log_weights_.resize(n);
  Weighting result;
  double average = 0.0;  // augmented MCL: expected per-beam likelihood under the prior weights
  double max_log = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    const double s = scores[i];
    if (std::isfinite(s)) average += weights[i] * std::exp(s / beam_count);
    log_weights_[i] = std::log(weights[i]) + exponent * s;
    if (std::isnan(log_weights_[i])) log_weights_[i] = -std::numeric_limits<double>::infinity();
    max_log = std::max(max_log, log_weights_[i]);
  }
  result.average_likelihood = average;
  if (!std::isfinite(max_log)) {
    result.collapsed = true;
    return result;
  }
  double total = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    weights[i] = std::exp(log_weights_[i] - max_log);
    total += weights[i];
  }
  for (double& w : weights) w /= total;  // total >= 1: the best particle has weight 1
  return result;
}

double ParticleSet::effectiveSampleSize() const {
  double sum_sq = 0.0;
  for (double w : weights) sum_sq += w * w;
  return sum_sq > 0.0 ? 1.0 / sum_sq : 0.0;
}

// ---- resampling ----
std::uint64_t ParticleSet::binKey(const Pose2& p) const {
  const auto ix = static_cast<std::int64_t>(std::floor(p.x / options_.kld_bin_m));
  const auto iy = static_cast<std::int64_t>(std::floor(p.y / options_.kld_bin_m));
  const auto it =
      static_cast<std::int64_t>(std::floor((p.theta + kPi) / degToRad(options_.kld_bin_deg)));
  return (static_cast<std::uint64_t>(ix & 0x1FFFFF) << 42) |
         (static_cast<std::uint64_t>(iy & 0x1FFFFF) << 21) |
         static_cast<std::uint64_t>(it & 0x1FFFFF);
}

std::size_t ParticleSet::drawIndex(double u) const {
  const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), u);
  return std::min<std::size_t>(static_cast<std::size_t>(it - cumulative_.begin()),
                               poses.size() - 1);
}

// KLD-sampling: draws from the posterior (and, with the injection probability, random poses,
// each counted as a new bin) until the count passes Fox's bound for the bins occupied so far.
// Returns the size of the new set; `random_count` of it are random poses.
std::size_t ParticleSet::kldSampleCount(const ResamplePlan& plan, double total,
                                        RandomStream& random, std::size_t& random_count) {
  const std::size_t max_n = static_cast<std::size_t>(options_.max_particles);
  bins_.reset(max_n);
  std::size_t count = 0, random_bins = 0;
  random_count = 0;
  while (count < max_n) {
    if (plan.injection_probability > 0.0 && random.uniform01() < plan.injection_probability) {
      ++random_count;
      ++random_bins;
    } else {
      bins_.insert(binKey(poses[drawIndex(random.uniform01() * total)]));
    }
    ++count;
    const double bound =
        kldParticleBound(bins_.size() + random_bins, options_.kld_epsilon, options_.kld_z);
    if (count >= plan.min_particles && static_cast<double>(count) >= bound) break;
  }
  return count;
}

// The new set itself: the low-variance sampler (Thrun et al. table 4.4) for the posterior part,
// then the random part.
std::size_t ParticleSet::resample(const ResamplePlan& plan, RandomStream& random,
                                  const std::function<Pose2()>& random_pose) {
  const std::size_t n_old = poses.size();
  cumulative_.resize(n_old);
  std::partial_sum(weights.begin(), weights.end(), cumulative_.begin());
  const double total = cumulative_.back();
  std::size_t random_count = 0;
  const std::size_t count = kldSampleCount(plan, total, random, random_count);
  const std::size_t posterior_count = count - random_count;
  if (plan.per_hypothesis) {
    resampleKeepingHypotheses(posterior_count, random_count, random, random_pose);
    return random_count;
  }
  scratch_poses_.clear();
  if (posterior_count > 0)
    drawLowVariance([](std::size_t k) { return k; }, n_old, total, posterior_count, random);
  for (std::size_t m = 0; m < random_count; ++m) scratch_poses_.push_back(random_pose());
  poses.swap(scratch_poses_);
  setUniformWeights();
  return random_count;
}

// Low-variance sampler (Thrun et al. table 4.4): appends `m` draws to scratch_poses_ from the
// particles index_at(0) .. index_at(count - 1), whose weights sum to `total`.
template <class IndexAt>
void ParticleSet::drawLowVariance(IndexAt index_at, std::size_t count, double total, std::size_t m,
                                  RandomStream& random) {
  const double step = total / static_cast<double>(m);
  double u = random.uniform01() * step, cum = weights[index_at(0)];
  std::size_t k = 0;
  for (std::size_t j = 0; j < m; ++j) {
    while (k + 1 < count && u > cum) cum += weights[index_at(++k)];
    scratch_poses_.push_back(poses[index_at(k)]);
    u += step;
  }
}

// Particles planned per cluster (0 for a cluster below hypothesis_min_weight): its share of
// the posterior draws, at least a floor of hypothesis_min_particles (their floors together at
// most hypothesis_floor_share of max_particles). `kept_weight`: the kept clusters' weight.
std::vector<std::size_t> ParticleSet::hypothesisCounts(std::size_t posterior_count,
                                                       double& kept_weight) const {
  const auto max_n = static_cast<std::size_t>(options_.max_particles);
  const auto min_particles = static_cast<std::size_t>(options_.hypothesis_min_particles);
  const double min_weight = options_.hypothesis_min_weight;
  const std::size_t clusters = cluster_weight_.size();
  kept_weight = 0.0;
  std::size_t kept = 0;
  for (double w : cluster_weight_)
    if (w >= min_weight) kept_weight += w, ++kept;
  // share * max_n / kept, truncated: with the default share 0.5 exactly max_n / (2 kept).
  const auto floor_cap =
      static_cast<std::size_t>(options_.hypothesis_floor_share * static_cast<double>(max_n) /
                               static_cast<double>(std::max<std::size_t>(kept, 1)));
  const std::size_t floor_n = std::max<std::size_t>(1, std::min(min_particles, floor_cap));
  std::vector<std::size_t> share_n(clusters, 0);
  for (std::size_t c = 0; c < clusters; ++c) {
    if (cluster_weight_[c] < min_weight) continue;
    const double share = cluster_weight_[c] / kept_weight;
    share_n[c] = std::max(floor_n, static_cast<std::size_t>(
                                       std::llround(share * static_cast<double>(posterior_count))));
  }
  return share_n;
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
void ParticleSet::resampleKeepingHypotheses(std::size_t posterior_count, std::size_t random_count,
                                            RandomStream& random,
                                            const std::function<Pose2()>& random_pose) {
  const auto max_n = static_cast<std::size_t>(options_.max_particles);
  clusterParticles();
  const std::size_t clusters = cluster_weight_.size();
  double kept_weight = 0.0;
  const std::vector<std::size_t> share_n = hypothesisCounts(posterior_count, kept_weight);
  const std::size_t planned = std::accumulate(share_n.begin(), share_n.end(), std::size_t{0});
  // Particles of each cluster, grouped by label (counting sort, stable).
  std::vector<std::size_t> start(clusters + 1, 0), order(poses.size());
  for (int c : particle_cluster_) ++start[static_cast<std::size_t>(c) + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < poses.size(); ++i)
    order[fill[static_cast<std::size_t>(particle_cluster_[i])]++] = i;
  const double shrink = planned + random_count > max_n ? static_cast<double>(max_n - random_count) /
                                                             static_cast<double>(planned)
                                                       : 1.0;
  const double random_share =
      static_cast<double>(random_count) / static_cast<double>(posterior_count + random_count);
  scratch_poses_.clear();
  std::vector<double> new_weights;
  for (std::size_t c = 0; c < clusters; ++c) {
    if (share_n[c] == 0) continue;
    const std::size_t m = std::max<std::size_t>(
        1, static_cast<std::size_t>(std::floor(shrink * static_cast<double>(share_n[c]))));
    const double w_each =
        (1.0 - random_share) * cluster_weight_[c] / kept_weight / static_cast<double>(m);
    const std::size_t first = start[c];
    drawLowVariance([&](std::size_t k) { return order[first + k]; }, start[c + 1] - first,
                    cluster_weight_[c], m, random);
    new_weights.resize(scratch_poses_.size(), w_each);
  }
  for (std::size_t j = 0; j < random_count; ++j) {
    scratch_poses_.push_back(random_pose());
    new_weights.push_back(random_share / static_cast<double>(random_count));
  }
  poses.swap(scratch_poses_);
  weights.swap(new_weights);
  const double total = std::accumulate(weights.begin(), weights.end(), 0.0);
  for (double& w : weights) w /= total;
}

// ---- clusters ----
// Clusters are 8-connected groups of occupied x-y bins (kld_bin_m). Fills particle_cluster_
// (one label per particle) and cluster_weight_ (total weight per label).
void ParticleSet::clusterParticles() {
  const std::size_t n = poses.size();
  const double bin = options_.kld_bin_m;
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
  cluster_weight_.clear();
  std::vector<int> stack;
  for (std::size_t b = 0; b < bin_cells.size(); ++b) {
    if (label[b] >= 0) continue;
    const int id = static_cast<int>(cluster_weight_.size());
    cluster_weight_.push_back(0.0);
    stack.assign(1, static_cast<int>(b));
    label[b] = id;
    while (!stack.empty()) {
      const int cur = stack.back();
      stack.pop_back();
      cluster_weight_[id] += bin_weight[cur];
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
  particle_cluster_.resize(n);
  for (std::size_t i = 0; i < n; ++i) particle_cluster_[i] = label[particle_bin[i]];
}

// ---- the estimate: the dominant cluster ----
// The cluster holding the most weight gives the mean (circular for the heading) and covariance.
void ParticleSet::estimateFromDominantCluster(LocalizationEstimate& estimate) {
  const std::size_t n = poses.size();
  if (n == 0) return;
  clusterParticles();
  const int best = static_cast<int>(
      std::max_element(cluster_weight_.begin(), cluster_weight_.end()) - cluster_weight_.begin());
  WeightedMoments m;
  for (std::size_t i = 0; i < n; ++i) {
    if (particle_cluster_[i] != best) continue;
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
    if (particle_cluster_[i] != best) continue;
    const double w = weights[i] / m.w;
    const double d[3] = {poses[i].x - mean.x, poses[i].y - mean.y,
                         angleDifference(poses[i].theta, mean.theta)};
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) cov[r * 3 + c] += w * d[r] * d[c];
  }
  estimate.pose = mean;
  estimate.covariance = cov;
  estimate.cluster_weight = std::min(1.0, m.w);
  estimate.clusters = static_cast<int>(cluster_weight_.size());
}

}  // namespace marblebot::localization_detail
