#pragma once
// Rooms: the free space of a map cut into cells, one or more viewpoint nodes per cell, their
// coverage of the free space by line of sight, and the room graph.
//
// Source: seed section 2.1 (vertical sweep-line corner detection, rectangular rooms, a node at
// each room's centre, nodes merged within 25 px), redone as a trapezoidal / boustrophedon
// decomposition on the raster (de Berg et al., "Computational Geometry", ch. 6; Choset,
// "Coverage of known spaces: the boustrophedon cellular decomposition", 2000): a vertical sweep
// over the columns keeps one cell per run of free cells and starts a new cell wherever a run
// splits, merges, or its top or bottom jumps (an obstacle vertex). Coverage: every node is a
// place where the robot turns on the spot; a free cell is covered when it is within range and
// in line of sight of a node (grid traversal, Amanatides & Woo 1987).
//
// Frames: world metres (x east, y north) for everything public; grids are row 0 at the top.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "marblebot/core/config.h"
#include "marblebot/core/pose.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/map/occupancy_grid.h"

namespace marblebot {

/// Options of decomposeRooms. Validated by validate() (InputError naming the key).
struct RoomsOptions {
  double robot_radius_m = 0.25;         ///< robot.radius_m
  double clearance_margin_m = 0.05;     ///< nodes keep >= radius + margin from walls
  double node_merge_distance_m = 1.25;  ///< seed: 25 px at 0.05 m/px
  double coverage_range_m = 8.0;        ///< camera's useful detection range (m)
  double sliver_width_m = 0.3;          ///< narrower cells merge into a neighbour
  int speck_max_cells = 4;              ///< wall and free specks up to this size are cleaned
  /// A run of free cells whose top or bottom moves more than this between two columns starts
  /// a new cell (keeps cells convex; 1 follows 45-degree walls without cutting them).
  int max_boundary_step_cells = 1;
  /// Drop nodes whose view adds nothing to the others' (lightest first).
  bool prune_redundant_nodes = true;

  double clearance() const { return robot_radius_m + clearance_margin_m; }
  void validate() const;
};

/// Options from the config's robot and rooms sections.
RoomsOptions roomsOptionsFromConfig(const RobotConfig& robot, const RoomsConfig& rooms);
RoomsOptions roomsOptionsFromConfig(const Config& config);

/// One cell of the decomposition: an x-monotone region (one run of free cells per column).
struct RoomCell {
  int id = 0;
  std::vector<Point2> polygon;  ///< outline, world m, simplified to within one grid cell
  Point2 centroid{};            ///< world m (of the cell's grid cells)
  double area_m2 = 0.0;
  Point2 diagonal_from{};  ///< top-left corner of the first column, world m (for drawing)
  Point2 diagonal_to{};    ///< bottom-right corner of the last column, world m
};

enum class NodeKind { kCellCentre, kViewpoint };

/// A place the robot visits and turns on the spot at.
struct RoomNode {
  int id = 0;
  Point2 position{};  ///< world m; always a cell with clearance >= options.clearance()
  int cell = -1;      ///< the RoomCell it lies in
  NodeKind kind = NodeKind::kCellCentre;
};

enum class EdgeKind { kAdjacentCells, kLineOfSight };

/// Room graph edge: two nodes whose cells touch, or that see each other with a straight
/// segment keeping the clearance.
struct RoomEdge {
  int a = 0;
  int b = 0;
  EdgeKind kind = EdgeKind::kAdjacentCells;
  double straight_length_m = 0.0;
  bool straight_clear = false;  ///< the straight segment keeps the clearance
};

struct CoverageReport {
  double range_m = 0.0;
  int target_cells = 0;     ///< free grid cells of the region the robot can reach
  int covered_cells = 0;    ///< of those, in range and line of sight of a node
  int uncovered_cells = 0;  ///< target_cells - covered_cells
  /// Of the uncovered cells, those that no reachable place within range sees at all.
  int unobservable_cells = 0;
  int unreachable_free_cells = 0;  ///< free cells in islands the robot cannot reach
  int islands = 0;                 ///< free components (4-connected) the robot cannot reach
  double fraction() const {
    return target_cells > 0 ? static_cast<double>(covered_cells) / target_cells : 0.0;
  }
};

enum class RoomsStatus {
  kOk,       ///< everything reachable is covered
  kPartial,  ///< some free space is unreachable (islands) or could not be covered: see message
};

struct RoomDecomposition {
  RoomsStatus status = RoomsStatus::kOk;
  std::string message;  ///< why the result is partial, empty when ok
  std::vector<RoomCell> cells;
  std::vector<RoomNode> nodes;
  std::vector<RoomEdge> edges;
  CoverageReport coverage;
  Point2 region_seed{};  ///< a point of the robot's reachable region (the start when given)
  /// Per grid cell (row-major, row 0 at the top): RoomCell id, -1 outside every cell.
  std::vector<int> cell_label;
  /// Per grid cell: 1 where a target cell is covered, 2 where uncovered, 0 not a target.
  std::vector<std::uint8_t> coverage_mask;
};

/// Decomposes the free space reachable from `start` (default: the largest region where the
/// robot fits) and places nodes covering it. Throws InputError (one line) when the map has no
/// free space, the robot fits nowhere, or `start` is outside the map or not a place the robot
/// fits. Islands and uncoverable corners give status kPartial with a message, never an error.
RoomDecomposition decomposeRooms(const OccupancyGrid& grid, const DistanceField& field,
                                 const RoomsOptions& options,
                                 std::optional<Point2> start = std::nullopt);

/// Minimum of the distance field (m) along the segment a-b sampled every step_m (and at both
/// ends); 0 when any sample is outside the free space.
double segmentClearance(const DistanceField& field, Point2 a, Point2 b, double step_m);
/// Whether every sample of the segment (as segmentClearance) is >= clearance_m; stops at the
/// first that is not found (a coarse subset of the samples is checked first).
bool segmentKeepsClearance(const DistanceField& field, Point2 a, Point2 b, double step_m,
                           double clearance_m);

}  // namespace marblebot
