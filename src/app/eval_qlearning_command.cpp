// `marblebot eval qlearning`: the seed's journal A6 redone. A grid of alpha x gamma (x epsilon),
// several training seeds each, trained the seed's way by default (constant alpha and epsilon,
// zero initial Q); for each run the greedy policy's mean marbles within the first K moves and
// its expected return against the exact optimum for the same gamma. Outputs in --out:
// qlearning_grid.csv (one row per run), qlearning_table.csv and qlearning_table.md (means per
// setting), qlearning_heatmap.png (return / optimum over alpha x gamma, per epsilon),
// qlearning_eval.json (the best setting and its shortfall).
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_common.h"
#include "marblebot/core/error.h"
#include "marblebot/learning/optimal_policy.h"
#include "marblebot/learning/q_learning.h"
#include "marblebot/report/charts.h"
#include "marblebot/report/output_directory.h"
#include "subcommand.h"

namespace marblebot::app {
namespace {

struct EvalQlearningOptions {
  std::string roadmap = "maps/bigworld.roadmap.yaml";
  std::vector<double> alphas{0.1, 0.25, 0.5, 0.85, 0.95};
  std::vector<double> gammas{0.1, 0.25, 0.5, 0.85, 0.95};
  std::vector<double> epsilons{0.1, 0.3};
  std::string alpha_schedule = "constant";
  std::string epsilon_schedule = "constant";
  int episodes = 20000;
  int seeds = 3;
  unsigned long long first_seed = 1;
  int eval_episodes = 2000;
  int k_moves = 10;
  std::string out_dir = "out/eval-qlearning";
};

struct Cell {
  double alpha, gamma, epsilon;
  double marbles_k = 0, ratio = 0, ratio_min = 1e9, learned = 0, optimal = 0, optimal_marbles_k = 0;
  int runs = 0;
};

std::string number(double v, int decimals = 3) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(decimals) << v;
  return s.str();
}

void checkGrid(const std::vector<double>& values, const std::string& flag, bool allow_zero) {
  if (values.empty()) throw InputError(flag + ": expected at least one value");
  for (double v : values)
    if (!((allow_zero ? v >= 0.0 : v > 0.0) && v <= 1.0))
      throw InputError(flag + " " + number(v) + ": expected values in " +
                       (allow_zero ? "[0, 1]" : "(0, 1]"));
}

int runEvalQlearning(const EvalQlearningOptions& o) {
  checkGrid(o.alphas, "--alphas", false);
  checkGrid(o.gammas, "--gammas", false);
  checkGrid(o.epsilons, "--epsilons", true);
  if (o.seeds < 1 || o.seeds > 1000)
    throw InputError("--seeds " + std::to_string(o.seeds) + ": expected an integer in [1, 1000]");
  if (o.eval_episodes < 1) throw InputError("--eval-episodes: expected >= 1");
  if (o.out_dir.empty()) throw InputError("--out '': expected a folder path");
  learning::QLearningOptions base;
  base.episodes = o.episodes;
  base.alpha_schedule = learning::parseSchedule(o.alpha_schedule, "--alpha-schedule");
  base.epsilon_schedule = learning::parseSchedule(o.epsilon_schedule, "--epsilon-schedule");
  base.alpha_final = 0.01;
  base.epsilon_final = 0.0;
  learning::validateQLearningOptions(base);
  const learning::RoadMap map = learning::loadRoadMap(resolveDataPath(o.roadmap));

  std::vector<Cell> cells;
  std::ostringstream runs_csv;
  runs_csv << "alpha,gamma,epsilon,seed,marbles_within_k,learned_return,optimal_return,ratio\n";
  for (double gamma : o.gammas) {
    const learning::OptimalPolicy optimal = learning::solveOptimalPolicy(map, gamma, base.game);
    RandomStream optimal_random(o.first_seed, "eval.qlearning.evaluation");
    const learning::PolicyEvaluation optimal_eval = learning::monteCarloEvaluation(
        map, optimal.policy(), gamma, base.game, o.eval_episodes, o.k_moves, optimal_random);
    for (double alpha : o.alphas)
      for (double epsilon : o.epsilons) {
        Cell cell{alpha, gamma, epsilon};
        cell.optimal = optimal.optimal_return;
        cell.optimal_marbles_k = optimal_eval.mean_marbles_within_k;
        for (int s = 0; s < o.seeds; ++s) {
          learning::QLearningOptions options = base;
          options.alpha = alpha;
          options.gamma = gamma;
          options.epsilon = epsilon;
          const std::uint64_t seed = o.first_seed + static_cast<std::uint64_t>(s);
          RandomStream training(seed, "eval.qlearning.training");
          const learning::QLearningResult trained =
              learning::trainQLearning(map, options, training);
          const auto policy = trained.greedyPolicy();
          RandomStream evaluation(seed, "eval.qlearning.evaluation");
          const learning::PolicyEvaluation e = learning::monteCarloEvaluation(
              map, policy, gamma, base.game, o.eval_episodes, o.k_moves, evaluation);
          const double learned = learning::expectedPolicyReturn(map, policy, gamma, base.game);
          const double ratio = learned / optimal.optimal_return;
          runs_csv << alpha << "," << gamma << "," << epsilon << "," << seed << ","
                   << e.mean_marbles_within_k << "," << learned << "," << optimal.optimal_return
                   << "," << ratio << "\n";
          cell.marbles_k += e.mean_marbles_within_k;
          cell.learned += learned;
          cell.ratio += ratio;
          cell.ratio_min = std::min(cell.ratio_min, ratio);
          ++cell.runs;
        }
        cell.marbles_k /= cell.runs;
        cell.learned /= cell.runs;
        cell.ratio /= cell.runs;
        cells.push_back(cell);
      }
  }

  const Cell* best = &cells.front();  // the seed's criterion: most marbles (within K moves)
  const Cell* best_ratio = &cells.front();
  double best_possible_k = 0.0;
  for (const Cell& c : cells) {
    if (c.marbles_k > best->marbles_k) best = &c;
    if (c.ratio > best_ratio->ratio) best_ratio = &c;
    best_possible_k = std::max(best_possible_k, c.optimal_marbles_k);
  }
  std::ostringstream table_csv, table_md;
  table_csv << "alpha,gamma,epsilon,runs,mean_marbles_within_k,optimal_marbles_within_k,"
               "mean_learned_return,optimal_return,mean_ratio,min_ratio\n";
  table_md << "| alpha | gamma | epsilon | marbles in first " << o.k_moves
           << " moves | optimal policy's | return / optimum (mean, min) |\n| --- | --- | --- | "
              "--- | --- | --- |\n";
  for (const Cell& c : cells) {
    table_csv << c.alpha << "," << c.gamma << "," << c.epsilon << "," << c.runs << ","
              << c.marbles_k << "," << c.optimal_marbles_k << "," << c.learned << "," << c.optimal
              << "," << c.ratio << "," << c.ratio_min << "\n";
    table_md << "| " << c.alpha << " | " << c.gamma << " | " << c.epsilon << " | "
             << number(c.marbles_k, 2) << " | " << number(c.optimal_marbles_k, 2) << " | "
             << number(c.ratio) << ", " << number(c.ratio_min) << " |\n";
  }
  std::ostringstream summary;
  summary << "Best by marbles in the first " << o.k_moves << " moves (the seed's criterion): alpha "
          << best->alpha << ", gamma " << best->gamma << ", epsilon " << best->epsilon << ": "
          << number(best->marbles_k, 2) << " marbles, "
          << number(100.0 * best->marbles_k / best_possible_k, 1)
          << "% of the most any gamma's optimal policy collects in as many moves ("
          << number(best_possible_k, 2)
          << "; an optimal policy maximises the discounted return, not this count); its return is "
          << number(100.0 * best->ratio, 1) << "% of the optimum for its gamma.\n"
          << "Best by return / optimum: alpha " << best_ratio->alpha << ", gamma "
          << best_ratio->gamma << ", epsilon " << best_ratio->epsilon << ": "
          << number(100.0 * best_ratio->ratio, 1) << "% of the optimum ("
          << number(100.0 * (1.0 - best_ratio->ratio), 1) << "% short).\n";
  table_md << "\n" << summary.str();

  const OutputDirectory out(o.out_dir,
                            {"qlearning_eval.json", "qlearning_grid.csv", "qlearning_table.csv",
                             "qlearning_table.md", "qlearning_heatmap.png"});
  out.writeText("qlearning_grid.csv", runs_csv.str());
  out.writeText("qlearning_table.csv", table_csv.str());
  out.writeText("qlearning_table.md", table_md.str());
  // Heat map: rows alpha x epsilon, columns gamma, cells mean return / optimum.
  std::vector<std::string> rows, cols;
  for (double g : o.gammas) cols.push_back("g " + number(g, 2));
  std::vector<double> values;
  for (double e : o.epsilons)
    for (double a : o.alphas) {
      rows.push_back("a " + number(a, 2) + " e " + number(e, 2));
      for (double g : o.gammas)
        for (const Cell& c : cells)
          if (c.alpha == a && c.gamma == g && c.epsilon == e) values.push_back(c.ratio);
    }
  const std::string png = out.temporaryPath("qlearning_heatmap.png");
  writeHeatMapPng(png, "Q-learning (journal A6 redone): mean return / optimum", "alpha, epsilon",
                  rows, "gamma", cols, values);
  out.commit("qlearning_heatmap.png");
  nlohmann::json j;
  j["roadmap"] = o.roadmap;
  j["episodes"] = o.episodes;
  j["seeds"] = o.seeds;
  j["k_moves"] = o.k_moves;
  j["alpha_schedule"] = o.alpha_schedule;
  j["epsilon_schedule"] = o.epsilon_schedule;
  auto cellJson = [](const Cell& c) {
    return nlohmann::json{{"alpha", c.alpha},           {"gamma", c.gamma},
                          {"epsilon", c.epsilon},       {"mean_marbles_within_k", c.marbles_k},
                          {"mean_ratio", c.ratio},      {"min_ratio", c.ratio_min},
                          {"optimal_return", c.optimal}};
  };
  j["best_by_marbles"] = cellJson(*best);
  j["best_by_ratio"] = cellJson(*best_ratio);
  j["best_optimal_marbles_within_k"] = best_possible_k;
  j["summary"] = summary.str();
  out.writeText("qlearning_eval.json", j.dump(2) + "\n");
  std::cout << table_md.str();
  return 0;
}

}  // namespace

