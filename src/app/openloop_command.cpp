// `marblebot openloop`: runs a YAML script of timed turn / move commands (the seed's
// ChangeDirection / ChangeSpeed, on sim time) through the simulator and reports, per command,
// what was commanded against what the robot achieved on ground truth (issue #4).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli_common.h"
#include "marblebot/control/open_loop.h"
#include "marblebot/core/error.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/report/output_directory.h"
#include "marblebot/report/run_report.h"
#include "marblebot/runner/run.h"
#include "marblebot/sim/simulator.h"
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

std::string describe(const TimedCommand& c) {
  char text[128];
  std::snprintf(text, sizeof text, "%s %g %s in %g s from %g s",
                c.kind == TimedCommandKind::kTurn ? "turn" : "move", c.amount,
                c.kind == TimedCommandKind::kTurn ? "deg" : "m", c.duration_s, c.start_s);
  return text;
}

// Sum of per-tick true velocities (m or rad) over ticks [from, to).
double integrate(const std::vector<double>& per_tick, std::int64_t from, std::int64_t to,
                 double dt) {
  double sum = 0.0;
  for (std::int64_t k = std::max<std::int64_t>(from, 0);
       k < std::min<std::int64_t>(to, static_cast<std::int64_t>(per_tick.size())); ++k)
    sum += per_tick[k] * dt;
  return sum;
}

int runOpenloop(const OpenloopOptions& o) {
  if (o.out_dir.empty()) throw InputError("--out '': expected a folder path");
  if (o.script.empty()) throw InputError("--script: required (a YAML list of commands)");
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

  const double dt = config.sim.dt_s;
  const OpenLoopPlanner planner(config.robot, config.motor, dt, config.control.settle_s);
  const ProfileShape shape = o.shape == "naive" ? ProfileShape::kNaive : ProfileShape::kShaped;
  std::vector<CommandProfile> profiles;
  for (std::size_t i = 0; i < commands.size(); ++i) {
    profiles.push_back(planner.plan(commands[i], shape));
    const CommandProfile& p = profiles.back();
    if (!p.feasible) {
      const std::string message = o.script + ": command " + std::to_string(i) + " (" +
                                  describe(commands[i]) + ") is infeasible: " + p.reason;
      if (!o.allow_infeasible) throw InputError(message + " (--allow-infeasible runs it clamped)");
      std::cerr << "marblebot openloop: " << message << "; running it clamped\n";
    }
  }
  const OpenLoopController controller(profiles);  // InputError if same-kind commands overlap

  const OutputDirectory out(
      o.out_dir, {"summary.json", "commands.csv", "trajectory.csv", "overview.png", "config.yaml"});
  Simulator sim(map.grid, config, start);
  const std::int64_t settle_ticks = std::llround(config.control.settle_s / dt);
  const std::int64_t total_ticks = controller.endTick() + settle_ticks;
  std::vector<double> speed(total_ticks), turn(total_ticks);
  std::vector<TrajectorySample> trajectory;
  const auto sample_every =
      std::max<std::int64_t>(1, std::llround(1.0 / (config.output.trajectory_rate_hz * dt)));
  for (std::int64_t k = 0; k < total_ticks; ++k) {
    const StepResult step = sim.step(controller.command(k));
    const VelocityCommand v = sim.trueVelocity();
    speed[k] = v.speed_m_s;
    turn[k] = v.turn_rate_rad_s;
    if (k % sample_every == 0) {
      const Pose2 odom = start.compose(step.odometry.pose);
      trajectory.push_back(
          {step.time_s, sim.truePose(), odom, odom, v.speed_m_s, v.turn_rate_rad_s});
    }
  }
  std::ostringstream csv;
  csv << "index,kind,shape,amount,unit,duration_s,start_s,feasible,peak_command,limit,"
         "achieved_at_end,achieved_final,error_at_end,error_final,model_final\n";
  int within = 0;
  for (std::size_t i = 0; i < profiles.size(); ++i) {
    const CommandProfile& p = profiles[i];
    const bool is_turn = p.command.kind == TimedCommandKind::kTurn;
    const std::int64_t end = p.first_tick + static_cast<std::int64_t>(p.values.size());
    // Coasting counts until settle_s after the end or until the next command of the kind.
    std::int64_t final_end = end + settle_ticks;
    for (const CommandProfile& q : profiles)
      if (q.command.kind == p.command.kind && q.first_tick >= end)
        final_end = std::min(final_end, q.first_tick);
    const std::vector<double>& v = is_turn ? turn : speed;
    const double unit = is_turn ? 180.0 / kPi : 1.0;  // report turns in degrees
    const double at_end = integrate(v, p.first_tick, end, dt) * unit;
    const double final = integrate(v, p.first_tick, final_end, dt) * unit;
    const double tolerance = std::max(0.01 * std::abs(p.command.amount), is_turn ? 1.0 : 0.02);
    within += std::abs(final - p.command.amount) <= tolerance &&
              std::abs(at_end - p.command.amount) <= tolerance;
    char row[512];
    std::snprintf(row, sizeof row,
                  "%zu,%s,%s,%.6g,%s,%.6g,%.6g,%d,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n", i,
                  is_turn ? "turn" : "move", profileShapeName(p.shape), p.command.amount,
                  is_turn ? "deg" : "m", p.command.duration_s, p.command.start_s,
                  p.feasible ? 1 : 0, p.peak, p.limit, at_end, final, at_end - p.command.amount,
                  final - p.command.amount, p.predicted_final * unit);
    csv << row;
    if (!o.quiet) std::cout << row;
  }
  out.writeText("config.yaml", configToYaml(config));
  out.writeText("commands.csv", csv.str());
  out.writeText("trajectory.csv", trajectoryCsv(trajectory));
  OverviewContent overview;
  overview.grid = &map.grid;
  overview.trajectory = &trajectory;
  const std::vector<MarbleRecord> no_marbles;
  overview.marbles = &no_marbles;
  overview.collisions = &sim.collisionPoints();
  overview.robot_radius_m = config.robot.radius_m;
  overview.title = o.script + "  " + o.shape;
  writeOverviewPng(overview, config.output.overview_max_px, out.temporaryPath("overview.png"));
  out.commit("overview.png");
  std::ostringstream json;
  json << "{\n  \"script\": \"" << o.script << "\",\n  \"shape\": \"" << o.shape
       << "\",\n  \"commands\": " << profiles.size() << ",\n  \"within_tolerance\": " << within
       << ",\n  \"collisions\": " << sim.collisionCount() << ",\n  \"sim_time_s\": " << sim.time()
       << ",\n  \"completed\": true\n}\n";
  out.writeText("summary.json", json.str());
  if (!o.quiet)
    std::cerr << "marblebot openloop: " << within << "/" << profiles.size()
              << " commands within tolerance (1% or 1 deg / 2 cm); outputs in " << o.out_dir
              << "/\n";
  return 0;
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
