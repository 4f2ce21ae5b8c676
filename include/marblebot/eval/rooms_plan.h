#pragma once
// `marblebot rooms`: what the mission would plan on a map, without driving: the trapezoidal
// decomposition, its nodes and coverage, the route (tsp or greedy, the same stream `run`
// uses), and a path for each leg (OMPL or straight). It composes rooms, route and planning as
// the mission does, and reports them: rooms.json, rooms.png and a few lines of text.
#include <optional>
#include <string>
#include <vector>

#include "marblebot/core/config.h"
#include "marblebot/core/pose.h"
#include "marblebot/map/occupancy_grid.h"
#include "marblebot/planning/path_planner.h"
#include "marblebot/report/output_directory.h"
#include "marblebot/rooms/decomposition.h"
#include "marblebot/rooms/route.h"

namespace marblebot::eval {

struct RoomsLeg {
  int from = -1;  ///< node id, -1 for the start
  int to = 0;
  PlanResult plan;
};

struct RoomsPlan {
  Point2 start;
  RoomDecomposition rooms;
  Route route;
  std::vector<RoomsLeg> legs;  ///< start -> first node, then node to node along the route
  int failedLegs() const;      ///< legs whose plan is not ok
};

/// Checks that the robot fits (InputError naming the map otherwise), chooses the start (the one
/// requested, else the map's, else the most open place) and plans everything from it.
RoomsPlan planRooms(const LoadedMap& map, const Config& config,
                    const std::optional<Pose2>& requested_start, RouteStrategy strategy,
                    PlannerKind planner);

/// rooms.json's text: cells, nodes, edges, route, legs and coverage (`map` and `planner` as
/// the user named them).
std::string roomsJson(const std::string& map, const RoomsPlan& plan, const std::string& planner);
/// The title of rooms.png, also the first line printed: cells, nodes, coverage, route length.
std::string roomsTitle(const std::string& map, const RoomsPlan& plan);
/// The lines printed: the title with the legs planned, then the partial and route messages.
std::string roomsReportText(const std::string& map, const RoomsPlan& plan, PlannerKind planner);

std::vector<std::string> roomsOutputFiles();
/// rooms.json and rooms.png (at most max_px on the longer side).
void writeRoomsOutputs(const LoadedMap& map, const RoomsPlan& plan, const std::string& planner,
                       int max_px, const OutputDirectory& out);

}  // namespace marblebot::eval
