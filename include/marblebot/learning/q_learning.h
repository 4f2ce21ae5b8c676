#pragma once
// Tabular Q-learning on the marble game (seed 6.4-6.5; Watkins 1989; Sutton & Barto 2018,
// section 6.5):  Q(S,A) <- Q(S,A) + alpha [R + gamma max_a Q(S',a) - Q(S,A)],  S <- S'.
// Epsilon-greedy action choice with random tie-breaking among the best actions. Convention:
// epsilon is the probability of a random action (the usual one; the seed's 6.5.1 words it the
// other way round, "0 would be only exploration", while using 0.1, which only makes sense as
// the probability of exploring). All Q values start at 0 (seed 6.4). A move into the terminal
// state (every node visited) bootstraps nothing; the move limit is a time limit, so the last
// move before it still bootstraps.
//
// Storage: dense, float, one value per (node, visited set of the others, neighbour): per node
// 2^(n-1) sets times its degree, so the table holds 2^(n-1) * sum of degrees values (bigworld
// road map: 65536 * 48 floats = 12.6 MB).
#include <cstdint>
#include <string>
#include <vector>

#include "marblebot/core/random.h"
#include "marblebot/learning/marble_game.h"
#include "marblebot/learning/optimal_policy.h"

namespace marblebot::learning {

/// How a rate changes over training: constant; linearly from its start value at the first
/// episode to its final value at the last; or (learning rate only) per state-action visit
/// count n: alpha / n^alpha_visit_power, floored at alpha_final (with alpha 1 and power 1 this
/// is the sample average of the targets; a power in (0.5, 1) is the polynomial rate of
/// Even-Dar & Mansour 2003, which converges faster with bootstrapped targets).
enum class Schedule { kConstant, kLinear, kVisits };

/// Parses "constant" | "linear" | "visits"; throws InputError naming `key` otherwise.
Schedule parseSchedule(const std::string& text, const std::string& key);
std::string scheduleName(Schedule schedule);

struct QLearningOptions {
  // Defaults: the settings that reach the optimum on maps/bigworld.roadmap.yaml on every
  // training seed tried (README, learning section); the seed's own were alpha 0.25 (or 0.85),
  // gamma 0.85 (or 0.25), epsilon 0.1, all constant.
  int episodes = 1000000;  ///< training episodes
  double alpha = 1.0;      ///< learning rate at the first episode / first visit, (0, 1]
  Schedule alpha_schedule = Schedule::kVisits;
  double alpha_final = 0.0;        ///< at the last episode (linear), or the floor (visits)
  double alpha_visit_power = 0.8;  ///< exponent of the visit-count schedule, [0.5, 1]
  double gamma = 0.85;             ///< discount per move, (0, 1]
  double epsilon = 1.0;            ///< probability of a random action at the first episode, [0, 1]
  Schedule epsilon_schedule = Schedule::kLinear;
  double epsilon_final = 0.0;  ///< at the last episode (linear schedule)
  /// Starting Q value of every state-action (the seed: 0). A value above the best return is
  /// "optimism in the face of uncertainty" (Sutton & Barto 2.6): untried moves look good until
  /// tried, which explores the 17 x 2^16 states far better than epsilon alone.
  double initial_q = 0.0;
  GameOptions game;
  int curve_points = 200;  ///< learning-curve rows (episodes averaged per row)
};

/// Throws InputError naming the option, value and range.
void validateQLearningOptions(const QLearningOptions& options);

/// The Q table: dense float storage, per node offsets (see the file comment).
class QTable {
 public:
  explicit QTable(const RoadMap& map, float initial_value = 0.0f);
  float* values(int node, std::uint32_t visited) {
    return &q_[offset_[node] + StateIndexer::dropBit(visited, node) * degree_[node]];
  }
  const float* values(int node, std::uint32_t visited) const {
    return &q_[offset_[node] + StateIndexer::dropBit(visited, node) * degree_[node]];
  }
  int degree(int node) const { return degree_[node]; }
  std::size_t valueCount() const { return q_.size(); }
  /// Bytes of Q values plus visit counts (counts exist only for the visits schedule).
  std::size_t memoryBytes() const {
    return q_.size() * sizeof(float) + counts_.size() * sizeof(std::uint32_t);
  }
  /// Allocates one visit counter per value (for the visit-count learning rate).
  void enableVisitCounts() { counts_.assign(q_.size(), 0); }
  std::uint32_t* counts(int node, std::uint32_t visited) {
    return &counts_[offset_[node] + StateIndexer::dropBit(visited, node) * degree_[node]];
  }
  /// Greedy action, ties to the lowest index (deterministic, for evaluation and routes).
  int greedyAction(int node, std::uint32_t visited) const;

 private:
  std::vector<float> q_;
  std::vector<std::uint32_t> counts_;
  std::vector<std::uint64_t> offset_;
  std::vector<int> degree_;
};

struct LearningCurvePoint {
  int episode = 0;             ///< last episode of the window (1-based)
  double mean_return = 0.0;    ///< mean discounted training return over the window
  double mean_marbles = 0.0;   ///< mean marbles collected per training episode in the window
  double greedy_return = 0.0;  ///< expected return of the greedy policy at the window's end
  double epsilon = 0.0;
  double alpha = 0.0;
};

enum class TrainingStatus { kCompleted };

struct QLearningResult {
  TrainingStatus status = TrainingStatus::kCompleted;
  QTable table;
  std::vector<LearningCurvePoint> curve;
  std::uint64_t updates = 0;  ///< Q-value updates performed
  int episodes = 0;
  PolicyFunction greedyPolicy() const;
};

/// Trains from a zero table, drawing rewards and exploration from `random`.
QLearningResult trainQLearning(const RoadMap& map, const QLearningOptions& options,
                               RandomStream& random);

/// Rate at a given episode (0-based) of `episodes` under a schedule.
double scheduledRate(Schedule schedule, double start, double final_value, int episode,
                     int episodes);

}  // namespace marblebot::learning
