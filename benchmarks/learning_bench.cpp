// Q-learning speed (updates per second on one core), the exact DP on the 17-node bigworld road
// map, and the Q table's memory (counters: q_table_bytes).
#include <benchmark/benchmark.h>

#include "marblebot/learning/optimal_policy.h"
#include "marblebot/learning/q_learning.h"

namespace {

using namespace marblebot::learning;

const RoadMap& bigworld() {
  static const RoadMap map = loadRoadMap(MARBLEBOT_SOURCE_DIR "/maps/bigworld.roadmap.yaml");
  return map;
}

// arg 0: the default settings (visit-count alpha, linear epsilon); arg 1: the seed's (constant
// alpha 0.25 and epsilon 0.1).
void BM_QLearningUpdates(benchmark::State& state) {
  QLearningOptions options;
  options.episodes = 20000;
  options.curve_points = 1;
  if (state.range(0) == 1) {
    options.alpha = 0.25;
    options.alpha_schedule = Schedule::kConstant;
    options.epsilon = 0.1;
    options.epsilon_schedule = Schedule::kConstant;
  }
  std::uint64_t updates = 0;
  std::size_t bytes = 0;
  std::uint64_t seed = 1;
  for (auto _ : state) {
    marblebot::RandomStream random(seed++);
    const QLearningResult r = trainQLearning(bigworld(), options, random);
    updates += r.updates;
    bytes = r.table.memoryBytes();
    benchmark::DoNotOptimize(r.table.values(0, 1));
  }
  state.counters["updates_per_s"] =
      benchmark::Counter(static_cast<double>(updates), benchmark::Counter::kIsRate);
  state.counters["q_table_bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_QLearningUpdates)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_OptimalPolicyBigworld(benchmark::State& state) {
  const GameOptions options;
  for (auto _ : state) {
    const OptimalPolicy p = solveOptimalPolicy(bigworld(), 0.85, options);
    benchmark::DoNotOptimize(p.optimal_return);
  }
  state.counters["states"] = static_cast<double>(StateIndexer(bigworld().size()).stateCount());
}
BENCHMARK(BM_OptimalPolicyBigworld)->Unit(benchmark::kMillisecond);

void BM_ExpectedRoomRewards(benchmark::State& state) {
  const std::vector<int> worths = worthsOf(bigworld());
  for (auto _ : state) benchmark::DoNotOptimize(expectedRoomRewards(worths, 100));
}
BENCHMARK(BM_ExpectedRoomRewards)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
