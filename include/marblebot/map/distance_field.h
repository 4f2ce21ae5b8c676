#pragma once
// Euclidean distance (m) from each cell centre to the nearest cell that is not free, the area
// outside the grid counting as not free. Used for clearance checks, start poses, marble
// spawning, the likelihood field and planning.
#include <vector>

#include "marblebot/map/occupancy_grid.h"

namespace marblebot {

class DistanceField {
 public:
  DistanceField() = default;
  explicit DistanceField(const OccupancyGrid& grid);

  int cols() const { return cols_; }
  int rows() const { return rows_; }
  /// Distance (m) at a cell; 0 for non-free cells and outside the grid.
  double at(CellIndex c) const;
  /// Distance (m) at a world point, from the cell containing it (0 outside the grid).
  double atWorld(Point2 p) const;
  double maxDistance() const { return max_distance_; }

 private:
  const OccupancyGrid* grid_ = nullptr;
  int cols_ = 0;
  int rows_ = 0;
  std::vector<float> distance_m_;
  double max_distance_ = 0.0;
  double resolution_ = 0.05;
  Point2 origin_{};
};

}  // namespace marblebot
