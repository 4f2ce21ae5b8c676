#pragma once
// Paths made of straight segments only, each keeping the clearance: the planner behind
// `--planner straight`.
//
// Source: the seed's section 2.2, where the robot moves between viewpoints along straight
// segments only (no sampling-based planner). A blocked segment there meant driving into the
// wall; here it becomes a chain of clear straight segments through a given set of places (the
// mission gives the room nodes and the room cells' centroids where the robot fits): a
// visibility graph over those places (after Lozano-Perez & Wesley, "An algorithm for planning
// collision-free paths among polyhedral obstacles", 1979, with given vertices instead of the
// obstacles' corners) searched with Dijkstra's algorithm (1959) for the shortest chain.
//
// Clearance tests: the direct segment from -> to is checked exactly on every grid cell it
// crosses (as PathPlanner's kStraight kind does); the segments of a chain are checked on the
// distance field every half cell (rooms' segmentKeepsClearance), both against clearance_m. The
// direct segment is never part of a chain: when the exact test refuses it, a chain goes
// through at least one vertex.
#include <vector>

#include "marblebot/core/pose.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/map/occupancy_grid.h"
#include "marblebot/planning/path_planner.h"

namespace marblebot {

class StraightChainPlanner {
 public:
  /// Keeps references to `grid` and `field` (they must outlive the planner). `vertices` (world
  /// m) are the places a chain may pass through; their mutual visibility is computed here once
  /// (n (n - 1) / 2 segment tests). clearance_m: the least distance field along every segment.
  /// Throws InputError when clearance_m is not in (0, 10].
  StraightChainPlanner(const OccupancyGrid& grid, const DistanceField& field,
                       std::vector<Point2> vertices, double clearance_m);

  /// The straight segment when it keeps the clearance, else the shortest chain of clear
  /// straight segments from `from` through vertices to `to` (status kOk, waypoints from ... to);
  /// kInvalidStart / kInvalidGoal when an end is closer to a wall than the clearance; kNoPath
  /// when no chain exists.
  PlanResult plan(Point2 from, Point2 to) const;

  const std::vector<Point2>& vertices() const { return vertices_; }
  double clearance() const { return clearance_m_; }

 private:
  bool clear(Point2 a, Point2 b) const;

  const OccupancyGrid& grid_;
  const DistanceField& field_;
  std::vector<Point2> vertices_;
  double clearance_m_;
  std::vector<char> sees_;  // vertices' mutual visibility, n x n row-major
};

}  // namespace marblebot
