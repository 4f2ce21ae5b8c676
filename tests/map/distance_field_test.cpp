// DistanceField against a brute-force search over all cells: the distance from a free cell's
// centre to the nearest non-free cell centre, the outside of the grid counting as non-free.
#include "marblebot/map/distance_field.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace marblebot {
namespace {

/// A grid with about `wall_percent` % non-free cells (occupied or unknown), fixed seed.
OccupancyGrid randomGrid(int cols, int rows, double resolution_m, unsigned seed,
                         unsigned wall_percent, bool walled_border) {
  OccupancyGrid grid(cols, rows, resolution_m, {0.7, -1.3});
  std::mt19937 rng(seed);
  for (int row = 0; row < rows; ++row) {
    for (int col = 0; col < cols; ++col) {
      const unsigned draw = rng() % 100;
      CellState state = CellState::kFree;
      if (draw < wall_percent / 2)
        state = CellState::kUnknown;
      else if (draw < wall_percent)
        state = CellState::kOccupied;
      const bool border = col == 0 || row == 0 || col == cols - 1 || row == rows - 1;
      if (walled_border && border) state = CellState::kOccupied;
      grid.set({col, row}, state);
    }
  }
  return grid;
}

/// Brute force (m): nearest non-free cell centre, or the nearest cell just outside the grid,
/// which for cell (c, r) is min(c + 1, cols - c, r + 1, rows - r) cells away.
double bruteForceDistance(const OccupancyGrid& grid, int col, int row) {
  if (grid.at({col, row}) != CellState::kFree) return 0.0;
  double best_cells = std::min({col + 1, grid.cols() - col, row + 1, grid.rows() - row});
  for (int r = 0; r < grid.rows(); ++r) {
    for (int c = 0; c < grid.cols(); ++c) {
      if (grid.at({c, r}) == CellState::kFree) continue;
      best_cells = std::min(best_cells, std::hypot(double(c - col), double(r - row)));
    }
  }
  return best_cells * grid.resolution();
}

void expectMatchesBruteForce(const OccupancyGrid& grid) {
  const DistanceField field(grid);
  ASSERT_EQ(field.cols(), grid.cols());
  ASSERT_EQ(field.rows(), grid.rows());
  double max_expected = 0.0;
  for (int row = 0; row < grid.rows(); ++row) {
    for (int col = 0; col < grid.cols(); ++col) {
      const double expected = bruteForceDistance(grid, col, row);
      max_expected = std::max(max_expected, expected);
      EXPECT_NEAR(field.at({col, row}), expected, 1e-6 * std::max(1.0, expected))
          << "cell (" << col << ", " << row << ")";
    }
  }
  EXPECT_NEAR(field.maxDistance(), max_expected, 1e-6 * std::max(1.0, max_expected));
}

TEST(DistanceFieldTest, MatchesBruteForceWithWalledBorder) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    SCOPED_TRACE(seed);
    expectMatchesBruteForce(randomGrid(23, 17, 0.05, seed, 12, true));
  }
}

TEST(DistanceFieldTest, MatchesBruteForceWithoutBorderWalls) {
  // Sparse obstacles, so the outside of the grid is often the nearest non-free area.
  for (unsigned seed = 11; seed <= 15; ++seed) {
    SCOPED_TRACE(seed);
    expectMatchesBruteForce(randomGrid(29, 19, 0.25, seed, 3, false));
  }
}

TEST(DistanceFieldTest, OutsideCountsAsWall) {
  // All free, 5 x 3, 1 m cells: distance is the number of cells to the edge, centre to centre.
  const OccupancyGrid grid(5, 3, 1.0, {});
  const DistanceField field(grid);
  EXPECT_DOUBLE_EQ(field.at({0, 0}), 1.0);
  EXPECT_DOUBLE_EQ(field.at({2, 1}), 2.0);
  EXPECT_DOUBLE_EQ(field.at({4, 1}), 1.0);
  EXPECT_DOUBLE_EQ(field.maxDistance(), 2.0);
  const DistanceField single(OccupancyGrid(1, 1, 0.1, {}));
  EXPECT_NEAR(single.at({0, 0}), 0.1, 1e-7);
}

TEST(DistanceFieldTest, CellNextToAWallIsOneResolutionAway) {
  OccupancyGrid grid(9, 9, 0.1, {});
  grid.set({4, 4}, CellState::kOccupied);
  const DistanceField field(grid);
  EXPECT_DOUBLE_EQ(field.at({4, 4}), 0.0);
  EXPECT_NEAR(field.at({5, 4}), 0.1, 1e-7);
  EXPECT_NEAR(field.at({5, 5}), 0.1 * std::sqrt(2.0), 1e-7);
  EXPECT_NEAR(field.at({6, 5}), 0.1 * std::sqrt(5.0), 1e-7);
}

TEST(DistanceFieldTest, UnknownIsNotFree) {
  OccupancyGrid grid(3, 1, 1.0, {}, CellState::kUnknown);
  grid.set({0, 0}, CellState::kFree);
  const DistanceField field(grid);
  EXPECT_DOUBLE_EQ(field.at({0, 0}), 1.0);
  EXPECT_DOUBLE_EQ(field.at({1, 0}), 0.0);
}

TEST(DistanceFieldTest, AtWorldUsesTheContainingCellAndIsZeroOutside) {
  // origin (-2, 3), 0.5 m cells, 4 x 3, all free: (col 1, row 1) has distance 2 cells = 1 m.
  const OccupancyGrid grid(4, 3, 0.5, {-2.0, 3.0});
  const DistanceField field(grid);
  EXPECT_DOUBLE_EQ(field.atWorld({-1.25, 3.75}), 1.0);  // centre of (1, 1)
  EXPECT_DOUBLE_EQ(field.atWorld({-1.01, 3.51}), 1.0);  // still (1, 1)
  EXPECT_DOUBLE_EQ(field.atWorld({-1.75, 4.25}), 0.5);  // (0, 0)
  EXPECT_DOUBLE_EQ(field.atWorld({-2.01, 3.75}), 0.0);  // left of the grid
  EXPECT_DOUBLE_EQ(field.atWorld({-1.0, 4.6}), 0.0);    // above the grid
  EXPECT_DOUBLE_EQ(field.at({4, 0}), 0.0);
  EXPECT_DOUBLE_EQ(field.at({0, -1}), 0.0);
}

TEST(DistanceFieldTest, EmptyGridAndDefault) {
  const DistanceField empty;
  EXPECT_EQ(empty.cols(), 0);
  EXPECT_DOUBLE_EQ(empty.atWorld({0.0, 0.0}), 0.0);
  const DistanceField none(OccupancyGrid(0, 0, 0.05, {}));
  EXPECT_DOUBLE_EQ(none.maxDistance(), 0.0);
  const DistanceField black(OccupancyGrid(4, 4, 0.05, {}, CellState::kOccupied));
  EXPECT_DOUBLE_EQ(black.maxDistance(), 0.0);
}

}  // namespace
}  // namespace marblebot
