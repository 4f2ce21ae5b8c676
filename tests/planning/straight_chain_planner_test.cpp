// StraightChainPlanner on a map built here, whose answers are worked out by hand: a 10 x 10 m
// room split by a wall from the floor up to y = 7 m, and a closed box in the right half.
#include "marblebot/planning/straight_chain_planner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "marblebot/core/error.h"

namespace marblebot {
namespace {

constexpr double kClearance = 0.3;

// 0.1 m cells, origin (0, 0). Walls: x in [4.8, 5.2], y in [0, 7] (the splitting wall), and
// a box of 0.2 m thick walls, outside x in [8.3, 9.9], y in [3.8, 6.2] (inside free).
OccupancyGrid splitRoom() {
  OccupancyGrid grid(100, 100, 0.1, {0.0, 0.0});
  for (int row = 0; row < grid.rows(); ++row)
    for (int col = 0; col < grid.cols(); ++col) {
      const Point2 c = grid.cellCentre({col, row});
      const bool wall = c.x > 4.8 && c.x < 5.2 && c.y < 7.0;
      const bool box_outside = c.x > 8.3 && c.x < 9.9 && c.y > 3.8 && c.y < 6.2;
      const bool box_inside = c.x > 8.5 && c.x < 9.7 && c.y > 4.0 && c.y < 6.0;
      if (wall || (box_outside && !box_inside)) grid.set({col, row}, CellState::kOccupied);
    }
  return grid;
}

// Least distance field along the path, sampled every 5 mm (independent of the planner's checks).
double denseClearance(const DistanceField& field, const std::vector<Point2>& path) {
  double least = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < path.size(); ++i) {
    const double dx = path[i].x - path[i - 1].x, dy = path[i].y - path[i - 1].y;
    const int n = std::max(1, static_cast<int>(std::hypot(dx, dy) / 0.005));
    for (int k = 0; k <= n; ++k)
      least =
          std::min(least, field.atWorld({path[i - 1].x + dx * k / n, path[i - 1].y + dy * k / n}));
  }
  return least;
}

void expectPath(const std::vector<Point2>& got, const std::vector<Point2>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    EXPECT_NEAR(got[i].x, want[i].x, 1e-12) << "waypoint " << i;
    EXPECT_NEAR(got[i].y, want[i].y, 1e-12) << "waypoint " << i;
  }
}

const Point2 kFrom{2.5, 2.0}, kTo{7.5, 2.0};  // either side of the splitting wall
const Point2 kLeftTop{2.5, 8.5}, kRightTop{7.5, 8.5}, kAboveWall{5.0, 9.3};

TEST(StraightChainPlanner, AClearStraightSegmentIsTheWholePath) {
  const OccupancyGrid grid = splitRoom();
  const DistanceField field(grid);
  const StraightChainPlanner planner(grid, field, {kLeftTop, kRightTop}, kClearance);
  const PlanResult r = planner.plan({2.0, 8.5}, {8.0, 8.5});  // above the wall: 1.5 m to spare
  ASSERT_TRUE(r.ok()) << planStatusName(r.status);
  expectPath(r.waypoints, {{2.0, 8.5}, {8.0, 8.5}});
  EXPECT_NEAR(r.length_m, 6.0, 1e-12);
}

TEST(StraightChainPlanner, ABlockedSegmentBecomesTheChainOverTheWall) {
  const OccupancyGrid grid = splitRoom();
  const DistanceField field(grid);
  // Up the left half, across above the wall, down the right half: 6.5 + 5 + 6.5 m. The
  // diagonals from -> right top and left top -> to cross the wall, so no shorter chain exists.
  const StraightChainPlanner planner(grid, field, {kRightTop, kLeftTop}, kClearance);
  const PlanResult r = planner.plan(kFrom, kTo);
  ASSERT_TRUE(r.ok()) << planStatusName(r.status);
  expectPath(r.waypoints, {kFrom, kLeftTop, kRightTop, kTo});
  EXPECT_NEAR(r.length_m, 18.0, 1e-12);
  EXPECT_GE(denseClearance(field, r.waypoints), kClearance);
}

TEST(StraightChainPlanner, TheShortestChainWins) {
  const OccupancyGrid grid = splitRoom();
  const DistanceField field(grid);
  // A vertex above the wall's top sees both ends (the diagonals pass the wall's corner about
  // 0.55 m away): 2 x hypot(2.5, 7.3) = 15.43 m, shorter than the 18 m over the two top vertices.
  const StraightChainPlanner planner(grid, field, {kLeftTop, kRightTop, kAboveWall}, kClearance);
  const PlanResult r = planner.plan(kFrom, kTo);
  ASSERT_TRUE(r.ok()) << planStatusName(r.status);
  expectPath(r.waypoints, {kFrom, kAboveWall, kTo});
  EXPECT_NEAR(r.length_m, 2.0 * std::hypot(2.5, 7.3), 1e-12);
  EXPECT_GE(denseClearance(field, r.waypoints), kClearance);
}

TEST(StraightChainPlanner, NoChainIntoAClosedBoxAndBadEndsSaySo) {
  const OccupancyGrid grid = splitRoom();
  const DistanceField field(grid);
  const StraightChainPlanner planner(grid, field, {kLeftTop, kRightTop, kAboveWall}, kClearance);
  EXPECT_EQ(planner.plan(kFrom, {9.1, 5.0}).status, PlanStatus::kNoPath);        // inside the box
  EXPECT_EQ(planner.plan({5.0, 3.0}, kTo).status, PlanStatus::kInvalidStart);    // in the wall
  EXPECT_EQ(planner.plan(kFrom, {4.66, 3.0}).status, PlanStatus::kInvalidGoal);  // 0.2 m off
  // Without a vertex above the wall the two halves are not joined.
  const StraightChainPlanner lonely(grid, field, {kLeftTop}, kClearance);
  EXPECT_EQ(lonely.plan(kFrom, kTo).status, PlanStatus::kNoPath);
  EXPECT_THROW(StraightChainPlanner(grid, field, {}, 0.0), InputError);
}

}  // namespace
}  // namespace marblebot