Subcommand addEvalQlearningCommand(CLI::App& eval) {
  CLI::App* sub = eval.add_subcommand("qlearning", "Q-learning parameter sweep (journal A6)");
  auto options = std::make_shared<EvalQlearningOptions>();
  EvalQlearningOptions& o = *options;
  sub->add_option("--roadmap", o.roadmap, "Road-map YAML")->capture_default_str();
  sub->add_option("--alphas", o.alphas, "Learning rates")->delimiter(',')->capture_default_str();
  sub->add_option("--gammas", o.gammas, "Discounts")->delimiter(',')->capture_default_str();
  sub->add_option("--epsilons", o.epsilons, "Exploration probabilities")
      ->delimiter(',')
      ->capture_default_str();
  sub->add_option("--alpha-schedule", o.alpha_schedule, "constant | linear | visits")
      ->capture_default_str();
  sub->add_option("--epsilon-schedule", o.epsilon_schedule, "constant | linear")
      ->capture_default_str();
  sub->add_option("--episodes", o.episodes, "Training episodes per run")->capture_default_str();
  sub->add_option("--seeds", o.seeds, "Training seeds per setting")->capture_default_str();
  sub->add_option("--seed", o.first_seed, "First seed")->capture_default_str();
  sub->add_option("--eval-episodes", o.eval_episodes, "Monte Carlo episodes per policy")
      ->capture_default_str();
  sub->add_option("--k-moves", o.k_moves, "Marbles counted within the first K moves")
      ->capture_default_str();
  sub->add_option("--out", o.out_dir, "Output folder")->capture_default_str();
  return {sub, [options] { return runEvalQlearning(*options); }};
}

}  // namespace marblebot::app
