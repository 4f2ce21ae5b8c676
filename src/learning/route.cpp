// Visiting order from the learned greedy policy (see route.h).
#include "marblebot/learning/route.h"

namespace marblebot::learning {

LearnedRoute learnVisitingOrder(const RoadMap& map, const QLearningOptions& options,
                                RandomStream& random) {
  const QLearningResult trained = trainQLearning(map, options, random);
  const PolicyFunction policy = trained.greedyPolicy();
  LearnedRoute route;
  route.walk = policyWalk(map, policy, options.game.max_moves);
  route.visiting_order = firstVisitOrder(route.walk);
  route.visits_all = static_cast<int>(route.visiting_order.size()) == map.size();
  route.learned_return = expectedPolicyReturn(map, policy, options.gamma, options.game);
  route.optimal_return = solveOptimalPolicy(map, options.gamma, options.game).optimal_return;
  route.updates = trained.updates;
  return route;
}

}  // namespace marblebot::learning
