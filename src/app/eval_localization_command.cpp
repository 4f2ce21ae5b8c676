// `marblebot eval localization`: the seed's journal A3 redone over seeds (issue #5); the
// experiment is eval/localization_experiment.h. Since issue #15 a predefined sweep: each case
// and seed is `marblebot run --localization-case CASE` in its own process (--jobs at once),
// its outputs and localization.json under --out/runs/. Outputs in --out as before:
// localization_runs.csv, localization_error.csv (1 Hz), localization_<case>.png,
// localization_summary.txt; the sweep's report in --out/report/.
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "marblebot/core/error.h"
#include "marblebot/eval/interruption.h"
#include "marblebot/eval/localization_experiment.h"
#include "marblebot/eval/sweep.h"
#include "marblebot/eval/table.h"
#include "marblebot/report/output_directory.h"
#include "subcommand.h"
#include "sweep_command.h"

namespace marblebot::app {
namespace {

struct EvalLocalizationOptions {
  std::string config_path;
  std::string map_path = "maps/bigworld.yaml";
  std::vector<std::string> overrides;
  std::string out_dir = "out/eval-localization";
  eval::LocalizationExperimentOptions experiment;
  int jobs = 0;  // 0: the cores
  bool quiet = false;
};

// The eval as a sweep: every case and seed one `marblebot run --localization-case`.
std::vector<eval::SweepRun> localizationRuns(const EvalLocalizationOptions& o) {
  const eval::LocalizationExperimentOptions& e = o.experiment;
  std::vector<eval::SweepRun> runs;
  for (const std::string& c : e.cases) {
    eval::SweepVariant v{c,
                         {"--route", "none", "--localization", "pf", "--localization-case", c,
                          "--duration", exactNumberText(eval::localizationCaseDuration(c, e))}};
    if (c == "kidnapped")
      v.args.insert(v.args.end(), {"--kidnap-at", exactNumberText(e.kidnap_at_s)});
    if (!o.config_path.empty()) v.args.insert(v.args.end(), {"--config", o.config_path});
    for (const std::string& s : o.overrides) v.args.insert(v.args.end(), {"--set", s});
    const int seeds = c == "soak" ? 1 : e.runs;
    for (int i = 0; i < seeds; ++i)
      runs.push_back(eval::makeSweepRun(o.map_path, v, e.first_seed + i));
  }
  return runs;
}

eval::LocalizationRun readCaseRun(const std::string& dir, const eval::SweepRun& r) {
  const std::string path = (std::filesystem::path(dir) / r.out / "localization.json").string();
  return eval::parseLocalizationRunJson(readTextFile(path), path);
}

void printRunLine(const eval::LocalizationRun& r) {
  std::cerr << "eval localization: " << r.case_name << " seed " << r.seed << ": rmse "
            << eval::format("%.3f", r.pf_rmse_m) << " m, converged "
            << eval::format("%.1f", r.converged_s) << " s, odom final "
            << eval::format("%.2f", r.odom_final_m) << " m\n";
}

int runEvalLocalization(const EvalLocalizationOptions& o) {
  if (o.out_dir.empty()) throw InputError("--out '': expected a folder path");
  if (o.jobs < 0) throw InputError("--jobs " + std::to_string(o.jobs) + ": expected 1 or more");
  o.experiment.validate();
  std::vector<eval::SweepRun> runs = localizationRuns(o);
  prepareCommands(runs, "eval localization");
  // The parent folder holds the tables; each run is a child `marblebot run` into runs/ with
  // its own staging, so a stopped eval keeps every finished run (a rerun skips them).
  OutputDirectory out(o.out_dir, withStatus(eval::localizationOutputFiles(o.experiment)));
  freezeConfigs(runs, o.out_dir);
  writeManifest(runs, out);
  const auto line = [&](const eval::SweepRun& r, const eval::RunStatus& s) {
    if (!o.quiet && s.exit_code == 0) printRunLine(readCaseRun(o.out_dir, r));
  };
  const eval::SweepOutcome outcome =
      executeRuns(runs, o.out_dir, o.jobs > 0 ? o.jobs : defaultJobs(), o.quiet, line);
  std::vector<eval::LocalizationRun> results;
  for (const eval::SweepRun& r : runs)
    if (eval::runFinished((std::filesystem::path(o.out_dir) / r.out).string(), r.command))
      results.push_back(readCaseRun(o.out_dir, r));
  std::cout << eval::writeLocalizationOutputs(results, o.experiment, out);
  eval::writeStatus(out, "eval localization", !outcome.interrupted,
                    static_cast<long>(results.size()));
  out.publish();
  writeEvalReport(o.out_dir);
  return outcome.failed > 0 || outcome.interrupted ? 1 : 0;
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
  cmd->add_option("--world",
                  "clean (the world is the map) | realistic (issue #19's world and sensor faults): "
                  "world.profile for every run")
      ->check(CLI::IsMember({"clean", "realistic"}))
      ->each([&o](const std::string& world) { o.overrides.push_back("world.profile=" + world); });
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
  cmd->add_option("--jobs", o.jobs, "Runs at once, each its own process [the cores]");
  cmd->add_flag("--quiet", o.quiet, "No per-run lines on stderr");
  return {cmd, [options] { return runEvalLocalization(*options); }};
}

}  // namespace marblebot::app
