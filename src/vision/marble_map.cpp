// Marble map: see include/marblebot/vision/marble_map.h.
#include "marblebot/vision/marble_map.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "marblebot/core/error.h"

namespace marblebot {
namespace {

constexpr double kGateChiSquare = 13.8;  // 2 dof, 99.9%
constexpr int kMaxIterations = 25;

void requirePositive(const std::string& key, double value, double hi) {
  if (!(value > 0.0 && value <= hi))
    throw InputError(key + " = " + std::to_string(value) + ": expected in (0, " +
                     std::to_string(hi) + "]");
}

// Whitened residuals of one observation of a marble at floor point (x, y). T is double or a
// Ceres Jet. The observation is made from the optical centre (ox, oy, height above the floor)
// with the robot heading theta; bearing is in the robot frame, range is to the sphere centre.
struct ObservationResidual {
  double ox, oy, theta, bearing, range, dz, bearing_sigma, range_sigma;

  template <typename T>
  bool operator()(const T* const p, T* residual) const {
    const T wx = p[0] - ox, wy = p[1] - oy;
    const double c = std::cos(theta), s = std::sin(theta);
    const T dx = c * wx + s * wy, dy = -s * wx + c * wy;  // robot frame
    // The predicted direction expressed relative to the measured bearing.
    const double cb = std::cos(bearing), sb = std::sin(bearing);
    const T along = cb * dx + sb * dy, across = -sb * dx + cb * dy;
    residual[0] = ceres::atan2(across, along) / bearing_sigma;
    residual[1] = (ceres::sqrt(dx * dx + dy * dy + dz * dz) - range) / range_sigma;
    return true;
  }
};

// 2x2 helpers, row-major.
std::array<double, 4> inverse2(const std::array<double, 4>& m) {
  const double det = m[0] * m[3] - m[1] * m[2];
  if (!(std::abs(det) > 1e-300)) {
    const double inf = std::numeric_limits<double>::infinity();
    return {inf, 0, 0, inf};
  }
  return {m[3] / det, -m[1] / det, -m[2] / det, m[0] / det};
}

double mahalanobis2(double ex, double ey, const std::array<double, 4>& cov) {
  const std::array<double, 4> inv = inverse2(cov);
  return ex * (inv[0] * ex + inv[1] * ey) + ey * (inv[2] * ex + inv[3] * ey);
}

}  // namespace

MarbleMap::MarbleMap(const CameraConfig& camera, const VisionConfig& vision)
    : camera_(camera), vision_(vision) {
  requirePositive("vision.map_gate_m", vision.map_gate_m, 100.0);
  requirePositive("vision.bearing_sigma_rad", vision.bearing_sigma_rad, 1.0);
  requirePositive("vision.range_sigma_rel", vision.range_sigma_rel, 1.0);
  requirePositive("vision.robust_loss_scale", vision.robust_loss_scale, 1000.0);
  requirePositive("vision.marble_radius_m", vision.marble_radius_m, 10.0);
}

// A detection ready for association: its observation, world position and covariance.
struct MarbleMap::Candidate {
  Observation obs;
  Point2 world;
  std::array<double, 4> cov{};
};

// A gated (candidate, marble) pair and its association score.
struct MarbleMap::Pair {
  double score;
  std::size_t candidate, marble;
};

std::optional<MarbleMap::Candidate> MarbleMap::candidateOf(
    const MarbleDetection& d, const Pose2& robot, const PoseUncertainty& uncertainty) const {
  const double horizontal =
      std::hypot(d.position_robot[0] - camera_.mount_x_m, d.position_robot[1]);
  if (!std::isfinite(d.range_m) || !std::isfinite(d.bearing_rad) || !(d.range_m > 0) ||
      !(horizontal > 1e-6))
    return std::nullopt;
  Candidate c;
  c.obs.robot = robot;
  c.obs.bearing_rad = d.bearing_rad;
  c.obs.range_m = d.range_m;
  const double p2 = uncertainty.position_m * uncertainty.position_m;
  c.obs.bearing_sigma_rad =
      std::sqrt(vision_.bearing_sigma_rad * vision_.bearing_sigma_rad +
                uncertainty.heading_rad * uncertainty.heading_rad + p2 / (horizontal * horizontal));
  const double range_sigma = vision_.range_sigma_rel * d.range_m;
  c.obs.range_sigma_m = std::sqrt(range_sigma * range_sigma + p2);
  c.world = MarbleDetector::worldPosition(d, robot);
  // Covariance: along the ray (horizontal part of the range error), across it (bearing).
  const double along = c.obs.range_sigma_m * d.range_m / horizontal;
  const double across = horizontal * c.obs.bearing_sigma_rad;
  const double phi = robot.theta + d.bearing_rad;
  const double cp = std::cos(phi), sp = std::sin(phi);
  const double a2 = along * along, c2 = across * across;
  c.cov = {a2 * cp * cp + c2 * sp * sp, (a2 - c2) * cp * sp, (a2 - c2) * cp * sp,
           a2 * sp * sp + c2 * cp * cp};
  return c;
}

// Gated pairs (candidate, marble, score), nearest first.
std::vector<MarbleMap::Pair> MarbleMap::gatedPairs(const std::vector<Candidate>& candidates) const {
  std::vector<Pair> pairs;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    for (std::size_t k = 0; k < marbles_.size(); ++k) {
      const double ex = candidates[i].world.x - marbles_[k].position.x;
      const double ey = candidates[i].world.y - marbles_[k].position.y;
      std::array<double, 4> sum = candidates[i].cov;
      for (int j = 0; j < 4; ++j) sum[j] += marbles_[k].covariance[j];
      const double m2 = mahalanobis2(ex, ey, sum);
      const double euclid = std::hypot(ex, ey);
      if (m2 <= kGateChiSquare || euclid <= vision_.map_gate_m)
        pairs.push_back({std::min(m2, euclid * euclid / (vision_.map_gate_m * vision_.map_gate_m) *
                                          kGateChiSquare),
                         i, k});
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) {
    return a.score < b.score || (a.score == b.score && a.candidate < b.candidate);
  });
  return pairs;
}

