// `marblebot wander`: the fuzzy obstacle avoidance alone, no goal (issue #4), or with
// --behaviour reactive the placeholder ReactiveWander of `marblebot run` (mission/wander.h).
// Drives the simulator with the behaviour's commands (one per lidar scan, held in between) and
// writes the trajectory, an overview and a summary with the run's collisions, clearance, speed
// and coverage (share of the reachable free cells passed within 1 m by the true path).
#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>

#include "cli_common.h"
#include "marblebot/avoidance/fuzzy_avoidance.h"
#include "marblebot/core/error.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/map/raster.h"
#include "marblebot/mission/wander.h"
#include "marblebot/report/output_directory.h"
#include "marblebot/report/run_report.h"
#include "marblebot/runner/run.h"
#include "marblebot/sim/simulator.h"
#include "subcommand.h"

namespace marblebot::app {
namespace {

struct WanderOptions {
  std::string config_path;
  std::string map_path = "maps/bigworld.yaml";
  std::string rules;
  std::string behaviour = "fuzzy";
  std::string start;
  std::optional<unsigned long long> seed;
  double duration_s = 600.0;
  std::string out_dir = "out-wander";
  std::vector<std::string> overrides;
  bool quiet = false;
};

constexpr double kCoverRadiusM = 1.0;  // a free cell this close to the true path is covered

// Coverage of the reachable free area (the largest free region for the robot's radius).
class CoverageCounter {
 public:
  CoverageCounter(const OccupancyGrid& grid, const DistanceField& field, double robot_radius_m)
      : grid_(grid), regions_(findFreeRegions(grid, field, robot_radius_m)) {
    covered_.assign(regions_.label.size(), 0);
    for (int label : regions_.label) reachable_ += label == regions_.largest;
  }
  void cover(Point2 p) {
    const CellIndex centre = grid_.worldToCell(p);
    const double res = grid_.resolution();
    const int r = static_cast<int>(std::ceil(kCoverRadiusM / res));
    for (int dr = -r; dr <= r; ++dr)
      for (int dc = -r; dc <= r; ++dc) {
        const CellIndex c{centre.col + dc, centre.row + dr};
        if (!grid_.contains(c) || (dr * dr + dc * dc) * res * res > kCoverRadiusM * kCoverRadiusM)
          continue;
        const std::size_t i = static_cast<std::size_t>(c.row) * grid_.cols() + c.col;
        if (regions_.label[i] != regions_.largest || covered_[i]) continue;
        covered_[i] = 1;
        ++covered_count_;
      }
  }
  double share() const { return reachable_ ? double(covered_count_) / reachable_ : 0.0; }

