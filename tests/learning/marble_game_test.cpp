// The seed's reward scheme (6.3): exact expectations checked against enumeration of every
// draw order and against a large Monte Carlo; the game's first-visit rewards by hand.
#include "marblebot/learning/marble_game.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace marblebot::learning {
namespace {

// Independent truth: every permutation of the draw order is equally likely (the scheme picks
// uniformly among the unrewarded rooms), so the mean over all orders is the expectation.
std::vector<double> enumeratedExpectation(const std::vector<int>& worths, int total) {
  std::vector<int> order(worths.size());
  std::iota(order.begin(), order.end(), 0);
  std::vector<double> sum(worths.size(), 0.0);
  long count = 0;
  do {
    int left = total;
    for (int room : order) {
      const int given = std::min(left, worths[room]);
      sum[room] += given;
      left -= given;
    }
    ++count;
  } while (std::next_permutation(order.begin(), order.end()));
  for (double& s : sum) s /= count;
  return sum;
}

TEST(MarbleGame, ExpectedRewardsEqualEnumerationOfAllDrawOrders) {
  const std::vector<std::vector<int>> cases = {{5, 10, 15, 10, 15, 5},
                                               {15, 15, 15, 15, 15, 15, 10, 10},
                                               {10, 10, 5},
                                               {15, 5, 5, 10, 10, 15, 5}};
  for (const auto& worths : cases)
    for (int total : {7, 25, 30, 100}) {
      const auto exact = expectedRoomRewards(worths, total);
      const auto truth = enumeratedExpectation(worths, total);
      for (std::size_t i = 0; i < worths.size(); ++i) EXPECT_NEAR(exact[i], truth[i], 1e-9);
    }
}

TEST(MarbleGame, ExpectedRewardsAgreeWithMonteCarloOnSeventeenRooms) {
  const std::vector<int> worths = {10, 5, 15, 10, 5, 10, 15, 10, 5, 10, 10, 5, 10, 15, 10, 5, 15};
  const auto exact = expectedRoomRewards(worths, 100);
  RandomStream random(7);
  const int draws = 200000;
  std::vector<double> sum(worths.size(), 0.0), sum_squares(worths.size(), 0.0);
  for (int d = 0; d < draws; ++d) {
    const auto r = drawRoomRewards(worths, 100, random);
    EXPECT_DOUBLE_EQ(std::accumulate(r.begin(), r.end(), 0.0), 100.0);
    for (std::size_t i = 0; i < r.size(); ++i) {
      sum[i] += r[i];
      sum_squares[i] += r[i] * r[i];
    }
  }
  double total = 0.0;
  for (std::size_t i = 0; i < worths.size(); ++i) {
    const double mean = sum[i] / draws;
    const double se = std::sqrt((sum_squares[i] / draws - mean * mean) / draws);
    EXPECT_NEAR(exact[i], mean, 4.5 * se) << "room " << i;
    total += exact[i];
  }
  EXPECT_NEAR(total, 100.0, 1e-9);
}

TEST(MarbleGame, DrawRespectsWorthsAndTheRemainderRule) {
  RandomStream random(3);
  const std::vector<int> worths = {15, 15, 15, 15, 15, 15, 15};  // 105 >= 100
  for (int d = 0; d < 1000; ++d) {
    const auto r = drawRoomRewards(worths, 100, random);
    EXPECT_EQ(std::count(r.begin(), r.end(), 15.0), 6);
    EXPECT_EQ(std::count(r.begin(), r.end(), 10.0), 1);  // the remainder 100 - 90
  }
  const auto small = drawRoomRewards({5, 10}, 100, random);  // total never reached
  EXPECT_EQ(small, (std::vector<double>{5, 10}));
}

TEST(MarbleGame, RewardOnlyOnFirstVisitAndMoveCostByLength) {
  // a - b - c in a line, 3 m apart; worths 10 each, total 100: every room gets 10.
  const RoadMap map =
      makeRoadMap({{"a", 0, 0, 10}, {"b", 3, 0, 10}, {"c", 6, 0, 10}}, {{0, 1}, {1, 2}}, 0);
  GameOptions options;
  options.move_cost_per_m = 0.5;
  MarbleGame game(map, options);
  RandomStream random(1);
  game.reset(random);
  EXPECT_DOUBLE_EQ(game.step(0), 10.0 - 1.5);  // a -> b
  EXPECT_DOUBLE_EQ(game.step(0), -1.5);        // b -> a, already visited
  EXPECT_FALSE(game.done());
  EXPECT_DOUBLE_EQ(game.step(0), -1.5);        // a -> b, already visited
  EXPECT_DOUBLE_EQ(game.step(1), 10.0 - 1.5);  // b -> c
  EXPECT_TRUE(game.allVisited());
  EXPECT_DOUBLE_EQ(game.marblesCollected(), 20.0);  // start room not counted
}

TEST(MarbleGame, StateIndexIsABijection) {
  const StateIndexer indexer(5);
  std::vector<int> hits(indexer.stateCount(), 0);
  for (int node = 0; node < 5; ++node)
    for (std::uint32_t set = 0; set < 32; ++set)
      if (set & (1u << node)) ++hits[indexer.index(node, set)];
  for (int h : hits) EXPECT_EQ(h, 1);
}

}  // namespace
}  // namespace marblebot::learning
