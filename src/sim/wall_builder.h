#pragma once
// Walls for the physics world: the grid's non-free cells merged into few axis-aligned
// rectangles (row runs merged downwards while they keep the same extent). No Box2D here, so
// it is tested on its own.
#include <vector>

#include "marblebot/map/occupancy_grid.h"

namespace marblebot::sim {

/// Cells [col_begin, col_end) x [row_begin, row_end), all not free.
struct CellRect {
  int col_begin = 0;
  int row_begin = 0;
  int col_end = 0;
  int row_end = 0;
};

/// Covers every non-free cell exactly once with rectangles; no free cell is covered.
std::vector<CellRect> mergeBlockedCells(const OccupancyGrid& grid);

}  // namespace marblebot::sim
