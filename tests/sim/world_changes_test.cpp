// The realistic world against the map (issue #19): doors found by hand-made geometry, changes
// where the header says they go, one world per seed; and the realistic lidar's faults against
// their configured rates and a hand-computed depth edge.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "marblebot/core/config.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/map/occupancy_grid.h"
#include "marblebot/sim/simulator.h"
#include "marblebot/sim/world_changes.h"

namespace marblebot {
namespace {

constexpr double kRes = 0.05;

// Two 6 x 6 m rooms side by side (x 0-6 and 6.15-12.15), a 0.15 m wall between them with one
// door of `door_m` at y 2.5 - 2.5 + door_m, walls 0.15 m thick all round.
OccupancyGrid twoRooms(double door_m) {
  const int cols = static_cast<int>(std::lround(12.6 / kRes));
  const int rows = static_cast<int>(std::lround(6.3 / kRes));
  OccupancyGrid g(cols, rows, kRes, {0.0, 0.0}, CellState::kOccupied);
  auto freeRect = [&](double x0, double y0, double x1, double y1) {
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c) {
        const Point2 p = g.cellCentre({c, r});
        if (p.x > x0 && p.x < x1 && p.y > y0 && p.y < y1) g.set({c, r}, CellState::kFree);
      }
  };
  freeRect(0.15, 0.15, 6.15, 6.15);
  freeRect(6.3, 0.15, 12.45, 6.15);
  freeRect(6.1, 2.5, 6.35, 2.5 + door_m);  // the door through the wall x 6.15 - 6.3
  return g;
}

TEST(WorldChanges, FindsTheDoorOfTwoRoomsAndNothingElse) {
  const std::vector<ClosedDoor> doors = findDoors(twoRooms(0.9));
  ASSERT_EQ(doors.size(), 1u);
  const Point2 m = doors[0].middle();
  EXPECT_NEAR(m.x, 6.225, 0.1);  // in the wall
  EXPECT_NEAR(m.y, 2.95, 0.1);   // the middle of the gap
  EXPECT_NEAR(distance(doors[0].a, doors[0].b), 0.9 - kRes, 0.11);
}

TEST(WorldChanges, AGapTooWideOrTooNarrowIsNoDoor) {
  EXPECT_TRUE(findDoors(twoRooms(2.0)).empty());
  EXPECT_TRUE(findDoors(twoRooms(0.4)).empty());
}

TEST(WorldChanges, ACorridorIsNoDoor) {
  // A 1 m wide corridor 10 m long: its cross-sections are 1 m gaps between walls, but the walls
  // run along the gap's direction, not on past its ends.
  OccupancyGrid g(100, 240, kRes, {0.0, 0.0}, CellState::kOccupied);
  for (int r = 10; r < 230; ++r)
    for (int c = 40; c < 60; ++c) g.set({c, r}, CellState::kFree);
  EXPECT_TRUE(findDoors(g).empty());
}

WorldConfig realistic() {
  WorldConfig w;
  w.profile = "realistic";
  return w;
}

TEST(WorldChanges, ClosingTheOnlyDoorKeepsTheStartSideAndSaysWhere) {
  const OccupancyGrid map = twoRooms(0.9);
  const DistanceField field(map);
  WorldConfig w = realistic();
  w.unmapped_boxes = 0;
  w.closed_door_share = 1.0;
  const Pose2 start{2.0, 3.0, 0.0};  // the left room, about half of the free space
  const WorldChanges world = makeRealisticWorld(map, field, w, 0.25, start, 1);
  EXPECT_EQ(world.doors_found, 1);
  // Closing the door would leave the start about half the free space, under the 60% kept.
  EXPECT_TRUE(world.closed_doors.empty());

  // With a small room behind the door, it is closed, and the gap is wall in the world only.
  OccupancyGrid small = twoRooms(0.9);
  for (int r = 0; r < small.rows(); ++r)
    for (int c = 0; c < small.cols(); ++c)
      if (small.cellCentre({c, r}).x > 8.0) small.set({c, r}, CellState::kOccupied);
  const WorldChanges closed = makeRealisticWorld(small, DistanceField(small), w, 0.25, start, 1);
  ASSERT_EQ(closed.closed_doors.size(), 1u);
  const CellIndex gap = small.worldToCell({6.22, 2.95});
  EXPECT_TRUE(small.isFree(gap));
  EXPECT_FALSE(closed.grid.isFree(gap));
}

TEST(WorldChanges, ASlitTheRobotCannotUseDoesNotKeepARoomReachable) {
  WorldConfig w = realistic();
  w.unmapped_boxes = 0;
  w.closed_door_share = 1.0;
  const Pose2 start{2.0, 3.0, 0.0};
  // The two rooms with a second opening, a 0.4 m slit near the top of the wall: free cells the
  // whole way, but narrower than the robot (radius 0.25 m). Closing the door would leave the
  // start about half of the places the robot can be: the door stays open.
  OccupancyGrid slit = twoRooms(0.9);
  for (int r = 0; r < slit.rows(); ++r)
    for (int c = 0; c < slit.cols(); ++c) {
      const Point2 p = slit.cellCentre({c, r});
      if (p.x > 6.1 && p.x < 6.35 && p.y > 5.0 && p.y < 5.4) slit.set({c, r}, CellState::kFree);
    }
  const WorldChanges world = makeRealisticWorld(slit, DistanceField(slit), w, 0.25, start, 1);
  EXPECT_TRUE(world.closed_doors.empty());
  // A slit of 1.2 m, where the robot passes with room to spare, keeps the right room
  // reachable: the door may close.
  OccupancyGrid wide = twoRooms(0.9);
  for (int r = 0; r < wide.rows(); ++r)
    for (int c = 0; c < wide.cols(); ++c) {
      const Point2 p = wide.cellCentre({c, r});
      if (p.x > 6.1 && p.x < 6.35 && p.y > 4.6 && p.y < 5.8) wide.set({c, r}, CellState::kFree);
    }
  EXPECT_EQ(makeRealisticWorld(wide, DistanceField(wide), w, 0.25, start, 1).closed_doors.size(),
            1u);
}

// Ground truth for evaluation: a marble behind a closed door is not one the robot can reach;
// one the robot can touch (a wall between them no thicker than the touching distance does not
// count) is.
TEST(WorldChanges, MarblesBehindAClosedDoorAreNotReachable) {
  const Pose2 start{2.0, 3.0, 0.0};
  const std::vector<Point2> marbles{{3.0, 1.0}, {5.0, 5.0}, {9.0, 3.0}, {11.5, 5.5}};
  const double robot = 0.25, marble = 0.1;
  const OccupancyGrid open = twoRooms(0.9);
  EXPECT_EQ(reachableMarbles(open, robot, start, marbles, marble), 4);
  OccupancyGrid closed = open;
  for (int r = 0; r < closed.rows(); ++r)
    for (int c = 0; c < closed.cols(); ++c) {
      const Point2 p = closed.cellCentre({c, r});
      if (p.x > 6.1 && p.x < 6.35) closed.set({c, r}, CellState::kOccupied);
    }
  EXPECT_EQ(reachableMarbles(closed, robot, start, marbles, marble), 2);
  // A marble just beyond the wall from the start's room: its centre 0.6 m from the left room's
  // places (x <= 6.15 - 0.35), more than the two radii + 0.1 m: not reachable either.
  EXPECT_EQ(reachableMarbles(closed, robot, start, {{6.3 + 0.1, 3.0}}, marble), 0);
  // The robot's start in a wall: nothing is.
  EXPECT_EQ(reachableMarbles(closed, robot, {6.2, 3.0, 0.0}, marbles, marble), 0);
}

// Three 6 x 6 m rooms in a row, the walls between them 0.15 m thick with a 0.9 m door each (at
// y 2.5 - 3.4), the first door closed in the world: the door beyond the closed one is out of
// the reach of a robot started in the first room, and both are within reach of one started in
// the third.
TEST(WorldChanges, ADoorBehindAClosedDoorIsOutOfReach) {
  const int cols = static_cast<int>(std::lround(18.6 / kRes));
  const int rows = static_cast<int>(std::lround(6.3 / kRes));
  OccupancyGrid map(cols, rows, kRes, {0.0, 0.0}, CellState::kOccupied);
  auto setRect = [&](OccupancyGrid& g, double x0, double y0, double x1, double y1, CellState s) {
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c) {
        const Point2 p = g.cellCentre({c, r});
        if (p.x > x0 && p.x < x1 && p.y > y0 && p.y < y1) g.set({c, r}, s);
      }
  };
  setRect(map, 0.15, 0.15, 6.15, 6.15, CellState::kFree);
  setRect(map, 6.3, 0.15, 12.3, 6.15, CellState::kFree);
  setRect(map, 12.45, 0.15, 18.45, 6.15, CellState::kFree);
  setRect(map, 6.1, 2.5, 6.35, 3.4, CellState::kFree);
  setRect(map, 12.25, 2.5, 12.5, 3.4, CellState::kFree);
  const std::vector<ClosedDoor> doors = findDoors(map);
  ASSERT_EQ(doors.size(), 2u);
  ASSERT_LT(doors[0].middle().x, doors[1].middle().x);
  OccupancyGrid world = map;
  setRect(world, 6.1, 2.4, 6.35, 3.5, CellState::kOccupied);  // the first door, closed
  const double robot = 0.25;
  const Pose2 first_room{2.0, 3.0, 0.0}, third_room{16.0, 3.0, 0.0};
  EXPECT_EQ(reachableDoors(world, robot, first_room, doors, 1.0), (std::vector<bool>{true, false}));
  EXPECT_EQ(reachableDoors(world, robot, third_room, doors, 1.0), (std::vector<bool>{true, true}));
  // By hand: a place keeps 0.25 + 0.1 m from the wall squares, so the first room's nearest place
  // centre is x 5.775, 0.45 m from the first door's middle (x 6.225, in the wall).
  EXPECT_EQ(reachableDoors(world, robot, first_room, doors, 0.40),
            (std::vector<bool>{false, false}));
  EXPECT_EQ(reachableDoors(world, robot, first_room, doors, 0.55),
            (std::vector<bool>{true, false}));
}

