#pragma once
// `marblebot eval qlearning`: the seed's journal A6 redone. A grid of alpha x gamma (x epsilon),
// several training seeds each, trained the seed's way by default (constant alpha and epsilon,
// zero initial Q); for each run the greedy policy's mean marbles within the first K moves and
// its expected return against the exact optimum for the same gamma. Outputs:
// qlearning_grid.csv (one row per run), qlearning_table.csv and qlearning_table.md (means per
// setting), qlearning_heatmap.png (return / optimum over alpha x gamma, per epsilon),
// qlearning_eval.json (the best setting and its shortfall).
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "marblebot/learning/q_learning.h"
#include "marblebot/learning/road_map.h"
#include "marblebot/report/output_directory.h"

namespace marblebot::eval {

struct QlearningSweepOptions {
  std::vector<double> alphas{0.1, 0.25, 0.5, 0.85, 0.95};  ///< learning rates, (0, 1]
  std::vector<double> gammas{0.1, 0.25, 0.5, 0.85, 0.95};  ///< discounts, (0, 1]
  std::vector<double> epsilons{0.1, 0.3};                  ///< exploration, [0, 1]
  std::string alpha_schedule = "constant";                 ///< constant | linear | visits
  std::string epsilon_schedule = "constant";               ///< constant | linear
  int episodes = 20000;                                    ///< training episodes per run
  int seeds = 3;                                           ///< training seeds per setting
  std::uint64_t first_seed = 1;
  int eval_episodes = 2000;  ///< Monte Carlo episodes per policy
  int k_moves = 10;          ///< marbles counted within the first K moves
  /// Set by Ctrl-C: after the first setting, no further setting starts (sweep.completed false).
  const std::atomic<bool>* stop_requested = nullptr;
  /// The grids, --seeds and --eval-episodes; InputError naming the flag.
  void validate() const;
  /// The training options every run starts from (schedules parsed and validated).
  learning::QLearningOptions baseOptions() const;
};

/// One setting of the grid, averaged over its training seeds.
struct QlearningCell {
  double alpha = 0, gamma = 0, epsilon = 0;
  double marbles_k = 0;          ///< mean marbles within the first K moves
  double ratio = 0;              ///< mean learned return / optimal return
  double ratio_min = 1e9;        ///< the worst seed's
  double learned = 0;            ///< mean learned return
  double optimal = 0;            ///< optimal return for this gamma
  double optimal_marbles_k = 0;  ///< the optimal policy's marbles within K moves
  int runs = 0;
};

struct QlearningSweep {
  std::vector<QlearningCell> cells;  ///< gamma-major, then alpha, then epsilon
  std::string runs_csv;              ///< qlearning_grid.csv
  bool completed = true;             ///< false: stopped early, part of the grid only
};
/// Every setting x seed, each run starting from `base` (options.baseOptions()).
QlearningSweep runQlearningSweep(const learning::RoadMap& map, const QlearningSweepOptions& options,
                                 const learning::QLearningOptions& base);

/// The best settings: by marbles within K moves (the seed's criterion; the first on ties) and
/// by return / optimum, and the most marbles any gamma's optimal policy collects in K moves.
struct QlearningBest {
  const QlearningCell* by_marbles = nullptr;
  const QlearningCell* by_ratio = nullptr;
  double best_possible_k = 0.0;
};
/// `cells` must not be empty; the pointers point into it.
QlearningBest bestQlearningCells(const std::vector<QlearningCell>& cells);

/// The two closing sentences (best by marbles, best by ratio).
std::string qlearningSummaryText(const QlearningBest& best, int k_moves);
/// qlearning_table.csv and qlearning_table.md (the table then the summary; also printed).
std::string qlearningTableCsv(const std::vector<QlearningCell>& cells);
std::string qlearningTableMarkdown(const std::vector<QlearningCell>& cells, int k_moves,
                                   const std::string& summary);

std::vector<std::string> qlearningOutputFiles();
/// Every output file; `roadmap` names the road map in qlearning_eval.json.
void writeQlearningOutputs(const QlearningSweep& sweep, const QlearningSweepOptions& options,
                           const std::string& roadmap, const OutputDirectory& out);

}  // namespace marblebot::eval
