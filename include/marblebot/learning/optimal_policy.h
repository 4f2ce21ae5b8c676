#pragma once
// Exact reference for the marble game: the optimal expected discounted return and policy over
// the same state space as the Q table (current node + visited flags), by backward induction
// over visited sets (Bellman 1957; Sutton & Barto 2018, ch. 4, value iteration).
//
// A move to an unvisited room enlarges the visited set, a move to a visited one keeps it, so
// sets are solved from the full set down to the smallest. Within one set the values satisfy
//   V(i) = max( max_{j unvisited} mu_j - c_ij + gamma V'(j, set+j),  max_{j visited} -c_ij + gamma
//   V(j) )
// with V' already known; the second part is a discounted longest-path fixed point over the
// visited nodes, solved by relaxation to the fixed point (|set| rounds when no move costs:
// then an optimal walk inside a set never repeats a node; with move costs and gamma < 1 it can
// pay to walk back and forth to postpone a room worth less than the way to it, so the rounds
// go on to convergence). mu_j is the expected reward of
// room j (expectedRoomRewards): exact for policies over this state, whose paths cannot depend
// on the drawn rewards. The move limit of the game is not part of the state: the reference is
// the optimum without it (its route is checked against the limit by the callers).
#include <cstdint>
#include <functional>
#include <vector>

#include "marblebot/learning/marble_game.h"

namespace marblebot::learning {

/// A deterministic policy over the game's state: the action (neighbour number) to take.
using PolicyFunction = std::function<int(int node, std::uint32_t visited)>;

struct OptimalPolicy {
  StateIndexer indexer{1};
  std::vector<double> values;            ///< per state (StateIndexer), optimal expected return
  std::vector<std::uint8_t> action;      ///< per state, an optimal action (lowest index on ties)
  std::vector<double> expected_rewards;  ///< mu per node
  double optimal_return = 0.0;           ///< value of the start state

  int actionAt(int node, std::uint32_t visited) const {
    return action[indexer.index(node, visited)];
  }
  PolicyFunction policy() const;
};

/// Solves the game exactly for discount gamma in (0, 1] and the game's move costs.
OptimalPolicy solveOptimalPolicy(const RoadMap& map, double gamma, const GameOptions& options);

/// The walk a deterministic policy takes from the start (nodes, start first), until every node
/// is visited or max_moves moves.
std::vector<int> policyWalk(const RoadMap& map, const PolicyFunction& policy, int max_moves);
/// The nodes in the order of their first visit along a walk (start first).
std::vector<int> firstVisitOrder(const std::vector<int>& walk);

/// Expected discounted return of a deterministic policy, computed exactly along its walk with
/// the expected room rewards.
double expectedPolicyReturn(const RoadMap& map, const PolicyFunction& policy, double gamma,
                            const GameOptions& options);
/// The same with the expected room rewards given (expectedRoomRewards), to avoid recomputing.
double expectedPolicyReturn(const RoadMap& map, const PolicyFunction& policy, double gamma,
                            const GameOptions& options, const std::vector<double>& mu);

struct PolicyEvaluation {
  int episodes = 0;
  double mean_return = 0.0;            ///< discounted by gamma per move
  double return_std_error = 0.0;       ///< standard error of mean_return
  double mean_marbles = 0.0;           ///< undiscounted marbles collected in the episode
  double mean_marbles_within_k = 0.0;  ///< marbles collected in the first k moves
  double mean_moves = 0.0;
};

/// Monte Carlo evaluation of a policy over fresh reward draws (the seed's scheme each episode).
PolicyEvaluation monteCarloEvaluation(const RoadMap& map, const PolicyFunction& policy,
                                      double gamma, const GameOptions& options, int episodes,
                                      int k_moves, RandomStream& random);

}  // namespace marblebot::learning
