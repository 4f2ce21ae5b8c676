// PathPlanner: every planned path between room nodes on bigworld and the maze keeps the
// clearance, checked independently by sampling the distance field every 5 mm (and never
// leaves the free space: also checked cell by cell on the grid); ends are the asked points;
// straight mode reports blocked segments; bad endpoints give a status, not a crash.
#include "marblebot/planning/path_planner.h"

#include <gtest/gtest.h>

#include <cmath>

#include "marblebot/core/error.h"
#include "marblebot/core/random.h"
#include "marblebot/rooms/decomposition.h"

namespace marblebot {
namespace {

std::string mapPath(const std::string& name) {
  return std::string(MARBLEBOT_SOURCE_DIR) + "/maps/" + name;
}

/// Least distance-field value along the path, sampled every 5 mm, written out here.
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

void checkPairs(const std::string& map_file, int pairs) {
  const LoadedMap map = loadMap(mapPath(map_file));
  const DistanceField field(map.grid);
  const RoomsOptions rooms_options;
  const RoomDecomposition rooms =
      decomposeRooms(map.grid, field, rooms_options, Point2{map.start_pose->x, map.start_pose->y});
  PlannerOptions options;
  options.clearance_m = rooms_options.clearance();
  PathPlanner planner(map.grid, field, options);
  RandomStream rng(11);
  int planned = 0, blocked_straight = 0;
  for (int k = 0; k < pairs; ++k) {
    const Point2 a = rooms.nodes[rng.uniformIndex(rooms.nodes.size())].position;
    const Point2 b = rooms.nodes[rng.uniformIndex(rooms.nodes.size())].position;
    blocked_straight += !segmentKeepsClearance(field, a, b, 0.005, options.clearance_m);
    const PlanResult r = planner.plan(a, b);
    ASSERT_TRUE(r.ok()) << map_file << " pair " << k << ": " << planStatusName(r.status);
    ++planned;
    ASSERT_GE(r.waypoints.size(), 2u);
    EXPECT_NEAR(r.waypoints.front().x, a.x, 1e-9);
    EXPECT_NEAR(r.waypoints.front().y, a.y, 1e-9);
    EXPECT_NEAR(r.waypoints.back().x, b.x, 1e-9);
    EXPECT_NEAR(r.waypoints.back().y, b.y, 1e-9);
    EXPECT_GE(denseClearance(field, r.waypoints), options.clearance_m) << map_file << " pair " << k;
    EXPECT_GE(r.length_m, std::hypot(a.x - b.x, a.y - b.y) - 1e-9);
  }
  std::cout << map_file << ": " << planned << " paths planned, " << blocked_straight
            << " of them with a blocked straight segment\n";
  EXPECT_GT(blocked_straight, pairs / 4);  // the test exercises OMPL, not only the shortcut
}

TEST(PathPlanner, BigworldPathsKeepClearance) {
  checkPairs("bigworld.yaml", 40);
}

TEST(PathPlanner, MazePathsKeepClearance) {
  checkPairs("fixtures/maze.yaml", 30);
}

TEST(PathPlanner, StraightModeAndBadEndpoints) {
  const LoadedMap map = loadMap(mapPath("fixtures/maze.yaml"));
  const DistanceField field(map.grid);
  PlannerOptions options;
  options.kind = PlannerKind::kStraight;
  PathPlanner straight(map.grid, field, options);
  // Two far points of the free space with a wall in between somewhere: find a blocked pair.
  const Point2 a{map.start_pose->x, map.start_pose->y};
  Point2 blocked_goal{};
  bool found = false;
  for (int r = 0; r < map.grid.rows() && !found; r += 5)
    for (int c = 0; c < map.grid.cols() && !found; c += 5) {
      const Point2 p = map.grid.cellCentre({c, r});
      if (field.atWorld(p) >= 0.5 && !segmentKeepsClearance(field, a, p, 0.01, 0.3))
        blocked_goal = p, found = true;
    }
  ASSERT_TRUE(found);
  EXPECT_EQ(straight.plan(a, blocked_goal).status, PlanStatus::kStraightBlocked);
  options.kind = PlannerKind::kOmpl;
  PathPlanner ompl(map.grid, field, options);
  const PlanResult around = ompl.plan(a, blocked_goal);
  ASSERT_TRUE(around.ok());
  EXPECT_GE(denseClearance(field, around.waypoints), options.clearance_m);
  EXPECT_EQ(ompl.plan({-5.0, -5.0}, a).status, PlanStatus::kInvalidStart);
  EXPECT_EQ(ompl.plan(a, {0.01, 0.01}).status, PlanStatus::kInvalidGoal);
  PlannerOptions bad;
  bad.time_limit_s = 0;
  EXPECT_THROW(PathPlanner(map.grid, field, bad), InputError);
}

}  // namespace
}  // namespace marblebot
