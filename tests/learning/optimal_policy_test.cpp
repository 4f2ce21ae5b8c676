// The exact DP against brute force over every walk on small road maps (<= 8 nodes), and the
// policy evaluations against each other.
#include "marblebot/learning/optimal_policy.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "marblebot/core/error.h"
#include "test_maps.h"

namespace marblebot::learning {
namespace {

// Best discounted return over every walk of at most `depth` moves from the start that visits
// every node (expected room rewards, a reward on the first visit only, move costs on every
// move; walks that run out of moves first do not count). Independent of the DP: plain
// depth-first enumeration.
double bruteForce(const RoadMap& map, const std::vector<double>& mu, double gamma,
                  double cost_per_m, int node, std::uint32_t visited, int depth) {
  const std::uint32_t full = (1u << map.size()) - 1;
  if (visited == full) return 0.0;
  if (depth == 0) return -1e300;  // did not finish
  double best = -1e300;
  for (int j : map.neighbours[node]) {
    const bool fresh = !(visited & (1u << j));
    const double reward = (fresh ? mu[j] : 0.0) - cost_per_m * map.edgeLength(node, j);
    best = std::max(best, reward + gamma * bruteForce(map, mu, gamma, cost_per_m, j,
                                                      visited | (1u << j), depth - 1));
  }
  return best;
}

TEST(OptimalPolicy, EqualsBruteForceOnSmallMaps) {
  int checked = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const int n = 5 + static_cast<int>(seed % 4);  // 5..8 nodes
    const RoadMap map = testing::randomRoadMap(n, static_cast<int>(seed % 3), seed);
    const std::vector<double> mu = expectedRoomRewards(worthsOf(map), 100);
    for (double gamma : {0.5, 0.85, 1.0})
      for (double cost : {0.0, 0.05}) {  // 0.05/m: every room stays worth the way to it
        GameOptions options;
        options.move_cost_per_m = cost;
        const OptimalPolicy dp = solveOptimalPolicy(map, gamma, options);
        // An optimal walk visits every node within 2(n-1) moves on a tree-like graph and
        // never needs more than (n-1)^2; depth 2n+2 is enough here and checked by the
        // plateau: one more move must not improve the brute force.
        const int depth = 2 * n + 2;
        const double brute = bruteForce(map, mu, gamma, cost, map.start, 1u << map.start, depth);
        const double deeper =
            bruteForce(map, mu, gamma, cost, map.start, 1u << map.start, depth + 1);
        ASSERT_NEAR(brute, deeper, 1e-9) << "brute-force depth too small: seed " << seed << " n "
                                         << n << " gamma " << gamma << " cost " << cost;
        EXPECT_NEAR(dp.optimal_return, brute, 1e-9)
            << "seed " << seed << " gamma " << gamma << " cost " << cost;
        // Following the DP policy earns exactly its value.
        EXPECT_NEAR(expectedPolicyReturn(map, dp.policy(), gamma, options), dp.optimal_return,
                    1e-9);
        ++checked;
      }
  }
  EXPECT_EQ(checked, 72);
}

TEST(OptimalPolicy, MonteCarloOverFreshDrawsMatchesTheExpectedReturn) {
  const RoadMap map = loadRoadMap(MARBLEBOT_SOURCE_DIR "/maps/bigworld.roadmap.yaml");
  const GameOptions options;
  const OptimalPolicy dp = solveOptimalPolicy(map, 0.85, options);
  RandomStream random(11);
  const PolicyEvaluation e =
      monteCarloEvaluation(map, dp.policy(), 0.85, options, 20000, 10, random);
  EXPECT_NEAR(e.mean_return, dp.optimal_return, 4.5 * e.return_std_error);
  EXPECT_GT(e.return_std_error, 0.0);
  // The walk visits every node, so all marbles but the start room's are collected on average.
  EXPECT_NEAR(e.mean_marbles, 100.0 - dp.expected_rewards[map.start], 0.5);
}

TEST(OptimalPolicy, AnyOtherPolicyEarnsNoMore) {
  const RoadMap map = testing::randomRoadMap(8, 3, 99);
  const GameOptions options;
  const OptimalPolicy dp = solveOptimalPolicy(map, 0.9, options);
  RandomStream random(5);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<std::uint8_t> actions(dp.action.size());
    for (std::size_t s = 0; s < actions.size(); ++s)
      actions[s] = static_cast<std::uint8_t>(random.nextU64() & 0xff);
    const PolicyFunction policy = [&](int node, std::uint32_t visited) {
      return actions[dp.indexer.index(node, visited)] % map.degree(node);
    };
    EXPECT_LE(expectedPolicyReturn(map, policy, 0.9, options), dp.optimal_return + 1e-9);
  }
}

TEST(OptimalPolicy, RejectsGammaOutOfRange) {
  const RoadMap map = testing::randomRoadMap(4, 0, 1);
  EXPECT_THROW(solveOptimalPolicy(map, 0.0, GameOptions{}), InputError);
  EXPECT_THROW(solveOptimalPolicy(map, 1.5, GameOptions{}), InputError);
}

}  // namespace
}  // namespace marblebot::learning

namespace marblebot::learning {
namespace {

// With high move costs values go negative and postponing rooms can pay; the DP must still
// satisfy the Bellman optimality equation in every state (checked directly, all actions).
TEST(OptimalPolicy, SatisfiesTheBellmanEquationWithHighMoveCosts) {
  const RoadMap map = testing::randomRoadMap(7, 2, 21);
  GameOptions options;
  options.move_cost_per_m = 0.5;
  const double gamma = 0.8;
  const OptimalPolicy dp = solveOptimalPolicy(map, gamma, options);
  const std::uint32_t full = (1u << map.size()) - 1;
  double worst = 0.0;
  for (int i = 0; i < map.size(); ++i)
    for (std::uint32_t set = 1; set < full; ++set) {
      if (!(set & (1u << i))) continue;
      double best = -1e300;
      for (int j : map.neighbours[i]) {
        const std::uint32_t next = set | (1u << j);
        const double reward =
            (set & (1u << j) ? 0.0 : dp.expected_rewards[j]) - 0.5 * map.edgeLength(i, j);
        const double future = next == full ? 0.0 : dp.values[dp.indexer.index(j, next)];
        best = std::max(best, reward + gamma * future);
      }
      worst = std::max(worst, std::abs(best - dp.values[dp.indexer.index(i, set)]));
    }
  EXPECT_LT(worst, 1e-9);
}

}  // namespace
}  // namespace marblebot::learning
