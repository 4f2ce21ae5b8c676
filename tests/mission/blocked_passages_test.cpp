// Blocked passages (src/mission/blocked_passages.h, issue #19): the circle fit and the path's
// samples against hand computations, and scans of a hand-made world cast by the map module's
// ray caster (not the code under test): a door closed across a corridor is confirmed after the
// persistence and marked where it stands, an unmapped marble and the map's own walls never are,
// and a blockage that walks away is taken back when the lidar sees through it.
#include "blocked_passages.h"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <vector>

#include "marblebot/map/raster.h"
#include "test_scans.h"

namespace marblebot::mission_detail {
namespace {

constexpr double kCell = 0.05;

// A corridor 20 m long and 2 m wide (free for 0 < x < 20, -1 < y < 1), walls round it.
OccupancyGrid corridor() {
  OccupancyGrid grid(440, 60, kCell, {-1.0, -1.5}, CellState::kOccupied);
  for (int row = 0; row < grid.rows(); ++row)
    for (int col = 0; col < grid.cols(); ++col) {
      const Point2 p = grid.cellCentre({col, row});
      if (p.x > 0.0 && p.x < 20.0 && p.y > -1.0 && p.y < 1.0)
        grid.set({col, row}, CellState::kFree);
    }
  return grid;
}

// The corridor with cells occupied across it at x in [x0, x0 + 0.1) (a closed door).
OccupancyGrid withDoorAt(OccupancyGrid grid, double x0) {
  for (int row = 0; row < grid.rows(); ++row)
    for (int col = 0; col < grid.cols(); ++col) {
      const Point2 p = grid.cellCentre({col, row});
      if (p.x >= x0 && p.x < x0 + 0.1) grid.set({col, row}, CellState::kOccupied);
    }
  return grid;
}

using test_scans::Disc;
using test_scans::scanOf;

BlockedPassageOptions options() {
  BlockedPassageOptions o;  // the defaults: robot radius 0.25 + 0.1, marble radius 0.5
  return o;
}

// The path from the robot along the corridor's middle to x = 15, sampled as the mission does.
std::vector<Point2> pathAhead(const Pose2& robot) {
  return pathSamplesAhead({{robot.x, robot.y}, {15.0, 0.0}}, 0.0, 3.0, 0.1);
}

// Scans at 10 Hz from `robot` for `seconds`; the blockages confirmed.
std::vector<BlockedPassage> watch(BlockedPassages& blocked, const OccupancyGrid& world,
                                  const Pose2& robot, const std::vector<Disc>& discs,
                                  double seconds, double& t) {
  std::vector<BlockedPassage> found;
  for (const double end = t + seconds; t < end - 1e-9; t += 0.1) {
    const LaserScan scan = scanOf(world, robot, discs);
    blocked.clearSeenThrough(scan, robot);
    if (auto p = blocked.observe(t, scan, robot, pathAhead(robot), {})) found.push_back(*p);
  }
  return found;
}

TEST(BlockedPassages, CircleFitRecoversAHandMadeCircleAndRefusesALine) {
  std::vector<Point2> arc;
  for (int k = 0; k <= 12; ++k) {
    const double a = degToRad(-60.0 + 10.0 * k);
    arc.push_back({1.0 + 0.5 * std::cos(a), 2.0 + 0.5 * std::sin(a)});
  }
  const std::optional<CircleFit> fit = fitCircle(arc);
  ASSERT_TRUE(fit);
  EXPECT_NEAR(fit->centre.x, 1.0, 1e-9);
  EXPECT_NEAR(fit->centre.y, 2.0, 1e-9);
  EXPECT_NEAR(fit->radius_m, 0.5, 1e-9);
  EXPECT_LT(fit->rms_m, 1e-9);
  EXPECT_FALSE(fitCircle({{0, 0}, {1, 1}, {2, 2}, {3, 3}}));
  EXPECT_FALSE(fitCircle({{0, 0}, {1, 1}}));
}

TEST(BlockedPassages, PathSamplesFollowThePathFromTheProgressOn) {
  const std::vector<Point2> s = pathSamplesAhead({{0, 0}, {2, 0}, {2, 2}}, 1.0, 2.0, 0.5);
  const std::vector<Point2> expected{{1, 0}, {1.5, 0}, {2, 0}, {2, 0.5}, {2, 1}};
  ASSERT_EQ(s.size(), expected.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_NEAR(s[i].x, expected[i].x, 1e-12);
    EXPECT_NEAR(s[i].y, expected[i].y, 1e-12);
  }
  // The end is included when it lies in the stretch.
  const std::vector<Point2> tail = pathSamplesAhead({{0, 0}, {1, 0}}, 0.5, 3.0, 0.3);
  EXPECT_NEAR(tail.back().x, 1.0, 1e-12);
}

TEST(BlockedPassages, ADoorClosedAcrossTheCorridorIsMarkedWhereItStandsAfterThePersistence) {
  const OccupancyGrid map = corridor();
  const OccupancyGrid world = withDoorAt(map, 5.0);
  BlockedPassages blocked(map, DistanceField(map), options());
  const Pose2 robot{3.0, 0.0, 0.0};
  double t = 0.0;
  EXPECT_TRUE(watch(blocked, world, robot, {}, 0.95, t).empty());  // not yet: persist_s 1
  const std::vector<BlockedPassage> found = watch(blocked, world, robot, {}, 0.3, t);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_NEAR(found[0].middle().x, 5.0, 0.06);
  EXPECT_NEAR(found[0].middle().y, 0.0, 0.2);
  // Every marked cell is a door cell; the marks reach across the corridor but for the cells
  // next to the walls (the map explains those).
  int marked = 0;
  double lowest = 1.0, highest = -1.0;
  for (int row = 0; row < map.rows(); ++row)
    for (int col = 0; col < map.cols(); ++col) {
      if (map.at({col, row}) == blocked.grid().at({col, row})) continue;
      ++marked;
      const Point2 p = map.cellCentre({col, row});
      EXPECT_EQ(world.at({col, row}), CellState::kOccupied) << p.x << " " << p.y;
      lowest = std::min(lowest, p.y), highest = std::max(highest, p.y);
    }
  EXPECT_EQ(marked, found[0].cells_marked);
  EXPECT_LT(lowest, -0.8);
  EXPECT_GT(highest, 0.8);
  // The planning map's field sees the door: no way past it for a robot of radius 0.25.
  double widest_gap = 0.0;
  for (double y = -0.95; y <= 0.95; y += 0.01)
    widest_gap = std::max(widest_gap, blocked.field().atWorld({5.025, y}));
  EXPECT_LT(widest_gap, 0.25);
  // Seen again, it is explained by the planning map: not found twice.
  EXPECT_TRUE(watch(blocked, world, robot, {}, 3.0, t).empty());
  EXPECT_EQ(blocked.passages().size(), 1u);
}

TEST(BlockedPassages, AMarbleNotMappedYetAndTheMapsOwnWallsAreNotBlockages) {
  const OccupancyGrid map = corridor();
  BlockedPassages blocked(map, DistanceField(map), options());
  double t = 0.0;
  const Disc marble{{5.0, 0.2}, 0.5};
  EXPECT_TRUE(watch(blocked, map, {3.0, 0.0, 0.0}, {marble}, 3.0, t).empty());
  EXPECT_TRUE(watch(blocked, map, {3.0, 0.5, 0.3}, {}, 3.0, t).empty());
  // The same place with a smaller round thing (a bin of radius 0.2) is a blockage.
  EXPECT_EQ(watch(blocked, map, {3.0, 0.0, 0.0}, {{{5.0, 0.2}, 0.2}}, 1.5, t).size(), 1u);
}

// A drum of about a marble's radius is spared as a marble, until the mission says what stands
// there is not one (mission.reject_unround_marbles): then it blocks the way and is marked.
TEST(BlockedPassages, ADrumFoundNotToBeAMarbleIsABlockage) {
  const OccupancyGrid map = corridor();
  BlockedPassages blocked(map, DistanceField(map), options());
  double t = 0.0;
  const Disc drum{{5.0, 0.2}, 0.4};  // within marble_radius_tolerance_m of the marble's 0.5
  EXPECT_TRUE(watch(blocked, map, {3.0, 0.0, 0.0}, {drum}, 3.0, t).empty());
  blocked.notAMarble({5.1, 0.25});  // where the camera put it: near, not exact
  const std::vector<BlockedPassage> found = watch(blocked, map, {3.0, 0.0, 0.0}, {drum}, 1.5, t);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_LT(distance(found[0].middle(), drum.centre), drum.radius_m + 0.05);
}

TEST(BlockedPassages, ABlockageThatWalksAwayIsTakenBackWhenSeenThrough) {
  const OccupancyGrid map = corridor();
  BlockedPassages blocked(map, DistanceField(map), options());
  const Pose2 robot{12.0, 0.0, 0.0};  // the corridor's end wall 7.9 m ahead of the scanner
  double t = 0.0;
  const Disc person{{14.0, 0.0}, 0.25};
  ASSERT_EQ(watch(blocked, map, robot, {person}, 1.5, t).size(), 1u);
  // Standing there it stays marked, seen from where it was found or from elsewhere.
  EXPECT_TRUE(blocked.clearSeenThrough(scanOf(map, robot, {person}), robot).empty());
  for (const Pose2& elsewhere : {Pose2{12.5, 0.7, -0.3}, Pose2{13.0, -0.6, 0.5}})
    EXPECT_TRUE(blocked.clearSeenThrough(scanOf(map, elsewhere, {person}), elsewhere).empty());
  EXPECT_EQ(blocked.passages().size(), 1u);
  // Gone: the beams through it end at the corridor's far wall.
  const std::vector<BlockedPassage> cleared =
      blocked.clearSeenThrough(scanOf(map, robot, {}), robot);
  ASSERT_EQ(cleared.size(), 1u);
  EXPECT_TRUE(blocked.passages().empty());
  EXPECT_EQ(blocked.history().size(), 1u);
  for (int row = 0; row < map.rows(); ++row)
    for (int col = 0; col < map.cols(); ++col)
      ASSERT_EQ(map.at({col, row}), blocked.grid().at({col, row}));
  EXPECT_NEAR(blocked.field().atWorld({14.0, 0.0}), DistanceField(map).atWorld({14.0, 0.0}), 1e-9);
}

TEST(BlockedPassages, APersonWalkingAcrossThePathIsNotMarkedUntilItStands) {
  const OccupancyGrid map = corridor();
  BlockedPassages blocked(map, DistanceField(map), options());
  const Pose2 robot{3.0, 0.0, 0.0};
  double t = 0.0;
  // Walking slowly (0.5 m/s) across the corridor at x = 5 from y = -0.8 to 0.2: the cells of its
  // face are hit on well over 30% of the scans, and its trail would close the corridor.
  for (; t < 2.0 - 1e-9; t += 0.1) {
    const LaserScan scan = scanOf(map, robot, {{{5.0, -0.8 + 0.5 * t}, 0.25}});
    blocked.clearSeenThrough(scan, robot);
    EXPECT_FALSE(blocked.observe(t, scan, robot, pathAhead(robot), {})) << t;
  }
  // Standing there, it is.
  EXPECT_EQ(watch(blocked, map, robot, {{{5.0, 0.2}, 0.25}}, 1.5, t).size(), 1u);
}

TEST(BlockedPassages, AClosedDoorSeenFromASlantStaysMarked) {
  const OccupancyGrid map = corridor();
  const OccupancyGrid world = withDoorAt(map, 15.0);
  BlockedPassages blocked(map, DistanceField(map), options());
  double t = 0.0;
  ASSERT_EQ(watch(blocked, world, {12.5, 0.0, 0.0}, {}, 1.5, t).size(), 1u);
  for (double y = -0.7; y <= 0.7; y += 0.35)
    for (double x = 11.0; x <= 14.5; x += 0.5) {
      const Pose2 at{x, y, std::atan2(-y, 15.0 - x)};
      EXPECT_TRUE(blocked.clearSeenThrough(scanOf(world, at, {}), at).empty()) << x << " " << y;
    }
  EXPECT_EQ(blocked.passages().size(), 1u);
}

TEST(BlockedPassages, UndoneBlockagesAreNotConfirmedThereAgain) {
  const OccupancyGrid map = corridor();
  const OccupancyGrid world = withDoorAt(map, 5.0);
  BlockedPassages blocked(map, DistanceField(map), options());
  const Pose2 robot{3.0, 0.0, 0.0};
  double t = 0.0;
  ASSERT_EQ(watch(blocked, world, robot, {}, 1.5, t).size(), 1u);
  blocked.undoLast();
  EXPECT_TRUE(blocked.passages().empty());
  EXPECT_TRUE(blocked.history().empty());
  EXPECT_TRUE(watch(blocked, world, robot, {}, 3.0, t).empty());
}

TEST(BlockedPassages, ForgettingAllButTheLastKeepsOnlyTheNewestMarks) {
  const OccupancyGrid map = corridor();
  const OccupancyGrid world = withDoorAt(withDoorAt(map, 5.0), 12.0);
  BlockedPassages blocked(map, DistanceField(map), options());
  double t = 0.0;
  ASSERT_EQ(watch(blocked, world, {3.0, 0.0, 0.0}, {}, 1.5, t).size(), 1u);
  ASSERT_EQ(watch(blocked, world, {10.0, 0.0, 0.0}, {}, 1.5, t).size(), 1u);
  EXPECT_EQ(blocked.forgetAllButLast(), 1);
  ASSERT_EQ(blocked.passages().size(), 1u);
  EXPECT_NEAR(blocked.passages()[0].middle().x, 12.0, 0.06);
  EXPECT_EQ(blocked.history().size(), 2u);  // the record keeps both
  // The first door's cells are the map's again, and so is the field there; the second's stay.
  EXPECT_NEAR(blocked.field().atWorld({5.025, 0.0}), DistanceField(map).atWorld({5.025, 0.0}),
              1e-9);
  EXPECT_LT(blocked.field().atWorld({12.025, 0.0}), 0.05);
  EXPECT_EQ(blocked.forgetAllButLast(), 0);
  EXPECT_EQ(blocked.passages().size(), 1u);
}

}  // namespace
}  // namespace marblebot::mission_detail
