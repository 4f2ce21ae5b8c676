// `marblebot eval qlearning`: the seed's journal A6 redone, a Q-learning parameter sweep; the
// experiment is eval/qlearning_experiment.h. The table goes to stdout; qlearning_grid.csv,
// qlearning_table.csv, qlearning_table.md, qlearning_heatmap.png and qlearning_eval.json to
// --out.
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "marblebot/core/error.h"
#include "marblebot/eval/interruption.h"
#include "marblebot/eval/qlearning_experiment.h"
#include "marblebot/report/output_directory.h"
#include "stop_signal.h"
#include "subcommand.h"

namespace marblebot::app {
namespace {

struct EvalQlearningOptions {
  std::string roadmap = "maps/bigworld.roadmap.yaml";
  eval::QlearningSweepOptions sweep;
  std::string out_dir = "out/eval-qlearning";
};

int runEvalQlearning(EvalQlearningOptions& o) {
  o.sweep.validate();
  o.sweep.stop_requested = installStopHandlers();
  if (o.out_dir.empty()) throw InputError("--out '': expected a folder path");
  const learning::QLearningOptions base = o.sweep.baseOptions();
  const learning::RoadMap map = learning::loadRoadMap(resolveDataPath(o.roadmap));
  OutputDirectory out(o.out_dir, withStatus(eval::qlearningOutputFiles()));
  const eval::QlearningSweep sweep = eval::runQlearningSweep(map, o.sweep, base);
  eval::writeQlearningOutputs(sweep, o.sweep, o.roadmap, out);
  eval::writeStatus(out, "eval qlearning", sweep.completed, static_cast<long>(sweep.cells.size()));
  out.publish();
  const eval::QlearningBest best = eval::bestQlearningCells(sweep.cells);
  std::cout << eval::qlearningTableMarkdown(sweep.cells, o.sweep.k_moves,
                                            eval::qlearningSummaryText(best, o.sweep.k_moves));
  return sweep.completed ? 0 : 1;
}

}  // namespace

Subcommand addEvalQlearningCommand(CLI::App& eval) {
  CLI::App* sub = eval.add_subcommand("qlearning", "Q-learning parameter sweep (journal A6)");
  auto options = std::make_shared<EvalQlearningOptions>();
  EvalQlearningOptions& o = *options;
  eval::QlearningSweepOptions& s = o.sweep;
  sub->add_option("--roadmap", o.roadmap, "Road-map YAML")->capture_default_str();
  sub->add_option("--alphas", s.alphas, "Learning rates")->delimiter(',')->capture_default_str();
  sub->add_option("--gammas", s.gammas, "Discounts")->delimiter(',')->capture_default_str();
  sub->add_option("--epsilons", s.epsilons, "Exploration probabilities")
      ->delimiter(',')
      ->capture_default_str();
  sub->add_option("--alpha-schedule", s.alpha_schedule, "constant | linear | visits")
      ->capture_default_str();
  sub->add_option("--epsilon-schedule", s.epsilon_schedule, "constant | linear")
      ->capture_default_str();
  sub->add_option("--episodes", s.episodes, "Training episodes per run")->capture_default_str();
  sub->add_option("--seeds", s.seeds, "Training seeds per setting")->capture_default_str();
  sub->add_option("--seed", s.first_seed, "First seed")->capture_default_str();
  sub->add_option("--eval-episodes", s.eval_episodes, "Monte Carlo episodes per policy")
      ->capture_default_str();
  sub->add_option("--k-moves", s.k_moves, "Marbles counted within the first K moves")
      ->capture_default_str();
  sub->add_option("--out", o.out_dir, "Output folder")->capture_default_str();
  return {sub, [options] { return runEvalQlearning(*options); }};
}

}  // namespace marblebot::app
