#pragma once
// Collision-free paths in the plane between two points, keeping a clearance from the wall
// surfaces (DistanceField: exact distance to the nearest non-free square).
//
// Deterministic by construction (issue #14): no wall clock decides anything, and a query's
// result depends only on the map, the clearance and the query.
//  - Feasibility is decided exactly before any search: start and goal must lie in one connected
//    component of the free space eroded by the clearance (the grid planner's lattice, labelled
//    once per planner, i.e. per clearance). An infeasible query costs nothing.
//  - algorithm grid (the default, chosen by measurement: docs/planning.md): A* on that lattice,
//    pulled taut along straight segments (src/planning/grid_planner.h).
//  - algorithm rrt_connect: OMPL 1.5's RRT-Connect (Kuffner & LaValle 2000; Sucan, Moll &
//    Kavraki 2012) per query, bounded by planning.max_iterations, shortened by OMPL's
//    PathSimplifier with a per-query seed.
//  - algorithm lazy_prm_star: OMPL's LazyPRM* (Bohlin & Kavraki 2000; Karaman & Frazzoli 2011),
//    one roadmap per planner grown by planning.max_iterations per query and reused.
// OMPL's planners draw from its process-wide random stream (ompl::RNG::setSeed, set once from
// PlannerOptions::seed): their results depend on the queries made before in the process; the
// grid planner draws nothing.
// Every path returned is certified: each of its segments keeps the clearance at every point
// (segmentClearanceBound, never optimistic). kind kStraight keeps straight segments
// (comparison).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "marblebot/core/config.h"
#include "marblebot/core/pose.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/map/occupancy_grid.h"

namespace marblebot {

enum class PlannerKind { kOmpl, kStraight };
/// "ompl" | "straight"; throws InputError naming `flag` otherwise.
PlannerKind parsePlannerKind(const std::string& text, const std::string& flag = "--planner");

/// How a planner of kind kOmpl searches (planning.algorithm).
enum class PlanningAlgorithm { kGrid, kRrtConnect, kLazyPrmStar };
/// "grid" | "rrt_connect" | "lazy_prm_star"; throws InputError naming `key` otherwise.
PlanningAlgorithm parsePlanningAlgorithm(const std::string& text,
                                         const std::string& key = "planning.algorithm");
const char* planningAlgorithmName(PlanningAlgorithm algorithm);

struct PlannerOptions {
  PlannerKind kind = PlannerKind::kOmpl;
  PlanningAlgorithm algorithm = PlanningAlgorithm::kGrid;
  double clearance_m = 0.3;    ///< robot radius + margin from the wall surfaces along a path (m)
  double grid_cell_m = 0.1;    ///< grid: lattice spacing, rounded to whole map cells (m)
  int max_iterations = 20000;  ///< rrt_connect / lazy_prm_star: planner iterations per query
  bool simplify = true;        ///< rrt_connect / lazy_prm_star: OMPL's shortcutting
  std::uint64_t seed = 1;      ///< OMPL's process-wide seed (first planner only) and per query
  /// grid: paths keep this clearance (m) where the map allows it, at a cost: every metre of
  /// lattice path at clearance_m costs 1 + clearance_cost_weight, falling linearly to 1 at
  /// preferred_clearance_m. 0 (or <= clearance_m): off, the shortest path at clearance_m.
  double preferred_clearance_m = 0.0;
  double clearance_cost_weight = 0.0;
  void validate() const;
};
/// Options from the robot, rooms (clearance margin) and planning sections; `seed` is the run's.
PlannerOptions plannerOptionsFromConfig(const RobotConfig& robot, const RoomsConfig& rooms,
                                        const PlanningConfig& planning, std::uint64_t seed,
                                        PlannerKind kind);
PlannerOptions plannerOptionsFromConfig(const Config& config, PlannerKind kind);

enum class PlanStatus {
  kOk,
  kInvalidStart,     ///< `from` is outside the map or closer to a wall than the clearance
  kInvalidGoal,      ///< same for `to`
  kNoPath,           ///< start and goal are not connected at the clearance (decided exactly)
  kBudgetExhausted,  ///< rrt_connect / lazy_prm_star: no path within max_iterations
  kStraightBlocked  ///< kind kStraight: the straight segment breaks the clearance (returned anyway)
};
std::string planStatusName(PlanStatus status);

struct PlanResult {
  PlanStatus status = PlanStatus::kNoPath;
  std::vector<Point2> waypoints;  ///< world m, from ... to; empty unless ok or kStraightBlocked
  double length_m = 0.0;
  double min_clearance_m = 0.0;  ///< lower bound of the clearance along the path (m)
  std::uint64_t expansions = 0;  ///< grid: A* expansions (work done, for the comparison)
  bool ok() const { return status == PlanStatus::kOk; }
};

/// Built once per map and clearance (shares the distance field's tables); plan() is not
/// thread-safe.
class PathPlanner {
 public:
  PathPlanner(const OccupancyGrid& grid, const DistanceField& field, const PlannerOptions& options);
  ~PathPlanner();
  PathPlanner(const PathPlanner&) = delete;
  PathPlanner& operator=(const PathPlanner&) = delete;

  PlanResult plan(Point2 from, Point2 to);
  const PlannerOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Least distance-field value (m) along a polyline, sampled every step_m and at every vertex.
double pathClearance(const DistanceField& field, const std::vector<Point2>& path, double step_m);
/// A lower bound (m) of the clearance at every point of a polyline (segmentClearanceBound over
/// its segments: never optimistic, at most a cell diagonal pessimistic).
double pathClearanceBound(const OccupancyGrid& grid, const DistanceField& field,
                          const std::vector<Point2>& path);
double pathLength(const std::vector<Point2>& path);

}  // namespace marblebot
