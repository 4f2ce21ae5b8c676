#include "marble_spawner.h"

#include <sstream>

#include "marblebot/core/error.h"
#include "marblebot/map/raster.h"

namespace marblebot::sim {
namespace {

// Cells whose centre may hold a marble: enough clearance, and in the robot's region.
std::vector<CellIndex> candidateCells(const OccupancyGrid& grid, const DistanceField& field,
                                      const MarbleConfig& config, double robot_radius_m,
                                      const Pose2& robot_start) {
  const FreeRegions regions = findFreeRegions(grid, field, robot_radius_m);
  const CellIndex start_cell = grid.worldToCell({robot_start.x, robot_start.y});
  const int start_label =
      grid.contains(start_cell) ? regions.label[start_cell.row * grid.cols() + start_cell.col] : -1;
  const double needed = config.radius_m + config.wall_clearance_m;
  std::vector<CellIndex> cells;
  for (int row = 0; row < grid.rows(); ++row)
    for (int col = 0; col < grid.cols(); ++col) {
      const CellIndex c{col, row};
      if (field.at(c) < needed) continue;
      if (start_label >= 0 && regions.label[row * grid.cols() + col] != start_label) continue;
      cells.push_back(c);
    }
  return cells;
}

bool farFromOthers(Point2 p, const std::vector<Point2>& placed, double min_centre_distance) {
  for (const Point2& q : placed)
    if (distance(p, q) < min_centre_distance) return false;
  return true;
}

}  // namespace

std::vector<Point2> spawnMarbles(const OccupancyGrid& grid, const DistanceField& field,
                                 const MarbleConfig& config, double robot_radius_m,
                                 const Pose2& robot_start, RandomStream& random) {
  std::vector<Point2> placed;
  if (config.count == 0) return placed;
  const std::vector<CellIndex> cells =
      candidateCells(grid, field, config, robot_radius_m, robot_start);
  const double min_centre_distance = 2.0 * config.radius_m + config.min_spacing_m;
  // Keep marbles off the robot's start so none is collected at t = 0.
  const double start_keep_out = robot_radius_m + config.radius_m + 0.5;
  const int attempts = 200 * config.count + 1000;
  for (int attempt = 0;
       attempt < attempts && !cells.empty() && static_cast<int>(placed.size()) < config.count;
       ++attempt) {
    const CellIndex c = cells[random.uniformIndex(cells.size())];
    // Jitter within the cell so positions are not on the cell lattice.
    Point2 p = grid.cellCentre(c);
    p.x += random.uniform(-0.5, 0.5) * grid.resolution();
    p.y += random.uniform(-0.5, 0.5) * grid.resolution();
    if (distance(p, Point2{robot_start.x, robot_start.y}) < start_keep_out) continue;
    if (!farFromOthers(p, placed, min_centre_distance)) continue;
    placed.push_back(p);
  }
  if (static_cast<int>(placed.size()) < config.count) {
    std::ostringstream message;
    message << "marbles.count = " << config.count << ": only " << placed.size()
            << " marbles of radius " << config.radius_m
            << " m fit in the reachable free space of this map; expected a smaller count";
    throw InputError(message.str());
  }
  return placed;
}

}  // namespace marblebot::sim
