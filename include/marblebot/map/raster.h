#pragma once
// Raster helpers on the occupancy grid.
#include <optional>
#include <vector>

#include "marblebot/map/distance_field.h"
#include "marblebot/map/occupancy_grid.h"

namespace marblebot {

/// Distance (m) along a ray from `from` (world m) in direction `angle_rad` (world frame, CCW
/// from +x) to the point where it enters the first cell that is not free (occupied or
/// unknown), by an exact grid traversal (Amanatides & Woo, 1987, "A fast voxel traversal
/// algorithm for ray tracing"); the grid's border counts as a wall. 0 when `from` is itself in
/// a non-free cell or outside the grid. nullopt when nothing is hit within max_range_m (>= 0;
/// a hit at exactly max_range_m is returned). About 0.2 us per 10 m beam on 5 cm cells.
std::optional<double> castRayOnGrid(const OccupancyGrid& grid, Point2 from, double angle_rad,
                                    double max_range_m);

/// A lower bound (m) of the clearance (distance to the nearest wall surface, as
/// DistanceField::atWorld) over every point of the segment a-b: for each cell the segment
/// crosses (exact traversal), the centre's clearance minus the farthest the crossing portion
/// gets from that centre (the field is 1-Lipschitz), so it is never optimistic and at most a
/// cell diagonal pessimistic (typically a fraction of a cell). Stops early, returning a value below
/// `stop_below_m`, as soon as the bound drops under it. 0 when a or b is outside the grid.
double segmentClearanceBound(const OccupancyGrid& grid, const DistanceField& field, Point2 a,
                             Point2 b, double stop_below_m = -1.0);

/// Labels of the 4-connected components of free cells with clearance >= min_clearance_m (m)
/// (-1 for cells that are not part of any), and the number of components. Labels are numbered
/// in row-major order of each component's first cell; `largest` is the lowest label among the
/// components of maximal size.
struct FreeRegions {
  std::vector<int> label;  ///< row-major, cols x rows
  int count = 0;
  std::vector<int> size;  ///< cells per component
  int largest = -1;       ///< index of the largest component, -1 if none
};
FreeRegions findFreeRegions(const OccupancyGrid& grid, const DistanceField& field,
                            double min_clearance_m);

/// The default start pose of a map that has none: the centre of the free cell with the largest
/// clearance in the largest region where the robot fits (clearance >= robot_radius_m), heading
/// 0. Ties: the largest region with the lowest label, then the smallest row, then col.
/// nullopt if the robot fits nowhere.
std::optional<Pose2> defaultStartPose(const OccupancyGrid& grid, const DistanceField& field,
                                      double robot_radius_m);

}  // namespace marblebot
