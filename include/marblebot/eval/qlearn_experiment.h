#pragma once
// `marblebot qlearn`: one Q-learning training run on a road map (seed section 6) set against
// the exact optimum (learning/optimal_policy.h): the greedy policy's expected return and its
// Monte Carlo figures beside the optimal policy's (same reward draws), both walks, and how many
// episodes the greedy policy needed to reach 99% of the optimum. Outputs: qlearn.json,
// learning_curve.csv, learning_curve.png.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "marblebot/core/config.h"
#include "marblebot/learning/optimal_policy.h"
#include "marblebot/learning/q_learning.h"
#include "marblebot/learning/road_map.h"
#include "marblebot/map/occupancy_grid.h"
#include "marblebot/report/output_directory.h"

namespace marblebot::eval {

struct QlearnOptions {
  learning::QLearningOptions learning;
  std::uint64_t seed = 1;     ///< of training ("qlearn.training") and evaluation streams
  int eval_episodes = 10000;  ///< Monte Carlo episodes per policy, [1, 10^7]
  int k_moves = 10;           ///< marbles counted within the first K moves, >= 1
  /// The learning options, then --eval-episodes and --k-moves; InputError naming the flag.
  void validate() const;
};

struct QlearnResult {
  learning::OptimalPolicy optimal;
  learning::QLearningResult trained;
  double learned_return = 0.0;  ///< the greedy policy's exact expected return
  learning::PolicyEvaluation learned_mc, optimal_mc;
  std::vector<int> learned_walk, optimal_walk;   ///< node indices, start first
  double dp_seconds = 0.0, train_seconds = 0.0;  ///< wall clock
  double ratio() const;  ///< learned / optimal return (1 when the optimum is 0)
};
QlearnResult runQlearn(const learning::RoadMap& map, const QlearnOptions& options);

/// The road map `run --route qlearn` learns on (mission/room_road_map.h): the map's rooms
/// decomposed from the map's start (else the most open place); none when fewer than two groups
/// of rooms can be formed. Throws InputError when the robot fits nowhere.
std::optional<learning::RoadMap> roadMapOfRooms(const LoadedMap& map, const Config& config);

/// The first curve point whose greedy return reaches `target`, and the first from which every
/// later point stays there (-1 when none).
struct EpisodesToTarget {
  int first = -1;
  int stays_from = -1;
};
EpisodesToTarget episodesToReach(const std::vector<learning::LearningCurvePoint>& curve,
                                 double target);

std::string learningCurveCsv(const std::vector<learning::LearningCurvePoint>& curve);
std::vector<std::string> qlearnOutputFiles();
/// learning_curve.csv, learning_curve.png and qlearn.json (`roadmap` names the road map).
void writeQlearnOutputs(const QlearnResult& result, const learning::RoadMap& map,
                        const QlearnOptions& options, const std::string& roadmap,
                        const OutputDirectory& out);
/// The command's closing line.
std::string qlearnClosingLine(const QlearnResult& result, const QlearnOptions& options,
                              const std::string& out_dir);

}  // namespace marblebot::eval
