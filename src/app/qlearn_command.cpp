// `marblebot qlearn`: train tabular Q-learning on a road map (seed section 6) and compare the
// learned greedy policy with the exact optimum (learning/optimal_policy.h). Outputs in --out:
// qlearn.json, learning_curve.csv, learning_curve.png, optimal_policy_route.csv.
#include <chrono>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_common.h"
#include "marblebot/core/error.h"
#include "marblebot/learning/optimal_policy.h"
#include "marblebot/learning/q_learning.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/mission/room_road_map.h"
#include "marblebot/report/charts.h"
#include "marblebot/report/output_directory.h"
#include "marblebot/rooms/decomposition.h"
#include "marblebot/runner/run.h"
#include "subcommand.h"

namespace marblebot::app {
namespace {

struct QlearnCliOptions {
  std::string roadmap = "maps/bigworld.roadmap.yaml";
  std::string map;
  learning::QLearningOptions learning;
  std::string alpha_schedule = "visits";
  std::string epsilon_schedule = "linear";
  unsigned long long seed = 1;
  int eval_episodes = 10000;
  int k_moves = 10;
  std::string out_dir = "out/qlearn";
  bool quiet = false;
};

nlohmann::json routeJson(const learning::RoadMap& map, const std::vector<int>& nodes) {
  nlohmann::json ids = nlohmann::json::array();
  for (int node : nodes) ids.push_back(map.nodes[node].id);
  return ids;
}

std::string curveCsv(const std::vector<learning::LearningCurvePoint>& curve) {
  std::ostringstream out;
  out << "episode,mean_return,mean_marbles,greedy_return,epsilon,alpha\n";
  for (const auto& p : curve)
    out << p.episode << "," << p.mean_return << "," << p.mean_marbles << "," << p.greedy_return
        << "," << p.epsilon << "," << p.alpha << "\n";
  return out.str();
}

// --map: the road map `run --route qlearn` learns on (groups of rooms, room_road_map.h).
learning::RoadMap roadMapOfRooms(const std::string& map_path) {
  const Config config = loadConfig("");
  const LoadedMap map = loadMapForConfig(map_path, config);
  const DistanceField field(map.grid);
  const RoomsOptions rooms_options = roomsOptionsFromConfig(config);
  checkMapFitsRobot(map, field, rooms_options.clearance());
  const Pose2 start = chooseStartPose(std::nullopt, map, field, rooms_options.clearance());
  const RoomDecomposition rooms =
      decomposeRooms(map.grid, field, rooms_options, Point2{start.x, start.y});
  std::optional<learning::RoadMap> road_map =
      roomRoadMap(map.grid, field, rooms, {start.x, start.y}, config);
  if (!road_map)
    throw InputError("--map " + map_path + ": fewer than two groups of rooms, nothing to learn");
  return *road_map;
}

int runQlearn(QlearnCliOptions& o) {
  if (o.out_dir.empty()) throw InputError("--out '': expected a folder path");
  o.learning.alpha_schedule = learning::parseSchedule(o.alpha_schedule, "--alpha-schedule");
  o.learning.epsilon_schedule = learning::parseSchedule(o.epsilon_schedule, "--epsilon-schedule");
  learning::validateQLearningOptions(o.learning);
  if (o.eval_episodes < 1 || o.eval_episodes > 10000000)
    throw InputError("--eval-episodes " + std::to_string(o.eval_episodes) +
                     ": expected an integer in [1, 10000000]");
  if (o.k_moves < 1) throw InputError("--k-moves " + std::to_string(o.k_moves) + ": expected >= 1");
  const learning::RoadMap map =
      o.map.empty() ? learning::loadRoadMap(resolveDataPath(o.roadmap)) : roadMapOfRooms(o.map);
  const learning::QLearningOptions& options = o.learning;

  const auto dp_start = std::chrono::steady_clock::now();
  const learning::OptimalPolicy optimal =
      learning::solveOptimalPolicy(map, options.gamma, options.game);
  const double dp_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - dp_start).count();

