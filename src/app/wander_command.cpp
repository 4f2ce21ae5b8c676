// `marblebot wander`: the fuzzy obstacle avoidance alone, no goal (issue #4), or with
// --behaviour reactive the reactive wander of `marblebot run --route none`; the drive and its
// measures are eval/wander_drive.h. Writes the trajectory, an overview and a summary.
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "marblebot/core/error.h"
#include "marblebot/eval/wander_drive.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/report/output_directory.h"
#include "marblebot/runner/run.h"
#include "stop_signal.h"
#include "subcommand.h"

namespace marblebot::app {
namespace {

struct WanderOptions {
  std::string config_path;
  std::string map_path = "maps/bigworld.yaml";
  std::string rules;
  std::string start;
  std::optional<unsigned long long> seed;
  eval::WanderDriveOptions drive;
  std::string out_dir = "out-wander";
  std::vector<std::string> overrides;
  bool quiet = false;
};

int runWander(const WanderOptions& o) {
  if (o.out_dir.empty()) throw InputError("--out '': expected a folder path");
  const std::atomic<bool>* stop = installStopHandlers();
  o.drive.validate();
  std::vector<std::string> overrides = o.overrides;
  if (o.seed) overrides.push_back("sim.seed=" + std::to_string(*o.seed));
  Config config = loadConfig(resolveDataPath(o.config_path), overrides);
  config.avoidance.rules_file =
      resolveDataPath(o.rules.empty() ? config.avoidance.rules_file : o.rules);
  const LoadedMap map = loadMapForConfig(o.map_path, config);
  const DistanceField field(map.grid);
  checkMapFitsRobot(map, field, config.robot.radius_m);
  checkMemoryBudget(config, map);
  std::optional<Pose2> requested;
  if (!o.start.empty()) requested = parsePose(o.start, "--start");
  const Pose2 start = chooseStartPose(requested, map, field, config.robot.radius_m);
  eval::WanderDrive drive(map, field, config, start, o.drive);  // InputError on a bad FLL file
  OutputDirectory out(o.out_dir, eval::WanderDrive::outputFiles());
  drive.streamInto(out);
  drive.run(stop);
  drive.writeOutputs(o.map_path, out);
  out.publish();
  if (!o.quiet) std::cerr << drive.closingLine(o.out_dir);
  return drive.completed() ? 0 : 1;
}

}  // namespace

Subcommand addWanderCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("wander", "Fuzzy obstacle avoidance alone, no goal");
  auto options = std::make_shared<WanderOptions>();
  WanderOptions& o = *options;
  cmd->add_option("--config", o.config_path, "YAML config over the built-in defaults");
  cmd->add_option("--map", o.map_path, "Map: ROS map_server YAML or PNG")->capture_default_str();
  cmd->add_option("--behaviour", o.drive.behaviour,
                  "fuzzy (the avoidance, default) or reactive (ReactiveWander, marblebot run's "
                  "--route none)")
      ->capture_default_str();
  cmd->add_option("--rules", o.rules,
                  "FLL rule base (default: avoidance.rules_file, config/avoidance.fll)");
  cmd->add_option("--duration", o.drive.duration_s, "Sim seconds")->capture_default_str();
  cmd->add_option("--start", o.start, "Start pose x,y[,theta] (m, m, rad)");
  cmd->add_option("--seed", o.seed, "Run seed (sim.seed)");
  cmd->add_option("--out", o.out_dir, "Output folder")->capture_default_str();
  cmd->add_option("--set", o.overrides, "Any config value: section.key=value (repeatable)");
  cmd->add_flag("--quiet", o.quiet, "No closing message");
  return {cmd, [options] { return runWander(*options); }};
}

}  // namespace marblebot::app
