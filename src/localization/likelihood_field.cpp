#include "likelihood_field.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "marblebot/map/distance_field.h"

namespace marblebot::localization_detail {

LikelihoodField::LikelihoodField(const OccupancyGrid& grid, double sigma_hit_m, double z_hit,
                                 double z_rand)
    : cols_(grid.cols()),
      rows_(grid.rows()),
      origin_x_(grid.origin().x),
      origin_y_(grid.origin().y),
      inverse_resolution_(1.0 / grid.resolution()),
      // log(0) = -inf when z_rand is 0: such beams then veto a particle, by the user's choice.
      outside_log_likelihood_(std::log(z_rand)) {
  const std::size_t cells = static_cast<std::size_t>(cols_) * static_cast<std::size_t>(rows_);
  log_likelihood_.assign(cells, static_cast<float>(outside_log_likelihood_));
  free_.assign(cells, 0);
  if (cells == 0) return;
  const DistanceField field(grid);
  const double half_cell = 0.5 * grid.resolution();
  for (int row = 0; row < rows_; ++row) {
    const int grid_row = rows_ - 1 - row;  // the grid's row 0 is the top
    for (int col = 0; col < cols_; ++col) {
      const bool free = grid.isFree({col, grid_row});
      const double d = free ? std::max(0.0, field.at({col, grid_row}) - half_cell) : 0.0;
      const double p = z_hit * std::exp(-d * d / (2.0 * sigma_hit_m * sigma_hit_m)) + z_rand;
      const std::size_t i = static_cast<std::size_t>(row) * cols_ + col;
      log_likelihood_[i] = static_cast<float>(std::log(p));
      free_[i] = free ? 1 : 0;
    }
  }
}

double LikelihoodField::logLikelihoodAt(double wx, double wy) const {
  const double fx = (wx - origin_x_) * inverse_resolution_;
  const double fy = (wy - origin_y_) * inverse_resolution_;
  if (!(fx >= 0.0 && fy >= 0.0 && fx < cols_ && fy < rows_)) return outside_log_likelihood_;
  return log_likelihood_[static_cast<std::size_t>(fy) * cols_ + static_cast<std::size_t>(fx)];
}

}  // namespace marblebot::localization_detail