  RandomStream training_random(o.seed, "qlearn.training");
  const auto train_start = std::chrono::steady_clock::now();
  const learning::QLearningResult trained = learning::trainQLearning(map, options, training_random);
  const double train_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - train_start).count();

  const learning::PolicyFunction greedy = trained.greedyPolicy();
  const learning::PolicyFunction best = optimal.policy();
  const double learned_return =
      learning::expectedPolicyReturn(map, greedy, options.gamma, options.game);
  RandomStream eval_random(o.seed, "qlearn.evaluation");
  const learning::PolicyEvaluation learned_mc = learning::monteCarloEvaluation(
      map, greedy, options.gamma, options.game, o.eval_episodes, o.k_moves, eval_random);
  RandomStream eval_random_optimal(o.seed, "qlearn.evaluation");  // same draws for both
  const learning::PolicyEvaluation optimal_mc = learning::monteCarloEvaluation(
      map, best, options.gamma, options.game, o.eval_episodes, o.k_moves, eval_random_optimal);
  const std::vector<int> learned_walk = learning::policyWalk(map, greedy, options.game.max_moves);
  const std::vector<int> optimal_walk = learning::policyWalk(map, best, options.game.max_moves);

  const OutputDirectory out(o.out_dir, {"qlearn.json", "learning_curve.csv", "learning_curve.png"});
  out.writeText("learning_curve.csv", curveCsv(trained.curve));
  const std::string png = out.temporaryPath("learning_curve.png");
  writeLearningCurvePng(png, trained.curve, optimal.optimal_return, learned_return);
  out.commit("learning_curve.png");

  const double start_share = optimal.expected_rewards[map.start];
  nlohmann::json j;
  j["roadmap"] = o.roadmap;
  j["nodes"] = map.size();
  j["seed"] = o.seed;
  j["episodes"] = options.episodes;
  j["alpha"] = options.alpha;
  j["alpha_schedule"] = learning::scheduleName(options.alpha_schedule);
  j["alpha_final"] = options.alpha_final;
  j["alpha_visit_power"] = options.alpha_visit_power;
  j["gamma"] = options.gamma;
  j["epsilon"] = options.epsilon;
  j["epsilon_schedule"] = learning::scheduleName(options.epsilon_schedule);
  j["epsilon_final"] = options.epsilon_final;
  j["initial_q"] = options.initial_q;
  j["max_moves"] = options.game.max_moves;
  j["move_cost_per_m"] = options.game.move_cost_per_m;
  j["total_reward"] = options.game.total_reward;
  j["optimal_return"] = optimal.optimal_return;
  j["learned_return"] = learned_return;
  j["ratio"] = optimal.optimal_return != 0.0 ? learned_return / optimal.optimal_return : 1.0;
  j["route"] = routeJson(map, learning::firstVisitOrder(learned_walk));
  j["route_walk"] = routeJson(map, learned_walk);
  j["optimal_route"] = routeJson(map, learning::firstVisitOrder(optimal_walk));
  j["optimal_route_walk"] = routeJson(map, optimal_walk);
  j["start_room_counted"] = false;
  j["start_room_expected_reward"] = start_share;
  nlohmann::json mu = nlohmann::json::object();
  for (int i = 0; i < map.size(); ++i) mu[map.nodes[i].id] = optimal.expected_rewards[i];
  j["expected_room_rewards"] = mu;
  auto mc = [&](const learning::PolicyEvaluation& e) {
    return nlohmann::json{{"episodes", e.episodes},
                          {"mean_return", e.mean_return},
                          {"return_std_error", e.return_std_error},
                          {"mean_marbles", e.mean_marbles},
                          {"mean_marbles_within_k_moves", e.mean_marbles_within_k},
                          {"k_moves", o.k_moves},
                          {"mean_moves", e.mean_moves}};
  };
  j["monte_carlo"] = {{"learned", mc(learned_mc)}, {"optimal", mc(optimal_mc)}};
  // Episodes needed: the first curve point whose greedy policy reaches 99% of the optimum, and
  // the first from which it stays there.
  int first_reach = -1, stays_from = -1;
  for (const auto& p : trained.curve) {
    const bool good = p.greedy_return >= 0.99 * optimal.optimal_return;
    if (good && first_reach < 0) first_reach = p.episode;
    if (good && stays_from < 0) stays_from = p.episode;
    if (!good) stays_from = -1;
  }
  j["episodes_to_99_percent"] = {
      {"first", first_reach},
      {"stays_from", stays_from},
      {"resolution_episodes", trained.curve.empty() ? 0 : trained.curve.front().episode}};
  j["q_updates"] = trained.updates;
  j["q_table"] = {{"storage", "dense float"},
                  {"states", optimal.indexer.stateCount()},
                  {"values", trained.table.valueCount()},
                  {"memory_bytes", trained.table.memoryBytes()}};
  j["status"] = "completed";
  j["wall_time_s"] = {{"dp", dp_seconds}, {"training", train_seconds}};
  out.writeText("qlearn.json", j.dump(2) + "\n");
  if (!o.quiet)
    std::cerr << "marblebot qlearn: learned " << learned_return << " vs optimal "
              << optimal.optimal_return << " (ratio " << j["ratio"].get<double>() << ") after "
              << options.episodes << " episodes, " << trained.updates << " Q updates in "
              << train_seconds << " s; DP " << dp_seconds << " s; outputs in " << o.out_dir
              << "/\n";
  return 0;
}

}  // namespace

