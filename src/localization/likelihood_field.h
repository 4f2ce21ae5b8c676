#pragma once
// Likelihood-field range model (Thrun, Burgard, Fox, Probabilistic Robotics, ch. 6.4, table
// 6.3), precomputed per cell as a log-likelihood table:
//   log p(z | endpoint in cell) = log(z_hit * exp(-d^2 / (2 sigma_hit^2)) + z_rand)
// with d the distance (m) from the cell's centre to the nearest non-free cell's edge, i.e. the
// map's distance field (centre to centre) less half a cell, so an endpoint on a wall's surface
// scores d = 0 whichever of the two cells it falls in. The Gaussian is left unnormalised (the
// filter normalises weights; z_rand is then the floor of a beam's likelihood relative to a
// perfect hit). Endpoints outside the grid score as random measurements, log(z_rand).
// Internal to the localization module.
#include <cmath>
#include <cstdint>
#include <vector>

#include "marblebot/map/occupancy_grid.h"

namespace marblebot::localization_detail {

class LikelihoodField {
 public:
  LikelihoodField(const OccupancyGrid& grid, double sigma_hit_m, double z_hit, double z_rand);

  /// Sum of the log-likelihoods of `count` beam endpoints given in the robot frame (ex, ey, m)
  /// for a robot at (x, y, theta) in the map frame. A pose whose centre is not in a free cell
  /// explains no beam: count * log(z_rand).
  double scoreScan(const float* ex, const float* ey, int count, double x, double y,
                   double theta) const {
    if (!isFreeWorld(x, y)) return count * outside_log_likelihood_;
    const float c = static_cast<float>(std::cos(theta)), s = static_cast<float>(std::sin(theta));
    // Continuous cell coordinates of the robot, shifted by kPad so that truncation floors for
    // every endpoint within kPad cells of the grid (and further ones land outside anyway).
    const float px = static_cast<float>((x - origin_x_) * inverse_resolution_) + kPad;
    const float py = static_cast<float>((y - origin_y_) * inverse_resolution_) + kPad;
    const float k = static_cast<float>(inverse_resolution_);
    const float* table = log_likelihood_.data();
    double sum = 0.0;
    for (int b = 0; b < count; ++b) {
      const float fx = px + k * (c * ex[b] - s * ey[b]);
      const float fy = py + k * (s * ex[b] + c * ey[b]);
      const int col = static_cast<int>(fx) - kPadInt;
      const int row = static_cast<int>(fy) - kPadInt;  // from the bottom
      if (static_cast<unsigned>(col) < static_cast<unsigned>(cols_) &&
          static_cast<unsigned>(row) < static_cast<unsigned>(rows_))
        sum += table[static_cast<std::size_t>(row) * cols_ + col];
      else
        sum += outside_log_likelihood_;
    }
    return sum;
  }

  /// Log-likelihood of one endpoint at a world point (m).
  double logLikelihoodAt(double wx, double wy) const;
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
  int cols_ = 0;
  int rows_ = 0;
  double origin_x_ = 0.0, origin_y_ = 0.0;
  double inverse_resolution_ = 20.0;
  double outside_log_likelihood_ = 0.0;
  std::vector<float> log_likelihood_;  ///< rows from the bottom (world y up), cols_ per row
  std::vector<std::uint8_t> free_;     ///< same layout: 1 for free cells
};

}  // namespace marblebot::localization_detail
