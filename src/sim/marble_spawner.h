#pragma once
// Random marble placement: free places with clearance from walls and from each other, in the
// free region the robot can reach from its start (so every marble can be collected).
#include <vector>

#include "marblebot/core/config.h"
#include "marblebot/core/random.h"
#include "marblebot/map/distance_field.h"

namespace marblebot::sim {

/// Places up to config.count marbles; returns their centres. Throws InputError when the map
/// has room for fewer than asked.
std::vector<Point2> spawnMarbles(const OccupancyGrid& grid, const DistanceField& field,
                                 const MarbleConfig& config, double robot_radius_m,
                                 const Pose2& robot_start, RandomStream& random);

}  // namespace marblebot::sim