TEST(WorldChanges, BoxesStayClearOfWallsOfEachOtherAndOfTheStart) {
  const OccupancyGrid map = twoRooms(0.9);
  const DistanceField field(map);
  WorldConfig w = realistic();
  w.unmapped_boxes = 6;
  w.closed_door_share = 0.0;
  const Pose2 start{2.0, 3.0, 0.0};
  const WorldChanges world = makeRealisticWorld(map, field, w, 0.25, start, 7);
  ASSERT_GE(world.unmapped_boxes.size(), 3u);
  for (std::size_t i = 0; i < world.unmapped_boxes.size(); ++i) {
    const WorldBox& b = world.unmapped_boxes[i];
    const double half_diagonal = std::hypot(b.half_length_m, b.half_width_m);
    EXPECT_GE(b.half_length_m, 0.5 * w.unmapped_box_min_m - 1e-12);
    EXPECT_LE(b.half_length_m, 0.5 * w.unmapped_box_max_m + 1e-12);
    // A passage of the robot's diameter + 0.3 m to every wall of the map.
    EXPECT_GE(field.atWorld(b.centre), half_diagonal + 0.8 - 1e-9);
    EXPECT_GE(distance(b.centre, Point2{start.x, start.y}), 2.0);
    // The box is wall in the world at its centre, free in the map.
    EXPECT_FALSE(world.grid.isFree(world.grid.worldToCell(b.centre)));
    EXPECT_TRUE(map.isFree(map.worldToCell(b.centre)));
  }
}

