// Exact DP for the marble game (see optimal_policy.h for the recursion and why it is exact).
#include "marblebot/learning/optimal_policy.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include "marblebot/core/error.h"

namespace marblebot::learning {
namespace {

constexpr double kMinusInfinity = -std::numeric_limits<double>::infinity();

struct SetSolver {
  const RoadMap& map;
  const StateIndexer& indexer;
  const std::vector<double>& mu;
  const std::vector<std::vector<double>>& costs;
  double gamma;
  std::vector<double>& values;
  std::vector<std::uint8_t>& action;

  // Values of every node of `visited` (a set other than the full one).
  void solve(std::uint32_t visited) {
    const int n = map.size();
    double value[32];
    int best[32];
    for (int i = 0; i < n; ++i) {
      value[i] = kMinusInfinity;
      best[i] = 0;
      if (!(visited & (1u << i))) continue;
      for (int a = 0; a < map.degree(i); ++a) {
        const int j = map.neighbours[i][a];
        if (visited & (1u << j)) continue;
        const double q =
            mu[j] - costs[i][a] + gamma * values[indexer.index(j, visited | (1u << j))];
        if (q > value[i]) {
          value[i] = q;
          best[i] = a;
        }
      }
    }
    // Moves inside the set: relaxation to the fixed point. With values >= 0 an optimal walk
    // inside the set is simple and |set| rounds suffice; with move costs values can be
    // negative and walking back and forth to postpone a room can pay, so iterate until no
    // value improves by more than a relative 1e-13 (geometric convergence for gamma < 1;
    // with gamma 1 cycles only cost, and the rounds stop after |set|).
    const int members = std::popcount(visited);
    const int max_rounds = gamma < 1.0 ? 100000 : members;
    for (int round = 0; round < max_rounds; ++round) {
      bool changed = false;
      for (int i = 0; i < n; ++i) {
        if (!(visited & (1u << i))) continue;
        for (int a = 0; a < map.degree(i); ++a) {
          const int j = map.neighbours[i][a];
          if (!(visited & (1u << j)) || value[j] == kMinusInfinity) continue;
          const double q = -costs[i][a] + gamma * value[j];
          if (q > value[i]) {
            const bool significant =
                value[i] == kMinusInfinity || q - value[i] > 1e-13 * (1.0 + std::abs(q));
            value[i] = q;
            best[i] = a;
            changed = changed || significant;
          }
        }
      }
      if (!changed) break;
    }
    for (int i = 0; i < n; ++i) {
      if (!(visited & (1u << i))) continue;
      MB_ASSERT(value[i] != kMinusInfinity, "a node of a visited set has no way out");
      const std::uint64_t s = indexer.index(i, visited);
      values[s] = value[i];
      action[s] = static_cast<std::uint8_t>(best[i]);
    }
  }
};

}  // namespace

PolicyFunction OptimalPolicy::policy() const {
  return [this](int node, std::uint32_t visited) { return actionAt(node, visited); };
}

OptimalPolicy solveOptimalPolicy(const RoadMap& map, double gamma, const GameOptions& options) {
  if (!(gamma > 0.0 && gamma <= 1.0))
    throw InputError("gamma " + std::to_string(gamma) + ": expected a number in (0, 1]");
  validateGameOptions(options);
  OptimalPolicy result;
  const int n = map.size();
  result.indexer = StateIndexer(n);
  result.values.assign(result.indexer.stateCount(), 0.0);
  result.action.assign(result.indexer.stateCount(), 0);
  result.expected_rewards = expectedRoomRewards(worthsOf(map), options.total_reward);
  const auto costs = moveCosts(map, options.move_cost_per_m);
  SetSolver solver{map,           result.indexer, result.expected_rewards, costs, gamma,
                   result.values, result.action};
  const std::uint32_t full = static_cast<std::uint32_t>((std::uint64_t{1} << n) - 1);
  // Sets by decreasing size: every set's successors (one more member) are solved before it.
  for (int size = n - 1; size >= 1; --size)
    for (std::uint32_t set = 1; set < full; ++set)
      if (std::popcount(set) == size) solver.solve(set);
  result.optimal_return = result.values[result.indexer.index(map.start, 1u << map.start)];
  return result;
}

std::vector<int> policyWalk(const RoadMap& map, const PolicyFunction& policy, int max_moves) {
  const std::uint32_t full = static_cast<std::uint32_t>((std::uint64_t{1} << map.size()) - 1);
  std::vector<int> walk{map.start};
  std::uint32_t visited = 1u << map.start;
  int node = map.start;
  for (int move = 0; move < max_moves && visited != full; ++move) {
    const int a = policy(node, visited);
    MB_ASSERT(a >= 0 && a < map.degree(node), "policy returned an invalid action");
    node = map.neighbours[node][a];
    visited |= 1u << node;
    walk.push_back(node);
  }
  return walk;
}

std::vector<int> firstVisitOrder(const std::vector<int>& walk) {
  std::vector<int> order;
  std::uint64_t seen = 0;
  for (int node : walk)
    if (!(seen & (std::uint64_t{1} << node))) {
      seen |= std::uint64_t{1} << node;
      order.push_back(node);
    }
  return order;
}

double expectedPolicyReturn(const RoadMap& map, const PolicyFunction& policy, double gamma,
                            const GameOptions& options) {
  return expectedPolicyReturn(map, policy, gamma, options,
                              expectedRoomRewards(worthsOf(map), options.total_reward));
}

double expectedPolicyReturn(const RoadMap& map, const PolicyFunction& policy, double gamma,
                            const GameOptions& options, const std::vector<double>& mu) {
  const std::vector<int> walk = policyWalk(map, policy, options.max_moves);
  std::uint64_t seen = std::uint64_t{1} << map.start;
  double total = 0.0;
  double discount = 1.0;
  for (std::size_t t = 1; t < walk.size(); ++t) {
    const int j = walk[t];
    double reward = -options.move_cost_per_m * map.edgeLength(walk[t - 1], j);
    if (!(seen & (std::uint64_t{1} << j))) {
      seen |= std::uint64_t{1} << j;
      reward += mu[j];
    }
    total += discount * reward;
    discount *= gamma;
  }
  return total;
}

PolicyEvaluation monteCarloEvaluation(const RoadMap& map, const PolicyFunction& policy,
                                      double gamma, const GameOptions& options, int episodes,
                                      int k_moves, RandomStream& random) {
  if (episodes < 1)
    throw InputError("evaluation episodes " + std::to_string(episodes) + ": expected at least 1");
  MarbleGame game(map, options);
  PolicyEvaluation e;
  e.episodes = episodes;
  double sum = 0.0;
  double sum_squares = 0.0;
  for (int episode = 0; episode < episodes; ++episode) {
    game.reset(random);
    double total = 0.0;
    double discount = 1.0;
    while (!game.done()) {
      total += discount * game.step(policy(game.node(), game.visited()));
      discount *= gamma;
      if (game.moves() == k_moves) e.mean_marbles_within_k += game.marblesCollected();
    }
    if (game.moves() < k_moves) e.mean_marbles_within_k += game.marblesCollected();
    sum += total;
    sum_squares += total * total;
    e.mean_marbles += game.marblesCollected();
    e.mean_moves += game.moves();
  }
  e.mean_return = sum / episodes;
  const double variance =
      episodes > 1 ? std::max(0.0, (sum_squares - sum * sum / episodes) / (episodes - 1)) : 0.0;
  e.return_std_error = std::sqrt(variance / episodes);
  e.mean_marbles /= episodes;
  e.mean_marbles_within_k /= episodes;
  e.mean_moves /= episodes;
  return e;
}

}  // namespace marblebot::learning
