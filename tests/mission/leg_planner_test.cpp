// The mission's leg planner (private to the mission library; the test reaches its header).
#include "leg_planner.h"

#include <gtest/gtest.h>

#include <cmath>

#include "marblebot/map/distance_field.h"
#include "marblebot/map/occupancy_grid.h"
#include "marblebot/planning/path_planner.h"

namespace marblebot::mission_detail {
namespace {

// A 6 m x 4 m room of 0.05 m cells split at y = 2 by a wall 0.1 m thick, with one door
// `door_width_m` wide whose centre is at x = door_centre_x.
OccupancyGrid roomSplitByAWallWithOneDoor(double door_width_m, double door_centre_x) {
  OccupancyGrid grid(120, 80, 0.05, {0.0, 0.0}, CellState::kOccupied);
  for (int row = 2; row < 78; ++row)
    for (int col = 2; col < 118; ++col) {
      const Point2 c = grid.cellCentre({col, row});
      const bool in_wall =
          std::abs(c.y - 2.0) < 0.05 && std::abs(c.x - door_centre_x) > door_width_m / 2;
      if (!in_wall) grid.set({col, row}, CellState::kFree);
    }
  return grid;
}

LegPlannerOptions gridLegOptions(double fine_lattice_cell_m) {
  LegPlannerOptions o;
  o.planner.kind = PlannerKind::kOmpl;
  o.planner.algorithm = PlanningAlgorithm::kGrid;
  o.planner.clearance_m = 0.30;  // robot radius 0.25 + margin 0.05
  o.planner.grid_cell_m = 0.1;
  o.wide_margin_m = 0.0;  // no wider tries: level 2 alone
  o.fine_lattice_cell_m = fine_lattice_cell_m;
  return o;
}

// A door 0.75 m wide (in whole cells: 0.7-0.8 m, its middle 0.35-0.40 m from the jambs) leaves
// the robot's centre a band 0.1-0.2 m wide at the bare clearance of 0.30 m: a path exists
// (independent truth: the door's geometry, checked on the field at its middle). Whether the
// 0.1 m lattice has nodes and edges in that band depends on where the door lies against it; over
// door centres half a cell apart, the door is always found with mission.fine_lattice_cell_m
// 0.05, and the path keeps the clearance (the field sampled along it every centimetre), while the
// coarse lattice alone misses it at some offsets (the office_7 seed 2 wing of issue #19, whose
// way round passed a door with 0.354 m at its middle).
TEST(LegPlanner, AFineLatticeFindsTheDoorTheCoarseOneMisses) {
  int coarse_misses = 0;
  for (int shift = 0; shift < 4; ++shift) {
    const double centre_x = 3.0 + 0.025 * shift;
    const OccupancyGrid grid = roomSplitByAWallWithOneDoor(0.75, centre_x);
    const DistanceField field(grid);
    ASSERT_GE(field.atWorld({centre_x, 2.0}), 0.35) << "door centre " << centre_x;
    const RoomDecomposition no_rooms;
    LegPlanner coarse(grid, field, no_rooms, gridLegOptions(0.0));
    LegPlanner fine(grid, field, no_rooms, gridLegOptions(0.05));
    const Point2 from{1.5, 1.0}, to{4.5, 3.0};
    if (!coarse.plan(from, to).path) ++coarse_misses;
    const Leg leg = fine.plan(from, to);
    ASSERT_TRUE(leg.path) << "door centre " << centre_x;
    EXPECT_GE(pathClearance(field, *leg.path, 0.01), 0.30 - 1e-9) << "door centre " << centre_x;
  }
  EXPECT_GE(coarse_misses, 1) << "no door offset the coarse lattice misses: the test shows nothing";
}

// The room beside a path through a door 0.8 m wide (x 2.6-3.4 in whole cells), for
// control.narrow_room_m: the vertex 0.5 m before the door counts the door's 0.4 - 0.25 m, the one
// 0.45 m past it (whose stretch starts 0.25 m before it) the jamb corners' 0.45 m, and the start
// the wall's distance from its stretch's end, 1 m along the first leg. Independent truth: the
// door's geometry (to within the field's half-cell).
TEST(RoomBesidePath, IsTheLeastClearanceBeyondTheRobotNearEachVertex) {
  const OccupancyGrid grid = roomSplitByAWallWithOneDoor(0.8, 3.0);
  const DistanceField field(grid);
  const std::vector<Point2> path{{1.5, 1.0}, {3.0, 1.5}, {3.0, 2.5}, {4.5, 3.0}};
  const double radius = 0.25;
  const std::vector<double> room = roomBesidePath(path, field, radius);
  ASSERT_EQ(room.size(), path.size());
  EXPECT_NEAR(room[1], 0.4 - radius, 0.03);
  EXPECT_NEAR(room[2], std::hypot(0.4, 0.2) - radius, 0.03);
  const Point2 stretch_end{1.5 + 1.5 / std::hypot(1.5, 0.5), 1.0 + 0.5 / std::hypot(1.5, 0.5)};
  EXPECT_NEAR(room[0], 1.95 - stretch_end.y - radius, 0.03);  // the wall's face at y = 1.95
  EXPECT_DOUBLE_EQ(roomBesidePath({{3.0, 2.0}}, field, 1.0)[0], 0.0);  // never below 0
}

}  // namespace
}  // namespace marblebot::mission_detail
