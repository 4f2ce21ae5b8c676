#pragma once
// Likelihood-field range model (Thrun, Burgard, Fox, Probabilistic Robotics, ch. 6.4, table
// 6.3): a beam endpoint at distance d (m) from the nearest wall surface scores
//   log p(z | endpoint) = log(z_hit * exp(-d^2 / (2 sigma_hit^2)) + z_rand).
// The Gaussian is left unnormalised (the filter normalises weights; z_rand is then the floor of
// a beam's likelihood relative to a perfect hit). Endpoints outside the grid score as random
// measurements, log(z_rand).
//
// Two departures from the textbook's per-cell table, both measured on bigworld (issue #5):
//  - d is the distance to the free / non-free boundary on both sides of it, so an endpoint
//    INSIDE a wall scores by its depth. With d = 0 for every non-free cell (the textbook's, and
//    AMCL's, table) a 0.1-0.15 m thick wall, or a solid block, scores all endpoints inside it as
//    perfect hits: the pose is then free to slide towards the walls by their thickness, which was
//    most of the tracking error (RMSE 0.05-0.07 m whatever the particle count or beam weight).
//  - The log-likelihood is tabulated at cell CORNERS and interpolated bilinearly at the endpoint,
//    so the score is continuous in the pose (not flat within a 0.05 m cell) and peaks on the wall
//    surface, where the corners lie.
// The distance at a corner is |mean of the signed distances at the centres of its 4 cells|: at a
// free centre the map's distance field (exact, to the nearest wall surface), at a non-free centre
// minus the distance to the nearest free square. Both are +-half a cell next to the boundary, so
// corners on a straight wall's surface get d = 0.
// Cells outside the grid count as wall, half a cell deep (the simulator closes the map there).
// Internal to the localization module.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "marblebot/map/distance_field.h"
#include "marblebot/map/occupancy_grid.h"

namespace marblebot::localization_detail {

/// log(z_hit * exp(-d^2 / (2 sigma^2)) + z_rand) for an endpoint d (m) from a wall surface (in
/// the log domain when z_rand is 0, so that a far endpoint stays finite).
double beamLogLikelihood(double d, double sigma, double z_hit, double z_rand);

/// Signed distance (m) at each cell centre, rows from the bottom: > 0 free (the map's exact
/// distance field `to_wall`), < 0 inside walls (the depth to the nearest free square).
std::vector<double> signedCentreDistances(const OccupancyGrid& grid, const DistanceField& to_wall);

class LikelihoodField {
 public:
  /// `signed_centre`: signedCentreDistances(grid, field) (shared by the fields of one map).
  LikelihoodField(const OccupancyGrid& grid, const std::vector<double>& signed_centre,
                  double sigma_hit_m, double z_hit, double z_rand);

  /// Sum of the log-likelihoods of `count` beam endpoints given in the robot frame (ex, ey, m)
  /// for a robot at (x, y, theta) in the map frame. A pose whose centre is not in a free cell
  /// explains no beam: count * log(z_rand).
  double scoreScan(const float* ex, const float* ey, int count, double x, double y,
                   double theta) const {
    if (!isFreeWorld(x, y)) return count * outside_log_likelihood_;
    const float c = static_cast<float>(std::cos(theta)), s = static_cast<float>(std::sin(theta));
    // Continuous coordinates on the lattice of cell corners (cell units; the grid's lower left
    // corner at 0), shifted by kPad so that truncation floors for every endpoint within kPad cells
    // of the grid (and further ones land outside anyway).
    const float px = static_cast<float>((x - origin_x_) * inverse_resolution_) + kPad;
    const float py = static_cast<float>((y - origin_y_) * inverse_resolution_) + kPad;
    const float k = static_cast<float>(inverse_resolution_);
    const Lookup lookup = makeLookup();
    float sum = 0.0F;  // 60-200 terms of order 1: float is ample, and faster
    for (int b = 0; b < count; ++b) {
      const float fx = px + k * (c * ex[b] - s * ey[b]);
      const float fy = py + k * (s * ex[b] + c * ey[b]);
      sum += lookup(fx, fy);
    }
    return static_cast<double>(sum);
  }