 private:
  const OccupancyGrid& grid_;
  FreeRegions regions_;
  std::vector<std::uint8_t> covered_;
  long reachable_ = 0, covered_count_ = 0;
};

std::string jsonNumber(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

std::string jsonString(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

int runWander(const WanderOptions& o) {
  if (o.out_dir.empty()) throw InputError("--out '': expected a folder path");
  if (!(o.duration_s > 0.0) || o.duration_s > 1e6)
    throw InputError("--duration " + std::to_string(o.duration_s) + ": expected in (0, 1e6] s");
  std::vector<std::string> overrides = o.overrides;
  if (o.seed) overrides.push_back("sim.seed=" + std::to_string(*o.seed));
  Config config = loadConfig(resolveDataPath(o.config_path), overrides);
  config.avoidance.rules_file =
      resolveDataPath(o.rules.empty() ? config.avoidance.rules_file : o.rules);
  const LoadedMap map = loadMapForConfig(o.map_path, config);
  const DistanceField field(map.grid);
  checkMapFitsRobot(map, field, config.robot.radius_m);
  std::optional<Pose2> requested;
  if (!o.start.empty()) requested = parsePose(o.start, "--start");
  const Pose2 start = chooseStartPose(requested, map, field, config.robot.radius_m);
  if (o.behaviour != "fuzzy" && o.behaviour != "reactive")
    throw InputError("--behaviour " + o.behaviour + ": expected fuzzy or reactive");
  const bool fuzzy = o.behaviour == "fuzzy";
  std::optional<FuzzyAvoidance> avoidance;
  if (fuzzy) avoidance.emplace(config.avoidance, config.robot);  // InputError on a bad FLL file
  ReactiveWander reactive(config.wander, config.robot, RandomStream(config.sim.seed, "behaviour"));
  CoverageCounter coverage(map.grid, field, config.robot.radius_m);
  const auto cover_every =
      std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(0.1 / config.sim.dt_s)));

  const OutputDirectory out(o.out_dir,
                            {"summary.json", "trajectory.csv", "overview.png", "config.yaml"});
  Simulator sim(map.grid, config, start);
  const auto ticks = static_cast<std::uint64_t>(std::llround(o.duration_s / config.sim.dt_s));
  const auto sample_every = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(
             std::llround(1.0 / (config.output.trajectory_rate_hz * config.sim.dt_s))));
  std::vector<TrajectorySample> trajectory;
  VelocityCommand command;
  double distance_m = 0.0, min_clearance = std::numeric_limits<double>::infinity();
  std::uint64_t escaping_scans = 0, scans = 0;
  for (std::uint64_t k = 0; k < ticks; ++k) {
    const StepResult step = sim.step(command);
    if (step.scan) {
      command = fuzzy ? avoidance->decide(*step.scan) : reactive.decide(*step.scan);
      ++scans;
      if (fuzzy) escaping_scans += avoidance->status().escaping;
    }
    const Pose2 truth = sim.truePose();
    if (k % cover_every == 0) coverage.cover({truth.x, truth.y});
    distance_m += std::abs(sim.trueVelocity().speed_m_s) * config.sim.dt_s;
    min_clearance =
        std::min(min_clearance, field.atWorld({truth.x, truth.y}) - config.robot.radius_m);
    if (k % sample_every == 0) {
      const Pose2 odom = start.compose(step.odometry.pose);
      const VelocityCommand v = sim.trueVelocity();
      trajectory.push_back({step.time_s, truth, odom, odom, v.speed_m_s, v.turn_rate_rad_s});
    }
  }
  out.writeText("config.yaml", configToYaml(config));
  out.writeText("trajectory.csv", trajectoryCsv(trajectory));
  OverviewContent overview;
  overview.grid = &map.grid;
  overview.trajectory = &trajectory;
  const std::vector<MarbleRecord> no_marbles;
  overview.marbles = &no_marbles;
  overview.collisions = &sim.collisionPoints();
  overview.robot_radius_m = config.robot.radius_m;
  overview.title = o.map_path + "  wander " +
                   (fuzzy ? config.avoidance.rules_file : std::string("reactive")) + "  " +
                   std::to_string(static_cast<long>(o.duration_s)) + " s  collisions " +
                   std::to_string(sim.collisionCount());
  writeOverviewPng(overview, config.output.overview_max_px, out.temporaryPath("overview.png"));
  out.commit("overview.png");
  const double mean_speed = distance_m / sim.time();
  std::ostringstream json;
  json << "{\n  \"map\": " << jsonString(o.map_path)
       << ",\n  \"behaviour\": " << jsonString(o.behaviour)
       << ",\n  \"rules_file\": " << jsonString(fuzzy ? config.avoidance.rules_file : "")
       << ",\n  \"seed\": " << config.sim.seed << ",\n  \"sim_time_s\": " << jsonNumber(sim.time())
       << ",\n  \"collisions\": " << sim.collisionCount()
       << ",\n  \"distance_m\": " << jsonNumber(distance_m)
       << ",\n  \"mean_speed_m_s\": " << jsonNumber(mean_speed)
       << ",\n  \"min_clearance_m\": " << jsonNumber(min_clearance)
       << ",\n  \"coverage_share\": " << jsonNumber(coverage.share())
       << ",\n  \"escaping_share\": " << jsonNumber(scans ? double(escaping_scans) / scans : 0.0)
       << ",\n  \"completed\": true\n}\n";
  out.writeText("summary.json", json.str());
  if (!o.quiet)
    std::cerr << "marblebot wander: " << sim.time() << " sim s, " << sim.collisionCount()
              << " collisions, mean speed " << mean_speed << " m/s, min clearance " << min_clearance
              << " m, coverage " << 100.0 * coverage.share() << "%; outputs in " << o.out_dir
              << "/\n";
  return 0;
}

}  // namespace

Subcommand addWanderCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("wander", "Fuzzy obstacle avoidance alone, no goal");
  auto options = std::make_shared<WanderOptions>();
  WanderOptions& o = *options;
  cmd->add_option("--config", o.config_path, "YAML config over the built-in defaults");
  cmd->add_option("--map", o.map_path, "Map: ROS map_server YAML or PNG")->capture_default_str();
  cmd->add_option("--behaviour", o.behaviour,
                  "fuzzy (the avoidance, default) or reactive (ReactiveWander, marblebot run's "
                  "placeholder)")
      ->capture_default_str();
  cmd->add_option("--rules", o.rules,
                  "FLL rule base (default: avoidance.rules_file, config/avoidance.fll)");
  cmd->add_option("--duration", o.duration_s, "Sim seconds")->capture_default_str();
  cmd->add_option("--start", o.start, "Start pose x,y[,theta] (m, m, rad)");
  cmd->add_option("--seed", o.seed, "Run seed (sim.seed)");
  cmd->add_option("--out", o.out_dir, "Output folder")->capture_default_str();
  cmd->add_option("--set", o.overrides, "Any config value: section.key=value (repeatable)");
  cmd->add_flag("--quiet", o.quiet, "No closing message");
  return {cmd, [options] { return runWander(*options); }};
}

}  // namespace marblebot::app
