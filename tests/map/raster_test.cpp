// castRayOnGrid against two independent truths (a dense ray march refined by bisection, and an
// exact ray-box intersection with every blocked cell), plus hand cases; findFreeRegions and
// defaultStartPose on a hand-built two-room grid.
#include "marblebot/map/raster.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <vector>

namespace marblebot {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// ------------------------------------------------------------------------------------------
// Ray casting

/// Whether a world point is in a non-free cell or outside the grid, by the map_server
/// conventions written out here (not through OccupancyGrid::worldToCell).
bool blockedAt(const OccupancyGrid& grid, double x, double y) {
  const double col = std::floor((x - grid.origin().x) / grid.resolution());
  const double row = std::floor(grid.rows() - (y - grid.origin().y) / grid.resolution());
  if (col < 0 || row < 0 || col >= grid.cols() || row >= grid.rows()) return true;
  return grid.at({static_cast<int>(col), static_cast<int>(row)}) != CellState::kFree;
}

/// Dense march in 1e-4 m steps to the first blocked sample, then bisection between it and the
/// previous (free) sample. nullopt if nothing is blocked within max_range_m.
std::optional<double> marchRay(const OccupancyGrid& grid, Point2 from, double angle,
                               double max_range_m) {
  constexpr double kStep = 1e-4;
  const double dx = std::cos(angle), dy = std::sin(angle);
  const auto blocked = [&](double t) { return blockedAt(grid, from.x + t * dx, from.y + t * dy); };
  if (blocked(0.0)) return 0.0;
  double free_t = 0.0;
  for (long i = 1;; ++i) {
    const double t = std::min(i * kStep, max_range_m);
    if (blocked(t)) {
      double lo = free_t, hi = t;
      for (int k = 0; k < 60; ++k) {
        const double mid = 0.5 * (lo + hi);
        (blocked(mid) ? hi : lo) = mid;
      }
      return hi;
    }
    if (t >= max_range_m) return std::nullopt;
    free_t = t;
  }
}

/// Entry distance of the ray into the axis-aligned box [x0, x1] x [y0, y1] (slab method),
/// infinite when it misses or the box is behind.
double rayBoxEntry(Point2 from, double dx, double dy, double x0, double x1, double y0, double y1) {
  double t_in = 0.0, t_out = kInf;
  const auto slab = [&](double origin, double direction, double lo, double hi) {
    if (direction == 0.0) {
      if (origin < lo || origin > hi) t_in = kInf;
      return;
    }
    double a = (lo - origin) / direction, b = (hi - origin) / direction;
    if (a > b) std::swap(a, b);
    t_in = std::max(t_in, a);
    t_out = std::min(t_out, b);
  };
  slab(from.x, dx, x0, x1);
  slab(from.y, dy, y0, y1);
  return t_in <= t_out ? t_in : kInf;
}

/// Exact: the smallest entry distance over every blocked cell and the grid's outside (the
/// exit distance from the grid's box).
double exactRay(const OccupancyGrid& grid, Point2 from, double angle) {
  const double dx = std::cos(angle), dy = std::sin(angle);
  const double r = grid.resolution(), ox = grid.origin().x, oy = grid.origin().y;
  double best = kInf;
  for (int row = 0; row < grid.rows(); ++row) {
    for (int col = 0; col < grid.cols(); ++col) {
      if (grid.at({col, row}) == CellState::kFree) continue;
      const double y0 = oy + (grid.rows() - row - 1) * r;
      best =
          std::min(best, rayBoxEntry(from, dx, dy, ox + col * r, ox + (col + 1) * r, y0, y0 + r));
    }
  }
  // Leaving the grid: the ray exits the box at the smaller of the two slab exits.
  const auto exit = [](double origin, double direction, double lo, double hi) {
    if (direction > 0.0) return (hi - origin) / direction;
    if (direction < 0.0) return (lo - origin) / direction;
    return kInf;
  };
  best = std::min({best, exit(from.x, dx, ox, ox + grid.cols() * r),
                   exit(from.y, dy, oy, oy + grid.rows() * r)});
  return best;
}

OccupancyGrid randomGrid(int cols, int rows, double resolution, unsigned seed) {
  OccupancyGrid grid(cols, rows, resolution, {-0.6, 1.1});
  std::mt19937 rng(seed);
  for (int row = 0; row < rows; ++row) {
    for (int col = 0; col < cols; ++col) {
      const unsigned draw = rng() % 100;
      grid.set({col, row}, draw < 8    ? CellState::kOccupied
                           : draw < 12 ? CellState::kUnknown
                                       : CellState::kFree);
    }
  }
  return grid;
}

TEST(CastRayOnGridTest, MatchesDenseMarchAndExactIntersectionOnRandomGrids) {
  int rays = 0, hits = 0, misses = 0;
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const OccupancyGrid grid = randomGrid(14, 11, 0.2, seed);
    std::mt19937 rng(seed + 100);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int i = 0; i < 150; ++i) {
      const Point2 from{grid.origin().x + unit(rng) * grid.widthMetres(),
                        grid.origin().y + unit(rng) * grid.heightMetres()};
      const double angle = (unit(rng) * 2.0 - 1.0) * kPi;
      const double max_range = 0.3 + unit(rng) * 2.5;
      const std::optional<double> cast = castRayOnGrid(grid, from, angle, max_range);
      const std::optional<double> marched = marchRay(grid, from, angle, max_range);
      const double exact = blockedAt(grid, from.x, from.y) ? 0.0 : exactRay(grid, from, angle);
      ++rays;
      SCOPED_TRACE(testing::Message() << "seed " << seed << " ray " << i << " from (" << from.x
                                      << ", " << from.y << ") angle " << angle);
      ASSERT_EQ(cast.has_value(), marched.has_value()) << "max range " << max_range;
      ASSERT_EQ(cast.has_value(), exact <= max_range);
      if (!cast) {
        ++misses;
        continue;
      }
      ++hits;
      EXPECT_NEAR(*cast, *marched, 1e-6 * std::max(1.0, *marched));
      EXPECT_NEAR(*cast, exact, 1e-9 * std::max(1.0, exact));
    }
  }
  // The sample exercises both outcomes.
  EXPECT_EQ(rays, 600);
  EXPECT_GT(hits, 100);
  EXPECT_GT(misses, 50);
}

