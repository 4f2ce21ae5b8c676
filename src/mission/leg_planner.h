#pragma once
// One leg of the mission, planned (private to the mission library): the path from the robot's
// estimate to a goal (a node's look-out point or a mapped marble), with a fallback in four
// levels:
//  1. wider clearances first (robot radius + mission.wide_clearance_margin_m, then + its
//     comfortable share): the estimate's error and unmapped clutter eat into the margin, so
//     keep away from walls where there is room;
//  2. the planner's own clearance, with a start or goal just inside it moved to the nearest
//     valid place within mission.valid_place_search_m (nodes may sit at the bare minimum, and
//     the estimate drifts); the leg then heads from the robot straight for the path's next
//     waypoint when that gets no closer to the walls, so it does not double back; with
//     mission.clearance_cost_weight the grid planner of this level (and of level 1's second
//     try) still keeps toward the wide clearance wherever the map allows it (one narrow door
//     no longer puts the whole leg at the bare clearance, nor the door's jambs);
//  2b. with mission.fine_lattice_cell_m, when the grid planner finds no path at level 2, the
//     same query on a lattice of that spacing (made on first use: most missions never need it);
//  3. when the planner finds no path (OMPL's budget), the straight segment if it keeps the
//     clearance;
//  4. --planner straight: a blocked straight segment becomes a chain of clear straight
//     segments through the room nodes and the room cells' centroids (StraightChainPlanner);
//     with no such chain the goal cannot be reached this way (driving into the wall would not
//     help).
// The grid planner is deterministic per query; OMPL's planners draw from a process-wide random
// stream, so the planners are made, and queried, in a fixed order.
#include <memory>
#include <optional>
#include <vector>

#include "marblebot/core/pose.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/map/occupancy_grid.h"
#include "marblebot/mission/mission.h"
#include "marblebot/planning/path_planner.h"
#include "marblebot/planning/straight_chain_planner.h"
#include "marblebot/rooms/decomposition.h"

namespace marblebot::mission_detail {

struct LegPlannerOptions {
  PlannerOptions planner;              ///< the planner's own: kind, clearance (level 2), seed
  double robot_radius_m = 0.25;        ///< robot.radius_m
  double wide_margin_m = 0.25;         ///< mission.wide_clearance_margin_m
  double comfortable_share = 0.4;      ///< mission.comfortable_margin_share
  double valid_place_search_m = 0.75;  ///< mission.valid_place_search_m
  double fine_lattice_cell_m = 0.0;    ///< mission.fine_lattice_cell_m (0: no level 2b)
};

/// From the mission's config sections; ompl: false for --planner straight.
LegPlannerOptions legPlannerOptions(const MissionSetup& setup, bool ompl);

struct Leg {
  std::optional<std::vector<Point2>> path;  ///< world m, from the start asked for; none: failed
  bool straight_fallback = false;           ///< level 3 gave it
};

class LegPlanner {
 public:
  /// Keeps references to `grid` and `field`; the rooms give the straight chain's vertices.
  LegPlanner(const OccupancyGrid& grid, const DistanceField& field, const RoomDecomposition& rooms,
             const LegPlannerOptions& options);
  ~LegPlanner();
  LegPlanner(const LegPlanner&) = delete;
  LegPlanner& operator=(const LegPlanner&) = delete;

  /// The path from `from` to `to` (world m); it starts at `from` exactly.
  Leg plan(Point2 from, Point2 to);
  /// Where to look around for a node: the node itself when it keeps the comfortable clearance
  /// (radius + comfortable share of the wide margin), else the nearest place within the search
  /// distance that does, else the node.
  Point2 lookoutPoint(Point2 node) const;
  /// The nearest place within the search distance (on the grid's cell pitch around p) where
  /// the distance field is at least clearance_m; p itself when it is.
  std::optional<Point2> nearestValid(Point2 p, double clearance_m) const;
  /// Wall seconds spent in plan() (profile).
  double planningSeconds() const { return planning_s_; }

 private:
  std::optional<std::vector<Point2>> planNarrow(Point2 from, Point2 to, bool& straight_fallback);
  PlanResult planOnFineLattice(Point2 a, Point2 b, const PlanResult& coarse);

  const OccupancyGrid& grid_;
  const DistanceField& field_;
  LegPlannerOptions options_;
  std::vector<std::unique_ptr<PathPlanner>> wider_;  // larger clearances, tried first
  std::unique_ptr<PathPlanner> narrow_;              // the planner's own clearance
  std::unique_ptr<PathPlanner> straight_;            // OMPL: the straight fallback
  std::unique_ptr<PathPlanner> fine_;                // level 2b, made on first use
  std::unique_ptr<StraightChainPlanner> chain_;      // --planner straight
  double planning_s_ = 0.0;
};

/// For each vertex of `path` (world m), the room beside the path around it: the least clearance
/// of the walls in `field` beyond `robot_radius_m` (m, >= 0) over the stretch from
/// kRoomBeforeVertexM before the vertex to kRoomAfterVertexM after it, where a robot rounding
/// that corner swings out (control.narrow_room_m).
constexpr double kRoomBeforeVertexM = 0.25;
constexpr double kRoomAfterVertexM = 1.0;
std::vector<double> roomBesidePath(const std::vector<Point2>& path, const DistanceField& field,
                                   double robot_radius_m);

}  // namespace marblebot::mission_detail
