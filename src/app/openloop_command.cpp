// `marblebot openloop`: runs a YAML script of timed turn / move commands (the seed's
// ChangeDirection / ChangeSpeed, on sim time) and reports, per command, what was commanded
// against what the robot achieved on ground truth (issue #4); eval/open_loop_drive.h.
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "marblebot/control/open_loop.h"
#include "marblebot/core/error.h"
#include "marblebot/eval/open_loop_drive.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/report/output_directory.h"
#include "marblebot/runner/run.h"
#include "stop_signal.h"
#include "subcommand.h"

namespace marblebot::app {
namespace {

struct OpenloopOptions {
  std::string script;
  std::string config_path;
  std::string map_path = "maps/bigworld.yaml";
  std::string start;
  std::optional<unsigned long long> seed;
  std::string shape = "shaped";
  bool allow_infeasible = false;
  std::string out_dir = "out-openloop";
  std::vector<std::string> overrides;
  bool quiet = false;
};

int runOpenloop(const OpenloopOptions& o) {
  if (o.out_dir.empty()) throw InputError("--out '': expected a folder path");
  if (o.script.empty()) throw InputError("--script: required (a YAML list of commands)");
  const std::atomic<bool>* stop = installStopHandlers();
  std::vector<std::string> overrides = o.overrides;
  if (o.seed) overrides.push_back("sim.seed=" + std::to_string(*o.seed));
  const Config config = loadConfig(resolveDataPath(o.config_path), overrides);
  const std::vector<TimedCommand> commands = loadOpenLoopScript(resolveDataPath(o.script));
  const LoadedMap map = loadMapForConfig(o.map_path, config);
  const DistanceField field(map.grid);
  checkMapFitsRobot(map, field, config.robot.radius_m);
  std::optional<Pose2> requested;
  if (!o.start.empty()) requested = parsePose(o.start, "--start");
  const Pose2 start = chooseStartPose(requested, map, field, config.robot.radius_m);
  const ProfileShape shape = o.shape == "naive" ? ProfileShape::kNaive : ProfileShape::kShaped;
  std::vector<std::string> warnings;
  std::vector<CommandProfile> profiles =
      eval::planOpenLoopScript(commands, config, shape, o.allow_infeasible, o.script, warnings);
  for (const std::string& w : warnings) std::cerr << "marblebot openloop: " << w << "\n";
  eval::OpenLoopDrive drive(map, config, start, std::move(profiles));
  OutputDirectory out(o.out_dir, eval::OpenLoopDrive::outputFiles());
  drive.streamInto(out);
  drive.run(stop);
  if (!o.quiet) std::cout << drive.commandRows();
  drive.writeOutputs(o.script, o.shape, out);
  out.publish();
  if (!o.quiet)
    std::cerr << "marblebot openloop: " << drive.withinTolerance() << "/" << commands.size()
              << " commands within tolerance (1% or 1 deg / 2 cm); outputs in " << o.out_dir
              << "/\n";
  return drive.completed() ? 0 : 1;
}

}  // namespace

Subcommand addOpenloopCommand(CLI::App& app) {
  CLI::App* cmd =
      app.add_subcommand("openloop", "Run a script of timed commands: commanded vs achieved");
  auto options = std::make_shared<OpenloopOptions>();
  OpenloopOptions& o = *options;
  cmd->add_option("--script", o.script,
                  "YAML: commands: [{turn_deg: 80, duration_s: 4, start_s: 5}, {move_m: 6, "
                  "duration_s: 5}, {change_direction: [-80, 4, 5]}, ...]")
      ->required();
  cmd->add_option("--config", o.config_path, "YAML config over the built-in defaults");
  cmd->add_option("--map", o.map_path, "Map: ROS map_server YAML or PNG")->capture_default_str();
  cmd->add_option("--start", o.start, "Start pose x,y[,theta] (m, m, rad)");
  cmd->add_option("--seed", o.seed, "Run seed (sim.seed)");
  cmd->add_option("--shape", o.shape, "shaped (motor-model profile) | naive (constant velocity)")
      ->check(CLI::IsMember({"shaped", "naive"}))
      ->capture_default_str();
  cmd->add_flag("--allow-infeasible", o.allow_infeasible,
                "Run infeasible commands anyway (the simulator clamps them)");
  cmd->add_option("--out", o.out_dir, "Output folder")->capture_default_str();
  cmd->add_option("--set", o.overrides, "Any config value: section.key=value (repeatable)");
  cmd->add_flag("--quiet", o.quiet, "No table or closing message");
  return {cmd, [options] { return runOpenloop(*options); }};
}

}  // namespace marblebot::app
