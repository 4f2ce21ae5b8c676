#pragma once
// The mission's visiting order of the room nodes (private to the mission library).
#include <string>
#include <vector>

#include "marblebot/core/pose.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/map/occupancy_grid.h"
#include "marblebot/mission/mission.h"
#include "marblebot/mission/room_road_map.h"
#include "marblebot/rooms/decomposition.h"

namespace marblebot::mission_detail {

struct MissionRoute {
  std::vector<int> order;        ///< node ids in visiting order
  std::vector<int> unreachable;  ///< node ids the route leaves out
  std::string description;       ///< one line for the report
  double length_m = 0.0;         ///< geodesic length from the start along `order` (m)
  /// Geodesic length of each leg (m): leg_m[0] from the start to order[0], leg_m[k] from
  /// order[k - 1] to order[k]; +infinity where unreachable.
  std::vector<double> leg_m;
};

/// tsp / greedy: the rooms module's route over the geodesic distances. qlearn: the nodes are
/// grouped into at most setup.mission.qlearn_clusters groups (k-medoids on geodesic
/// distance), the groups become a road map (edges where room edges join two groups, worth
/// 5/10/15 by area tertile: seed section 6.3), Q-learning (learning module) learns the order of
/// the groups, and the nodes of each group are visited nearest first.
MissionRoute planMissionRoute(const OccupancyGrid& grid, const DistanceField& field,
                              const RoomDecomposition& rooms, Point2 start, RouteMode mode,
                              const MissionSetup& setup);

}  // namespace marblebot::mission_detail
