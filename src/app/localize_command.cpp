// `marblebot localize`: a CARMEN log (ROBOTLASER1, or FLASER and TRUEPOS as the classic public
// 2D datasets have them) through the particle filter against a map (eval/log_localization.h).
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>

#include "cli_common.h"
#include "marblebot/core/error.h"
#include "marblebot/core/random.h"
#include "marblebot/eval/log_localization.h"
#include "marblebot/localization/carmen_log.h"
#include "marblebot/localization/log_replay.h"
#include "marblebot/report/output_directory.h"
#include "subcommand.h"

namespace marblebot::app {
namespace {

struct LocalizeOptions {
  std::string log_path;
  std::string map_path;
  std::string config_path;
  std::vector<std::string> overrides;
  std::string initial;
  bool global = false;
  std::uint64_t seed = 1;
  std::string reference_path;
  double reference_tolerance_s = 0.05;
  double flaser_fov_deg = 180.0;
  double flaser_max_range_m = 80.0;
  std::string out_dir = "out";
};

std::vector<CarmenScanRecord> readLog(const LocalizeOptions& o) {
  std::ifstream in(o.log_path);
  if (!in) throw InputError(o.log_path + ": cannot open the CARMEN log");
  const FlaserGeometry flaser{degToRad(o.flaser_fov_deg), o.flaser_max_range_m};
  std::vector<CarmenScanRecord> records = readCarmenLog(in, o.log_path, flaser);
  if (records.empty())
    throw InputError(o.log_path + ": no ROBOTLASER1 or FLASER line: not a CARMEN laser log");
  return records;
}

std::vector<eval::TimedPose> readReference(const LocalizeOptions& o) {
  if (o.reference_path.empty()) return {};
  std::ifstream in(o.reference_path);
  if (!in) throw InputError(o.reference_path + ": cannot open the reference trajectory");
  std::vector<eval::TimedPose> poses = eval::readTumTrajectory(in, o.reference_path);
  if (poses.empty()) throw InputError(o.reference_path + ": no pose in the TUM trajectory");
  return poses;
}

void checkOptions(const LocalizeOptions& o) {
  if (o.out_dir.empty()) throw InputError("--out '': expected a folder path");
  if (o.global == !o.initial.empty())
    throw InputError("localize: give either --initial x,y,theta or --global");
  if (!(o.flaser_fov_deg > 0.0 && o.flaser_fov_deg <= 360.0))
    throw InputError("--flaser-fov " + std::to_string(o.flaser_fov_deg) + ": expected (0, 360]");
  if (!(o.flaser_max_range_m > 0.0 && std::isfinite(o.flaser_max_range_m)))
    throw InputError("--flaser-max-range: expected a positive number of m");
  if (!(o.reference_tolerance_s >= 0.0 && std::isfinite(o.reference_tolerance_s)))
    throw InputError("--reference-tolerance: expected a number of s >= 0");
}

int localizeCommand(const LocalizeOptions& o) {
  checkOptions(o);
  std::vector<std::string> overrides = o.overrides;
  overrides.push_back("sim.seed=" + std::to_string(o.seed));
  const Config config = loadConfig(resolveDataPath(o.config_path), overrides);
  const LoadedMap map = loadMapForConfig(o.map_path, config);
  std::optional<Pose2> start;
  if (!o.global) start = parsePose(o.initial, "--initial");
  const std::vector<CarmenScanRecord> records = readLog(o);
  const std::vector<eval::TimedPose> tum = readReference(o);
  OutputDirectory out(o.out_dir, eval::localizeOutputFiles());
  // The same stream as a run's filter, so a run's own log replays with the run's draws.
  const LogReplay replay = replayLog(map.grid, config.localization, records, start,
                                     deriveSeed(config.sim.seed, "localization"));
  const std::vector<std::optional<Pose2>> reference =
      eval::referencePoses(records, tum, o.reference_tolerance_s);
  eval::LocalizeReport report;
  report.log = o.log_path;
  report.map = map.source_path;
  report.reference = o.reference_path;
  report.seed = config.sim.seed;
  report.global = o.global;
  report.replay = &replay;
  report.reference_poses = &reference;
  const eval::LogErrors errors = eval::logErrors(replay, reference);
  if (errors.matched > 0) report.errors = errors;
  eval::writeLocalizeOutputs(report, map.grid, config.output.overview_max_px, out);
  out.publish();
  std::cout << "localize: " << eval::localizeSummaryLine(report) << "; outputs in " << o.out_dir
            << "/\n";
  return 0;
}

}  // namespace

Subcommand addLocalizeCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "localize", "A CARMEN log through the particle filter against a map (estimate, error)");
  auto options = std::make_shared<LocalizeOptions>();
  LocalizeOptions& o = *options;
  cmd->add_option("--log", o.log_path,
                  "CARMEN log: ROBOTLASER1 lines (run --carmen-log writes them), or FLASER "
                  "(+ TRUEPOS) lines of the classic 2D datasets")
      ->required();
  cmd->add_option("--map", o.map_path, "Map: ROS map_server YAML or PNG")->required();
  cmd->add_option("--initial", o.initial, "Initial pose x,y,theta (m, m, rad), map frame");
  cmd->add_flag("--global", o.global, "Global localization (no initial pose)");
  cmd->add_option("--seed", o.seed, "Run seed (the filter's stream derives from it as in run)")
      ->capture_default_str();
  cmd->add_option("--reference", o.reference_path,
                  "TUM trajectory to score the estimate against (e.g. a run's groundtruth.tum)");
  cmd->add_option("--reference-tolerance", o.reference_tolerance_s,
                  "Largest time gap (s) between a scan and its reference pose")
      ->capture_default_str();
  cmd->add_option("--flaser-fov", o.flaser_fov_deg,
                  "FLASER lines: field of view (deg), beams from -fov/2 to +fov/2")
      ->capture_default_str();
  cmd->add_option("--flaser-max-range", o.flaser_max_range_m,
                  "FLASER lines: ranges at or beyond this (m) are no return")
      ->capture_default_str();
  cmd->add_option("--config", o.config_path, "YAML config over the built-in defaults");
  cmd->add_option("--set", o.overrides, "Any config value: section.key=value (repeatable)");
  cmd->add_option("--out", o.out_dir, "Output folder")->capture_default_str();
  return {cmd, [options] { return localizeCommand(*options); }};
}

}  // namespace marblebot::app