TEST(WorldChanges, AFreeStandingObstacleMovesWithinTheLimitAndKeepsItsSize) {
  OccupancyGrid map = twoRooms(0.9);
  // A 0.5 x 0.5 m pillar in the right room.
  for (int r = 0; r < map.rows(); ++r)
    for (int c = 0; c < map.cols(); ++c) {
      const Point2 p = map.cellCentre({c, r});
      if (p.x > 9.0 && p.x < 9.5 && p.y > 3.0 && p.y < 3.5) map.set({c, r}, CellState::kOccupied);
    }
  const DistanceField field(map);
  WorldConfig w = realistic();
  w.unmapped_boxes = 0;
  w.closed_door_share = 0.0;
  w.moved_obstacle_share = 1.0;
  const WorldChanges world = makeRealisticWorld(map, field, w, 0.25, {2.0, 3.0, 0.0}, 3);
  ASSERT_EQ(world.moved_obstacles.size(), 1u);
  const MovedObstacle& m = world.moved_obstacles[0];
  EXPECT_NEAR(m.from.x, 9.25, 0.03);
  EXPECT_NEAR(m.from.y, 3.25, 0.03);
  EXPECT_LE(std::abs(m.to.x - m.from.x), w.moved_obstacle_max_m + 1e-9);
  EXPECT_LE(std::abs(m.to.y - m.from.y), w.moved_obstacle_max_m + 1e-9);
  EXPECT_GT(distance(m.to, m.from), 0.0);
  EXPECT_EQ(m.cells, 100);
  // Free where it stood unless the move overlaps, and wall where it went.
  EXPECT_FALSE(world.grid.isFree(world.grid.worldToCell(m.to)));
  int occupied_world = 0, occupied_map = 0;
  for (int r = 0; r < map.rows(); ++r)
    for (int c = 0; c < map.cols(); ++c) {
      occupied_world += !world.grid.isFree({c, r});
      occupied_map += !map.isFree({c, r});
    }
  EXPECT_EQ(occupied_world, occupied_map);
}

