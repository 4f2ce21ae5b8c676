#include "marblebot/eval/qlearn_experiment.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <sstream>

#include "marblebot/core/error.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/mission/room_road_map.h"
#include "marblebot/report/charts.h"
#include "marblebot/rooms/decomposition.h"
#include "marblebot/runner/run.h"

namespace marblebot::eval {
namespace {

constexpr double kTargetShare = 0.99;  // "episodes to 99% of the optimum"

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

nlohmann::json routeJson(const learning::RoadMap& map, const std::vector<int>& nodes) {
  nlohmann::json ids = nlohmann::json::array();
  for (int node : nodes) ids.push_back(map.nodes[node].id);
  return ids;
}

nlohmann::json monteCarloJson(const learning::PolicyEvaluation& e, int k_moves) {
  return nlohmann::json{{"episodes", e.episodes},
                        {"mean_return", e.mean_return},
                        {"return_std_error", e.return_std_error},
                        {"mean_marbles", e.mean_marbles},
                        {"mean_marbles_within_k_moves", e.mean_marbles_within_k},
                        {"k_moves", k_moves},
                        {"mean_moves", e.mean_moves}};
}

// The options of the run, as qlearn.json records them.
void addOptionsJson(nlohmann::json& j, const QlearnOptions& o) {
  const learning::QLearningOptions& options = o.learning;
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
}

// The outcome: returns, routes, Monte Carlo figures, episodes needed, the table's size.
void addResultJson(nlohmann::json& j, const QlearnResult& r, const learning::RoadMap& map,
                   int k_moves) {
  j["optimal_return"] = r.optimal.optimal_return;
  j["learned_return"] = r.learned_return;
  j["ratio"] = r.ratio();
  j["route"] = routeJson(map, learning::firstVisitOrder(r.learned_walk));
  j["route_walk"] = routeJson(map, r.learned_walk);
  j["optimal_route"] = routeJson(map, learning::firstVisitOrder(r.optimal_walk));
  j["optimal_route_walk"] = routeJson(map, r.optimal_walk);
  j["start_room_counted"] = false;
  j["start_room_expected_reward"] = r.optimal.expected_rewards[map.start];
  nlohmann::json mu = nlohmann::json::object();
  for (int i = 0; i < map.size(); ++i) mu[map.nodes[i].id] = r.optimal.expected_rewards[i];
  j["expected_room_rewards"] = mu;
  j["monte_carlo"] = {{"learned", monteCarloJson(r.learned_mc, k_moves)},
                      {"optimal", monteCarloJson(r.optimal_mc, k_moves)}};
  const EpisodesToTarget reach =
      episodesToReach(r.trained.curve, kTargetShare * r.optimal.optimal_return);
  j["episodes_to_99_percent"] = {
      {"first", reach.first},
      {"stays_from", reach.stays_from},
      {"resolution_episodes", r.trained.curve.empty() ? 0 : r.trained.curve.front().episode}};
  j["q_updates"] = r.trained.updates;
  j["q_table"] = {{"storage", "dense float"},
                  {"states", r.optimal.indexer.stateCount()},
                  {"values", r.trained.table.valueCount()},
                  {"memory_bytes", r.trained.table.memoryBytes()}};
  j["status"] = "completed";
  j["wall_time_s"] = {{"dp", r.dp_seconds}, {"training", r.train_seconds}};
}

}  // namespace

void QlearnOptions::validate() const {
  learning::validateQLearningOptions(learning);
  if (eval_episodes < 1 || eval_episodes > 10000000)
    throw InputError("--eval-episodes " + std::to_string(eval_episodes) +
                     ": expected an integer in [1, 10000000]");
  if (k_moves < 1) throw InputError("--k-moves " + std::to_string(k_moves) + ": expected >= 1");
}

double QlearnResult::ratio() const {
  return optimal.optimal_return != 0.0 ? learned_return / optimal.optimal_return : 1.0;
}

QlearnResult runQlearn(const learning::RoadMap& map, const QlearnOptions& o) {
  const learning::QLearningOptions& options = o.learning;
  const auto dp_start = std::chrono::steady_clock::now();
  learning::OptimalPolicy optimal = learning::solveOptimalPolicy(map, options.gamma, options.game);
  const double dp_seconds = secondsSince(dp_start);
  RandomStream training_random(o.seed, "qlearn.training");
  const auto train_start = std::chrono::steady_clock::now();
  learning::QLearningResult trained = learning::trainQLearning(map, options, training_random);
  const double train_seconds = secondsSince(train_start);

  const learning::PolicyFunction greedy = trained.greedyPolicy();
  const learning::PolicyFunction best = optimal.policy();
  const double learned_return =
      learning::expectedPolicyReturn(map, greedy, options.gamma, options.game);
  RandomStream eval_random(o.seed, "qlearn.evaluation");
  learning::PolicyEvaluation learned_mc = learning::monteCarloEvaluation(
      map, greedy, options.gamma, options.game, o.eval_episodes, o.k_moves, eval_random);
  RandomStream eval_random_optimal(o.seed, "qlearn.evaluation");  // same draws for both
  learning::PolicyEvaluation optimal_mc = learning::monteCarloEvaluation(
      map, best, options.gamma, options.game, o.eval_episodes, o.k_moves, eval_random_optimal);
  std::vector<int> learned_walk = learning::policyWalk(map, greedy, options.game.max_moves);
  std::vector<int> optimal_walk = learning::policyWalk(map, best, options.game.max_moves);
  return {.optimal = std::move(optimal),
          .trained = std::move(trained),
          .learned_return = learned_return,
          .learned_mc = learned_mc,
          .optimal_mc = optimal_mc,
          .learned_walk = std::move(learned_walk),
          .optimal_walk = std::move(optimal_walk),
          .dp_seconds = dp_seconds,
          .train_seconds = train_seconds};
}

std::optional<learning::RoadMap> roadMapOfRooms(const LoadedMap& map, const Config& config) {
  const DistanceField field(map.grid);
  const RoomsOptions rooms_options = roomsOptionsFromConfig(config);
  checkMapFitsRobot(map, field, rooms_options.clearance());
  const Pose2 start = chooseStartPose(std::nullopt, map, field, rooms_options.clearance());
  const RoomDecomposition rooms =
      decomposeRooms(map.grid, field, rooms_options, Point2{start.x, start.y});
  return roomRoadMap(map.grid, field, rooms, {start.x, start.y}, config);
}

EpisodesToTarget episodesToReach(const std::vector<learning::LearningCurvePoint>& curve,
                                 double target) {
  EpisodesToTarget reach;
  for (const auto& p : curve) {
    const bool good = p.greedy_return >= target;
    if (good && reach.first < 0) reach.first = p.episode;
    if (good && reach.stays_from < 0) reach.stays_from = p.episode;
    if (!good) reach.stays_from = -1;
  }
  return reach;
}

std::string learningCurveCsv(const std::vector<learning::LearningCurvePoint>& curve) {
  std::ostringstream out;
  out << "episode,mean_return,mean_marbles,greedy_return,epsilon,alpha\n";
  for (const auto& p : curve)
    out << p.episode << "," << p.mean_return << "," << p.mean_marbles << "," << p.greedy_return
        << "," << p.epsilon << "," << p.alpha << "\n";
  return out.str();
}

std::vector<std::string> qlearnOutputFiles() {
  return {"qlearn.json", "learning_curve.csv", "learning_curve.png"};
}

void writeQlearnOutputs(const QlearnResult& result, const learning::RoadMap& map,
                        const QlearnOptions& options, const std::string& roadmap,
                        const OutputDirectory& out) {
  out.writeText("learning_curve.csv", learningCurveCsv(result.trained.curve));
  writeLearningCurvePng(out.temporaryPath("learning_curve.png"), result.trained.curve,
                        result.optimal.optimal_return, result.learned_return);
  out.commit("learning_curve.png");
  nlohmann::json j;
  j["roadmap"] = roadmap;
  j["nodes"] = map.size();
  addOptionsJson(j, options);
  addResultJson(j, result, map, options.k_moves);
  out.writeText("qlearn.json", j.dump(2) + "\n");
}

std::string qlearnClosingLine(const QlearnResult& result, const QlearnOptions& options,
                              const std::string& out_dir) {
  std::ostringstream line;
  line << "marblebot qlearn: learned " << result.learned_return << " vs optimal "
       << result.optimal.optimal_return << " (ratio " << result.ratio() << ") after "
       << options.learning.episodes << " episodes, " << result.trained.updates << " Q updates in "
       << result.train_seconds << " s; DP " << result.dp_seconds << " s; outputs in " << out_dir
       << "/\n";
  return line.str();
}

}  // namespace marblebot::eval
