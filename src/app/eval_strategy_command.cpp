// `marblebot eval strategy`: the seed's journal A1 redone, route strategies over seeded start
// positions (tsp vs greedy vs the best found); the experiment is eval/strategy_experiment.h.
// Table on stdout, strategy.csv and strategy.png in --out.
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "marblebot/core/error.h"
#include "marblebot/eval/interruption.h"
#include "marblebot/eval/strategy_experiment.h"
#include "marblebot/report/output_directory.h"
#include "marblebot/runner/run.h"
#include "stop_signal.h"
#include "subcommand.h"

namespace marblebot::app {
namespace {

struct EvalStrategyOptions {
  eval::StrategyExperimentOptions experiment;
  std::vector<std::string> maps{"maps/bigworld.yaml", "maps/smallworld.yaml",
                                "maps/fixtures/maze.yaml", "maps/fixtures/dead_end.yaml"};
  std::string config_path;
  std::string out_dir = "out/eval_strategy";
  std::vector<std::string> overrides;
};

int evalStrategyCommand(const EvalStrategyOptions& o) {
  o.experiment.validate();
  if (o.out_dir.empty()) throw InputError("--out '': expected a folder path");
  installStopHandlers();
  const Config config = loadConfig(resolveDataPath(o.config_path), o.overrides);
  std::vector<eval::StrategyRow> rows;
  std::vector<LoadedMap> maps;
  for (const std::string& map_path : o.maps) {
    maps.push_back(loadMapForConfig(map_path, config));
    checkMemoryBudget(config, maps.back());
  }
  OutputDirectory out(o.out_dir, withStatus(eval::strategyOutputFiles()));
  bool completed = true;
  for (std::size_t i = 0; i < o.maps.size(); ++i) {
    if (stopRequested()) {
      completed = false;
      break;
    }
    const std::vector<eval::StrategyRow> map_rows =
        eval::runStrategyOnMap(o.maps[i], maps[i], config, o.experiment);
    rows.insert(rows.end(), map_rows.begin(), map_rows.end());
  }
  eval::writeStrategyOutputs(rows, out);
  eval::writeStatus(out, "eval strategy", completed, static_cast<long>(rows.size()));
  out.publish();
  std::cout << eval::strategyTableText(rows, o.maps);
  std::cout << "outputs in " << o.out_dir << "/ (strategy.csv, strategy.png)\n";
  return completed ? 0 : 1;
}

}  // namespace

Subcommand addEvalStrategyCommand(CLI::App& eval) {
  CLI::App* cmd = eval.add_subcommand(
      "strategy", "Route strategies over start positions (journal A1): tsp vs greedy vs best");
  auto options = std::make_shared<EvalStrategyOptions>();
  EvalStrategyOptions& o = *options;
  cmd->add_option("--runs", o.experiment.runs, "Start positions per map")->capture_default_str();
  cmd->add_option("--maps", o.maps, "Maps (YAML or PNG)")->capture_default_str();
  cmd->add_option("--seed", o.experiment.seed, "Seed of the start positions and the tsp restarts")
      ->capture_default_str();
  cmd->add_option("--reference-iterations", o.experiment.reference_iterations,
                  "Iterated local search steps of the best-found reference")
      ->capture_default_str();
  cmd->add_option("--config", o.config_path, "YAML config over the built-in defaults");
  cmd->add_option("--out", o.out_dir, "Output folder")->capture_default_str();
  cmd->add_option("--set", o.overrides, "Any config value: section.key=value (repeatable)");
  return {cmd, [options] { return evalStrategyCommand(*options); }};
}

}  // namespace marblebot::app
