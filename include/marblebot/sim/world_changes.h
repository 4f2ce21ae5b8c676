#pragma once
// The world is not the map (issue #19, the realistic profile): the simulated world built from
// the map with seeded changes the robot is not told of.
//  - Unmapped boxes: world.unmapped_boxes yawed rectangles (sides in [unmapped_box_min_m,
//    unmapped_box_max_m]) at random free places, each where the map leaves at least a passage of
//    twice the robot's diameter all around it, so a box never closes a corridor by itself.
//  - Moved obstacles: a share of the map's free-standing obstacles (8-connected groups of
//    occupied cells at most 2 m across that do not touch the map's border) moved by up to
//    moved_obstacle_max_m along each axis to a place where the world is free over its
//    bounding box widened by the robot's diameter plus 0.1 m.
//  - Closed doors: a share of the map's doors closed by a wall. A door is a gap of 0.6-1.4 m in a
//    wall at most 0.5 m thick, with free space on both sides of the gap and the wall running on
//    past both of its ends; a door is closed only if the start stays connected to at least 60%
//    of the places it reached before, a place being a cell where the robot's centre keeps its
//    radius + 0.1 m from the walls (a way the robot can squeeze through but a planner with a
//    margin cannot is no way).
//  - Distractors: distractor_red_objects red boxes and cylinders and distractor_spheres spheres
//    of another colour, placed as the boxes are; the camera draws them as objects, the lidar
//    and the body meet their footprints (body_grid).
// Every change keeps clear of the robot's start (2 m). All randomness comes from one stream
// (RandomStream(seed, "world")), so a seed gives one world. The world's grid is what the
// simulator builds its walls, lidar and camera from; the robot keeps the map.
#include <cstdint>
#include <vector>
#include "marblebot/sim/simulator_side.h"

#include "marblebot/core/config.h"
#include "marblebot/core/pose.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/map/occupancy_grid.h"

namespace marblebot {

/// A box on the floor (world m, rad): centre, half sides along its own axes, yaw.
struct WorldBox {
  Point2 centre;
  double half_length_m = 0.0;
  double half_width_m = 0.0;
  double yaw_rad = 0.0;
};

/// A free-standing map obstacle moved in the world: its cells' centroid before and after (m).
struct MovedObstacle {
  Point2 from;
  Point2 to;
  int cells = 0;
};

/// A door of the map closed in the world: the gap's two ends on the wall line (m).
struct ClosedDoor {
  Point2 a;
  Point2 b;
  Point2 middle() const { return {(a.x + b.x) / 2, (a.y + b.y) / 2}; }
};

/// A distractor for the camera (and an obstacle for the lidar and the body): a red box or
/// cylinder, or a sphere of another colour than the marbles', standing on the floor (m, rad).
struct Distractor {
  enum class Shape { kBox, kCylinder, kSphere };
  Shape shape = Shape::kBox;
  Point2 at;
  double length_m = 0.0;  ///< box: side along its yaw; cylinder, sphere: diameter
  double width_m = 0.0;   ///< box: the other side; cylinder, sphere: diameter
  double height_m = 0.0;  ///< box, cylinder; a sphere's is its diameter
  double yaw_rad = 0.0;
  std::uint8_t b = 0, g = 0, r = 0;  ///< colour
};

struct WorldChanges {
  /// The world's walls: the map with the changes below (what the camera extrudes to wall
  /// height).
  OccupancyGrid grid;
  /// grid plus the distractors' footprints: what the lidar and the robot's body meet.
  OccupancyGrid body_grid;
  std::vector<Distractor> distractors;
  std::vector<WorldBox> unmapped_boxes;
  std::vector<MovedObstacle> moved_obstacles;
  std::vector<ClosedDoor> closed_doors;
  int doors_found = 0;  ///< doors of the map (closed or not)
};

/// The realistic world of `map` (see the top of this file). `field`: the map's distance field.
WorldChanges makeRealisticWorld(const OccupancyGrid& map, const DistanceField& field,
                                const WorldConfig& world, double robot_radius_m, const Pose2& start,
                                std::uint64_t seed);

/// How many of `marbles` (centres, m; radius marble_radius_m) a robot of radius robot_radius_m
/// starting at `start` can touch in `world` (its body grid): a marble whose centre lies within
/// the two radii + 0.1 m of a place connected to the start, a place as for closed doors (the
/// radius + 0.1 m from every wall). Ground truth: for evaluation only (a marble behind a closed
/// door is not one the robot can be asked to collect).
int reachableMarbles(const OccupancyGrid& world, double robot_radius_m, const Pose2& start,
                     const std::vector<Point2>& marbles, double marble_radius_m);

/// Per door of `doors` (in the world's closed doors' order): whether a robot of radius
/// robot_radius_m starting at `start` can come within within_m of its middle in `world` (its
/// body grid), to a place as for reachableMarbles. A closed door not reachable so lies where
/// other closed doors (or unmapped boxes) shut the robot out. Ground truth: for evaluation only.
std::vector<bool> reachableDoors(const OccupancyGrid& world, double robot_radius_m,
                                 const Pose2& start, const std::vector<ClosedDoor>& doors,
                                 double within_m);

/// The map's doors (as in the header's definition), each once, in row-major order of their
/// first gap cell. Exposed for tests.
std::vector<ClosedDoor> findDoors(const OccupancyGrid& map);

}  // namespace marblebot