TEST(CastRayOnGridTest, HandCasesOnAnOpenGrid) {
  // 5 x 5 free cells of 1 m, origin (0, 0): the border is at x, y = 0 and 5.
  OccupancyGrid grid(5, 5, 1.0, {});
  EXPECT_DOUBLE_EQ(*castRayOnGrid(grid, {2.5, 2.5}, 0.0, 10.0), 2.5);         // east border
  EXPECT_DOUBLE_EQ(*castRayOnGrid(grid, {2.5, 2.5}, kPi / 2, 10.0), 2.5);     // north border
  EXPECT_DOUBLE_EQ(*castRayOnGrid(grid, {1.0, 2.5}, kPi, 10.0), 1.0);         // west border
  EXPECT_DOUBLE_EQ(*castRayOnGrid(grid, {2.5, 0.25}, -kPi / 2, 10.0), 0.25);  // south border
  EXPECT_NEAR(*castRayOnGrid(grid, {0.5, 0.5}, kPi / 4, 10.0), 4.5 * std::sqrt(2.0), 1e-12);
  EXPECT_FALSE(castRayOnGrid(grid, {2.5, 2.5}, 0.0, 2.4).has_value());  // beyond max range
  EXPECT_DOUBLE_EQ(*castRayOnGrid(grid, {2.5, 2.5}, 0.0, 2.5), 2.5);    // at max range

  // A wall in cell (col 4, row 2), x in [4, 5], y in [2, 3]: the ray enters it at x = 4.
  grid.set({4, 2}, CellState::kOccupied);
  EXPECT_DOUBLE_EQ(*castRayOnGrid(grid, {0.5, 2.5}, 0.0, 10.0), 3.5);
  // An unknown cell blocks too.
  grid.set({0, 2}, CellState::kUnknown);
  EXPECT_DOUBLE_EQ(*castRayOnGrid(grid, {3.5, 2.5}, kPi, 10.0), 2.5);
}

