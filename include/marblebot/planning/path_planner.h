#pragma once
// Collision-free paths in the plane between two points, keeping a clearance from the walls.
//
// Source: OMPL 1.5 (Sucan, Moll & Kavraki, "The Open Motion Planning Library", 2012):
// RRT-Connect (Kuffner & LaValle, 2000) per query in R^2 over the map's extent, states valid
// where the map's distance field is >= the clearance, motions checked every quarter cell;
// the solution is simplified (vertex reduction and shortcutting) and smoothed by B-spline
// steps (OMPL's PathSimplifier), and finally checked exactly on the distance field over every
// grid cell the path crosses (smoothed, else simplified, else raw path: the first that passes). A
// query whose straight segment already keeps the clearance returns that segment without planning.
// kind kStraight keeps straight segments (comparison).
//
// OMPL's random numbers come from its process-wide seed (ompl::RNG::setSeed), set once from
// PlannerOptions::seed before the first planner is made; a process that plans the same
// queries in the same order gets the same paths.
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

struct PlannerOptions {
  PlannerKind kind = PlannerKind::kOmpl;
  double clearance_m = 0.3;   ///< robot radius + margin: the least distance field along a path
  double time_limit_s = 1.0;  ///< wall-clock bound of one OMPL query
  bool simplify = true;       ///< shortcut and reduce vertices
  bool smooth = true;         ///< B-spline smoothing where it stays valid
  std::uint64_t seed = 1;     ///< OMPL's process-wide seed (first planner only)
  void validate() const;
};
/// Options from the robot, rooms (clearance margin) and planning sections; `seed` is the run's.
PlannerOptions plannerOptionsFromConfig(const RobotConfig& robot, const RoomsConfig& rooms,
                                        const PlanningConfig& planning, std::uint64_t seed,
                                        PlannerKind kind);
PlannerOptions plannerOptionsFromConfig(const Config& config, PlannerKind kind);

enum class PlanStatus {
  kOk,
  kInvalidStart,    ///< `from` is outside the map or closer to a wall than the clearance
  kInvalidGoal,     ///< same for `to`
  kNoPath,          ///< OMPL found no path within the time limit
  kStraightBlocked  ///< kind kStraight: the straight segment breaks the clearance (returned anyway)
};
std::string planStatusName(PlanStatus status);

struct PlanResult {
  PlanStatus status = PlanStatus::kNoPath;
  std::vector<Point2> waypoints;  ///< world m, from ... to; empty unless ok or kStraightBlocked
  double length_m = 0.0;
  double min_clearance_m = 0.0;  ///< least distance field over the cells the path crosses
  bool ok() const { return status == PlanStatus::kOk; }
};

/// Built once per map (keeps a copy of the distance field); plan() is not thread-safe.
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
/// Least distance-field value (m) over every grid cell the polyline crosses (exact: no
/// sampling can find less).
double pathClearanceOnCells(const OccupancyGrid& grid, const DistanceField& field,
                            const std::vector<Point2>& path);
double pathLength(const std::vector<Point2>& path);

}  // namespace marblebot
