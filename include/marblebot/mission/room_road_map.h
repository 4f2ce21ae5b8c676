#pragma once
// The room graph as a road map for the seed's marble game (seed section 6.2): the room nodes
// reachable from the start grouped into at most config.mission.qlearn_clusters groups
// (k-medoids on geodesic distance, farthest-point seeds from the start), an edge where a room
// edge joins two groups (then the shortest links joining what is still apart), each group's
// worth 5 / 10 / 15 by the tertile of its rooms' area (seed section 6.3), the start group the
// one nearest the start. `run --route qlearn` learns the order of these groups.
#include <optional>

#include "marblebot/core/config.h"
#include "marblebot/core/pose.h"
#include "marblebot/learning/road_map.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/map/occupancy_grid.h"
#include "marblebot/rooms/decomposition.h"

namespace marblebot {

/// None when fewer than two groups can be formed (nothing to learn).
std::optional<learning::RoadMap> roomRoadMap(const OccupancyGrid& grid, const DistanceField& field,
                                             const RoomDecomposition& rooms, Point2 start,
                                             const Config& config);

}  // namespace marblebot