TEST(CastRayOnGridTest, RaysPassingCloseToACornerEnterTheRightCell) {
  // 5 x 5 free cells of 1 m; the only wall is cell (col 3, row 1): x in [3, 4], y in [3, 4].
  // Rays from (0.5, 0.5) pass 0.5 mm beside the wall's lower-left corner (3, 3).
  OccupancyGrid grid(5, 5, 1.0, {});
  grid.set({3, 1}, CellState::kOccupied);
  constexpr double kMiss = 5e-4;
  // Below the corner: through (3, 3 - kMiss), then up through the wall's bottom edge y = 3.
  const double below = std::atan2(2.5 - kMiss, 2.5);
  EXPECT_NEAR(*castRayOnGrid(grid, {0.5, 0.5}, below, 10.0), 2.5 / std::sin(below), 1e-12);
  // Left of the corner: through (3 - kMiss, 3), then right through the wall's left edge x = 3.
  const double left = std::atan2(2.5, 2.5 - kMiss);
  EXPECT_NEAR(*castRayOnGrid(grid, {0.5, 0.5}, left, 10.0), 2.5 / std::cos(left), 1e-12);
  // Exactly through the corner: the wall is touched at the corner itself.
  EXPECT_NEAR(*castRayOnGrid(grid, {0.5, 0.5}, kPi / 4, 10.0), 2.5 * std::sqrt(2.0), 1e-12);
}

TEST(CastRayOnGridTest, StartInsideAWallOrOutsideIsZero) {
  OccupancyGrid grid(5, 5, 1.0, {});
  grid.set({2, 2}, CellState::kOccupied);
  EXPECT_DOUBLE_EQ(*castRayOnGrid(grid, {2.5, 2.5}, 0.3, 10.0), 0.0);
  EXPECT_DOUBLE_EQ(*castRayOnGrid(grid, {-1.0, 2.5}, 0.0, 10.0), 0.0);
}

// ------------------------------------------------------------------------------------------
// Free regions and the default start pose

/// 20 x 9 cells of 1 m, origin (0, 0): walls on the border (cols 0 and 19, rows 0 and 8) and
/// along col 12 with a one-cell door at (12, 4). Left room cols 1..11 x rows 1..7 (77 cells),
/// right room cols 13..18 x rows 1..7 (42 cells).
OccupancyGrid twoRooms(bool with_door) {
  OccupancyGrid grid(20, 9, 1.0, {});
  for (int row = 0; row < 9; ++row) {
    for (int col = 0; col < 20; ++col) {
      const bool wall = col == 0 || col == 19 || row == 0 || row == 8 || col == 12;
      if (wall) grid.set({col, row}, CellState::kOccupied);
    }
  }
  if (with_door) grid.set({12, 4}, CellState::kFree);
  return grid;
}

int labelAt(const FreeRegions& regions, const OccupancyGrid& grid, int col, int row) {
  return regions.label[static_cast<std::size_t>(row) * grid.cols() + col];
}

TEST(FreeRegionsTest, DoorJoinsRoomsAtSmallClearance) {
  const OccupancyGrid grid = twoRooms(true);
  const DistanceField field(grid);
  // Every free cell: the field is the distance to the nearest wall surface, at least half a
  // cell (0.5 m) at any free centre, exactly 0.5 m beside a wall and in the door.
  const FreeRegions regions = findFreeRegions(grid, field, 0.45);
  ASSERT_EQ(regions.count, 1);
  ASSERT_EQ(regions.size.size(), 1u);
  EXPECT_EQ(regions.size[0], 77 + 42 + 1);
  EXPECT_EQ(regions.largest, 0);
  EXPECT_EQ(labelAt(regions, grid, 12, 4), 0);
  EXPECT_EQ(labelAt(regions, grid, 12, 3), -1);
  EXPECT_EQ(labelAt(regions, grid, 0, 0), -1);
  EXPECT_EQ(regions.label.size(), 180u);
}

TEST(FreeRegionsTest, ClearanceClosesTheDoor) {
  // Clearance >= 1.5 m (distance to the nearest wall surface) keeps the cells with no non-free
  // cell among their 8 neighbours: a wall square two cells off along an axis is 1.5 m away, a
  // diagonal neighbour sqrt(0.5^2 + 0.5^2) = 0.71 m, an orthogonal one 0.5 m. Left cols 2..10 x
  // rows 2..6 (45), right cols 14..17 x rows 2..6 (20); the door is out.
  const OccupancyGrid grid = twoRooms(true);
  const DistanceField field(grid);
  const FreeRegions regions = findFreeRegions(grid, field, 1.5);
  ASSERT_EQ(regions.count, 2);
  EXPECT_EQ(regions.size[0], 45);
  EXPECT_EQ(regions.size[1], 20);
  EXPECT_EQ(regions.largest, 0);
  EXPECT_EQ(labelAt(regions, grid, 2, 2), 0);
  EXPECT_EQ(labelAt(regions, grid, 17, 6), 1);
  EXPECT_EQ(labelAt(regions, grid, 12, 4), -1);
  EXPECT_EQ(labelAt(regions, grid, 11, 4), -1);
  EXPECT_EQ(labelAt(regions, grid, 1, 4), -1);
}

