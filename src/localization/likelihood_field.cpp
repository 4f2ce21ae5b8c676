#include "likelihood_field.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "marblebot/map/distance_field.h"

namespace marblebot::localization_detail {
namespace {

// Cells of "wall" around the inverted grid, so that the depth of the map's outer walls counts
// the outside as wall too.
constexpr int kDepthPadCells = 16;

}  // namespace

std::vector<double> signedCentreDistances(const OccupancyGrid& grid, const DistanceField& to_wall) {
  const int cols = grid.cols(), rows = grid.rows();
  const int p = kDepthPadCells;
  const double res = grid.resolution();
  // Depth inside walls: the distance field of the inverted grid (free <-> not free), padded.
  OccupancyGrid inverted(cols + 2 * p, rows + 2 * p, res,
                         {grid.origin().x - p * res, grid.origin().y - p * res}, CellState::kFree);
  for (int row = 0; row < rows; ++row)
    for (int col = 0; col < cols; ++col)
      if (grid.isFree({col, row})) inverted.set({col + p, row + p}, CellState::kOccupied);
  const DistanceField to_free(inverted);
  std::vector<double> signed_distance(static_cast<std::size_t>(cols) * rows);
  for (int row = 0; row < rows; ++row) {
    const int grid_row = rows - 1 - row;  // the grid's row 0 is the top
    for (int col = 0; col < cols; ++col)
      signed_distance[static_cast<std::size_t>(row) * cols + col] =
          grid.isFree({col, grid_row}) ? to_wall.at({col, grid_row})
                                       : -to_free.at({col + p, grid_row + p});
  }
  return signed_distance;
}

double beamLogLikelihood(double d, double sigma, double z_hit, double z_rand) {
  const double a = d * d / (2.0 * sigma * sigma);
  if (z_rand == 0.0) return std::log(z_hit) - a;
  return std::log(z_hit * std::exp(-a) + z_rand);
}

LikelihoodField::LikelihoodField(const OccupancyGrid& grid, const std::vector<double>& centre,
                                 double sigma_hit_m, double z_hit, double z_rand)
    : cols_(grid.cols()),
      rows_(grid.rows()),
      origin_x_(grid.origin().x),
      origin_y_(grid.origin().y),
      inverse_resolution_(1.0 / grid.resolution()),
      // log(0) = -inf when z_rand is 0: such beams then veto a particle, by the user's choice.
      outside_log_likelihood_(std::log(z_rand)),
      outside_log_likelihood_f_(static_cast<float>(outside_log_likelihood_)) {
  const std::size_t cells = static_cast<std::size_t>(cols_) * static_cast<std::size_t>(rows_);
  if (cells == 0) {
    cols_ = rows_ = 0;
    return;
  }
  free_.resize(cells);
  for (int row = 0; row < rows_; ++row)
    for (int col = 0; col < cols_; ++col)
      free_[static_cast<std::size_t>(row) * cols_ + col] = grid.isFree({col, rows_ - 1 - row});
  const double outside = -0.5 * grid.resolution();  // beyond the grid: wall, half a cell deep
  auto at = [&](int col, int row) {
    if (col < 0 || row < 0 || col >= cols_ || row >= rows_) return outside;
    return centre[static_cast<std::size_t>(row) * cols_ + col];
  };
  const int stride = cols_ + 1;
  corner_log_likelihood_.resize(static_cast<std::size_t>(stride) * (rows_ + 1));
  for (int row = 0; row <= rows_; ++row)
    for (int col = 0; col <= cols_; ++col) {
      // Corner (col, row) touches cells col-1..col, row-1..row.
      const double d =
          0.25 * (at(col - 1, row - 1) + at(col, row - 1) + at(col - 1, row) + at(col, row));
      corner_log_likelihood_[static_cast<std::size_t>(row) * stride + col] =
          static_cast<float>(beamLogLikelihood(std::abs(d), sigma_hit_m, z_hit, z_rand));
    }
}

}  // namespace marblebot::localization_detail
