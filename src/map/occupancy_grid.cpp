#include "marblebot/map/occupancy_grid.h"

#include <algorithm>
#include <cmath>

#include "grid_frame.h"
#include "marblebot/core/error.h"

namespace marblebot {

namespace {
map_detail::GridFrame frameOf(const OccupancyGrid& grid) {
  return {grid.resolution(), grid.origin(), grid.rows()};
}
}  // namespace

OccupancyGrid::OccupancyGrid(int cols, int rows, double resolution_m, Point2 origin, CellState fill)
    : cols_(cols), rows_(rows), resolution_(resolution_m), origin_(origin) {
  MB_ASSERT(cols >= 0 && rows >= 0, "grid size must not be negative");
  MB_ASSERT(std::isfinite(resolution_m) && resolution_m > 0.0,
            "grid resolution must be finite and > 0");
  MB_ASSERT(std::isfinite(origin.x) && std::isfinite(origin.y), "grid origin must be finite");
  cells_.assign(static_cast<std::size_t>(cols) * static_cast<std::size_t>(rows), fill);
}

CellIndex OccupancyGrid::worldToCell(Point2 p) const {
  return frameOf(*this).toCell(p);
}

Point2 OccupancyGrid::cellCentre(CellIndex c) const {
  return frameOf(*this).centre(c);
}

void OccupancyGrid::worldToContinuous(Point2 p, double& col, double& row) const {
  frameOf(*this).toContinuous(p, col, row);
}

int OccupancyGrid::freeCellCount() const {
  return static_cast<int>(std::count(cells_.begin(), cells_.end(), CellState::kFree));
}

GlassMask::GlassMask(int cols, int rows) : cols_(cols), rows_(rows) {
  MB_ASSERT(cols >= 0 && rows >= 0, "glass mask size must not be negative");
  cells_.assign(static_cast<std::size_t>(cols) * static_cast<std::size_t>(rows), 0);
}

void GlassMask::setGlass(CellIndex c) {
  MB_ASSERT(c.col >= 0 && c.row >= 0 && c.col < cols_ && c.row < rows_,
            "glass cell outside the mask");
  std::uint8_t& cell = cells_[index(c)];
  glass_cells_ += cell == 0;
  cell = 1;
}

OccupancyGrid withoutGlass(const OccupancyGrid& grid, const GlassMask& glass) {
  if (glass.empty()) return grid;
  MB_ASSERT(glass.cols() == grid.cols() && glass.rows() == grid.rows(),
            "glass mask and grid differ in size");
  OccupancyGrid seen = grid;
  for (int row = 0; row < grid.rows(); ++row)
    for (int col = 0; col < grid.cols(); ++col)
      if (glass.isGlass({col, row})) seen.set({col, row}, CellState::kFree);
  return seen;
}

}  // namespace marblebot
