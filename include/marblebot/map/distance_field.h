#pragma once
// Euclidean distance (m) from each free cell's centre to the centre of the nearest cell that is
// not free, the area outside the grid counting as not free. So a free cell next to a wall (or
// to the grid's edge) has distance = resolution, and non-free cells have 0. Used for clearance
// checks, start poses, marble spawning, the likelihood field and planning.
// The field copies the grid's geometry and keeps no reference to the grid.
#include <vector>

#include "marblebot/map/occupancy_grid.h"

namespace marblebot {

class DistanceField {
 public:
  DistanceField() = default;
  /// Exact Euclidean distance transform of the grid (OpenCV, Felzenszwalb's algorithm).
  explicit DistanceField(const OccupancyGrid& grid);

  int cols() const { return cols_; }
  int rows() const { return rows_; }
  /// Distance (m) at a cell; 0 for non-free cells and outside the grid.
  double at(CellIndex c) const;
  /// Distance (m) at a world point, from the cell containing it (0 outside the grid).
  double atWorld(Point2 p) const;
  /// Largest distance (m) over the grid; 0 when no cell is free.
  double maxDistance() const { return max_distance_; }

 private:
  int cols_ = 0;
  int rows_ = 0;
  std::vector<float> distance_m_;  ///< row-major, m
  double max_distance_ = 0.0;
  double resolution_ = 0.05;  ///< of the grid, m per cell
  Point2 origin_{};           ///< of the grid, world m
};

}  // namespace marblebot