TEST(FreeRegionsTest, EqualSizesKeepTheFirstAsLargest) {
  // Two 3 x 3 rooms split by a wall at col 4, no door.
  OccupancyGrid grid(7, 3, 1.0, {});
  for (int row = 0; row < 3; ++row) grid.set({3, row}, CellState::kOccupied);
  const DistanceField field(grid);
  const FreeRegions regions = findFreeRegions(grid, field, 0.5);
  ASSERT_EQ(regions.count, 2);
  EXPECT_EQ(regions.size[0], 9);
  EXPECT_EQ(regions.size[1], 9);
  EXPECT_EQ(regions.largest, 0);
  EXPECT_EQ(labelAt(regions, grid, 0, 0), 0);
  EXPECT_EQ(labelAt(regions, grid, 6, 2), 1);
}

TEST(FreeRegionsTest, DiagonalNeighboursAreNotConnected) {
  // A 3 x 3 checkerboard: the 5 free cells touch only at corners, so 5 regions of 1 cell.
  OccupancyGrid grid(3, 3, 1.0, {});
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) {
      if ((col + row) % 2 == 1) grid.set({col, row}, CellState::kOccupied);
    }
  }
  const FreeRegions regions = findFreeRegions(grid, DistanceField(grid), 0.0);
  EXPECT_EQ(regions.count, 5);
  EXPECT_EQ(regions.size, (std::vector<int>{1, 1, 1, 1, 1}));
  EXPECT_EQ(labelAt(regions, grid, 1, 1), 2);  // row-major order: (0,0), (2,0), (1,1), ...
  EXPECT_EQ(labelAt(regions, grid, 1, 0), -1);
}

TEST(FreeRegionsTest, NoRegionWhenNothingIsClearEnough) {
  const OccupancyGrid grid = twoRooms(true);
  const FreeRegions regions = findFreeRegions(grid, DistanceField(grid), 5.0);
  EXPECT_EQ(regions.count, 0);
  EXPECT_EQ(regions.largest, -1);
  EXPECT_TRUE(std::all_of(regions.label.begin(), regions.label.end(),
                          [](int label) { return label == -1; }));
}

TEST(DefaultStartPoseTest, MostClearCellOfTheLargestRoomWithDeterministicTie) {
  // Left room: the largest clearance is 3.5 m (centre to the surfaces of rows 0 and 8) at row
  // 4, cols 4..8 (col 4 is 3.5 m from col 0's surface; col 8 is hypot(3.5, 0.5) = 3.54 m from
  // the door's neighbours (12, 3) and (12, 5)). The tie goes to the smallest col: (4, 4), whose
  // centre is (4.5, 9 - 4 - 0.5) = (4.5, 4.5).
  const OccupancyGrid grid = twoRooms(true);
  const DistanceField field(grid);
  const std::optional<Pose2> start = defaultStartPose(grid, field, 2.0);
  ASSERT_TRUE(start.has_value());
  EXPECT_DOUBLE_EQ(start->x, 4.5);
  EXPECT_DOUBLE_EQ(start->y, 4.5);
  EXPECT_DOUBLE_EQ(start->theta, 0.0);
  EXPECT_NEAR(field.atWorld({start->x, start->y}), 3.5, 1e-9);
}

