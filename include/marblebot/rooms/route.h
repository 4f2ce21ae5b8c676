#pragma once
// Route ordering: in which order the robot visits the nodes, from its start, without returning.
//
// Sources: seed section 2.2 (greedy: the closest unvisited node reachable in a straight line,
// else backtrack through the route), and the travelling-salesman heuristics of Lin & Kernighan's
// school (nearest neighbour, 2-opt: Croes 1958; Or-opt: Or 1976; multi-start) on geodesic
// distances; Held-Karp dynamic programming (1962) solves small instances exactly.
//
// Geodesic distances are shortest paths on a coarse grid (cell `geodesic_cell_m`) of the places
// where the robot fits (clearance >= radius + margin), 16-connected (moves (1,0), (1,1), (2,1)),
// which overestimates the straight-line length of an open path by at most about 3%.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "marblebot/core/random.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/map/occupancy_grid.h"
#include "marblebot/rooms/decomposition.h"

namespace marblebot {

/// Shortest paths on the coarse grid of places where the robot fits.
class GeodesicGrid {
 public:
  /// clearance_m: robot radius + margin; cell_m: coarse cell side (> 0, m).
  GeodesicGrid(const OccupancyGrid& grid, const DistanceField& field, double clearance_m,
               double cell_m);
  /// Geodesic distance (m) from `source` to each target; +infinity when unreachable (or when
  /// source or target is not a place the robot fits).
  std::vector<double> distancesFrom(Point2 source, const std::vector<Point2>& targets) const;

 private:
  int coarseIndex(Point2 p) const;
  int cols_ = 0, rows_ = 0;
  double cell_m_ = 0.2;
  Point2 origin_{};
  double top_y_ = 0.0;
  std::vector<std::uint8_t> passable_;
  std::vector<std::uint16_t> moves_;  ///< per coarse cell: bit k set when move k is allowed
};

enum class RouteStrategy { kGreedy, kTsp };
/// "greedy" | "tsp"; throws InputError naming `flag` otherwise.
RouteStrategy parseRouteStrategy(const std::string& text, const std::string& flag = "--route");
std::string routeStrategyName(RouteStrategy strategy);

/// The points of a route problem: index 0 is the start, index i + 1 is node i.
struct RouteProblem {
  std::vector<Point2> points;
  std::vector<double> distance;             ///< geodesic (m), points^2, +inf when unreachable
  std::vector<std::uint8_t> line_of_sight;  ///< straight segment keeps the clearance
  int size() const { return static_cast<int>(points.size()); }
  double d(int i, int j) const { return distance[static_cast<std::size_t>(i) * size() + j]; }
  bool sees(int i, int j) const { return line_of_sight[static_cast<std::size_t>(i) * size() + j]; }
};

struct RouteOptions {
  double clearance_m = 0.3;      ///< robot radius + margin
  double geodesic_cell_m = 0.2;  ///< coarse grid cell of the distances
  int tsp_restarts = 64;         ///< multi-start count (>= 1)
  void validate() const;
};
/// Options from the config's robot and rooms sections.
RouteOptions routeOptionsFromConfig(const RobotConfig& robot, const RoomsConfig& rooms);
RouteOptions routeOptionsFromConfig(const Config& config);

/// Distances between the start and every node of the decomposition.
RouteProblem makeRouteProblem(const OccupancyGrid& grid, const DistanceField& field,
                              const RoomDecomposition& rooms, Point2 start,
                              const RouteOptions& options);
/// From explicit points (tests): distances are given, all pairs see each other.
RouteProblem makeRouteProblem(std::vector<Point2> points, std::vector<double> distance);

enum class RouteStatus {
  kOk,
  kPartial,  ///< some nodes are unreachable from the start: they are left out (see message)
};

struct Route {
  RouteStrategy strategy = RouteStrategy::kTsp;
  RouteStatus status = RouteStatus::kOk;
  std::string message;
  std::vector<int> order;        ///< node ids (problem index - 1) in visiting order, start excluded
  double length_m = 0.0;         ///< geodesic length from the start through every node in order
  std::vector<int> unreachable;  ///< node ids left out
};

/// Orders the nodes. tsp: nearest neighbour, then restarts from randomised nearest neighbour
/// tours (rng), each improved by 2-opt and Or-opt to a local optimum, then as many
/// double-bridge kicks of the best (iterated local search); the best is returned.
Route planRoute(const RouteProblem& problem, RouteStrategy strategy, const RouteOptions& options,
                RandomStream& rng);

/// Length (m) of the open tour start -> order[0] -> order[1] ... (node ids).
double openTourLength(const RouteProblem& problem, const std::vector<int>& order);

/// Exact shortest open tour by Held-Karp; nullopt when more than 13 nodes (or unreachable ones).
std::optional<Route> solveHeldKarp(const RouteProblem& problem);

/// A strong reference tour for evaluation: many restarts with double-bridge perturbations
/// (iterated local search), `iterations` in total.
Route bestKnownRoute(const RouteProblem& problem, int iterations, RandomStream& rng);

}  // namespace marblebot
