#pragma once
// Raster helpers on the occupancy grid.
#include <optional>
#include <vector>

#include "marblebot/map/distance_field.h"
#include "marblebot/map/occupancy_grid.h"

namespace marblebot {

/// Distance (m) along a ray from `from` (world m) in direction `angle_rad` to the first cell
/// that is not free, by an exact grid traversal (Amanatides & Woo, 1987); the grid's border
/// counts as a wall. Returns nullopt when nothing is hit within max_range_m.
std::optional<double> castRayOnGrid(const OccupancyGrid& grid, Point2 from, double angle_rad,
                                    double max_range_m);

/// Labels of the 4-connected components of cells with clearance >= min_clearance_m
/// (-1 for cells that are not part of any), and the number of components.
struct FreeRegions {
  std::vector<int> label;  ///< row-major, cols x rows
  int count = 0;
  std::vector<int> size;   ///< cells per component
  int largest = -1;        ///< index of the largest component, -1 if none
};
FreeRegions findFreeRegions(const OccupancyGrid& grid, const DistanceField& field,
                            double min_clearance_m);

/// The default start pose of a map that has none: the free cell with the largest clearance in
/// the largest region where the robot fits, heading 0. nullopt if the robot fits nowhere.
std::optional<Pose2> defaultStartPose(const OccupancyGrid& grid, const DistanceField& field,
                                      double robot_radius_m);

}  // namespace marblebot
