// AvoidanceGate on a synthetic grid and hand-built scans whose geometry is worked out here: a
// wall across the room 0.4 m in front of the scanner, or open space ahead with an unmapped box
// or a mapped marble in it.
#include "marblebot/avoidance/avoidance_gate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace marblebot {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
const Pose2 kRobot{1.0, 5.0, 0.0};  // facing +x; the scanner 0.1 m ahead, at (1.1, 5.0)

// 10 x 10 m, 5 cm cells, origin (0, 0); with `wall`, a band x in [1.5, 1.7] over the full height.
OccupancyGrid room(bool wall) {
  OccupancyGrid grid(200, 200, 0.05, {0.0, 0.0});
  if (wall)
    for (int row = 0; row < grid.rows(); ++row)
      for (int col = 30; col < 34; ++col) grid.set({col, row}, CellState::kOccupied);
  return grid;
}

// 200 beams over 270 deg, scanner 0.1 m ahead of the robot centre, no returns.
LaserScan emptyScan() {
  LaserScan s;
  s.angle_min_rad = degToRad(-135.0);
  s.angle_increment_rad = degToRad(270.0) / 199.0;
  s.range_max_m = 10.0;
  s.mount = {0.1, 0.0, 0.0};
  s.ranges.assign(200, kInf);
  return s;
}

// Sets the range of every beam within max_bearing of `bearing` (rad) from the scanner.
void setReturns(LaserScan& s, double bearing, double max_bearing, double (*range)(double)) {
  for (std::size_t i = 0; i < s.ranges.size(); ++i)
    if (std::abs(s.beamAngle(i) - bearing) <= max_bearing) s.ranges[i] = range(s.beamAngle(i));
}

// The wall band seen from the scanner: it starts 0.4 m ahead.
double wallRange(double bearing) {
  return 0.4 / std::cos(bearing);
}
double boxRange(double /*bearing*/) {
  return 0.35;
}

AvoidanceGateOptions options() {
  AvoidanceGateOptions o;  // centre sector: |bearing| <= 0.2 * 270 / 2 = 27 deg
  o.engage_range_m = 0.45;
  o.unexplained_margin_m = 0.3;
  o.mask_radius_m = 0.7;
  return o;
}

TEST(AvoidanceGate, AReturnTheMapExplainsDoesNotEngage) {
  const OccupancyGrid grid = room(true);
  LaserScan scan = emptyScan();
  setReturns(scan, 0.0, degToRad(60.0), wallRange);  // 0.40 m straight ahead: close, but mapped
  ASSERT_LT(scan.ranges[99], 0.45);
  AvoidanceGate gate(grid, options());
  EXPECT_FALSE(gate.engage(scan, kRobot, {}, 10.0));
  EXPECT_FALSE(hasUnexplainedReturnAhead(grid, scan, kRobot, 10.0, options()));
}

TEST(AvoidanceGate, AnUnmappedBoxAheadEngages) {
  const OccupancyGrid grid = room(false);
  LaserScan scan = emptyScan();
  setReturns(scan, 0.0, degToRad(10.0), boxRange);
  AvoidanceGate gate(grid, options());
  EXPECT_TRUE(gate.engage(scan, kRobot, {}, 10.0));
  // In front of the mapped wall, 0.35 m where the map says 0.40 m is within the 0.3 m margin
  // (explained: the wall, ranged short); 0.09 m is 0.31 m short of it (unexplained).
  const OccupancyGrid walled = room(true);
  EXPECT_FALSE(hasUnexplainedReturnAhead(walled, scan, kRobot, 10.0, options()));
  setReturns(scan, 0.0, degToRad(10.0), [](double) { return 0.09; });
  EXPECT_TRUE(hasUnexplainedReturnAhead(walled, scan, kRobot, 10.0, options()));
}

TEST(AvoidanceGate, AMaskedMarbleDoesNotEngage) {
  const OccupancyGrid grid = room(false);
  LaserScan scan = emptyScan();
  setReturns(scan, 0.0, degToRad(10.0), boxRange);
  // A marble of radius 0.5 whose surface is the 0.35 m return: centre 0.85 m ahead of the
  // scanner; every return of the box lies within 0.7 m of it.
  const Point2 marble{1.1 + 0.85, 5.0};
  AvoidanceGate gate(grid, options());
  EXPECT_FALSE(gate.engage(scan, kRobot, {marble}, 10.0));
  EXPECT_EQ(gate.maskedScan().ranges[99], kInf);
  EXPECT_EQ(scan.ranges[99], 0.35);  // the scan itself is left alone
  // A marble elsewhere masks nothing here.
  EXPECT_TRUE(gate.engage(scan, kRobot, {{1.0, 8.0}}, 10.0));
  EXPECT_EQ(gate.maskedScan().ranges[99], 0.35);
}