// Whether the robot's centre, `clearance_m` from every wall of `grid`, can go from `from` to
// `to` (4-connected cells whose distance-field value is at least the clearance).
bool passable(const OccupancyGrid& grid, double clearance_m, Point2 from, Point2 to) {
  const DistanceField field(grid);
  const CellIndex a = grid.worldToCell(from), b = grid.worldToCell(to);
  std::vector<std::uint8_t> seen(static_cast<std::size_t>(grid.cols()) * grid.rows(), 0);
  auto index = [&](CellIndex c) { return static_cast<std::size_t>(c.row) * grid.cols() + c.col; };
  std::vector<CellIndex> stack{a};
  seen[index(a)] = 1;
  while (!stack.empty()) {
    const CellIndex c = stack.back();
    stack.pop_back();
    if (c.col == b.col && c.row == b.row) return true;
    for (const CellIndex n : {CellIndex{c.col + 1, c.row}, CellIndex{c.col - 1, c.row},
                              CellIndex{c.col, c.row + 1}, CellIndex{c.col, c.row - 1}}) {
      if (!grid.contains(n) || seen[index(n)] || field.at(n) < clearance_m) continue;
      seen[index(n)] = 1;
      stack.push_back(n);
    }
  }
  return false;
}

// A corridor 1.75 m wide (y 0.15 - 1.9) from x 0.15 to 9 with a bulge above it (x 5.5 - 7,
// up to y 2.9) holding a 0.5 m pillar at (6.25, 2.4), and a room (x 9 - 12.15, y 0.15 - 4.4)
// with another at (10.5, 3). Moved by up to 1.5 m, the first pillar fits only in the middle of
// the corridor, with 0.6-0.65 m each side: a robot of radius 0.25 fits through, a planner that
// keeps 0.1 m more than the radius does not. Whatever the seed, the corridor stays open to it.
TEST(WorldChanges, AMovedObstacleNeverClosesACorridorToThePlanner) {
  const int cols = static_cast<int>(std::lround(12.3 / kRes));
  const int rows = static_cast<int>(std::lround(4.55 / kRes));
  OccupancyGrid map(cols, rows, kRes, {0.0, 0.0}, CellState::kOccupied);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const Point2 p = map.cellCentre({c, r});
      const bool corridor = p.x > 0.15 && p.x < 9.0 && p.y > 0.15 && p.y < 1.9;
      const bool bulge = p.x > 5.5 && p.x < 7.0 && p.y > 0.15 && p.y < 2.9;
      const bool room = p.x > 9.0 && p.x < 12.15 && p.y > 0.15 && p.y < 4.4;
      const bool pillar = (std::abs(p.x - 6.25) < 0.25 && std::abs(p.y - 2.4) < 0.25) ||
                          (std::abs(p.x - 10.5) < 0.25 && std::abs(p.y - 3.0) < 0.25);
      if ((corridor || bulge || room) && !pillar) map.set({c, r}, CellState::kFree);
    }
  const DistanceField field(map);
  const double clearance = 0.25 + 0.1;
  const Point2 west{0.8, 1.0}, east{11.75, 0.55};  // the east end: a corner of the room
  ASSERT_TRUE(passable(map, clearance, west, east));
  WorldConfig w = realistic();
  w.unmapped_boxes = 0;
  w.closed_door_share = 0.0;
  w.moved_obstacle_share = 1.0;
  w.moved_obstacle_max_m = 1.5;
  int moved = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const WorldChanges world = makeRealisticWorld(map, field, w, 0.25, {1.0, 1.0, 0.0}, seed);
    moved += static_cast<int>(world.moved_obstacles.size());
    EXPECT_TRUE(passable(world.grid, clearance, west, east)) << "seed " << seed;
  }
  EXPECT_GT(moved, 0);  // the pillar in the room still moves
}

