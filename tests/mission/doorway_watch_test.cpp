// The doorway watch (src/mission/doorway_watch.h, issue #19): two rooms joined by a 1 m doorway,
// scans cast on a hand-made world by the map module's ray caster and exact ray-disc hits (not
// the code under test). A leaf filling the doorway is called closed and confirmed after ten
// scans; the open doorway never is; a person standing in front of it and a marble just behind
// it are not a closed door; a doorway already marked in the planning map is not watched.
#include "doorway_watch.h"

#include <gtest/gtest.h>

#include <vector>

#include "marblebot/map/doorways.h"
#include "test_scans.h"

namespace marblebot::mission_detail {
namespace {

constexpr double kCell = 0.05;

// Two rooms (-4 < x < 4, -2 < y < 2) split by a wall 0.2 m thick at x = 0 with a doorway at
// -0.5 < y < 0.5; `closed` fills the doorway (the world with its door shut).
OccupancyGrid twoRooms(bool closed) {
  OccupancyGrid grid(180, 100, kCell, {-4.5, -2.5}, CellState::kOccupied);
  for (int row = 0; row < grid.rows(); ++row)
    for (int col = 0; col < grid.cols(); ++col) {
      const Point2 p = grid.cellCentre({col, row});
      const bool room = p.x > -4.0 && p.x < 4.0 && p.y > -2.0 && p.y < 2.0;
      const bool wall = p.x > -0.1 && p.x < 0.1 && (closed || p.y < -0.5 || p.y > 0.5);
      if (room && !wall) grid.set({col, row}, CellState::kFree);
    }
  return grid;
}

using test_scans::Disc;
using test_scans::scanOf;

struct Called {
  DoorwayCall call;
  int hits = 0, judged = 0;
};

Called callFrom(const OccupancyGrid& world, const Pose2& robot,
                const std::vector<Disc>& discs = {}) {
  const OccupancyGrid map = twoRooms(false);
  const std::vector<Doorway> doorways = findDoorways(map);
  EXPECT_EQ(doorways.size(), 1u);
  const LaserScan scan = scanOf(world, robot, discs);
  Called c{};
  c.call = callDoorway(doorways.front(), doorwayBand(map, doorways.front()), scan,
                       robot.compose(scan.mount), DoorwayWatchOptions{}, &c.hits, &c.judged);
  return c;
}

TEST(DoorwayWatch, TheMapsDoorwayIsFoundWhereItWasDrawn) {
  const std::vector<Doorway> doorways = findDoorways(twoRooms(false));
  ASSERT_EQ(doorways.size(), 1u);
  const Doorway& d = doorways.front();
  EXPECT_NEAR(d.middle().x, 0.0, kCell);
  EXPECT_NEAR(d.middle().y, 0.0, kCell);
  // The end cells' centres: the 1 m gap less a cell.
  EXPECT_NEAR(distance(d.a, d.b), 1.0 - kCell, 1e-9);
  EXPECT_EQ(d.cells.size(), 4u * 20u);  // 4 columns of the wall, 20 rows of the gap
  EXPECT_TRUE(findDoorways(twoRooms(true)).empty());
}

TEST(DoorwayWatch, ALeafFillingTheDoorwayIsCalledClosedFromAcrossTheRoom) {
  for (const Pose2& robot :
       {Pose2{-3.0, 0.0, 0.0}, Pose2{-2.5, 1.2, -0.4}, Pose2{2.5, -1.0, 3.0}}) {
    const Called c = callFrom(twoRooms(true), robot);
    EXPECT_EQ(c.call, DoorwayCall::kClosed) << robot.x << ", " << robot.y;
    EXPECT_GE(c.hits, 4);
    EXPECT_EQ(c.hits, c.judged);
  }
}

TEST(DoorwayWatch, TheOpenDoorwayIsCalledOpen) {
  const Called c = callFrom(twoRooms(false), {-3.0, 0.0, 0.0});
  EXPECT_EQ(c.call, DoorwayCall::kOpen);
  EXPECT_EQ(c.hits, 0);
  EXPECT_GE(c.judged, 4);
}

TEST(DoorwayWatch, APersonInFrontOfTheDoorwayOrAMarbleJustBehindItIsNoClosedDoor) {
  // A person 1 m in front hides the doorway: their returns end before it, no say.
  EXPECT_EQ(callFrom(twoRooms(false), {-3.0, 0.0, 0.0}, {Disc{{-1.0, 0.0}, 0.25}}).call,
            DoorwayCall::kNoSay);
  // A marble (0.5 m radius) whose surface is 0.05 m past the wall: its returns end at the
  // doorway's band across the middle of the opening only, and on a circle of its radius.
  const Called marble = callFrom(twoRooms(false), {-3.0, 0.0, 0.0}, {Disc{{0.65, 0.0}, 0.5}});
  EXPECT_NE(marble.call, DoorwayCall::kClosed);
  EXPECT_GE(marble.hits, 4);  // it would have been called closed by the beams alone
}

TEST(DoorwayWatch, AClosedDoorwayIsConfirmedOnItsTenthScanAndOnlyOnce) {
  const OccupancyGrid map = twoRooms(false), world = twoRooms(true);
  DoorwayWatch watch(map, DoorwayWatchOptions{});
  const Pose2 robot{-3.0, 0.3, 0.1};
  const LaserScan scan = scanOf(world, robot);
  for (int k = 1; k <= 9; ++k) EXPECT_TRUE(watch.observe(0.1 * k, scan, robot, map).empty()) << k;
  EXPECT_EQ(watch.observe(1.0, scan, robot, map), std::vector<std::size_t>{0});
  // Marked in the planning map now: not watched, so never confirmed again while it stays marked.
  OccupancyGrid planning = map;
  for (const CellIndex& c : watch.doorways().front().cells) planning.set(c, CellState::kOccupied);
  for (int k = 11; k <= 40; ++k) EXPECT_TRUE(watch.observe(0.1 * k, scan, robot, planning).empty());
}

TEST(DoorwayWatch, TheOpenDoorwayIsNeverConfirmedAndAnOpenCallStartsTheCountOver) {
  const OccupancyGrid map = twoRooms(false), closed = twoRooms(true);
  DoorwayWatch watch(map, DoorwayWatchOptions{});
  const Pose2 robot{-3.0, 0.0, 0.0};
  const LaserScan open_scan = scanOf(map, robot), closed_scan = scanOf(closed, robot);
  double t = 0.0;
  for (int k = 0; k < 50; ++k) EXPECT_TRUE(watch.observe(t += 0.1, open_scan, robot, map).empty());
  // Nine closed scans, one open (someone opened it), nine closed again: no confirmation.
  for (int k = 0; k < 9; ++k) EXPECT_TRUE(watch.observe(t += 0.1, closed_scan, robot, map).empty());
  EXPECT_TRUE(watch.observe(t += 0.1, open_scan, robot, map).empty());
  for (int k = 0; k < 9; ++k) EXPECT_TRUE(watch.observe(t += 0.1, closed_scan, robot, map).empty());
  EXPECT_EQ(watch.observe(t += 0.1, closed_scan, robot, map).size(), 1u);
}

}  // namespace
}  // namespace marblebot::mission_detail
