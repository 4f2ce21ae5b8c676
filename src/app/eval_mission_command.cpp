// `marblebot eval mission` (issue #8): the whole mission over seeds and maps, each module on
// and off; the experiment is eval/mission_experiment.h. Since issue #15 a predefined sweep:
// each run is `marblebot run` in its own process (--jobs at once) with its outputs under
// --out/runs/, so it is the same run as its command made alone; the table goes to stdout,
// mission_runs.csv, mission_summary.csv and mission.png to --out, the sweep's report to
// --out/report/.
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "marblebot/core/error.h"
#include "marblebot/eval/interruption.h"
#include "marblebot/eval/mission_experiment.h"
#include "marblebot/eval/sweep.h"
#include "marblebot/report/output_directory.h"
#include "marblebot/report/run_report.h"
#include "subcommand.h"
#include "sweep_command.h"

namespace marblebot::app {
namespace {

struct EvalMissionOptions {
  eval::MissionExperimentOptions experiment;
  std::vector<std::string> maps = {"maps/bigworld.yaml"};
  std::vector<std::string> variants = {"all"};
  std::string config_path;
  std::vector<std::string> overrides;
  std::string out_dir = "out-eval-mission";
  int jobs = 0;  // 0: the cores
  bool quiet = false;
};

// The eval as a sweep: every map x variant x seed one `marblebot run`, with the ids of old
// (runs/<map>_<variant>_<seed>).
std::vector<eval::SweepRun> missionRuns(const EvalMissionOptions& o) {
  std::vector<std::string> common;
  if (!o.config_path.empty()) common.insert(common.end(), {"--config", o.config_path});
  for (const std::string& s : o.overrides) common.insert(common.end(), {"--set", s});
  std::vector<eval::SweepRun> runs;
  for (const std::string& map : o.maps)
    for (const eval::MissionVariant& v : eval::chooseMissionVariants(o.variants)) {
      eval::SweepVariant variant{v.name, common};
      variant.args.insert(variant.args.end(), v.args.begin(), v.args.end());
      for (int i = 0; i < o.experiment.runs; ++i)
        runs.push_back(eval::makeSweepRun(map, variant, o.experiment.seed + i));
    }
  return runs;
}

// The table's rows from the runs' summaries, map by map and variant by variant as before.
eval::MissionResults missionResults(const std::vector<eval::SweepRun>& runs,
                                    const std::string& dir) {
  eval::MissionResults results;
  for (const eval::SweepRun& r : runs) {
    const std::string path = (std::filesystem::path(dir) / r.out / "summary.json").string();
    if (!eval::runFinished((std::filesystem::path(dir) / r.out).string(), r.command)) continue;
    const RunSummary s = parseSummaryJson(readTextFile(path), path);
    results.runs.push_back({r.map, r.variant, r.seed, s});
    if (results.table.empty() || results.table.back().map != r.map ||
        results.table.back().variant != r.variant) {
      results.table.emplace_back();
      results.table.back().map = r.map;
      results.table.back().variant = r.variant;
    }
    results.table.back().add(s);
  }
  return results;
}

int runEvalMission(const EvalMissionOptions& o) {
  o.experiment.validate();
  if (o.out_dir.empty()) throw InputError("--out '': expected a folder path");
  if (o.jobs < 0) throw InputError("--jobs " + std::to_string(o.jobs) + ": expected 1 or more");
  std::vector<eval::SweepRun> runs = missionRuns(o);
  prepareCommands(runs, "eval mission");
  // The parent folder holds the tables; each run is a child `marblebot run` into runs/ with
  // its own staging, so a stopped eval keeps every finished run (a rerun skips them).
  OutputDirectory out(o.out_dir, withStatus(eval::missionOutputFiles()));
  freezeConfigs(runs, o.out_dir);
  writeManifest(runs, out);
  const auto line = [&](const eval::SweepRun& r, const eval::RunStatus& s) {
    if (o.quiet || s.exit_code != 0) return;
    const std::string path = (std::filesystem::path(o.out_dir) / r.out / "summary.json").string();
    std::cerr << eval::missionRunLine(
        {r.map, r.variant, r.seed, parseSummaryJson(readTextFile(path), path)});
  };
  const eval::SweepOutcome outcome =
      executeRuns(runs, o.out_dir, o.jobs > 0 ? o.jobs : defaultJobs(), o.quiet, line);
  const eval::MissionResults results = missionResults(runs, o.out_dir);
  std::cout << eval::missionTableText(results.table);
  eval::writeMissionOutputs(results, o.experiment, out);
  eval::writeStatus(out, "eval mission", !outcome.interrupted,
                    static_cast<long>(results.runs.size()));
  out.publish();
  writeEvalReport(o.out_dir);
  if (!o.quiet) std::cerr << "eval mission: outputs in " << o.out_dir << "/\n";
  return outcome.failed > 0 || outcome.interrupted ? 1 : 0;
}

}  // namespace

Subcommand addEvalMissionCommand(CLI::App& eval) {
  CLI::App* cmd = eval.add_subcommand(
      "mission", "The whole mission over seeds and maps, each module on and off (issue #8)");
  auto options = std::make_shared<EvalMissionOptions>();
  EvalMissionOptions& o = *options;
  cmd->add_option("--runs", o.experiment.runs, "Seeds per map and variant")->capture_default_str();
  cmd->add_option("--maps", o.maps, "Maps (YAML or PNG), comma separated or repeated")
      ->delimiter(',')
      ->capture_default_str();
  std::string names;
  for (const eval::MissionVariant& v : eval::knownMissionVariants())
    names += (names.empty() ? "" : ", ") + v.name;
  cmd->add_option("--variants", o.variants, "all, or any of (comma separated): " + names)
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--seed", o.experiment.seed, "Seed of the first run (then +1 per run)")
      ->capture_default_str();
  cmd->add_option("--config", o.config_path, "YAML config over the built-in defaults");
  cmd->add_option("--set", o.overrides, "Any config value: section.key=value (repeatable)");
  cmd->add_option("--world",
                  "clean (the world is the map) | realistic (issue #19's world and sensor faults): "
                  "world.profile for every run")
      ->check(CLI::IsMember({"clean", "realistic"}))
      ->each([&o](const std::string& world) { o.overrides.push_back("world.profile=" + world); });
  cmd->add_option("--out", o.out_dir, "Output folder")->capture_default_str();
  cmd->add_option("--jobs", o.jobs, "Runs at once, each its own process [the cores]");
  cmd->add_flag("--quiet", o.quiet, "No progress lines");
  return {cmd, [options] { return runEvalMission(*options); }};
}

}  // namespace marblebot::app