TEST(AvoidanceGate, AReturnBeyondTheGoalOrOutsideTheCentreDoesNotEngage) {
  const OccupancyGrid grid = room(false);
  LaserScan ahead = emptyScan();
  setReturns(ahead, 0.0, degToRad(10.0), boxRange);
  AvoidanceGate gate(grid, options());
  EXPECT_FALSE(gate.engage(ahead, kRobot, {}, 0.3));  // the path ends before the box
  EXPECT_TRUE(gate.engage(ahead, kRobot, {}, 0.36));
  LaserScan side = emptyScan();
  setReturns(side, degToRad(60.0), degToRad(10.0), boxRange);  // 50-70 deg: not ahead
  EXPECT_FALSE(gate.engage(side, kRobot, {}, 10.0));
  LaserScan far = emptyScan();
  setReturns(far, 0.0, degToRad(10.0), [](double) { return 0.5; });  // beyond the engage range
  EXPECT_FALSE(gate.engage(far, kRobot, {}, 10.0));
}

}  // namespace
}  // namespace marblebot

namespace marblebot {
namespace {

// A box met at a slant (issue #19): its near face 0.35 m from the scanner at bearings 35-45 deg,
// outside the centre sector (27 deg). Hand geometry: the endpoints' lateral offsets in the robot
// frame are 0.35 sin(bearing) = 0.20-0.25 m, inside a 0.35 m corridor half width, and their x
// = 0.1 + 0.35 cos(bearing) = 0.35-0.39 m, inside a 0.7 m corridor.
double slantRange(double /*bearing*/) {
  return 0.35;
}

TEST(AvoidanceGate, AnUnmappedBoxAtASlantEngagesOnlyWithTheCorridor) {
  const OccupancyGrid grid = room(false);
  LaserScan scan = emptyScan();
  setReturns(scan, degToRad(40.0), degToRad(5.0), slantRange);
  AvoidanceGateOptions options;
  EXPECT_FALSE(hasUnexplainedReturnAhead(grid, scan, kRobot, 10.0, options));
  options.corridor_half_width_m = 0.35;
  options.corridor_length_m = 0.7;
  EXPECT_TRUE(hasUnexplainedReturnAhead(grid, scan, kRobot, 10.0, options));
  // Narrower than the offsets (0.20 m at 35 deg): out of the corridor again.
  options.corridor_half_width_m = 0.15;
  EXPECT_FALSE(hasUnexplainedReturnAhead(grid, scan, kRobot, 10.0, options));
}

TEST(AvoidanceGate, ALoneSpuriousReturnEngagesOnlyWhenOneBeamIsEnough) {
  const OccupancyGrid grid = room(false);
  LaserScan scan = emptyScan();
  scan.ranges[99] = 0.2;  // one beam straight ahead, its neighbours see nothing
  AvoidanceGateOptions o = options();
  EXPECT_TRUE(hasUnexplainedReturnAhead(grid, scan, kRobot, 10.0, o));
  o.min_beams = 2;
  EXPECT_FALSE(hasUnexplainedReturnAhead(grid, scan, kRobot, 10.0, o));
  // A neighbour 0.15 m farther does not back it (more than 0.1 m apart); one 0.05 m farther does.
  scan.ranges[100] = 0.35;
  EXPECT_FALSE(hasUnexplainedReturnAhead(grid, scan, kRobot, 10.0, o));
  scan.ranges[100] = 0.25;
  EXPECT_TRUE(hasUnexplainedReturnAhead(grid, scan, kRobot, 10.0, o));
  // The box of the tests above, many beams wide, engages either way.
  LaserScan box = emptyScan();
  setReturns(box, 0.0, degToRad(10.0), boxRange);
  EXPECT_TRUE(hasUnexplainedReturnAhead(grid, box, kRobot, 10.0, o));
}

// A mapped wall along the robot's left, its face `lateral` (m) from the heading line, seen by
// the beams from 1 to 150 degrees left of the scanner's axis.
LaserScan sideWallScan(double lateral) {
  LaserScan scan = emptyScan();
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double b = scan.beamAngle(i);
    if (b > degToRad(1.0) && b < degToRad(150.0)) scan.ranges[i] = lateral / std::sin(b);
  }
  return scan;
}

// About to touch: a wall the map has, 0.27 m from the heading line (the hull 2 cm off it),
// does not engage as unexplained, but engages in a contact strip of radius 0.25 + 0.03 m
// ahead to 0.4 m; at 0.30 m it does not.
TEST(AvoidanceGate, AMappedWallAlongsideEngagesOnlyWithinTheContactStrip) {
  OccupancyGrid grid(200, 200, 0.05, {0.0, 0.0});
  for (int row = 90; row < 95; ++row)  // y in [5.25, 5.5]
    for (int col = 0; col < grid.cols(); ++col) grid.set({col, row}, CellState::kOccupied);
  const Pose2 robot{1.0, 4.98, 0.0};  // the wall's face 0.27 m to its left
  const LaserScan near = sideWallScan(0.27);
  AvoidanceGateOptions o = options();
  o.corridor_half_width_m = 0.35;
  o.corridor_length_m = 0.7;
  EXPECT_FALSE(hasUnexplainedReturnAhead(grid, near, robot, 10.0, o));  // the map explains it
  EXPECT_FALSE(hasReturnAboutToTouch(near, o));                         // off by default
  AvoidanceGate off(grid, o);
  EXPECT_FALSE(off.engage(near, robot, {}, 10.0));
  o.contact_half_width_m = 0.28;
  o.contact_length_m = 0.4;
  EXPECT_TRUE(hasReturnAboutToTouch(near, o));
  AvoidanceGate on(grid, o);
  EXPECT_TRUE(on.engage(near, robot, {}, 10.0));
  EXPECT_FALSE(hasReturnAboutToTouch(sideWallScan(0.30), o));
  // Behind the robot's centre only (beams beyond 112 degrees: 0.1 + 0.27 cot 112 < 0): not ahead.
  LaserScan behind = near;
  for (std::size_t i = 0; i < behind.ranges.size(); ++i)
    if (behind.beamAngle(i) < degToRad(112.0)) behind.ranges[i] = kInf;
  EXPECT_FALSE(hasReturnAboutToTouch(behind, o));
}

// The nearest unexplained return in the corridor ahead, for mission.slow_for_unexplained_m: a
// person-sized face 1.5 m ahead of the scanner across the heading line (beams within 8 deg) is
// 1.6 m ahead of the robot's centre (the scanner sits 0.1 m ahead of it); the same face in front
// of a mapped wall 1.6 m ahead of the scanner is explained (within the 0.3 m margin); beyond
// max_ahead_m, or off the corridor (the face at 40 deg to the left, 0.96 m off the heading
// line), it is not counted. Independent truth: the geometry of the hand-built scan.
TEST(NearestUnexplainedAhead, IsTheForwardDistanceOfTheClosestUnmappedReturnInTheCorridor) {
  const OccupancyGrid open = room(false);
  LaserScan scan = emptyScan();
  setReturns(scan, 0.0, degToRad(8.0), [](double b) { return 1.5 / std::cos(b); });
  const std::optional<double> ahead =
      nearestUnexplainedAhead(open, scan, kRobot, 0.35, 3.0, options());
  ASSERT_TRUE(ahead);
  EXPECT_NEAR(*ahead, 1.6, 1e-9);
  EXPECT_FALSE(nearestUnexplainedAhead(open, scan, kRobot, 0.35, 1.5, options()));
  // A wall band at x in [2.7, 2.9]: the map's ray from the scanner (1.1) ends 1.6 m ahead.
  OccupancyGrid walled(200, 200, 0.05, {0.0, 0.0});
  for (int row = 0; row < walled.rows(); ++row)
    for (int col = 54; col < 58; ++col) walled.set({col, row}, CellState::kOccupied);
  EXPECT_FALSE(nearestUnexplainedAhead(walled, scan, kRobot, 0.35, 3.0, options()));
  // Something nearer in the corridor counts first; one at a slant outside it does not.
  LaserScan two = scan;
  setReturns(two, degToRad(40.0), degToRad(3.0), [](double) { return 1.5; });
  EXPECT_NEAR(*nearestUnexplainedAhead(open, two, kRobot, 0.35, 3.0, options()), 1.6, 1e-9);
  setReturns(two, 0.0, degToRad(2.0), [](double b) { return 0.9 / std::cos(b); });
  EXPECT_NEAR(*nearestUnexplainedAhead(open, two, kRobot, 0.35, 3.0, options()), 1.0, 1e-9);
}

}  // namespace
}  // namespace marblebot
