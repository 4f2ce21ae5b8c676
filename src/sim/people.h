#pragma once
// People of the realistic world (issue #19): world.people circles of world.person_radius_m
// walking between random free places of the world's grid, each along its own path, standing
// world.person_pause_s at each place before choosing the next. Kinematic: a person moves by
// its speed along its path, whatever it meets (walls are kept clear by the paths; people pass
// through each other). It is polite to the robot: it stands while the robot is within
// kYieldGapM of it ahead on its path, never takes a step that would touch the robot (closer than
// the two radii + 5 cm), and after kPatienceS of standing so it chooses another
// place. A new place's path keeps clear of the robot where it stands then (its radius, the
// person's and kYieldLateralSlackM + half a walk cell): a person steps round the robot, or, when
// the robot stands in the only way, walks elsewhere on its own side, as people do; one who stands
// beside the robot walks away from it (never nearer). No Box2D here; the simulator moves a
// kinematic body with each person.
//
// Walk graph: the grid coarsened to cells of about kWalkCellM; a node is walkable when the map
// cell at its centre has clearance >= radius + kWallMarginM and no marble within that much,
// an edge (8-connected) when every map cell its segment crosses is walkable in that sense.
// Places are the walkable nodes connected to the robot's start. Paths: A* on the graph
// (octile distance, ties by node index), then shortcut by line of sight on the map's cells.
// All randomness from one stream (RandomStream(seed, "people")), on sim time only.
#include <vector>

#include "marblebot/core/config.h"
#include "marblebot/core/random.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/map/occupancy_grid.h"
#include "marblebot/sim/simulator.h"

namespace marblebot::sim {

class Crowd {
 public:
  static constexpr double kWalkCellM = 0.2;      ///< walk graph node spacing (m, about)
  static constexpr double kWallMarginM = 0.1;    ///< clearance beyond the radius (m)
  static constexpr double kStartKeepOutM = 2.0;  ///< nobody within this of the robot's start at t=0
  static constexpr double kYieldGapM = 0.6;      ///< stand while the robot is this close ahead (m)
  static constexpr double kPatienceS = 5.0;      ///< then, after standing this long, walk elsewhere

  /// Places up to world.people people (fewer when the reachable free space has no room) at
  /// least kStartKeepOutM from `robot_start`, each first standing a random part of its pause.
  /// `marbles`: centres (m) kept clear by marble_radius_m + the person's clearance.
  Crowd(const OccupancyGrid& grid, const DistanceField& field, const WorldConfig& world,
        const std::vector<Point2>& marbles, double marble_radius_m, const Pose2& robot_start,
        RandomStream random);

  /// Moves everyone over one tick of dt_s ending at sim time now_s (s). `robot`: the robot's
  /// true centre (world m) at the tick's start, radius robot_radius_m (m), for yielding.
  void advance(double now_s, double dt_s, Point2 robot, double robot_radius_m);

  const std::vector<Person>& people() const { return people_; }

  /// Puts person `index` at waypoints[0] and sends it along the rest at its speed, then as
  /// usual (a pause, the next place). `yields`: false, it never stands for the robot (tests).
  void route(int index, const std::vector<Point2>& waypoints, bool yields);

  /// True when a circle of the person's radius at p keeps the walk clearance (tests, checks).
  bool walkable(Point2 p) const;

 private:
  struct Walk {
    std::vector<Point2> path;  ///< world m; path[next] is the next waypoint
    std::size_t next = 0;
    double stand_until_s = 0.0;  ///< standing at a place until this sim time (s)
    double waited_s = 0.0;       ///< standing for the robot so far (s)
    bool yields = true;
  };

  bool clearCell(CellIndex c) const;
  bool segmentClear(Point2 a, Point2 b) const;
  Point2 nodeCentre(int node) const;
  int nearestWalkableNode(Point2 p) const;
  void buildGraph();
  void markReachable(int from);
  /// The robot where a new path is planned: a disc the path keeps out of (world m). A person
  /// already in it (standing beside the robot) may walk out of it, never nearer the robot.
  struct KeepOut {
    Point2 centre;
    double radius_m = 0.0;
    bool contains(Point2 p) const { return distance(p, centre) < radius_m; }
    /// A step from `from` to `to` that ends in the disc nearer the robot than it started.
    bool entered(Point2 from, Point2 to) const {
      return contains(to) && distance(to, centre) < distance(from, centre);
    }
  };
  std::vector<int> shortestPath(int from, int to, const KeepOut& keep_out) const;
  std::vector<Point2> plan(Point2 from, int to_node, const KeepOut& keep_out) const;
  void chooseNextPlace(std::size_t index, double now_s, const KeepOut& keep_out);
  bool robotAhead(const Person& person, const Walk& walk, Point2 robot,
                  double robot_radius_m) const;
  void walk(Person& person, Walk& walk, double now_s, double dt_s);

  OccupancyGrid grid_;
  DistanceField field_;  // shares the caller's tables
  WorldConfig world_;
  RandomStream random_;
  double needed_clearance_m_ = 0.0;        ///< radius + kWallMarginM
  std::vector<unsigned char> clear_cell_;  ///< map cells: clearance and no marble near
  int step_cells_ = 1;                     ///< map cells per graph node
  int node_cols_ = 0, node_rows_ = 0;
  std::vector<unsigned char> edges_;  ///< per node: bit d set when its edge in direction d is free
  std::vector<int> places_;           ///< walkable nodes reachable from the start
  std::vector<Person> people_;
  std::vector<Walk> walks_;
};

}  // namespace marblebot::sim