TEST(WorldChanges, OneSeedOneWorldAndAnotherSeedAnother) {
  const OccupancyGrid map = twoRooms(0.9);
  const DistanceField field(map);
  const WorldConfig w = realistic();
  const Pose2 start{2.0, 3.0, 0.0};
  const WorldChanges a = makeRealisticWorld(map, field, w, 0.25, start, 5);
  const WorldChanges b = makeRealisticWorld(map, field, w, 0.25, start, 5);
  const WorldChanges c = makeRealisticWorld(map, field, w, 0.25, start, 6);
  EXPECT_EQ(a.grid.cells(), b.grid.cells());
  EXPECT_NE(a.grid.cells(), c.grid.cells());
}

// ---- the realistic lidar ------------------------------------------------------------------

// A robot in the middle of a 20 x 20 m room: every beam of a 10 m lidar hits a wall.
struct Room {
  OccupancyGrid grid{400, 400, kRes, {0.0, 0.0}, CellState::kFree};
  Room() {
    for (int i = 0; i < 400; ++i)
      for (int k = 0; k < 4; ++k) {
        grid.set({i, k}, CellState::kOccupied), grid.set({i, 399 - k}, CellState::kOccupied);
        grid.set({k, i}, CellState::kOccupied), grid.set({399 - k, i}, CellState::kOccupied);
      }
  }
};

Config lidarOnly(bool realistic_world) {
  Config c;
  c.marbles.count = 0;
  c.lidar.noise_stddev_m = 0.0;
  c.lidar.fov_deg = 360.0;
  c.lidar.range_max_m = 30.0;
  c.lidar.rate_hz = 1.0 / c.sim.dt_s;  // a scan every tick
  if (realistic_world) c.world.profile = "realistic";
  c.world.people = 0;  // the lidar's faults alone: nobody walks through the beams
  return c;
}

