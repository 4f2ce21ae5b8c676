// World <-> cell transforms checked against hand computations on the map_server conventions:
// row 0 is the top of the map, origin is the lower-left corner of the lower-left cell.
#include "marblebot/map/occupancy_grid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace marblebot {
namespace {

// origin (-2, 3), 0.5 m cells, 4 cols x 3 rows: x spans [-2, 0], y spans [3, 4.5].
OccupancyGrid handGrid() {
  return OccupancyGrid(4, 3, 0.5, {-2.0, 3.0});
}

TEST(OccupancyGridTest, SizeAndExtent) {
  const OccupancyGrid grid = handGrid();
  EXPECT_EQ(grid.cols(), 4);
  EXPECT_EQ(grid.rows(), 3);
  EXPECT_DOUBLE_EQ(grid.widthMetres(), 2.0);
  EXPECT_DOUBLE_EQ(grid.heightMetres(), 1.5);
  EXPECT_EQ(grid.cells().size(), 12u);
}

TEST(OccupancyGridTest, CellCentresMatchHandComputation) {
  const OccupancyGrid grid = handGrid();
  // Top-left cell: x = -2 + 0.25, y = 4.5 - 0.25.
  EXPECT_DOUBLE_EQ(grid.cellCentre({0, 0}).x, -1.75);
  EXPECT_DOUBLE_EQ(grid.cellCentre({0, 0}).y, 4.25);
  // Bottom-right cell: x = 0 - 0.25, y = 3 + 0.25.
  EXPECT_DOUBLE_EQ(grid.cellCentre({3, 2}).x, -0.25);
  EXPECT_DOUBLE_EQ(grid.cellCentre({3, 2}).y, 3.25);
  // Bottom-left cell (the one whose lower-left corner is the origin).
  EXPECT_DOUBLE_EQ(grid.cellCentre({0, 2}).x, -1.75);
  EXPECT_DOUBLE_EQ(grid.cellCentre({0, 2}).y, 3.25);
}

TEST(OccupancyGridTest, WorldToCellMatchesHandComputation) {
  const OccupancyGrid grid = handGrid();
  EXPECT_EQ(grid.worldToCell({-1.75, 4.25}), (CellIndex{0, 0}));
  EXPECT_EQ(grid.worldToCell({-1.99, 3.01}), (CellIndex{0, 2}));  // just inside the origin corner
  EXPECT_EQ(grid.worldToCell({-0.01, 4.49}), (CellIndex{3, 0}));  // just inside the top-right
  EXPECT_EQ(grid.worldToCell({-1.2, 3.6}), (CellIndex{1, 1}));
  // Cells are [x0, x0 + r) x [y0, y0 + r): the origin corner is in the lower-left cell and a
  // point on a cell line belongs to the cell right of it (x) and above it (y).
  EXPECT_EQ(grid.worldToCell({-2.0, 3.0}), (CellIndex{0, 2}));
  EXPECT_EQ(grid.worldToCell({-1.5, 4.0}), (CellIndex{1, 0}));
  EXPECT_EQ(grid.worldToCell({-1.5, 3.5}), (CellIndex{1, 1}));
  // Outside on each side.
  EXPECT_FALSE(grid.contains(grid.worldToCell({-2.01, 3.5})));
  EXPECT_FALSE(grid.contains(grid.worldToCell({0.0, 3.5})));
  EXPECT_FALSE(grid.contains(grid.worldToCell({-1.0, 2.99})));
  EXPECT_FALSE(grid.contains(grid.worldToCell({-1.0, 4.5})));
}

TEST(OccupancyGridTest, WorldToContinuousMatchesHandComputation) {
  const OccupancyGrid grid = handGrid();
  double col = 0.0, row = 0.0;
  grid.worldToContinuous({-2.0, 3.0}, col, row);  // origin = lower-left corner
  EXPECT_DOUBLE_EQ(col, 0.0);
  EXPECT_DOUBLE_EQ(row, 3.0);
  grid.worldToContinuous({0.0, 4.5}, col, row);  // upper-right corner
  EXPECT_DOUBLE_EQ(col, 4.0);
  EXPECT_DOUBLE_EQ(row, 0.0);
  grid.worldToContinuous({-1.75, 4.25}, col, row);  // centre of (0, 0)
  EXPECT_DOUBLE_EQ(col, 0.5);
  EXPECT_DOUBLE_EQ(row, 0.5);
}

TEST(OccupancyGridTest, CentreRoundTripsForEveryCell) {
  const OccupancyGrid grid(7, 5, 0.05, {10.0, -3.0});
  for (int row = 0; row < grid.rows(); ++row) {
    for (int col = 0; col < grid.cols(); ++col) {
      EXPECT_EQ(grid.worldToCell(grid.cellCentre({col, row})), (CellIndex{col, row}));
    }
  }
}

TEST(OccupancyGridTest, FarAndNonFinitePointsAreOutside) {
  const OccupancyGrid grid = handGrid();
  EXPECT_FALSE(grid.contains(grid.worldToCell({1e300, -1e300})));
  EXPECT_FALSE(grid.contains(grid.worldToCell({std::numeric_limits<double>::quiet_NaN(), 3.5})));
  EXPECT_FALSE(grid.isFree(grid.worldToCell({1e300, 3.5})));
}

TEST(OccupancyGridTest, FillSetAndFreeCellCount) {
  OccupancyGrid grid(4, 3, 0.5, {0.0, 0.0}, CellState::kUnknown);
  EXPECT_EQ(grid.freeCellCount(), 0);
  grid.set({1, 2}, CellState::kFree);
  grid.set({3, 0}, CellState::kFree);
  grid.set({0, 0}, CellState::kOccupied);
  EXPECT_EQ(grid.freeCellCount(), 2);
  EXPECT_EQ(grid.at({1, 2}), CellState::kFree);
  EXPECT_EQ(grid.at({0, 0}), CellState::kOccupied);
  EXPECT_EQ(grid.at({2, 1}), CellState::kUnknown);
  EXPECT_TRUE(grid.isFree({3, 0}));
  EXPECT_FALSE(grid.isFree({2, 1}));   // unknown is not free
  EXPECT_FALSE(grid.isFree({4, 0}));   // outside
  EXPECT_FALSE(grid.isFree({0, -1}));  // outside
  // Row-major storage: (col 1, row 2) is element 2 * 4 + 1.
  EXPECT_EQ(grid.cells()[9], CellState::kFree);
  EXPECT_EQ(OccupancyGrid(3, 2, 1.0, {}).freeCellCount(), 6);
}

}  // namespace
}  // namespace marblebot
