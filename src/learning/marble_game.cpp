// The seed's marble game (seed 6.3-6.5); see marble_game.h for the rules and the decisions.
#include "marblebot/learning/marble_game.h"

#include <algorithm>
#include <numeric>

#include "marblebot/core/error.h"

namespace marblebot::learning {

std::vector<double> drawRoomRewards(const std::vector<int>& worths, int total,
                                    RandomStream& random) {
  std::vector<double> rewards(worths.size(), 0.0);
  std::vector<int> unrewarded(worths.size());
  std::iota(unrewarded.begin(), unrewarded.end(), 0);
  int left = total;
  while (left > 0 && !unrewarded.empty()) {
    const auto pick = static_cast<std::size_t>(random.uniformIndex(unrewarded.size()));
    const int room = unrewarded[pick];
    const int given = std::min(worths[room], left);  // the remainder rule
    rewards[room] = given;
    left -= given;
    unrewarded[pick] = unrewarded.back();
    unrewarded.pop_back();
  }
  return rewards;
}

std::vector<double> expectedRoomRewards(const std::vector<int>& worths, int total) {
  const int n = static_cast<int>(worths.size());
  const int max_sum = std::accumulate(worths.begin(), worths.end(), 0);
  std::vector<double> expected(n, 0.0);
  for (int j = 0; j < n; ++j) {
    // subsets[k][s]: number of k-subsets of the other rooms whose worths sum to s.
    std::vector<std::vector<double>> subsets(n, std::vector<double>(max_sum + 1, 0.0));
    subsets[0][0] = 1.0;
    int others = 0;
    for (int i = 0; i < n; ++i) {
      if (i == j) continue;
      ++others;
      for (int k = others; k >= 1; --k)
        for (int s = max_sum; s >= worths[i]; --s) subsets[k][s] += subsets[k - 1][s - worths[i]];
    }
    double binomial = 1.0;  // C(n-1, k)
    for (int k = 0; k < n; ++k) {
      double sum = 0.0;
      for (int s = 0; s <= max_sum; ++s)
        if (subsets[k][s] > 0.0) sum += subsets[k][s] * std::clamp(total - s, 0, worths[j]);
      expected[j] += sum / binomial / n;
      binomial = binomial * (n - 1 - k) / (k + 1);
    }
  }
  return expected;
}

std::vector<int> worthsOf(const RoadMap& map) {
  std::vector<int> worths;
  for (const RoadMapNode& node : map.nodes) worths.push_back(node.worth);
  return worths;
}

void validateGameOptions(const GameOptions& o) {
  if (o.total_reward < 1 || o.total_reward > 100000)
    throw InputError("total reward " + std::to_string(o.total_reward) +
                     ": expected an integer in [1, 100000]");
  if (o.max_moves < 1 || o.max_moves > 1000000)
    throw InputError("max moves " + std::to_string(o.max_moves) +
                     ": expected an integer in [1, 1000000]");
  if (!(o.move_cost_per_m >= 0.0 && o.move_cost_per_m <= 1000.0))
    throw InputError("move cost " + std::to_string(o.move_cost_per_m) +
                     " per m: expected a number in [0, 1000]");
}

std::vector<std::vector<double>> moveCosts(const RoadMap& map, double move_cost_per_m) {
  std::vector<std::vector<double>> costs(map.size());
  for (int i = 0; i < map.size(); ++i)
    for (int j : map.neighbours[i]) costs[i].push_back(move_cost_per_m * map.edgeLength(i, j));
  return costs;
}

MarbleGame::MarbleGame(const RoadMap& map, GameOptions options)
    : map_(&map),
      options_(options),
      worths_(worthsOf(map)),
      move_costs_(moveCosts(map, options.move_cost_per_m)),
      all_visited_(static_cast<std::uint32_t>((std::uint64_t{1} << map.size()) - 1)) {
  validateGameOptions(options_);
}

void MarbleGame::reset(RandomStream& random) {
  rewards_ = drawRoomRewards(worths_, options_.total_reward, random);
  node_ = map_->start;
  visited_ = std::uint32_t{1} << node_;
  moves_ = 0;
  marbles_ = 0.0;
}

double MarbleGame::step(int action) {
  MB_ASSERT(action >= 0 && action < map_->degree(node_), "action out of range");
  const double cost = move_costs_[node_][action];
  node_ = map_->neighbours[node_][action];
  ++moves_;
  const std::uint32_t bit = std::uint32_t{1} << node_;
  double reward = -cost;
  if (!(visited_ & bit)) {
    visited_ |= bit;
    reward += rewards_[node_];
    marbles_ += rewards_[node_];
  }
  return reward;
}

}  // namespace marblebot::learning
