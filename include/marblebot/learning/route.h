#pragma once
// Room visiting order from Q-learning, for the mission's `--route qlearn` (issue #6): build a
// RoadMap from the room graph (nodes with positions and worths 5/10/15, edges between adjacent
// rooms, the start room), train, and follow the learned greedy policy. The exact optimum is
// computed as well, so the caller can report how close the learned order is.
#include <vector>

#include "marblebot/core/random.h"
#include "marblebot/learning/q_learning.h"
#include "marblebot/learning/road_map.h"

namespace marblebot::learning {

struct LearnedRoute {
  std::vector<int> visiting_order;  ///< node indices in the order of first visit, start first
  std::vector<int> walk;            ///< every node passed, start first (revisits included)
  bool visits_all = false;          ///< false if the greedy walk hit the move limit first
  double learned_return = 0.0;      ///< expected discounted return of the greedy policy
  double optimal_return = 0.0;      ///< the exact optimum (solveOptimalPolicy)
  std::uint64_t updates = 0;        ///< Q-value updates spent
};

/// Trains Q-learning on `map` with `options` (validated; InputError when out of range) and
/// returns the greedy policy's route. `random` supplies rewards and exploration.
LearnedRoute learnVisitingOrder(const RoadMap& map, const QLearningOptions& options,
                                RandomStream& random);

}  // namespace marblebot::learning
