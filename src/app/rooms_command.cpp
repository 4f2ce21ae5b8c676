// `marblebot rooms`: decomposition, nodes, coverage, route and paths for a map, without
// driving (eval/rooms_plan.h). Writes rooms.json and rooms.png into --out.
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "marblebot/core/error.h"
#include "marblebot/eval/rooms_plan.h"
#include "marblebot/report/output_directory.h"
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

int roomsCommand(const RoomsCommandOptions& o) {
  if (o.out_dir.empty()) throw InputError("--out '': expected a folder path");
  const RouteStrategy strategy = parseRouteStrategy(o.route);
  const PlannerKind planner = parsePlannerKind(o.planner);
  const Config config = loadConfig(resolveDataPath(o.config_path), o.overrides);
  const LoadedMap map = loadMapForConfig(o.map_path, config);
  checkMemoryBudget(config, map);
  std::optional<Pose2> requested;
  if (!o.start.empty()) requested = parsePose(o.start, "--start");
  OutputDirectory out(o.out_dir, eval::roomsOutputFiles());
  const eval::RoomsPlan plan = eval::planRooms(map, config, requested, strategy, planner);
  eval::writeRoomsOutputs(map, plan, o.planner, config.output.overview_max_px, out);
  out.publish();
  std::cout << eval::roomsReportText(map.source_path, plan, planner);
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
