// PathPlanner, for each algorithm: every planned path between room nodes on bigworld and the
// maze keeps the clearance, checked independently by sampling the exact distance field every
// 5 mm; ends are the asked points; grid paths never cross themselves and are the same on every
// query; an infeasible query is decided without a search; straight mode reports blocked
// segments; bad endpoints give a status, not a crash.
#include "marblebot/planning/path_planner.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <optional>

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

/// Whether two segments cross properly (not just touch at a shared vertex).
bool segmentsCross(Point2 a, Point2 b, Point2 c, Point2 d) {
  auto side = [](Point2 p, Point2 q, Point2 r) {
    return (q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x);
  };
  const double d1 = side(c, d, a), d2 = side(c, d, b), d3 = side(a, b, c), d4 = side(a, b, d);
  return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}

bool crossesItself(const std::vector<Point2>& path) {
  for (std::size_t i = 1; i < path.size(); ++i)
    for (std::size_t j = i + 2; j < path.size(); ++j)
      if (segmentsCross(path[i - 1], path[i], path[j - 1], path[j])) return true;
  return false;
}

void checkPairs(const std::string& map_file, int pairs, PlanningAlgorithm algorithm) {
  const LoadedMap map = loadMap(mapPath(map_file));
  const DistanceField field(map.grid);
  const RoomsOptions rooms_options;
  const RoomDecomposition rooms =
      decomposeRooms(map.grid, field, rooms_options, Point2{map.start_pose->x, map.start_pose->y});
  PlannerOptions options;
  options.clearance_m = rooms_options.clearance();
  options.algorithm = algorithm;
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
    if (algorithm == PlanningAlgorithm::kGrid) {
      EXPECT_FALSE(crossesItself(r.waypoints)) << map_file << " pair " << k;
      const std::vector<Point2> again = planner.plan(a, b).waypoints;
      ASSERT_EQ(again.size(), r.waypoints.size()) << "the same query, another path";
      for (std::size_t i = 0; i < again.size(); ++i)
        EXPECT_TRUE(again[i].x == r.waypoints[i].x && again[i].y == r.waypoints[i].y);
    }
  }
  std::cout << map_file << ": " << planned << " paths planned, " << blocked_straight
            << " of them with a blocked straight segment\n";
  EXPECT_GT(blocked_straight, pairs / 4);  // the test exercises OMPL, not only the shortcut
}

class PathPlannerAlgorithm : public ::testing::TestWithParam<PlanningAlgorithm> {};

TEST_P(PathPlannerAlgorithm, BigworldPathsKeepClearance) {
  checkPairs("bigworld.yaml", 40, GetParam());
}

TEST_P(PathPlannerAlgorithm, MazePathsKeepClearance) {
  checkPairs("fixtures/maze.yaml", 30, GetParam());
}

INSTANTIATE_TEST_SUITE_P(PathPlanner, PathPlannerAlgorithm,
                         ::testing::Values(PlanningAlgorithm::kGrid, PlanningAlgorithm::kRrtConnect,
                                           PlanningAlgorithm::kLazyPrmStar),
                         [](const auto& info) { return planningAlgorithmName(info.param); });

// Issue #14, acceptance 4 and 5: on bigworld and on a generated scan-like office plan (ragged
// walls, clutter, narrow doors), legs planned between route nodes at the mission's clearance
// (robot radius + margin, RoomsOptions) by the default planner never cross themselves and keep
// that clearance from every wall surface, checked by a brute-force distance written out here:
// from points every 5 mm along the path to every non-free square (and the outside of the grid)
// within reach, not by the distance field.
double bruteForceClearance(const OccupancyGrid& grid, Point2 p, double reach_m) {
  const double res = grid.resolution();
  const Point2 o = grid.origin();
  const double width = grid.cols() * res, height = grid.rows() * res;
  double best = std::min({p.x - o.x, o.x + width - p.x, p.y - o.y, o.y + height - p.y});
  const int span = static_cast<int>(std::ceil(reach_m / res)) + 1;
  const int pc = static_cast<int>(std::floor((p.x - o.x) / res));
  const int pr = static_cast<int>(std::floor((p.y - o.y) / res));  // from the bottom
  for (int r = pr - span; r <= pr + span; ++r)
    for (int c = pc - span; c <= pc + span; ++c) {
      if (c < 0 || r < 0 || c >= grid.cols() || r >= grid.rows()) continue;
      if (grid.isFree({c, grid.rows() - 1 - r})) continue;
      const double x0 = o.x + c * res, y0 = o.y + r * res;  // the square [x0, x0+res] x [y0, ...]
      const double dx = std::max({x0 - p.x, 0.0, p.x - (x0 + res)});
      const double dy = std::max({y0 - p.y, 0.0, p.y - (y0 + res)});
      best = std::min(best, std::hypot(dx, dy));
    }
  return best;
}

