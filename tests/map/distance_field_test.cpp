// DistanceField against an independent brute force: the distance from a point to the nearest
// non-free square (every non-free cell's whole square, and the outside of the grid), at cell
// centres and at random points, on random maps with specks, wall runs and staircases.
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

/// Adds straight, diagonal and staircase wall runs (where nearest squares tie).
void addWallRuns(OccupancyGrid& grid, unsigned seed, int runs) {
  std::mt19937 rng(seed);
  for (int k = 0; k < runs; ++k) {
    const int c0 = rng() % grid.cols(), r0 = rng() % grid.rows(), length = 5 + rng() % 25;
    const int kind = rng() % 4, step = 1 + rng() % 3;
    for (int t = 0; t < length; ++t) {
      const CellIndex c = kind == 0   ? CellIndex{c0 + t, r0}
                          : kind == 1 ? CellIndex{c0, r0 + t}
                          : kind == 2 ? CellIndex{c0 + t, r0 + t / step}
                                      : CellIndex{c0 + t / step, r0 + t};
      if (grid.contains(c)) grid.set(c, CellState::kOccupied);
    }
  }
}

/// Brute force (m): the least distance from world point p to any non-free square, the ring of
/// squares just outside the grid standing for its whole outside.
double bruteForceClearance(const OccupancyGrid& grid, Point2 p) {
  const double res = grid.resolution();
  const double col = (p.x - grid.origin().x) / res,
               row = grid.rows() - (p.y - grid.origin().y) / res;
  double best = std::numeric_limits<double>::infinity();
  for (int r = -1; r <= grid.rows(); ++r)
    for (int c = -1; c <= grid.cols(); ++c) {
      if (grid.contains({c, r}) && grid.isFree({c, r})) continue;
      const double dx = std::max(0.0, std::abs(col - (c + 0.5)) - 0.5);
      const double dy = std::max(0.0, std::abs(row - (r + 0.5)) - 0.5);
      best = std::min(best, std::hypot(dx, dy));
    }
  return best * res;
}

void expectExactAtCentres(const OccupancyGrid& grid) {
  const DistanceField field(grid);
  ASSERT_EQ(field.cols(), grid.cols());
  ASSERT_EQ(field.rows(), grid.rows());
  double max_expected = 0.0;
  for (int row = 0; row < grid.rows(); ++row)
    for (int col = 0; col < grid.cols(); ++col) {
      const double expected =
          grid.isFree({col, row}) ? bruteForceClearance(grid, grid.cellCentre({col, row})) : 0.0;
      max_expected = std::max(max_expected, expected);
      EXPECT_NEAR(field.at({col, row}), expected, 1e-6) << "cell (" << col << ", " << row << ")";
    }
  EXPECT_NEAR(field.maxDistance(), max_expected, 1e-6);
}

TEST(DistanceFieldTest, ExactAtCentresWithWalledBorder) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    SCOPED_TRACE(seed);
    expectExactAtCentres(randomGrid(23, 17, 0.05, seed, 12, true));
  }
}

TEST(DistanceFieldTest, ExactAtCentresWithoutBorderWalls) {
  // Sparse obstacles, so the outside of the grid is often the nearest non-free area.
  for (unsigned seed = 11; seed <= 15; ++seed) {
    SCOPED_TRACE(seed);
    OccupancyGrid grid = randomGrid(29, 19, 0.25, seed, 3, false);
    addWallRuns(grid, seed, 4);
    expectExactAtCentres(grid);
  }
}

// Issue #14's bar: at any point, never more than the true clearance (never optimistic) and
// at most a quarter cell less. The field is exact, so the test asks for 1e-6 m both ways.
TEST(DistanceFieldTest, ExactAtRandomPointsOnRandomMaps) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double worst_optimistic = 0.0, worst_pessimistic = 0.0;
  int points = 0;
  for (unsigned seed = 1; seed <= 60; ++seed) {
    OccupancyGrid grid = randomGrid(40, 30, 0.05, seed, 1 + seed % 15, false);
    addWallRuns(grid, seed + 100, 6);
    const DistanceField field(grid);
    for (int k = 0; k < 600; ++k) {
      const Point2 p{grid.origin().x + unit(rng) * grid.widthMetres(),
                     grid.origin().y + unit(rng) * grid.heightMetres()};
      if (!grid.isFree(grid.worldToCell(p))) continue;
      const double truth = bruteForceClearance(grid, p), got = field.atWorld(p);
      worst_optimistic = std::max(worst_optimistic, got - truth);
      worst_pessimistic = std::max(worst_pessimistic, truth - got);
      ++points;
    }
  }
  EXPECT_GT(points, 20000);
  EXPECT_LE(worst_optimistic, 1e-6);
  EXPECT_LE(worst_pessimistic, 1e-6);
}

TEST(DistanceFieldTest, OutsideCountsAsWall) {
  // All free, 5 x 3, 1 m cells: the distance to the grid's edge.
  const OccupancyGrid grid(5, 3, 1.0, {});
  const DistanceField field(grid);
  EXPECT_DOUBLE_EQ(field.at({0, 0}), 0.5);
  EXPECT_DOUBLE_EQ(field.at({2, 1}), 1.5);
  EXPECT_DOUBLE_EQ(field.at({4, 1}), 0.5);
  EXPECT_DOUBLE_EQ(field.maxDistance(), 1.5);
  const DistanceField single(OccupancyGrid(1, 1, 0.1, {}));
  EXPECT_NEAR(single.at({0, 0}), 0.05, 1e-7);
}

TEST(DistanceFieldTest, CellNextToAWallIsHalfACellFromItsSurface) {
  OccupancyGrid grid(9, 9, 0.1, {});
  grid.set({4, 4}, CellState::kOccupied);
  const DistanceField field(grid);
  EXPECT_DOUBLE_EQ(field.at({4, 4}), 0.0);
  EXPECT_NEAR(field.at({5, 4}), 0.05, 1e-7);                   // to the square's side
  EXPECT_NEAR(field.at({5, 5}), 0.05 * std::sqrt(2.0), 1e-7);  // to its corner
  EXPECT_NEAR(field.at({6, 5}), std::hypot(0.15, 0.05), 1e-7);
}

TEST(DistanceFieldTest, UnknownIsNotFree) {
  OccupancyGrid grid(3, 1, 1.0, {}, CellState::kUnknown);
  grid.set({0, 0}, CellState::kFree);
  const DistanceField field(grid);
  EXPECT_DOUBLE_EQ(field.at({0, 0}), 0.5);
  EXPECT_DOUBLE_EQ(field.at({1, 0}), 0.0);
}

TEST(DistanceFieldTest, AtWorldMeasuresFromThePointAndIsZeroInWallsAndOutside) {
  // origin (-2, 3), 0.5 m cells, 4 x 3, all free: the grid spans x [-2, 0], y [3, 4.5].
  const OccupancyGrid grid(4, 3, 0.5, {-2.0, 3.0});
  const DistanceField field(grid);
  EXPECT_DOUBLE_EQ(field.atWorld({-1.25, 3.75}), 0.75);  // centre of (1, 1)
  EXPECT_NEAR(field.atWorld({-1.9, 3.75}), 0.1, 1e-12);  // 0.1 m from the left edge
  EXPECT_NEAR(field.atWorld({-0.3, 4.4}), 0.1, 1e-12);   // 0.1 m from the top edge
  EXPECT_DOUBLE_EQ(field.atWorld({-2.01, 3.75}), 0.0);   // left of the grid
  EXPECT_DOUBLE_EQ(field.atWorld({-1.0, 4.6}), 0.0);     // above the grid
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
