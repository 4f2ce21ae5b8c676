#include "marblebot/map/distance_field.h"

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "grid_frame.h"
#include "marblebot/core/error.h"

namespace marblebot {

namespace {

/// The grid as an 8-bit image with one extra non-free ring around it: 255 for free cells,
/// 0 for everything else (cv::distanceTransform measures the distance to the nearest 0).
/// The ring holds, for every inside cell, its nearest outside cell, so it stands in for the
/// whole (non-free) outside of the grid.
cv::Mat paddedFreeMask(const OccupancyGrid& grid) {
  cv::Mat mask(grid.rows() + 2, grid.cols() + 2, CV_8UC1, cv::Scalar(0));
  for (int row = 0; row < grid.rows(); ++row) {
    auto* out = mask.ptr<std::uint8_t>(row + 1) + 1;
    for (int col = 0; col < grid.cols(); ++col) {
      out[col] = grid.at({col, row}) == CellState::kFree ? 255 : 0;
    }
  }
  return mask;
}

}  // namespace

DistanceField::DistanceField(const OccupancyGrid& grid)
    : cols_(grid.cols()),
      rows_(grid.rows()),
      resolution_(grid.resolution()),
      origin_(grid.origin()) {
  distance_m_.assign(static_cast<std::size_t>(cols_) * static_cast<std::size_t>(rows_), 0.0F);
  if (cols_ == 0 || rows_ == 0) return;

  cv::Mat distance_cells;  // CV_32F, in cells, centre to centre
  cv::distanceTransform(paddedFreeMask(grid), distance_cells, cv::DIST_L2, cv::DIST_MASK_PRECISE,
                        CV_32F);
  MB_ASSERT(distance_cells.type() == CV_32FC1, "distanceTransform must return CV_32FC1");

  const auto resolution = static_cast<float>(resolution_);
  float max_distance = 0.0F;
  for (int row = 0; row < rows_; ++row) {
    const float* in = distance_cells.ptr<float>(row + 1) + 1;
    float* out = distance_m_.data() + static_cast<std::size_t>(row) * cols_;
    for (int col = 0; col < cols_; ++col) {
      out[col] = in[col] * resolution;
      max_distance = std::max(max_distance, out[col]);
    }
  }
  max_distance_ = max_distance;
}

double DistanceField::at(CellIndex c) const {
  if (c.col < 0 || c.row < 0 || c.col >= cols_ || c.row >= rows_) return 0.0;
  return distance_m_[static_cast<std::size_t>(c.row) * cols_ + c.col];
}

double DistanceField::atWorld(Point2 p) const {
  return at(map_detail::GridFrame{resolution_, origin_, rows_}.toCell(p));
}

}  // namespace marblebot
