// `marblebot qlearn`: train tabular Q-learning on a road map (seed section 6) and compare the
// learned greedy policy with the exact optimum; the run is eval/qlearn_experiment.h. Outputs
// in --out: qlearn.json, learning_curve.csv, learning_curve.png.
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "marblebot/core/error.h"
#include "marblebot/eval/qlearn_experiment.h"
#include "marblebot/report/output_directory.h"
#include "marblebot/runner/run.h"
#include "subcommand.h"

namespace marblebot::app {
namespace {

struct QlearnCliOptions {
  std::string roadmap = "maps/bigworld.roadmap.yaml";
  std::string map;
  eval::QlearnOptions run;
  std::string alpha_schedule = "visits";
  std::string epsilon_schedule = "linear";
  std::string out_dir = "out/qlearn";
  bool quiet = false;
};

// --map: the road map `run --route qlearn` learns on, with the default config.
learning::RoadMap roadMapOfRooms(const std::string& map_path) {
  const Config config = loadConfig("");
  const LoadedMap map = loadMapForConfig(map_path, config);
  checkMemoryBudget(config, map);
  std::optional<learning::RoadMap> road_map = eval::roadMapOfRooms(map, config);
  if (!road_map)
    throw InputError("--map " + map_path + ": fewer than two groups of rooms, nothing to learn");
  return *road_map;
}

int runQlearn(QlearnCliOptions& o) {
  if (o.out_dir.empty()) throw InputError("--out '': expected a folder path");
  o.run.learning.alpha_schedule = learning::parseSchedule(o.alpha_schedule, "--alpha-schedule");
  o.run.learning.epsilon_schedule =
      learning::parseSchedule(o.epsilon_schedule, "--epsilon-schedule");
  o.run.validate();
  const learning::RoadMap map =
      o.map.empty() ? learning::loadRoadMap(resolveDataPath(o.roadmap)) : roadMapOfRooms(o.map);
  OutputDirectory out(o.out_dir, eval::qlearnOutputFiles());
  const eval::QlearnResult result = eval::runQlearn(map, o.run);
  eval::writeQlearnOutputs(result, map, o.run, o.roadmap, out);
  out.publish();
  if (!o.quiet) std::cerr << eval::qlearnClosingLine(result, o.run, o.out_dir);
  return 0;
}

}  // namespace

Subcommand addQlearnCommand(CLI::App& app) {
  CLI::App* sub = app.add_subcommand("qlearn", "Train and evaluate Q-learning on a road map");
  auto options = std::make_shared<QlearnCliOptions>();
  QlearnCliOptions& o = *options;
  learning::QLearningOptions& l = o.run.learning;
  auto option = [sub](const std::string& name, auto& value, const std::string& description) {
    sub->add_option(name, value, description)->capture_default_str();
  };
  option("--roadmap", o.roadmap, "Road-map YAML (start, nodes, edges)");
  sub->add_option(
      "--map", o.map,
      "Instead of --roadmap: the road map of a map's rooms, as `run --route qlearn` uses it");
  option("--episodes", l.episodes, "Training episodes");
  option("--alpha", l.alpha, "Learning rate (first episode or first visit)");
  option("--alpha-schedule", o.alpha_schedule, "constant | linear | visits");
  option("--alpha-final", l.alpha_final, "Learning rate at the end (linear) or floor");
  option("--alpha-power", l.alpha_visit_power, "Exponent of the visits schedule");
  option("--gamma", l.gamma, "Discount per move");
  option("--epsilon", l.epsilon, "Probability of a random action (first episode)");
  option("--epsilon-schedule", o.epsilon_schedule, "constant | linear");
  option("--epsilon-final", l.epsilon_final, "Epsilon at the last episode (linear)");
  option("--initial-q", l.initial_q, "Initial Q value (seed: 0)");
  option("--max-moves", l.game.max_moves, "Moves per episode at most");
  option("--move-cost", l.game.move_cost_per_m, "Reward subtracted per metre moved");
  option("--seed", o.run.seed, "Seed of training and evaluation");
  option("--eval-episodes", o.run.eval_episodes, "Monte Carlo evaluation episodes");
  option("--k-moves", o.run.k_moves, "Report marbles collected within the first K moves");
  option("--out", o.out_dir, "Output folder");
  sub->add_flag("--quiet", o.quiet, "No closing message");
  return {sub, [options] { return runQlearn(*options); }};
}

}  // namespace marblebot::app
