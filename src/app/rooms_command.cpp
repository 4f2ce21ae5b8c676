// `marblebot rooms`: decomposition, nodes, coverage, route and paths for a map, without
// driving. Writes rooms.json and rooms.png into --out.
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_common.h"
#include "marblebot/core/error.h"
#include "marblebot/core/random.h"
#include "marblebot/planning/path_planner.h"
#include "marblebot/report/output_directory.h"
#include "marblebot/report/rooms_image.h"
#include "marblebot/rooms/decomposition.h"
#include "marblebot/rooms/route.h"
#include "marblebot/runner/run.h"
#include "subcommand.h"

namespace marblebot::app {
namespace {

struct RoomsCommandOptions {
  std::string config_path;
  std::string map_path = "maps/bigworld.yaml";
  std::string start;
  std::string route = "tsp";
  std::string planner = "ompl";
  std::string out_dir = "out";
  std::vector<std::string> overrides;
};

nlohmann::ordered_json point(Point2 p) {
  return nlohmann::ordered_json::array({p.x, p.y});
}

std::string edgeKindName(EdgeKind k) {
  return k == EdgeKind::kAdjacentCells ? "adjacent_cells" : "line_of_sight";
}

struct Leg {
  int from = -1;  ///< node id, -1 for the start
  int to = 0;
  PlanResult plan;
};

nlohmann::ordered_json roomsJson(const std::string& map, Point2 start, const RoomDecomposition& r,
                                 const Route& route, const std::string& planner,
                                 const std::vector<Leg>& legs) {
  nlohmann::ordered_json j;
  j["map"] = map;
  j["status"] = r.status == RoomsStatus::kOk ? "ok" : "partial";
  j["message"] = r.message;
  j["start"] = point(start);
  nlohmann::ordered_json cells = nlohmann::ordered_json::array();
  for (const RoomCell& c : r.cells) {
    nlohmann::ordered_json polygon = nlohmann::ordered_json::array();
    for (const Point2& p : c.polygon) polygon.push_back(point(p));
    cells.push_back({{"id", c.id},
                     {"area_m2", c.area_m2},
                     {"centroid", point(c.centroid)},
                     {"diagonal", {point(c.diagonal_from), point(c.diagonal_to)}},
                     {"polygon", polygon}});
  }
  j["cells"] = cells;
  nlohmann::ordered_json nodes = nlohmann::ordered_json::array();
  for (const RoomNode& n : r.nodes)
    nodes.push_back({{"id", n.id},
                     {"x", n.position.x},
                     {"y", n.position.y},
                     {"cell", n.cell},
                     {"kind", n.kind == NodeKind::kViewpoint ? "viewpoint" : "cell_centre"}});
  j["nodes"] = nodes;
  nlohmann::ordered_json edges = nlohmann::ordered_json::array();
  for (const RoomEdge& e : r.edges)
    edges.push_back({{"a", e.a},
                     {"b", e.b},
                     {"kind", edgeKindName(e.kind)},
                     {"straight_length_m", e.straight_length_m},
                     {"straight_clear", e.straight_clear}});
  j["edges"] = edges;
  j["route_strategy"] = routeStrategyName(route.strategy);
  j["route"] = route.order;
  j["route_length_m"] = route.length_m;
  j["route_status"] = route.status == RouteStatus::kOk ? "ok" : "partial";
  j["route_message"] = route.message;
  j["route_unreachable"] = route.unreachable;
  double path_length = 0.0;
  nlohmann::ordered_json leg_json = nlohmann::ordered_json::array();
  for (const Leg& leg : legs) {
    path_length += leg.plan.length_m;
    nlohmann::ordered_json waypoints = nlohmann::ordered_json::array();
    for (const Point2& p : leg.plan.waypoints) waypoints.push_back(point(p));
    leg_json.push_back({{"from", leg.from},
                        {"to", leg.to},
                        {"status", planStatusName(leg.plan.status)},
                        {"length_m", leg.plan.length_m},
                        {"min_clearance_m", leg.plan.min_clearance_m},
                        {"waypoints", waypoints}});
  }
  j["planner"] = planner;
  j["path_length_m"] = path_length;
  j["legs"] = leg_json;
  const CoverageReport& c = r.coverage;
  j["coverage"] = {{"fraction", c.fraction()},
                   {"range_m", c.range_m},
                   {"target_cells", c.target_cells},
                   {"covered_cells", c.covered_cells},
                   {"uncovered_cells", c.uncovered_cells},
                   {"unobservable_cells", c.unobservable_cells},
                   {"islands", c.islands},
                   {"unreachable_free_cells", c.unreachable_free_cells}};
  return j;
}

int roomsCommand(const RoomsCommandOptions& o) {
  if (o.out_dir.empty()) throw InputError("--out '': expected a folder path");
  const RouteStrategy strategy = parseRouteStrategy(o.route);
  const PlannerKind planner_kind = parsePlannerKind(o.planner);
  const Config config = loadConfig(resolveDataPath(o.config_path), o.overrides);
  const LoadedMap map = loadMapForConfig(o.map_path, config);
  const DistanceField field(map.grid);
  const RoomsOptions rooms_options = roomsOptionsFromConfig(config);
  checkMapFitsRobot(map, field, rooms_options.clearance());
  std::optional<Pose2> requested;
  if (!o.start.empty()) requested = parsePose(o.start, "--start");
  const Pose2 start_pose = chooseStartPose(requested, map, field, rooms_options.clearance());
  const Point2 start{start_pose.x, start_pose.y};

  const RoomDecomposition rooms = decomposeRooms(map.grid, field, rooms_options, start);
  const RouteOptions route_options = routeOptionsFromConfig(config);
  const RouteProblem problem = makeRouteProblem(map.grid, field, rooms, start, route_options);
  RandomStream rng(config.sim.seed, "route");
  const Route route = planRoute(problem, strategy, route_options, rng);

  PathPlanner planner(map.grid, field, plannerOptionsFromConfig(config, planner_kind));
  std::vector<Leg> legs;
  std::vector<std::vector<Point2>> leg_points;
  Point2 from = start;
  int from_id = -1;
  int failed_legs = 0;
  for (int id : route.order) {
    Leg leg{from_id, id, planner.plan(from, rooms.nodes[id].position)};
    failed_legs += !leg.plan.ok();
    leg_points.push_back(leg.plan.waypoints);
    legs.push_back(std::move(leg));
    from = rooms.nodes[id].position;
    from_id = id;
  }

  OutputDirectory out(o.out_dir, {"rooms.json", "rooms.png"});
  out.writeText("rooms.json",
                roomsJson(map.source_path, start, rooms, route, o.planner, legs).dump(2) + "\n");
  std::ostringstream title;
  title.precision(4);
  title << map.source_path << ": " << rooms.cells.size() << " cells, " << rooms.nodes.size()
        << " nodes, coverage " << 100.0 * rooms.coverage.fraction() << "% within "
        << rooms.coverage.range_m << " m; route " << routeStrategyName(strategy) << " "
        << route.length_m << " m";
  writeRoomsPng(map.grid, rooms, route, start, leg_points, title.str(),
                config.output.overview_max_px, out.temporaryPath("rooms.png"));
  out.commit("rooms.png");

  std::cout << title.str() << "; " << legs.size() - failed_legs << "/" << legs.size() << " legs "
            << (planner_kind == PlannerKind::kOmpl ? "planned" : "straight and clear") << "\n";
  if (!rooms.message.empty()) std::cout << "partial: " << rooms.message << "\n";
  if (!route.message.empty()) std::cout << "route: " << route.message << "\n";
  std::cout << "outputs in " << o.out_dir << "/ (rooms.json, rooms.png)\n";
  return 0;
}

}  // namespace

Subcommand addRoomsCommand(CLI::App& app) {
  CLI::App* cmd =
      app.add_subcommand("rooms", "Decomposition, nodes, coverage, route and paths for a map");
  auto options = std::make_shared<RoomsCommandOptions>();
  RoomsCommandOptions& o = *options;
  cmd->add_option("--config", o.config_path, "YAML config over the built-in defaults");
  cmd->add_option("--map", o.map_path, "Map: ROS map_server YAML or PNG")->capture_default_str();
  cmd->add_option("--start", o.start,
                  "Start x,y in m (default: the map's start, else the most open free place)");
  cmd->add_option("--route", o.route, "tsp | greedy")
      ->check(CLI::IsMember({"tsp", "greedy"}))
      ->capture_default_str();
  cmd->add_option("--planner", o.planner, "ompl | straight: paths between consecutive nodes")
      ->check(CLI::IsMember({"ompl", "straight"}))
      ->capture_default_str();
  cmd->add_option("--out", o.out_dir, "Output folder")->capture_default_str();
  cmd->add_option("--set", o.overrides, "Any config value: section.key=value (repeatable)");
  return {cmd, [options] { return roomsCommand(*options); }};
}

}  // namespace marblebot::app