void checkLegs(const std::string& map_file, int pairs) {
  const LoadedMap map = loadMap(map_file);
  const DistanceField field(map.grid);
  const RoomsOptions rooms_options;
  const Point2 start = map.start_pose ? Point2{map.start_pose->x, map.start_pose->y} : Point2{};
  const RoomDecomposition rooms = decomposeRooms(
      map.grid, field, rooms_options, map.start_pose ? std::optional<Point2>(start) : std::nullopt);
  ASSERT_GE(rooms.nodes.size(), 4u) << map_file;
  PlannerOptions options;
  options.clearance_m = rooms_options.clearance();
  PathPlanner planner(map.grid, field, options);
  RandomStream rng(5);
  int planned = 0, bent = 0;
  for (int k = 0; k < pairs; ++k) {
    const Point2 a = rooms.nodes[rng.uniformIndex(rooms.nodes.size())].position;
    const Point2 b = rooms.nodes[rng.uniformIndex(rooms.nodes.size())].position;
    const PlanResult r = planner.plan(a, b);
    if (!r.ok()) continue;  // other components: decided exactly, tested elsewhere
    ++planned;
    bent += r.waypoints.size() > 2;
    EXPECT_FALSE(crossesItself(r.waypoints)) << map_file << " pair " << k;
    double least = std::numeric_limits<double>::infinity();
    for (std::size_t i = 1; i < r.waypoints.size(); ++i) {
      const Point2 p = r.waypoints[i - 1], q = r.waypoints[i];
      const int n = std::max(1, static_cast<int>(distance(p, q) / 0.005));
      for (int j = 0; j <= n; ++j)
        least = std::min(
            least,
            bruteForceClearance(map.grid, {p.x + (q.x - p.x) * j / n, p.y + (q.y - p.y) * j / n},
                                options.clearance_m + 0.1));
    }
    // The nodes themselves sit at the clearance or more; allow the float rounding of the field
    // at an end that sits exactly on it.
    EXPECT_GE(least, options.clearance_m - 1e-9) << map_file << " pair " << k;
  }
  std::cout << map_file << ": " << planned << " legs, " << bent << " around corners\n";
  EXPECT_GT(planned, pairs / 2);
  EXPECT_GT(bent, planned / 4);
}

TEST(PlannedLegs, KeepRadiusPlusMarginFromWallSurfacesAndNeverCrossThemselves) {
  checkLegs(mapPath("bigworld.yaml"), 40);
  const std::string dir =
      (std::filesystem::temp_directory_path() / ("marblebot-legs-" + std::to_string(::getpid())))
          .string();
  const std::string command = std::string("'") + MARBLEBOT_MAPGEN +
                              "' office --seed 7 --scan --out '" + dir + "' >/dev/null 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  checkLegs(dir + "/office_7_scan.yaml", 60);
  std::filesystem::remove_all(dir);
}

