#include "marblebot/eval/qlearning_experiment.h"

#include "marblebot/eval/interruption.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <iomanip>
#include <sstream>

#include "marblebot/core/error.h"
#include "marblebot/core/random.h"
#include "marblebot/learning/optimal_policy.h"
#include "marblebot/report/charts.h"

namespace marblebot::eval {
namespace {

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

// The training seeds of one setting; the optimum for its gamma is given.
QlearningCell runCell(const learning::RoadMap& map, const QlearningSweepOptions& o,
                      const learning::QLearningOptions& base, QlearningCell cell,
                      std::ostringstream& runs_csv) {
  for (int s = 0; s < o.seeds; ++s) {
    learning::QLearningOptions options = base;
    options.alpha = cell.alpha;
    options.gamma = cell.gamma;
    options.epsilon = cell.epsilon;
    const std::uint64_t seed = o.first_seed + static_cast<std::uint64_t>(s);
    RandomStream training(seed, "eval.qlearning.training");
    const learning::QLearningResult trained = learning::trainQLearning(map, options, training);
    const auto policy = trained.greedyPolicy();
    RandomStream evaluation(seed, "eval.qlearning.evaluation");
    const learning::PolicyEvaluation e = learning::monteCarloEvaluation(
        map, policy, cell.gamma, base.game, o.eval_episodes, o.k_moves, evaluation);
    const double learned = learning::expectedPolicyReturn(map, policy, cell.gamma, base.game);
    const double ratio = learned / cell.optimal;
    runs_csv << cell.alpha << "," << cell.gamma << "," << cell.epsilon << "," << seed << ","
             << e.mean_marbles_within_k << "," << learned << "," << cell.optimal << "," << ratio
             << "\n";
    cell.marbles_k += e.mean_marbles_within_k;
    cell.learned += learned;
    cell.ratio += ratio;
    cell.ratio_min = std::min(cell.ratio_min, ratio);
    ++cell.runs;
  }
  cell.marbles_k /= cell.runs;
  cell.learned /= cell.runs;
  cell.ratio /= cell.runs;
  return cell;
}

nlohmann::json cellJson(const QlearningCell& c) {
  return nlohmann::json{{"alpha", c.alpha},           {"gamma", c.gamma},
                        {"epsilon", c.epsilon},       {"mean_marbles_within_k", c.marbles_k},
                        {"mean_ratio", c.ratio},      {"min_ratio", c.ratio_min},
                        {"optimal_return", c.optimal}};
}

// Heat map: rows alpha x epsilon, columns gamma, cells mean return / optimum.
void writeHeatMap(const std::vector<QlearningCell>& cells, const QlearningSweepOptions& o,
                  const std::string& path) {
  std::vector<std::string> rows, cols;
  for (double g : o.gammas) cols.push_back("g " + number(g, 2));
  std::vector<double> values;
  for (double e : o.epsilons)
    for (double a : o.alphas) {
      rows.push_back("a " + number(a, 2) + " e " + number(e, 2));
      for (double g : o.gammas)
        for (const QlearningCell& c : cells)
          if (c.alpha == a && c.gamma == g && c.epsilon == e) values.push_back(c.ratio);
    }
  writeHeatMapPng(path, "Q-learning (journal A6 redone): mean return / optimum", "alpha, epsilon",
                  rows, "gamma", cols, values);
}

}  // namespace

void QlearningSweepOptions::validate() const {
  checkGrid(alphas, "--alphas", false);
  checkGrid(gammas, "--gammas", false);
  checkGrid(epsilons, "--epsilons", true);
  if (seeds < 1 || seeds > 1000)
    throw InputError("--seeds " + std::to_string(seeds) + ": expected an integer in [1, 1000]");
  if (eval_episodes < 1) throw InputError("--eval-episodes: expected >= 1");
}

learning::QLearningOptions QlearningSweepOptions::baseOptions() const {
  learning::QLearningOptions base;
  base.episodes = episodes;
  base.alpha_schedule = learning::parseSchedule(alpha_schedule, "--alpha-schedule");
  base.epsilon_schedule = learning::parseSchedule(epsilon_schedule, "--epsilon-schedule");
  base.alpha_final = 0.01;
  base.epsilon_final = 0.0;
  learning::validateQLearningOptions(base);
  return base;
}

QlearningSweep runQlearningSweep(const learning::RoadMap& map, const QlearningSweepOptions& o,
                                 const learning::QLearningOptions& base) {
  QlearningSweep sweep;
  std::ostringstream runs_csv;
  runs_csv << "alpha,gamma,epsilon,seed,marbles_within_k,learned_return,optimal_return,ratio\n";
  for (double gamma : o.gammas) {
    const learning::OptimalPolicy optimal = learning::solveOptimalPolicy(map, gamma, base.game);
    RandomStream optimal_random(o.first_seed, "eval.qlearning.evaluation");
    const learning::PolicyEvaluation optimal_eval = learning::monteCarloEvaluation(
        map, optimal.policy(), gamma, base.game, o.eval_episodes, o.k_moves, optimal_random);
    for (double alpha : o.alphas)
      for (double epsilon : o.epsilons) {
        QlearningCell cell;
        cell.alpha = alpha, cell.gamma = gamma, cell.epsilon = epsilon;
        cell.optimal = optimal.optimal_return;
        cell.optimal_marbles_k = optimal_eval.mean_marbles_within_k;
        if (!sweep.cells.empty() && stopRequested(o.stop_requested)) {
          sweep.completed = false;
          sweep.runs_csv = runs_csv.str();
          return sweep;
        }
        sweep.cells.push_back(runCell(map, o, base, cell, runs_csv));
      }
  }
  sweep.runs_csv = runs_csv.str();
  return sweep;
}

QlearningBest bestQlearningCells(const std::vector<QlearningCell>& cells) {
  MB_ASSERT(!cells.empty(), "no settings to choose from");
  QlearningBest best{&cells.front(), &cells.front(), 0.0};
  for (const QlearningCell& c : cells) {
    if (c.marbles_k > best.by_marbles->marbles_k) best.by_marbles = &c;
    if (c.ratio > best.by_ratio->ratio) best.by_ratio = &c;
    best.best_possible_k = std::max(best.best_possible_k, c.optimal_marbles_k);
  }
  return best;
}

std::string qlearningSummaryText(const QlearningBest& best, int k_moves) {
  const QlearningCell& m = *best.by_marbles;
  const QlearningCell& r = *best.by_ratio;
  std::ostringstream summary;
  summary << "Best by marbles in the first " << k_moves << " moves (the seed's criterion): alpha "
          << m.alpha << ", gamma " << m.gamma << ", epsilon " << m.epsilon << ": "
          << number(m.marbles_k, 2) << " marbles, "
          << number(100.0 * m.marbles_k / best.best_possible_k, 1)
          << "% of the most any gamma's optimal policy collects in as many moves ("
          << number(best.best_possible_k, 2)
          << "; an optimal policy maximises the discounted return, not this count); its return is "
          << number(100.0 * m.ratio, 1) << "% of the optimum for its gamma.\n"
          << "Best by return / optimum: alpha " << r.alpha << ", gamma " << r.gamma << ", epsilon "
          << r.epsilon << ": " << number(100.0 * r.ratio, 1) << "% of the optimum ("
          << number(100.0 * (1.0 - r.ratio), 1) << "% short).\n";
  return summary.str();
}

std::string qlearningTableCsv(const std::vector<QlearningCell>& cells) {
  std::ostringstream csv;
  csv << "alpha,gamma,epsilon,runs,mean_marbles_within_k,optimal_marbles_within_k,"
         "mean_learned_return,optimal_return,mean_ratio,min_ratio\n";
  for (const QlearningCell& c : cells)
    csv << c.alpha << "," << c.gamma << "," << c.epsilon << "," << c.runs << "," << c.marbles_k
        << "," << c.optimal_marbles_k << "," << c.learned << "," << c.optimal << "," << c.ratio
        << "," << c.ratio_min << "\n";
  return csv.str();
}

std::string qlearningTableMarkdown(const std::vector<QlearningCell>& cells, int k_moves,
                                   const std::string& summary) {
  std::ostringstream md;
  md << "| alpha | gamma | epsilon | marbles in first " << k_moves
     << " moves | optimal policy's | return / optimum (mean, min) |\n| --- | --- | --- | "
        "--- | --- | --- |\n";
  for (const QlearningCell& c : cells)
    md << "| " << c.alpha << " | " << c.gamma << " | " << c.epsilon << " | "
       << number(c.marbles_k, 2) << " | " << number(c.optimal_marbles_k, 2) << " | "
       << number(c.ratio) << ", " << number(c.ratio_min) << " |\n";
  md << "\n" << summary;
  return md.str();
}

std::vector<std::string> qlearningOutputFiles() {
  return {"qlearning_eval.json", "qlearning_grid.csv", "qlearning_table.csv", "qlearning_table.md",
          "qlearning_heatmap.png"};
}

void writeQlearningOutputs(const QlearningSweep& sweep, const QlearningSweepOptions& o,
                           const std::string& roadmap, const OutputDirectory& out) {
  const QlearningBest best = bestQlearningCells(sweep.cells);
  const std::string summary = qlearningSummaryText(best, o.k_moves);
  out.writeText("qlearning_grid.csv", sweep.runs_csv);
  out.writeText("qlearning_table.csv", qlearningTableCsv(sweep.cells));
  out.writeText("qlearning_table.md", qlearningTableMarkdown(sweep.cells, o.k_moves, summary));
  writeHeatMap(sweep.cells, o, out.temporaryPath("qlearning_heatmap.png"));
  out.commit("qlearning_heatmap.png");
  nlohmann::json j;
  j["roadmap"] = roadmap;
  j["episodes"] = o.episodes;
  j["seeds"] = o.seeds;
  j["k_moves"] = o.k_moves;
  j["alpha_schedule"] = o.alpha_schedule;
  j["epsilon_schedule"] = o.epsilon_schedule;
  j["best_by_marbles"] = cellJson(*best.by_marbles);
  j["best_by_ratio"] = cellJson(*best.by_ratio);
  j["best_optimal_marbles_within_k"] = best.best_possible_k;
  j["summary"] = summary;
  out.writeText("qlearning_eval.json", j.dump(2) + "\n");
}

}  // namespace marblebot::eval