MapUpdate MarbleMap::addObservations(const std::vector<MarbleDetection>& detections,
                                     const Pose2& robot, const PoseUncertainty& uncertainty) {
  MapUpdate update;
  if (!robot.isFinite() || !std::isfinite(uncertainty.position_m) ||
      !std::isfinite(uncertainty.heading_rad) || uncertainty.position_m < 0 ||
      uncertainty.heading_rad < 0) {
    update.rejected = static_cast<int>(detections.size());
    return update;
  }
  std::vector<Candidate> candidates;
  for (const MarbleDetection& d : detections) {
    if (std::optional<Candidate> c = candidateOf(d, robot, uncertainty))
      candidates.push_back(*c);
    else
      ++update.rejected;
  }
  // Greedy one-to-one association, nearest first.
  std::vector<char> candidate_used(candidates.size(), 0), marble_used(marbles_.size(), 0);
  std::vector<char> in_gate_of_taken(candidates.size(), 0);
  for (const Pair& p : gatedPairs(candidates)) {
    if (candidate_used[p.candidate]) continue;
    if (marble_used[p.marble]) {
      in_gate_of_taken[p.candidate] = 1;
      continue;
    }
    candidate_used[p.candidate] = marble_used[p.marble] = 1;
    observations_[p.marble].push_back(candidates[p.candidate].obs);
    ++update.associated;
  }
  for (std::size_t k = 0; k < marbles_.size(); ++k)
    if (marble_used[k]) refine(k);
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    if (candidate_used[i]) continue;
    // Only in the gate of a marble that already took a detection this frame: most likely the
    // same marble twice, not a new one.
    if (in_gate_of_taken[i]) {
      ++update.rejected;
      continue;
    }
    MappedMarble m;
    m.id = static_cast<int>(marbles_.size());
    m.position = candidates[i].world;
    m.covariance = candidates[i].cov;
    marbles_.push_back(m);
    observations_.push_back({candidates[i].obs});
    refine(marbles_.size() - 1);
    ++update.created;
  }
  return update;
}

void MarbleMap::refine(std::size_t index) {
  MappedMarble& marble = marbles_[index];
  const std::vector<Observation>& list = observations_[index];
  marble.observations = static_cast<int>(list.size());
  const double dz = vision_.marble_radius_m - camera_.mount_height_m;
  std::vector<ObservationResidual> residuals;
  for (const Observation& o : list) {
    const Point2 origin = o.robot.transform({camera_.mount_x_m, 0.0});
    residuals.push_back({origin.x, origin.y, o.robot.theta, o.bearing_rad, o.range_m, dz,
                         o.bearing_sigma_rad, o.range_sigma_m});
  }
  double p[2] = {marble.position.x, marble.position.y};
  ceres::Problem problem;
  for (const ObservationResidual& r : residuals) {
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<ObservationResidual, 2, 2>(new ObservationResidual(r)),
        new ceres::HuberLoss(vision_.robust_loss_scale), p);
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = kMaxIterations;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  options.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  marble.converged = summary.termination_type == ceres::CONVERGENCE;
  if (!std::isfinite(p[0]) || !std::isfinite(p[1])) return;  // keep the previous estimate
  marble.position = {p[0], p[1]};
  // Gauss-Newton normal matrix of the whitened residuals with Huber's weights.
  std::array<double, 4> normal{};
  const double scale2 = vision_.robust_loss_scale * vision_.robust_loss_scale;
  for (const ObservationResidual& r : residuals) {
    using Jet = ceres::Jet<double, 2>;
    const Jet q[2] = {Jet(p[0], 0), Jet(p[1], 1)};
    Jet out[2];
    r(q, out);
    const double s = out[0].a * out[0].a + out[1].a * out[1].a;
    const double weight = s <= scale2 ? 1.0 : std::sqrt(scale2 / s);
    for (int k = 0; k < 2; ++k) {
      normal[0] += weight * out[k].v[0] * out[k].v[0];
      normal[1] += weight * out[k].v[0] * out[k].v[1];
      normal[3] += weight * out[k].v[1] * out[k].v[1];
    }
  }
  normal[2] = normal[1];
  marble.covariance = inverse2(normal);
}

}  // namespace marblebot