Subcommand addQlearnCommand(CLI::App& app) {
  CLI::App* sub = app.add_subcommand("qlearn", "Train and evaluate Q-learning on a road map");
  auto options = std::make_shared<QlearnCliOptions>();
  QlearnCliOptions& o = *options;
  learning::QLearningOptions& l = o.learning;
  sub->add_option("--roadmap", o.roadmap, "Road-map YAML (start, nodes, edges)")
      ->capture_default_str();
  sub->add_option(
      "--map", o.map,
      "Instead of --roadmap: the road map of a map's rooms, as `run --route qlearn` uses it");
  sub->add_option("--episodes", l.episodes, "Training episodes")->capture_default_str();
  sub->add_option("--alpha", l.alpha, "Learning rate (first episode or first visit)")
      ->capture_default_str();
  sub->add_option("--alpha-schedule", o.alpha_schedule, "constant | linear | visits")
      ->capture_default_str();
  sub->add_option("--alpha-final", l.alpha_final, "Learning rate at the end (linear) or floor")
      ->capture_default_str();
  sub->add_option("--alpha-power", l.alpha_visit_power, "Exponent of the visits schedule")
      ->capture_default_str();
  sub->add_option("--gamma", l.gamma, "Discount per move")->capture_default_str();
  sub->add_option("--epsilon", l.epsilon, "Probability of a random action (first episode)")
      ->capture_default_str();
  sub->add_option("--epsilon-schedule", o.epsilon_schedule, "constant | linear")
      ->capture_default_str();
  sub->add_option("--epsilon-final", l.epsilon_final, "Epsilon at the last episode (linear)")
      ->capture_default_str();
  sub->add_option("--initial-q", l.initial_q, "Initial Q value (seed: 0)")->capture_default_str();
  sub->add_option("--max-moves", l.game.max_moves, "Moves per episode at most")
      ->capture_default_str();
  sub->add_option("--move-cost", l.game.move_cost_per_m, "Reward subtracted per metre moved")
      ->capture_default_str();
  sub->add_option("--seed", o.seed, "Seed of training and evaluation")->capture_default_str();
  sub->add_option("--eval-episodes", o.eval_episodes, "Monte Carlo evaluation episodes")
      ->capture_default_str();
  sub->add_option("--k-moves", o.k_moves, "Report marbles collected within the first K moves")
      ->capture_default_str();
  sub->add_option("--out", o.out_dir, "Output folder")->capture_default_str();
  sub->add_flag("--quiet", o.quiet, "No closing message");
  return {sub, [options] { return runQlearn(*options); }};
}

}  // namespace marblebot::app
