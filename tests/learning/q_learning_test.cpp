// Q-learning: one update by hand, determinism, convergence to the exact optimum on small maps,
// option validation, and the route API.
#include "marblebot/learning/q_learning.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "marblebot/core/error.h"
#include "marblebot/learning/route.h"
#include "test_maps.h"

namespace marblebot::learning {
namespace {

TEST(QLearning, OneEpisodeOnTwoNodesIsOneUpdateByHand) {
  // a - b, worths 10 + 10 < 100: both rooms always get 10. One move a -> b ends the episode
  // (terminal: no bootstrap), so Q(a, {a}, b) = 0 + alpha (10 - 0) = 5 for alpha 0.5.
  const RoadMap map = makeRoadMap({{"a", 0, 0, 10}, {"b", 1, 0, 10}}, {{0, 1}}, 0);
  QLearningOptions options;
  options.episodes = 1;
  options.alpha = 0.5;
  options.alpha_schedule = Schedule::kConstant;
  options.epsilon = 0.0;
  options.epsilon_schedule = Schedule::kConstant;
  RandomStream random(1);
  const QLearningResult result = trainQLearning(map, options, random);
  EXPECT_FLOAT_EQ(result.table.values(0, 0b01)[0], 5.0f);
  EXPECT_EQ(result.updates, 1u);
  EXPECT_EQ(result.table.valueCount(), 4u);  // 2 nodes x 2^1 sets x degree 1
}

TEST(QLearning, BootstrapsFromTheNextStateWithGamma) {
  // a - b - c; first episode (epsilon 0, ties random): a -> b (10) bootstraps on Q(b) = 0;
  // two episodes later Q(a,{a},b) = alpha (10 + gamma max Q(b,{a,b})) with Q(b,{a,b},c) > 0.
  const RoadMap map =
      makeRoadMap({{"a", 0, 0, 10}, {"b", 1, 0, 10}, {"c", 2, 0, 10}}, {{0, 1}, {1, 2}}, 0);
  QLearningOptions options;
  options.episodes = 1;
  options.alpha = 1.0;
  options.alpha_schedule = Schedule::kConstant;
  options.gamma = 0.5;
  options.epsilon = 0.0;
  options.epsilon_schedule = Schedule::kConstant;
  options.game.max_moves = 2;
  // With alpha 1 one episode along a -> b -> c gives Q(b,{a,b},c) = 10 and Q(a,{a},b) = 10;
  // the walk may also go b -> a first (tie), so run until c was reached in training.
  for (std::uint64_t seed = 1; seed < 20; ++seed) {
    RandomStream random(seed);
    const QLearningResult r = trainQLearning(map, options, random);
    if (r.table.values(1, 0b011)[1] == 10.0f) {             // went b -> c
      EXPECT_FLOAT_EQ(r.table.values(0, 0b001)[0], 10.0f);  // bootstrapped on 0 then
      options.episodes = 2;
      RandomStream again(seed);
      const QLearningResult r2 = trainQLearning(map, options, again);
      EXPECT_FLOAT_EQ(r2.table.values(0, 0b001)[0], 10.0f + 0.5f * 10.0f);
      return;
    }
  }
  FAIL() << "no seed walked a -> b -> c";
}

TEST(QLearning, SameSeedSameTable) {
  const RoadMap map = testing::randomRoadMap(7, 2, 3);
  QLearningOptions options;
  options.episodes = 3000;
  RandomStream a(42), b(42);
  const QLearningResult ra = trainQLearning(map, options, a);
  const QLearningResult rb = trainQLearning(map, options, b);
  for (int node = 0; node < map.size(); ++node)
    for (std::uint32_t set = 0; set < (1u << map.size()); ++set)
      if (set & (1u << node)) {
        for (int k = 0; k < map.degree(node); ++k)
          ASSERT_EQ(ra.table.values(node, set)[k], rb.table.values(node, set)[k]);
      }
}

TEST(QLearning, DefaultsReachTheExactOptimumOnSmallMaps) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const RoadMap map = testing::randomRoadMap(8, 3, seed + 100);
    QLearningOptions options;
    options.episodes = 30000;
    RandomStream random(seed);
    const QLearningResult r = trainQLearning(map, options, random);
    const double optimal = solveOptimalPolicy(map, options.gamma, options.game).optimal_return;
    const double learned = expectedPolicyReturn(map, r.greedyPolicy(), options.gamma, options.game);
    EXPECT_GE(learned, 0.99 * optimal) << "map seed " << seed + 100;
    EXPECT_LE(learned, optimal + 1e-9);
  }
}

TEST(QLearning, RouteApiVisitsEveryRoom) {
  const RoadMap map = testing::randomRoadMap(6, 1, 8);
  QLearningOptions options;
  options.episodes = 20000;
  RandomStream random(1);
  const LearnedRoute route = learnVisitingOrder(map, options, random);
  EXPECT_TRUE(route.visits_all);
  ASSERT_EQ(static_cast<int>(route.visiting_order.size()), map.size());
  EXPECT_EQ(route.visiting_order.front(), map.start);
  EXPECT_GE(route.learned_return, 0.99 * route.optimal_return);
}

TEST(QLearning, OptionsAreValidatedWithTheirNames) {
  QLearningOptions o;
  o.alpha = 0.0;
  EXPECT_THAT([&] { validateQLearningOptions(o); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("alpha 0")));
  o = {};
  o.gamma = 1.5;
  EXPECT_THAT([&] { validateQLearningOptions(o); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("gamma 1.5")));
  o = {};
  o.epsilon = -0.1;
  EXPECT_THROW(validateQLearningOptions(o), InputError);
  o = {};
  o.episodes = 0;
  EXPECT_THROW(validateQLearningOptions(o), InputError);
  EXPECT_THROW(parseSchedule("cubic", "--alpha-schedule"), InputError);
}

}  // namespace
}  // namespace marblebot::learning