TEST(DefaultStartPoseTest, PicksTheLargestRegionEvenIfAnotherIsClearer) {
  // A wide-open 9 x 9 room (clearance up to 5 cells) joined to nothing, and a long 40 x 3
  // corridor with more cells (120 > 81) but clearance 1.5 m at most (its middle row, to the
  // surfaces of rows 3 and 7): the corridor wins. The robot radius 0.45 m admits every free
  // cell of both (each at least half a cell from a wall surface).
  OccupancyGrid grid(51, 11, 1.0, {}, CellState::kOccupied);
  for (int row = 1; row <= 9; ++row) {
    for (int col = 1; col <= 9; ++col) grid.set({col, row}, CellState::kFree);
  }
  for (int row = 4; row <= 6; ++row) {
    for (int col = 11; col <= 50; ++col) grid.set({col, row}, CellState::kFree);
  }
  const DistanceField field(grid);
  const std::optional<Pose2> start = defaultStartPose(grid, field, 0.45);
  ASSERT_TRUE(start.has_value());
  // First cell of the corridor's middle row (row 5) with clearance 1.5 m: col 12 (col 11 is
  // 0.5 m from col 10's surface).
  const CellIndex cell = grid.worldToCell({start->x, start->y});
  EXPECT_EQ(cell, (CellIndex{12, 5}));
}

TEST(DefaultStartPoseTest, NulloptWhenTheRobotFitsNowhere) {
  const OccupancyGrid grid = twoRooms(true);
  EXPECT_FALSE(defaultStartPose(grid, DistanceField(grid), 4.5).has_value());
  const OccupancyGrid black(5, 5, 0.1, {}, CellState::kOccupied);
  EXPECT_FALSE(defaultStartPose(black, DistanceField(black), 0.0).has_value());
}

}  // namespace
}  // namespace marblebot

namespace marblebot {
namespace {

// segmentClearanceBound: never above the least exact clearance along the segment (sampled
// densely with DistanceField::atWorld, itself exact), and at most a cell diagonal (the most a
// cell's centre can be off the segment, twice) below it, on random maps and segments.
TEST(SegmentClearanceBound, NeverOptimisticAndTight) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double worst_optimism = -kInf, worst_pessimism = 0.0;
  int segments = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    OccupancyGrid grid(60, 40, 0.05, {-1.0, 2.0});
    std::mt19937 cells(seed);
    for (int r = 0; r < grid.rows(); ++r)
      for (int c = 0; c < grid.cols(); ++c)
        if (cells() % 100 < 3) grid.set({c, r}, CellState::kOccupied);
    const DistanceField field(grid);
    for (int k = 0; k < 200; ++k) {
      const Point2 a{grid.origin().x + unit(rng) * grid.widthMetres(),
                     grid.origin().y + unit(rng) * grid.heightMetres()};
      const Point2 b{a.x + (unit(rng) - 0.5) * 1.5, a.y + (unit(rng) - 0.5) * 1.5};
      if (!grid.contains(grid.worldToCell(b))) continue;
      double least = kInf;
      for (int i = 0; i <= 2000; ++i) {
        const double t = i / 2000.0;
        least = std::min(least, field.atWorld({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)}));
      }
      const double bound = segmentClearanceBound(grid, field, a, b);
      worst_optimism = std::max(worst_optimism, bound - least);
      if (least > 0.0) worst_pessimism = std::max(worst_pessimism, least - bound);
      ++segments;
    }
  }
  EXPECT_GT(segments, 2000);
  // Dense samples 0.75 mm apart can miss the true minimum by at most 0.4 mm.
  EXPECT_LE(worst_optimism, 4e-4);
  EXPECT_LE(worst_pessimism, std::sqrt(2.0) * 0.05);
}

TEST(SegmentClearanceBound, HandCase) {
  // 1 m cells, a wall cell at (5, 5): a horizontal segment through the centres of row 3 passes
  // 1.5 m below the wall's lower face (row 3's centre is 2 cells from row 5's, less half a cell).
  OccupancyGrid grid(10, 10, 1.0, {0.0, 0.0});
  grid.set({5, 5}, CellState::kOccupied);
  const DistanceField field(grid);
  const Point2 a = grid.cellCentre({2, 3}), b = grid.cellCentre({8, 3});
  const double bound = segmentClearanceBound(grid, field, a, b);
  EXPECT_LE(bound, 1.5 + 1e-12);
  EXPECT_GE(bound, 1.0 - 1e-12);  // 1.5 less half a cell: the centre cell's portion
  // Stops early below a threshold.
  EXPECT_LT(segmentClearanceBound(grid, field, a, b, 5.0), 5.0);
}

}  // namespace
}  // namespace marblebot
