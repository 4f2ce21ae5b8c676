// `marblebot eval mission` (issue #8): the whole mission over seeds and maps, each module on
// and off; the experiment is eval/mission_experiment.h. Each run keeps its own outputs under
// --out/runs/; the table goes to stdout, mission_runs.csv, mission_summary.csv and mission.png
// to --out.
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "marblebot/core/error.h"
#include "marblebot/eval/mission_experiment.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/report/output_directory.h"
#include "marblebot/runner/run.h"
#include "subcommand.h"

namespace marblebot::app {
namespace {

struct EvalMissionOptions {
  eval::MissionExperimentOptions experiment;
  std::vector<std::string> maps = {"maps/bigworld.yaml"};
  std::vector<std::string> variants = {"all"};
  std::string config_path;
  std::vector<std::string> overrides;
  std::string out_dir = "out-eval-mission";
  bool quiet = false;
};

int runEvalMission(const EvalMissionOptions& o) {
  o.experiment.validate();
  if (o.out_dir.empty()) throw InputError("--out '': expected a folder path");
  const std::vector<eval::MissionVariant> variants = eval::chooseMissionVariants(o.variants);
  const Config config = loadConfig(resolveDataPath(o.config_path), o.overrides);
  std::vector<std::unique_ptr<eval::MissionMap>> maps;
  for (const std::string& path : o.maps) {
    auto entry = std::make_unique<eval::MissionMap>();
    entry->name = std::filesystem::path(path).stem().string();
    entry->map = loadMapForConfig(path, config);
    entry->field = DistanceField(entry->map.grid);
    checkMapFitsRobot(entry->map, entry->field, config.robot.radius_m);
    entry->start =
        chooseStartPose(std::nullopt, entry->map, entry->field, config.robot.radius_m);
    maps.push_back(std::move(entry));
  }
  const OutputDirectory out(o.out_dir, eval::missionOutputFiles());
  const auto run_dir = [&](const std::string& name) { return out.file("runs/" + name); };
  const auto progress = [&](const eval::MissionRunRow& row) {
    if (!o.quiet) std::cerr << eval::missionRunLine(row);
  };
  const eval::MissionResults results = eval::runMissionExperiment(
      config, maps, variants, o.experiment, resolveDataPath, run_dir, progress);
  std::cout << eval::missionTableText(results.table);
  eval::writeMissionOutputs(results, o.experiment, out);
  if (!o.quiet) std::cerr << "eval mission: outputs in " << o.out_dir << "/\n";
  return 0;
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
  cmd->add_option("--out", o.out_dir, "Output folder")->capture_default_str();
  cmd->add_flag("--quiet", o.quiet, "No progress lines");
  return {cmd, [options] { return runEvalMission(*options); }};
}

}  // namespace marblebot::app
