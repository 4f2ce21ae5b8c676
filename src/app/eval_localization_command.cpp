// `marblebot eval localization`: the seed's journal A3 redone over seeds (issue #5); the
// experiment is eval/localization_experiment.h. Outputs in --out: localization_runs.csv,
// localization_error.csv (1 Hz), localization_<case>.png, localization_summary.txt.
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "marblebot/core/error.h"
#include "marblebot/eval/interruption.h"
#include "marblebot/eval/localization_experiment.h"
#include "marblebot/eval/table.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/report/output_directory.h"
#include "marblebot/runner/run.h"
#include "stop_signal.h"
#include "subcommand.h"

namespace marblebot::app {
namespace {

struct EvalLocalizationOptions {
  std::string config_path;
  std::string map_path = "maps/bigworld.yaml";
  std::vector<std::string> overrides;
  std::string out_dir = "out/eval-localization";
  eval::LocalizationExperimentOptions experiment;
  bool quiet = false;
};

int runEvalLocalization(EvalLocalizationOptions& o) {
  if (o.out_dir.empty()) throw InputError("--out '': expected a folder path");
  o.experiment.validate();
  o.experiment.stop_requested = installStopHandlers();
  const Config config = loadConfig(resolveDataPath(o.config_path), o.overrides);
  const LoadedMap map = loadMapForConfig(o.map_path, config);
  const DistanceField field(map.grid);
  checkMapFitsRobot(map, field, config.robot.radius_m);
  checkMemoryBudget(config, map);
  OutputDirectory out(o.out_dir, withStatus(eval::localizationOutputFiles(o.experiment)));
  const auto progress = [&](const eval::LocalizationRun& r) {
    if (o.quiet) return;
    std::cerr << "eval localization: " << r.case_name << " seed " << r.seed << ": rmse "
              << eval::format("%.3f", r.pf_rmse_m) << " m, converged "
              << eval::format("%.1f", r.converged_s) << " s, odom final "
              << eval::format("%.2f", r.odom_final_m) << " m\n";
  };
  const std::vector<eval::LocalizationRun> runs =
      eval::runLocalizationExperiment(config, map, field, o.experiment, progress);
  std::cout << eval::writeLocalizationOutputs(runs, o.experiment, out);
  const bool completed = !stopRequested();
  eval::writeStatus(out, "eval localization", completed, static_cast<long>(runs.size()));
  out.publish();
  return completed ? 0 : 1;
}

}  // namespace

Subcommand addEvalLocalizationCommand(CLI::App& eval) {
  CLI::App* cmd = eval.add_subcommand("localization", "Particle filter vs odometry (journal A3)");
  auto options = std::make_shared<EvalLocalizationOptions>();
  EvalLocalizationOptions& o = *options;
  eval::LocalizationExperimentOptions& e = o.experiment;
  cmd->add_option("--config", o.config_path, "YAML config over the built-in defaults");
  cmd->add_option("--map", o.map_path, "Map: ROS map_server YAML or PNG")->capture_default_str();
  cmd->add_option("--set", o.overrides, "Any config value: section.key=value (repeatable)");
  cmd->add_option("--out", o.out_dir, "Output folder")->capture_default_str();
  cmd->add_option("--cases", e.cases, "Cases: tracking global kidnapped soak")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--runs", e.runs, "Seeds per case (soak: always 1)")->capture_default_str();
  cmd->add_option("--first-seed", e.first_seed, "First seed; runs use first..first+runs-1")
      ->capture_default_str();
  cmd->add_option("--minutes", e.minutes, "Sim minutes per tracking / soak run")
      ->capture_default_str();
  cmd->add_option("--global-seconds", e.global_seconds, "Sim seconds per global run")
      ->check(CLI::Range(1.0, 1e6))
      ->capture_default_str();
  cmd->add_option("--kidnap-at", e.kidnap_at_s, "Sim second of the kidnapping")
      ->check(CLI::Range(1.0, 1e6))
      ->capture_default_str();
  cmd->add_option("--kidnap-seconds", e.kidnap_seconds, "Sim seconds after the kidnapping")
      ->check(CLI::Range(1.0, 1e6))
      ->capture_default_str();
  cmd->add_flag("--quiet", o.quiet, "No per-run lines on stderr");
  return {cmd, [options] { return runEvalLocalization(*options); }};
}

}  // namespace marblebot::app
