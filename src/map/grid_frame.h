#pragma once
// The world <-> cell transform shared by OccupancyGrid and DistanceField (private to the map
// module). Continuous cell coordinates: col grows with world x, row grows with decreasing
// world y (row 0 is the top of the map); (col + 0.5, row + 0.5) is the centre of a cell and the
// grid's lower-left corner (world `origin`) is (0, rows).
#include <climits>
#include <cmath>

#include "marblebot/core/pose.h"
#include "marblebot/map/occupancy_grid.h"

namespace marblebot::map_detail {

/// floor(value) as an int; values beyond the int range (and NaN) land far outside any grid.
inline int floorToCellIndex(double value) {
  constexpr double kLimit = static_cast<double>(INT_MAX / 2);
  if (!(value > -kLimit)) return -INT_MAX / 2;  // also catches NaN
  if (value >= kLimit) return INT_MAX / 2;
  return static_cast<int>(std::floor(value));
}

struct GridFrame {
  double resolution_m = 0.05;  ///< cell side (m)
  Point2 origin{};             ///< world position (m) of the lower-left corner of the grid
  int rows = 0;

  /// World point (m) -> continuous (col, row) in cells.
  void toContinuous(Point2 p, double& col, double& row) const {
    col = (p.x - origin.x) / resolution_m;
    row = rows - (p.y - origin.y) / resolution_m;
  }
  /// World point (m) -> the cell containing it (possibly outside the grid). Cells are
  /// half-open in world terms, [x0, x0 + r) x [y0, y0 + r), so the origin is in the lower-left
  /// cell and a point on a cell line belongs to the cell right of it / above it.
  CellIndex toCell(Point2 p) const {
    const double col = (p.x - origin.x) / resolution_m;
    const double row_from_bottom = (p.y - origin.y) / resolution_m;
    const int row = floorToCellIndex(row_from_bottom);
    return {floorToCellIndex(col), rows - 1 - row};
  }
  /// Centre of a cell in world metres.
  Point2 centre(CellIndex c) const {
    return {origin.x + (c.col + 0.5) * resolution_m,
            origin.y + (rows - c.row - 0.5) * resolution_m};
  }
};

}  // namespace marblebot::map_detail