  /// Beams (as in scoreScan) whose endpoint scores above `min_log_likelihood`, i.e. lies closer
  /// to a wall surface than the distance that threshold stands for.
  int countAbove(const float* ex, const float* ey, int count, double x, double y, double theta,
                 float min_log_likelihood) const {
    if (!isFreeWorld(x, y)) return 0;
    const float c = static_cast<float>(std::cos(theta)), s = static_cast<float>(std::sin(theta));
    const float px = static_cast<float>((x - origin_x_) * inverse_resolution_) + kPad;
    const float py = static_cast<float>((y - origin_y_) * inverse_resolution_) + kPad;
    const float k = static_cast<float>(inverse_resolution_);
    const Lookup lookup = makeLookup();
    int above = 0;
    for (int b = 0; b < count; ++b)
      above += lookup(px + k * (c * ex[b] - s * ey[b]), py + k * (s * ex[b] + c * ey[b])) >
               min_log_likelihood;
    return above;
  }

  /// Log-likelihood of one endpoint at a world point (m).
  double logLikelihoodAt(double wx, double wy) const {
    const float fx = static_cast<float>((wx - origin_x_) * inverse_resolution_ + kPad);
    const float fy = static_cast<float>((wy - origin_y_) * inverse_resolution_ + kPad);
    if (!(std::isfinite(fx) && std::isfinite(fy))) return outside_log_likelihood_;
    return makeLookup()(fx, fy);
  }
  bool isFreeWorld(double x, double y) const {
    const double fx = (x - origin_x_) * inverse_resolution_;
    const double fy = (y - origin_y_) * inverse_resolution_;
    if (!(fx >= 0.0 && fy >= 0.0 && fx < cols_ && fy < rows_)) return false;
    return free_[static_cast<std::size_t>(fy) * cols_ + static_cast<std::size_t>(fx)] != 0;
  }
  double outsideLogLikelihood() const { return outside_log_likelihood_; }

 private:
  static constexpr float kPad = 4096.0F;
  static constexpr int kPadInt = 4096;

  // The per-endpoint lookup with the field's constants in locals (so that the compiler keeps
  // them in registers across a scan). (fx, fy): padded corner-lattice coordinates as in
  // scoreScan. Endpoints outside the grid are random measurements.
  struct Lookup {
    const float* corners;
    int stride;  ///< corners per row, cols + 1
    unsigned cols, rows;
    float outside;
    float operator()(float fx, float fy) const {
      const int col = static_cast<int>(fx) - kPadInt;
      const int row = static_cast<int>(fy) - kPadInt;  // from the bottom
      if (!(static_cast<unsigned>(col) < cols && static_cast<unsigned>(row) < rows)) return outside;
      const float tx = fx - static_cast<float>(col + kPadInt);
      const float ty = fy - static_cast<float>(row + kPadInt);
      const float* r0 = corners + static_cast<std::ptrdiff_t>(row) * stride + col;
      const float* r1 = r0 + stride;
      const float bottom = r0[0] + tx * (r0[1] - r0[0]);
      const float top = r1[0] + tx * (r1[1] - r1[0]);
      return bottom + ty * (top - bottom);
    }
  };
  Lookup makeLookup() const {
    return {corner_log_likelihood_.data(), cols_ + 1, static_cast<unsigned>(cols_),
            static_cast<unsigned>(rows_), outside_log_likelihood_f_};
  }

  int cols_ = 0;
  int rows_ = 0;
  double origin_x_ = 0.0, origin_y_ = 0.0;
  double inverse_resolution_ = 20.0;
  double outside_log_likelihood_ = 0.0;
  float outside_log_likelihood_f_ = 0.0F;
  /// log p at the cell corners, (rows_ + 1) rows from the bottom (world y up) of cols_ + 1.
  std::vector<float> corner_log_likelihood_;
  std::vector<std::uint8_t> free_;  ///< per cell, rows from the bottom: 1 for free cells
};

}  // namespace marblebot::localization_detail
