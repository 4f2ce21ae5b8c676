// The closed doors as the lidar saw them (evaluation, issue #19): beams ending on a closed
// door's leaf, counted against a hand computation of the angles the leaf subtends. The scan is
// cast on the world's grid as the simulator's lidar would (noise-free).
#include <gtest/gtest.h>

#include <cmath>

#include "marblebot/map/raster.h"
#include "marblebot/runner/observers.h"

namespace marblebot {
namespace {

constexpr double kCellM = 0.05;

// An 8 x 6 m hall, a wall across it at x 4.0-4.2 m with a doorway at y 2.5-3.5 m.
OccupancyGrid hallWithDoorway() {
  OccupancyGrid map(160, 120, kCellM, {0.0, 0.0});
  for (int row = 0; row < 120; ++row)
    for (int col = 80; col < 84; ++col)
      if (row < 50 || row >= 70) map.set({col, row}, CellState::kOccupied);
  return map;
}

void fill(OccupancyGrid& grid, int col_from, int col_to, int row_from, int row_to) {
  for (int row = row_from; row < row_to; ++row)
    for (int col = col_from; col < col_to; ++col) grid.set({col, row}, CellState::kOccupied);
}

// 360 beams 1 degree apart from the robot's centre (no mount offset), cast on `world`.
LaserScan scanOf(const OccupancyGrid& world, const Pose2& robot) {
  LaserScan scan;
  scan.angle_min_rad = -kPi;
  scan.angle_increment_rad = kPi / 180.0;
  scan.range_min_m = 0.05;
  scan.range_max_m = 12.0;
  for (int i = 0; i < 360; ++i) {
    const double angle = robot.theta + scan.beamAngle(static_cast<std::size_t>(i));
    const std::optional<double> r = castRayOnGrid(world, {robot.x, robot.y}, angle, 12.0);
    scan.ranges.push_back(r ? *r : std::numeric_limits<double>::infinity());
  }
  return scan;
}

const ClosedDoor kDoor{{4.1, 2.525}, {4.1, 3.475}};

TEST(DoorSightings, BeamsOnAClosedLeafAreTheAnglesItSubtends) {
  const OccupancyGrid map = hallWithDoorway();
  OccupancyGrid world = map;
  fill(world, 80, 84, 50, 70);  // the door closed
  const Pose2 robot{1.0, 3.0, 0.0};
  // The leaf's face x = 4.0, y 2.5-3.5, from (1, 3): within atan(0.5 / 3) = 9.46 degrees of
  // the heading, so beams -9 .. 9 degrees.
  EXPECT_EQ(beamsEndingOnLeaf(scanOf(world, robot), robot, map, world, kDoor), 19);
  // Turned: the same beams by bearing, other indices.
  const Pose2 turned{1.0, 3.0, 0.7};
  EXPECT_EQ(beamsEndingOnLeaf(scanOf(world, turned), turned, map, world, kDoor), 19);
}

TEST(DoorSightings, AnOpenDoorAndTheWallBesideItAreNoLeaf) {
  const OccupancyGrid map = hallWithDoorway();
  const Pose2 robot{1.0, 3.0, 0.0};
  // Open: the beams go through to the hall's far border, the wall beside it is mapped.
  EXPECT_EQ(beamsEndingOnLeaf(scanOf(map, robot), robot, map, map, kDoor), 0);
  // Closed, seen along the wall from 0.1 m beside its face (x 3.9, y 0.5, looking up): a
  // beam at angle b crosses x = 4.0 at y = 0.5 + 0.1 tan(b); the leaf's 2.5-3.5 m is
  // 87.1-88.1 degrees, so only the 88 degree beam reaches it (87 meets the mapped wall at 2.41).
  OccupancyGrid world = map;
  fill(world, 80, 84, 50, 70);
  const Pose2 beside{3.9, 0.5, 0.0};
  EXPECT_EQ(beamsEndingOnLeaf(scanOf(world, beside), beside, map, world, kDoor), 1);
}

TEST(DoorSightings, WhatStandsInFrontHidesTheLeaf) {
  const OccupancyGrid map = hallWithDoorway();
  OccupancyGrid world = map;
  fill(world, 80, 84, 50, 70);
  fill(world, 50, 52, 57, 63);  // an unmapped box at x 2.5-2.6, y 2.85-3.15
  const Pose2 robot{1.0, 3.0, 0.0};
  // The box's face x = 2.5 hides the beams within atan(0.15 / 1.5) = 5.7 degrees: -5 .. 5 (at
  // 6 degrees a beam passes 3.158 m, above it); 19 - 11 = 8 reach the leaf. The box's own
  // returns are unmapped too, but 1.6 m from the door's line.
  EXPECT_EQ(beamsEndingOnLeaf(scanOf(world, robot), robot, map, world, kDoor), 8);
}

}  // namespace
}  // namespace marblebot
