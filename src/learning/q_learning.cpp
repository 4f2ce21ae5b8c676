// Tabular Q-learning (seed 6.5; Sutton & Barto 2018, 6.5). See q_learning.h.
#include "marblebot/learning/q_learning.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "marblebot/core/error.h"

namespace marblebot::learning {
namespace {

void requireRange(const std::string& key, double value, double low, double high,
                  bool low_open = false) {
  const bool ok = (low_open ? value > low : value >= low) && value <= high;
  if (!ok) {
    std::ostringstream text;
    text << key << " " << value << ": expected a number in " << (low_open ? "(" : "[") << low
         << ", " << high << "]";
    throw InputError(text.str());
  }
}

// Epsilon-greedy with random tie-breaking among the best actions (reservoir choice).
int chooseAction(const float* q, int degree, double epsilon, RandomStream& random) {
  if (epsilon > 0.0 && random.uniform01() < epsilon)
    return static_cast<int>(random.uniformIndex(static_cast<std::uint64_t>(degree)));
  int best = 0;
  float best_value = q[0];
  int ties = 1;
  for (int a = 1; a < degree; ++a) {
    if (q[a] > best_value) {
      best_value = q[a];
      best = a;
      ties = 1;
    } else if (q[a] == best_value) {
      ++ties;
      if (random.uniformIndex(static_cast<std::uint64_t>(ties)) == 0) best = a;
    }
  }
  return best;
}

float maxValue(const float* q, int degree) {
  float best = q[0];
  for (int a = 1; a < degree; ++a) best = std::max(best, q[a]);
  return best;
}

}  // namespace

Schedule parseSchedule(const std::string& text, const std::string& key) {
  if (text == "constant") return Schedule::kConstant;
  if (text == "linear") return Schedule::kLinear;
  if (text == "visits") return Schedule::kVisits;
  throw InputError(key + " '" + text + "': expected constant, linear or visits");
}

std::string scheduleName(Schedule schedule) {
  switch (schedule) {
    case Schedule::kConstant:
      return "constant";
    case Schedule::kLinear:
      return "linear";
    case Schedule::kVisits:
      return "visits";
  }
  return "constant";
}

double scheduledRate(Schedule schedule, double start, double final_value, int episode,
                     int episodes) {
  if (schedule != Schedule::kLinear || episodes <= 1) return start;
  const double fraction = static_cast<double>(episode) / (episodes - 1);
  return start + (final_value - start) * fraction;
}

void validateQLearningOptions(const QLearningOptions& o) {
  if (o.episodes < 1 || o.episodes > 100000000)
    throw InputError("episodes " + std::to_string(o.episodes) +
                     ": expected an integer in [1, 100000000]");
  requireRange("alpha", o.alpha, 0.0, 1.0, true);
  requireRange("alpha final", o.alpha_final, 0.0, 1.0);
  requireRange("alpha visit power", o.alpha_visit_power, 0.5, 1.0);
  requireRange("gamma", o.gamma, 0.0, 1.0, true);
  if (o.epsilon_schedule == Schedule::kVisits)
    throw InputError("epsilon schedule 'visits': expected constant or linear");
  requireRange("epsilon", o.epsilon, 0.0, 1.0);
  requireRange("initial q", o.initial_q, -1e6, 1e6);
  requireRange("epsilon final", o.epsilon_final, 0.0, 1.0);
  if (o.curve_points < 1 || o.curve_points > 100000)
    throw InputError("curve points " + std::to_string(o.curve_points) +
                     ": expected an integer in [1, 100000]");
  validateGameOptions(o.game);
}

QTable::QTable(const RoadMap& map, float initial_value) {
  const std::uint64_t sets = std::uint64_t{1} << (map.size() - 1);
  std::uint64_t offset = 0;
  for (int i = 0; i < map.size(); ++i) {
    offset_.push_back(offset);
    degree_.push_back(map.degree(i));
    offset += sets * static_cast<std::uint64_t>(map.degree(i));
  }
  q_.assign(offset, initial_value);
}

int QTable::greedyAction(int node, std::uint32_t visited) const {
  const float* q = values(node, visited);
  int best = 0;
  for (int a = 1; a < degree_[node]; ++a)
    if (q[a] > q[best]) best = a;
  return best;
}

PolicyFunction QLearningResult::greedyPolicy() const {
  return [this](int node, std::uint32_t visited) { return table.greedyAction(node, visited); };
}

QLearningResult trainQLearning(const RoadMap& map, const QLearningOptions& options,
                               RandomStream& random) {
  validateQLearningOptions(options);
  QLearningResult result{TrainingStatus::kCompleted,
                         QTable(map, static_cast<float>(options.initial_q)),
                         {},
                         0,
                         options.episodes};
  const bool visit_rate = options.alpha_schedule == Schedule::kVisits;
  if (visit_rate) result.table.enableVisitCounts();
  const auto alpha_floor = static_cast<float>(options.alpha_final);
  // alpha / n^power for the first visits from a table (std::pow per update halves the rate).
  std::vector<float> visit_rate_table(visit_rate ? 4096 : 0);
  for (std::size_t n = 1; n < visit_rate_table.size(); ++n)
    visit_rate_table[n] = static_cast<float>(
        std::max(options.alpha_final,
                 options.alpha / std::pow(static_cast<double>(n), options.alpha_visit_power)));
  const auto visit_power = static_cast<float>(options.alpha_visit_power);
  MarbleGame game(map, options.game);
  const std::vector<double> mu = expectedRoomRewards(worthsOf(map), options.game.total_reward);
  const int window = std::max(1, options.episodes / options.curve_points);
  double window_return = 0.0;
  double window_marbles = 0.0;
  int window_count = 0;
  const auto gamma = static_cast<float>(options.gamma);
  for (int episode = 0; episode < options.episodes; ++episode) {
    const double epsilon = scheduledRate(options.epsilon_schedule, options.epsilon,
                                         options.epsilon_final, episode, options.episodes);
    const auto alpha = static_cast<float>(scheduledRate(
        options.alpha_schedule, options.alpha, options.alpha_final, episode, options.episodes));
    game.reset(random);
    double episode_return = 0.0;
    double discount = 1.0;
    while (!game.done()) {
      const int node = game.node();
      const std::uint32_t visited = game.visited();
      float* q = result.table.values(node, visited);
      const int action = chooseAction(q, map.degree(node), epsilon, random);
      float step_size = alpha;
      if (visit_rate) {
        const std::uint32_t n = ++result.table.counts(node, visited)[action];
        step_size = n < visit_rate_table.size()
                        ? visit_rate_table[n]
                        : std::max(alpha_floor, static_cast<float>(options.alpha) /
                                                    std::pow(static_cast<float>(n), visit_power));
      }
      const auto reward = static_cast<float>(game.step(action));
      float target = reward;
      if (!game.allVisited())
        target += gamma * maxValue(result.table.values(game.node(), game.visited()),
                                   map.degree(game.node()));
      q[action] += step_size * (target - q[action]);
      ++result.updates;
      episode_return += discount * reward;
      discount *= options.gamma;
    }
    window_return += episode_return;
    window_marbles += game.marblesCollected();
    if (++window_count == window || episode + 1 == options.episodes) {
      result.curve.push_back(
          {episode + 1, window_return / window_count, window_marbles / window_count,
           expectedPolicyReturn(map, result.greedyPolicy(), options.gamma, options.game, mu),
           epsilon, alpha});
      window_return = window_marbles = 0.0;
      window_count = 0;
    }
  }
  return result;
}

}  // namespace marblebot::learning