// Two rooms with no door: no algorithm searches, the answer is immediate and exact.
TEST(PathPlanner, DisconnectedIsDecidedWithoutASearch) {
  OccupancyGrid grid(80, 40, 0.1, {0.0, 0.0});
  for (int r = 0; r < 40; ++r) grid.set({40, r}, CellState::kOccupied);  // the wall between
  const DistanceField field(grid);
  for (PlanningAlgorithm algorithm : {PlanningAlgorithm::kGrid, PlanningAlgorithm::kRrtConnect,
                                      PlanningAlgorithm::kLazyPrmStar}) {
    PlannerOptions options;
    options.algorithm = algorithm;
    options.max_iterations = 100000000;  // would take minutes if it ran
    PathPlanner planner(grid, field, options);
    const PlanResult r = planner.plan({1.0, 2.0}, {7.0, 2.0});
    EXPECT_EQ(r.status, PlanStatus::kNoPath) << planningAlgorithmName(algorithm);
    EXPECT_EQ(r.expansions, 0u);
    // With a door the grid finds the way through it.
    if (algorithm != PlanningAlgorithm::kGrid) continue;
    OccupancyGrid door = grid;
    for (int r2 = 18; r2 < 27; ++r2) door.set({40, r2}, CellState::kFree);  // 0.9 m
    const DistanceField door_field(door);
    PathPlanner through(door, door_field, options);
    const PlanResult p = through.plan({1.0, 2.0}, {7.0, 2.0});
    ASSERT_TRUE(p.ok());
    EXPECT_GE(denseClearance(door_field, p.waypoints), options.clearance_m);
    EXPECT_GT(p.expansions, 0u);
  }
}

// Two rooms joined by a 1.2 m door (a 0.05 m grid as scans have, wall at x 4.0-4.1 m, door
// y 1.4-2.6 m); the leg runs from below the door on one side to below it on the other. The
// shortest path at 0.3 m rounds the door's lower jamb within the lattice's half spacing of
// that; preferring 0.55 m (the door's half-width is 0.6 m) the path keeps 0.55 m less the
// one-cell shortcut slack everywhere, and is still short.
TEST(PathPlanner, APreferredClearanceKeepsThePathOffTheDoorJamb) {
  OccupancyGrid grid(160, 80, 0.05, {0.0, 0.0});
  for (int r = 0; r < 80; ++r)
    for (int c = 80; c < 82; ++c)
      if (r < 28 || r >= 52) grid.set({c, r}, CellState::kOccupied);
  const DistanceField field(grid);
  const Point2 from{2.0, 0.9}, to{6.0, 0.9};
  PlannerOptions options;
  options.clearance_m = 0.3;
  PathPlanner shortest(grid, field, options);
  const PlanResult bare = shortest.plan(from, to);
  ASSERT_TRUE(bare.ok());
  EXPECT_LT(denseClearance(field, bare.waypoints), 0.45);  // it hugs the jamb
  options.preferred_clearance_m = 0.55;
  options.clearance_cost_weight = 2.0;
  PathPlanner preferring(grid, field, options);
  const PlanResult wide = preferring.plan(from, to);
  ASSERT_TRUE(wide.ok());
  EXPECT_GE(denseClearance(field, wide.waypoints), 0.55 - 0.05 - 1e-9);
  EXPECT_LT(wide.length_m, 1.15 * bare.length_m);
  EXPECT_FALSE(crossesItself(wide.waypoints));
  // A 0.8 m door leaves no room for the preference: the path still goes through it.
  OccupancyGrid narrow = grid;
  for (int r = 28; r < 52; ++r)
    if (r < 32 || r >= 48) narrow.set({80, r}, CellState::kOccupied);
  const DistanceField narrow_field(narrow);
  PathPlanner through(narrow, narrow_field, options);
  const PlanResult squeezed = through.plan(from, to);
  ASSERT_TRUE(squeezed.ok());
  EXPECT_GE(denseClearance(narrow_field, squeezed.waypoints), 0.3 - 1e-9);
  // Open floor: the straight segment, as without a preference.
  const PlanResult open = through.plan({1.0, 3.0}, {3.0, 3.2});
  ASSERT_TRUE(open.ok());
  EXPECT_EQ(open.waypoints.size(), 2u);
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
  bad.grid_cell_m = 0;
  EXPECT_THROW(PathPlanner(map.grid, field, bad), InputError);
  bad = PlannerOptions{};
  bad.max_iterations = 0;
  EXPECT_THROW(PathPlanner(map.grid, field, bad), InputError);
  EXPECT_THROW(parsePlanningAlgorithm("a_star"), InputError);
}

}  // namespace
}  // namespace marblebot
