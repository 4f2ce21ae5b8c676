#include "wall_builder.h"

#include <gtest/gtest.h>

#include <vector>

#include "marblebot/core/random.h"

namespace marblebot::sim {
namespace {

// Paints the rectangles and checks that they cover exactly the blocked cells, once each.
void expectExactCover(const OccupancyGrid& grid, const std::vector<CellRect>& rects) {
  std::vector<int> cover(static_cast<std::size_t>(grid.cols()) * grid.rows(), 0);
  for (const CellRect& r : rects)
    for (int row = r.row_begin; row < r.row_end; ++row)
      for (int col = r.col_begin; col < r.col_end; ++col) ++cover[row * grid.cols() + col];
  for (int row = 0; row < grid.rows(); ++row)
    for (int col = 0; col < grid.cols(); ++col) {
      const int expected = grid.isFree({col, row}) ? 0 : 1;
      ASSERT_EQ(cover[row * grid.cols() + col], expected) << "cell " << col << "," << row;
    }
}

TEST(MergeBlockedCells, RandomGridsAreCoveredExactly) {
  RandomStream random(11);
  for (int trial = 0; trial < 20; ++trial) {
    OccupancyGrid grid(37, 23, 0.1, {0, 0});
    for (int row = 0; row < grid.rows(); ++row)
      for (int col = 0; col < grid.cols(); ++col) {
        const double u = random.uniform01();
        if (u < 0.3)
          grid.set({col, row}, CellState::kOccupied);
        else if (u < 0.35)
          grid.set({col, row}, CellState::kUnknown);
      }
    expectExactCover(grid, mergeBlockedCells(grid));
  }
}

TEST(MergeBlockedCells, AWallRectangleIsOneBox) {
  OccupancyGrid grid(50, 40, 0.05, {0, 0});
  for (int row = 10; row < 30; ++row)
    for (int col = 5; col < 9; ++col) grid.set({col, row}, CellState::kOccupied);
  const auto rects = mergeBlockedCells(grid);
  ASSERT_EQ(rects.size(), 1u);
  EXPECT_EQ(rects[0].col_begin, 5);
  EXPECT_EQ(rects[0].col_end, 9);
  EXPECT_EQ(rects[0].row_begin, 10);
  EXPECT_EQ(rects[0].row_end, 30);
}

}  // namespace
}  // namespace marblebot::sim
