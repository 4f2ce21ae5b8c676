#include "marblebot/eval/rooms_plan.h"

#include <nlohmann/json.hpp>

#include <sstream>

#include "marblebot/core/random.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/report/rooms_image.h"
#include "marblebot/runner/run.h"

namespace marblebot::eval {
namespace {

using Json = nlohmann::ordered_json;

Json point(Point2 p) {
  return Json::array({p.x, p.y});
}

std::string edgeKindName(EdgeKind k) {
  return k == EdgeKind::kAdjacentCells ? "adjacent_cells" : "line_of_sight";
}

Json cellsJson(const RoomDecomposition& r) {
  Json cells = Json::array();
  for (const RoomCell& c : r.cells) {
    Json polygon = Json::array();
    for (const Point2& p : c.polygon) polygon.push_back(point(p));
    cells.push_back({{"id", c.id},
                     {"area_m2", c.area_m2},
                     {"centroid", point(c.centroid)},
                     {"diagonal", {point(c.diagonal_from), point(c.diagonal_to)}},
                     {"polygon", polygon}});
  }
  return cells;
}

Json graphNodesJson(const RoomDecomposition& r) {
  Json nodes = Json::array();
  for (const RoomNode& n : r.nodes)
    nodes.push_back({{"id", n.id},
                     {"x", n.position.x},
                     {"y", n.position.y},
                     {"cell", n.cell},
                     {"kind", n.kind == NodeKind::kViewpoint ? "viewpoint" : "cell_centre"}});
  return nodes;
}

Json graphEdgesJson(const RoomDecomposition& r) {
  Json edges = Json::array();
  for (const RoomEdge& e : r.edges)
    edges.push_back({{"a", e.a},
                     {"b", e.b},
                     {"kind", edgeKindName(e.kind)},
                     {"straight_length_m", e.straight_length_m},
                     {"straight_clear", e.straight_clear}});
  return edges;
}

Json legsJson(const std::vector<RoomsLeg>& legs) {
  Json leg_json = Json::array();
  for (const RoomsLeg& leg : legs) {
    Json waypoints = Json::array();
    for (const Point2& p : leg.plan.waypoints) waypoints.push_back(point(p));
    leg_json.push_back({{"from", leg.from},
                        {"to", leg.to},
                        {"status", planStatusName(leg.plan.status)},
                        {"length_m", leg.plan.length_m},
                        {"min_clearance_m", leg.plan.min_clearance_m},
                        {"waypoints", waypoints}});
  }
  return leg_json;
}

Json coverageJson(const CoverageReport& c) {
  return {{"fraction", c.fraction()},
          {"range_m", c.range_m},
          {"target_cells", c.target_cells},
          {"covered_cells", c.covered_cells},
          {"uncovered_cells", c.uncovered_cells},
          {"unobservable_cells", c.unobservable_cells},
          {"islands", c.islands},
          {"unreachable_free_cells", c.unreachable_free_cells}};
}

}  // namespace

int RoomsPlan::failedLegs() const {
  int failed = 0;
  for (const RoomsLeg& leg : legs) failed += !leg.plan.ok();
  return failed;
}

RoomsPlan planRooms(const LoadedMap& map, const Config& config,
                    const std::optional<Pose2>& requested_start, RouteStrategy strategy,
                    PlannerKind planner_kind) {
  const DistanceField field(map.grid);
  const RoomsOptions rooms_options = roomsOptionsFromConfig(config);
  checkMapFitsRobot(map, field, rooms_options.clearance());
  const Pose2 start_pose = chooseStartPose(requested_start, map, field, rooms_options.clearance());
  RoomsPlan plan;
  plan.start = {start_pose.x, start_pose.y};
  plan.rooms = decomposeRooms(map.grid, field, rooms_options, plan.start);
  const RouteOptions route_options = routeOptionsFromConfig(config);
  const RouteProblem problem =
      makeRouteProblem(map.grid, field, plan.rooms, plan.start, route_options);
  RandomStream rng(config.sim.seed, "route");
  plan.route = planRoute(problem, strategy, route_options, rng);
  PathPlanner planner(map.grid, field, plannerOptionsFromConfig(config, planner_kind));
  Point2 from = plan.start;
  int from_id = -1;
  for (int id : plan.route.order) {
    plan.legs.push_back({from_id, id, planner.plan(from, plan.rooms.nodes[id].position)});
    from = plan.rooms.nodes[id].position;
    from_id = id;
  }
  return plan;
}

std::string roomsJson(const std::string& map, const RoomsPlan& plan, const std::string& planner) {
  const RoomDecomposition& r = plan.rooms;
  const Route& route = plan.route;
  Json j;
  j["map"] = map;
  j["status"] = r.status == RoomsStatus::kOk ? "ok" : "partial";
  j["message"] = r.message;
  j["start"] = point(plan.start);
  j["cells"] = cellsJson(r);
  j["nodes"] = graphNodesJson(r);
  j["edges"] = graphEdgesJson(r);
  j["route_strategy"] = routeStrategyName(route.strategy);
  j["route"] = route.order;
  j["route_length_m"] = route.length_m;
  j["route_status"] = route.status == RouteStatus::kOk ? "ok" : "partial";
  j["route_message"] = route.message;
  j["route_unreachable"] = route.unreachable;
  double path_length = 0.0;
  for (const RoomsLeg& leg : plan.legs) path_length += leg.plan.length_m;
  j["planner"] = planner;
  j["path_length_m"] = path_length;
  j["legs"] = legsJson(plan.legs);
  j["coverage"] = coverageJson(r.coverage);
  return j.dump(2) + "\n";
}

std::string roomsTitle(const std::string& map, const RoomsPlan& plan) {
  std::ostringstream title;
  title.precision(4);
  title << map << ": " << plan.rooms.cells.size() << " cells, " << plan.rooms.nodes.size()
        << " nodes, coverage " << 100.0 * plan.rooms.coverage.fraction() << "% within "
        << plan.rooms.coverage.range_m << " m; route " << routeStrategyName(plan.route.strategy)
        << " " << plan.route.length_m << " m";
  return title.str();
}

std::string roomsReportText(const std::string& map, const RoomsPlan& plan, PlannerKind planner) {
  std::ostringstream text;
  text << roomsTitle(map, plan) << "; " << plan.legs.size() - plan.failedLegs() << "/"
       << plan.legs.size() << " legs "
       << (planner == PlannerKind::kOmpl ? "planned" : "straight and clear") << "\n";
  if (!plan.rooms.message.empty()) text << "partial: " << plan.rooms.message << "\n";
  if (!plan.route.message.empty()) text << "route: " << plan.route.message << "\n";
  return text.str();
}

std::vector<std::string> roomsOutputFiles() {
  return {"rooms.json", "rooms.png"};
}

void writeRoomsOutputs(const LoadedMap& map, const RoomsPlan& plan, const std::string& planner,
                       int max_px, const OutputDirectory& out) {
  out.writeText("rooms.json", roomsJson(map.source_path, plan, planner));
  std::vector<std::vector<Point2>> leg_points;
  for (const RoomsLeg& leg : plan.legs) leg_points.push_back(leg.plan.waypoints);
  writeRoomsPng(map.grid, plan.rooms, plan.route, plan.start, leg_points,
                roomsTitle(map.source_path, plan), max_px, out.temporaryPath("rooms.png"));
  out.commit("rooms.png");
}

}  // namespace marblebot::eval
