// `marblebot eval fuzzy`: journal A7 redone (issue #4); the experiment is
// eval/fuzzy_experiment.h. Table on stdout, fuzzy_runs.csv, fuzzy_summary.csv and fuzzy.png
// in --out.
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "marblebot/avoidance/fuzzy_avoidance.h"
#include "marblebot/core/error.h"
#include "marblebot/eval/fuzzy_experiment.h"
#include "marblebot/eval/interruption.h"
#include "marblebot/report/output_directory.h"
#include "stop_signal.h"
#include "subcommand.h"

namespace marblebot::app {
namespace {

struct EvalFuzzyOptions {
  std::vector<std::string> maps = {"maps/bigworld.yaml", "maps/smallworld.yaml",
                                   "maps/fixtures/dead_end.yaml", "maps/fixtures/corridor.yaml"};
  std::vector<std::string> rules = {"config/avoidance.fll", "config/avoidance-seed.fll"};
  eval::FuzzyExperimentOptions experiment;
  std::string config_path;
  std::vector<std::string> overrides;
  std::string out_dir = "out-eval-fuzzy";
  bool quiet = false;
};

int runEvalFuzzy(EvalFuzzyOptions& o) {
  o.experiment.validate();
  o.experiment.stop_requested = installStopHandlers();
  if (o.out_dir.empty()) throw InputError("--out '': expected a folder path");
  const Config config = loadConfig(resolveDataPath(o.config_path), o.overrides);
  std::vector<std::string> rule_files;
  for (const std::string& r : o.rules) {
    rule_files.push_back(resolveDataPath(r));
    AvoidanceConfig check = config.avoidance;
    check.rules_file = rule_files.back();
    FuzzyAvoidance probe(check, config.robot);  // bad files fail before any run
  }
  std::vector<eval::FuzzyArena> arenas;
  for (const std::string& m : o.maps)
    arenas.push_back(eval::makeFuzzyArena(m, loadMapForConfig(m, config), config));
  OutputDirectory out(o.out_dir, withStatus(eval::fuzzyOutputFiles()));
  const auto progress = [&](const eval::FuzzyAggregate& g) {
    if (!o.quiet) std::cerr << "eval fuzzy: " << g.map << " / " << g.rules << " done\n";
  };
  const eval::FuzzyResults results =
      eval::runFuzzyExperiment(arenas, o.rules, rule_files, config, o.experiment, progress);
  std::cout << eval::fuzzyTableText(results.table, config.robot.max_speed_m_s);
  eval::writeFuzzyOutputs(results, o.experiment, config.robot.max_speed_m_s, out);
  eval::writeStatus(out, "eval fuzzy", results.completed, static_cast<long>(results.table.size()));
  out.publish();
  if (!o.quiet) std::cerr << "eval fuzzy: outputs in " << o.out_dir << "/\n";
  return results.completed ? 0 : 1;
}

}  // namespace

Subcommand addEvalFuzzyCommand(CLI::App& eval) {
  CLI::App* cmd = eval.add_subcommand("fuzzy", "Fuzzy avoidance rule bases (journal A7)");
  auto options = std::make_shared<EvalFuzzyOptions>();
  EvalFuzzyOptions& o = *options;
  cmd->add_option("--runs", o.experiment.runs, "Runs per map and rule base")->capture_default_str();
  cmd->add_option("--minutes", o.experiment.minutes, "Sim minutes per run")->capture_default_str();
  cmd->add_option("--maps", o.maps, "Maps (YAML or PNG)")->capture_default_str();
  cmd->add_option("--rules", o.rules, "FLL rule bases")->capture_default_str();
  cmd->add_option("--seed", o.experiment.seed, "Base seed of the runs")->capture_default_str();
  cmd->add_option("--config", o.config_path, "YAML config over the built-in defaults");
  cmd->add_option("--set", o.overrides, "Any config value: section.key=value (repeatable)");
  cmd->add_option("--out", o.out_dir, "Output folder")->capture_default_str();
  cmd->add_flag("--quiet", o.quiet, "No progress lines");
  return {cmd, [options] { return runEvalFuzzy(*options); }};
}

}  // namespace marblebot::app
