#pragma once
// The seed's marble game on a road map (seed sections 6.3-6.5), as an episodic environment.
//
// Rewards (6.3), drawn afresh every episode: rooms are picked one at a time uniformly at random
// among those that have not received a reward yet; each receives its worth (5, 10, 15) until
// the total (100) is spent; the room picked when less than its worth is left receives the
// remainder; the rest receive 0. (Ambiguities, decided here: picking "a random room" again
// after it was rewarded is read as picking among the unrewarded ones, which gives the same
// distribution as re-drawing; if all worths together are below the total, every room gets its
// worth and the rest of the total is not placed. Every room takes part in the draw, the start
// room too.)
//
// State (6.4): the current node and the visited flags of the others. Actions: move to an
// adjacent node. A room's reward is received on its first visit, 0 afterwards. The start room
// counts as visited when the episode starts and its reward is NOT part of the return: the
// return is what the agent's moves earn (the start room's share, startRoomExpectedReward, is a
// constant no policy can change). An optional move cost proportional to the edge length is
// subtracted on every move. The episode ends when every node is visited (terminal) or after
// max_moves (a time limit, not a terminal state).
#include <cstdint>
#include <vector>

#include "marblebot/core/random.h"
#include "marblebot/learning/road_map.h"

namespace marblebot::learning {

/// Total reward distributed per episode (seed 6.3).
inline constexpr int kSeedTotalReward = 100;

/// One episode's rewards: reward[i] for node i, drawn by the seed's scheme (above).
std::vector<double> drawRoomRewards(const std::vector<int>& worths, int total,
                                    RandomStream& random);

/// Exact expected reward of each room under the seed's scheme: the order of the draw is a
/// uniformly random permutation, so for room j at position k+1 the rooms before it are a
/// uniformly random k-subset of the others, and E[r_j] = mean over k of
/// E[min(w_j, max(0, total - sum of that subset))], computed by counting subsets by size and
/// sum (a subset-sum dynamic programme). Rewards of different rooms are correlated (they sum to
/// the total), but a policy over the tabular state does not see them, so its path does not
/// depend on them and its expected return only needs these marginals.
std::vector<double> expectedRoomRewards(const std::vector<int>& worths, int total);

/// Worths of the nodes of a road map, in node order.
std::vector<int> worthsOf(const RoadMap& map);

/// Dense index of (node, visited set): node * 2^(n-1) + the visited flags of the other n-1
/// nodes (the node's own flag is always set and dropped).
class StateIndexer {
 public:
  explicit StateIndexer(int nodes)
      : nodes_(nodes), sets_per_node_(std::uint64_t{1} << (nodes - 1)) {}
  int nodes() const { return nodes_; }
  std::uint64_t setsPerNode() const { return sets_per_node_; }
  std::uint64_t stateCount() const { return sets_per_node_ * static_cast<std::uint64_t>(nodes_); }
  /// Visited flags of the others, the node's own bit removed.
  static std::uint32_t dropBit(std::uint32_t visited, int node) {
    const std::uint32_t low = visited & ((std::uint32_t{1} << node) - 1);
    const std::uint32_t high = (visited >> (node + 1)) << node;
    return low | high;
  }
  std::uint64_t index(int node, std::uint32_t visited) const {
    return static_cast<std::uint64_t>(node) * sets_per_node_ + dropBit(visited, node);
  }

 private:
  int nodes_;
  std::uint64_t sets_per_node_;
};

struct GameOptions {
  int total_reward = kSeedTotalReward;
  int max_moves = 200;           ///< episode time limit (moves)
  double move_cost_per_m = 0.0;  ///< subtracted per move times the edge length; 0 = off
};

/// Throws InputError naming the option when out of range.
void validateGameOptions(const GameOptions& options);

/// The environment: one episode at a time, seeded by the caller's stream.
class MarbleGame {
 public:
  MarbleGame(const RoadMap& map, GameOptions options);

  /// New episode: fresh rewards, agent on the start node, only it visited.
  void reset(RandomStream& random);
  /// Moves to neighbour number `action` of the current node; returns the reward of the move.
  double step(int action);

  int node() const { return node_; }
  std::uint32_t visited() const { return visited_; }
  int moves() const { return moves_; }
  bool allVisited() const { return visited_ == all_visited_; }
  bool timedOut() const { return moves_ >= options_.max_moves; }
  bool done() const { return allVisited() || timedOut(); }
  const std::vector<double>& rewards() const { return rewards_; }
  /// Marbles collected by moves so far (start room excluded, move costs not subtracted).
  double marblesCollected() const { return marbles_; }
  const RoadMap& map() const { return *map_; }
  const GameOptions& options() const { return options_; }

 private:
  const RoadMap* map_;
  GameOptions options_;
  std::vector<int> worths_;
  std::vector<std::vector<double>> move_costs_;  ///< per node, per action
  std::vector<double> rewards_;
  std::uint32_t all_visited_;
  std::uint32_t visited_ = 0;
  int node_ = 0;
  int moves_ = 0;
  double marbles_ = 0.0;
};

/// Move cost of each action of each node (move_cost_per_m times the edge length).
std::vector<std::vector<double>> moveCosts(const RoadMap& map, double move_cost_per_m);

}  // namespace marblebot::learning
