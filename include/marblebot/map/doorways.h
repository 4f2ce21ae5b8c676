#pragma once
// The doorways of a map (issue #19): a doorway is a gap of 0.6-1.4 m in a wall at most 0.5 m
// thick, with the wall running on at least 0.3 m past both ends of the gap and at least 1 m of
// free space on both sides of its middle. The simulator's realistic world closes some of them;
// the mission watches them with its lidar. Both read them off the map, never off the world.
#include <vector>

#include "marblebot/core/pose.h"
#include "marblebot/map/occupancy_grid.h"

namespace marblebot {

struct Doorway {
  Point2 a;  ///< the ends of the gap on the middle line through the wall (cell centres, m)
  Point2 b;
  std::vector<CellIndex> cells;  ///< the gap's free cells on every line through the wall
  Point2 middle() const { return {(a.x + b.x) / 2, (a.y + b.y) / 2}; }
};

/// The map's doorways, each once: first those whose gaps run along rows, then along columns,
/// each set in row-major (column-major) order of its first gap.
std::vector<Doorway> findDoorways(const OccupancyGrid& map);

}  // namespace marblebot