TEST(RealisticLidar, DropoutsAndShortReturnsComeAtTheirRates) {
  Room room;
  Config c = lidarOnly(true);
  c.world.lidar_dropout_probability = 0.05;
  c.world.lidar_short_return_probability = 0.03;
  c.world.lidar_mixed_pixel_probability = 0.0;
  Simulator clean_sim(room.grid, lidarOnly(false), {10.0, 10.0, 0.3});
  Simulator sim(room.grid, c, {10.0, 10.0, 0.3});
  int beams = 0, dropouts = 0, short_returns = 0, exact = 0;
  for (int tick = 0; tick < 200; ++tick) {
    const StepResult truth = clean_sim.step({0.0, 0.0});
    const StepResult faulty = sim.step({0.0, 0.0});
    ASSERT_TRUE(truth.scan && faulty.scan);
    for (std::size_t i = 0; i < truth.scan->ranges.size(); ++i) {
      const double t = truth.scan->ranges[i], f = faulty.scan->ranges[i];
      ASSERT_TRUE(std::isfinite(t));
      ++beams;
      if (!std::isfinite(f)) {
        ++dropouts;
      } else if (f < t - 1e-9) {
        ++short_returns;
        EXPECT_GE(f, c.lidar.range_min_m);
      } else {
        exact += f == t;
      }
    }
  }
  // Binomial counts over 40 000 beams: 3 standard deviations.
  const double n = beams;
  EXPECT_NEAR(dropouts / n, 0.05, 3 * std::sqrt(0.05 * 0.95 / n));
  EXPECT_NEAR(short_returns / n, 0.03, 3 * std::sqrt(0.03 * 0.97 / n));
  EXPECT_EQ(exact + dropouts + short_returns, beams);
}

TEST(RealisticLidar, AMixedPixelReadsBetweenTheTwoSurfacesOfADepthEdge) {
  // A pillar 2 m in front of the robot in the 20 m room: the beams at its edges see 2 m and
  // their neighbours about 8 m.
  Room room;
  for (int r = 0; r < 400; ++r)
    for (int col = 0; col < 400; ++col) {
      const Point2 p = room.grid.cellCentre({col, r});
      if (p.x > 12.0 && p.x < 12.5 && p.y > 9.5 && p.y < 10.5)
        room.grid.set({col, r}, CellState::kOccupied);
    }
  Config c = lidarOnly(true);
  c.world.lidar_dropout_probability = 0.0;
  c.world.lidar_short_return_probability = 0.0;
  c.world.lidar_mixed_pixel_probability = 1.0;
  Simulator clean_sim(room.grid, lidarOnly(false), {10.0, 10.0, 0.0});
  Simulator sim(room.grid, c, {10.0, 10.0, 0.0});
  const StepResult truth = clean_sim.step({0.0, 0.0});
  const StepResult faulty = sim.step({0.0, 0.0});
  const std::vector<double>& t = truth.scan->ranges;
  const std::vector<double>& f = faulty.scan->ranges;
  int mixed = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double left = t[(i + t.size() - 1) % t.size()], right = t[(i + 1) % t.size()];
    const bool edge_left = i > 0 && std::abs(left - t[i]) >= c.world.lidar_depth_edge_m;
    const bool edge_right =
        i + 1 < t.size() && std::abs(right - t[i]) >= c.world.lidar_depth_edge_m;
    if (!edge_left && !edge_right) {
      EXPECT_EQ(f[i], t[i]) << "beam " << i << " is on no depth edge";
      continue;
    }
    const double other = edge_left ? left : right;
    EXPECT_GE(f[i], std::min(t[i], other) - 1e-9);
    EXPECT_LE(f[i], std::max(t[i], other) + 1e-9);
    ++mixed;
  }
  EXPECT_GE(mixed, 4);  // both edges of the pillar, both sides of each
}

TEST(RealisticLidar, TheCleanProfileDrawsNoFault) {
  Room room;
  Config clean = lidarOnly(false);
  clean.world.lidar_dropout_probability = 1.0;  // the realistic keys do not apply when clean
  Simulator a(room.grid, clean, {10.0, 10.0, 0.0});
  Simulator b(room.grid, lidarOnly(false), {10.0, 10.0, 0.0});
  EXPECT_EQ(a.step({0.0, 0.0}).scan->ranges, b.step({0.0, 0.0}).scan->ranges);
}

}  // namespace
}  // namespace marblebot
