// Cost of the fuzzy avoidance per lidar scan (200 beams over 270 deg, the default lidar):
// sector extraction alone, engine.process() alone (both rule bases), and a whole decide().
#include <benchmark/benchmark.h>

#include <cmath>

#include "marblebot/avoidance/fuzzy_avoidance.h"
#include "marblebot/core/random.h"

namespace marblebot {
namespace {

const std::string kRules[] = {std::string(MARBLEBOT_SOURCE_DIR) + "/config/avoidance.fll",
                              std::string(MARBLEBOT_SOURCE_DIR) + "/config/avoidance-seed.fll"};

// Scans with random ranges (some +inf), so every call sees different inputs.
std::vector<LaserScan> randomScans(int count) {
  RandomStream random(7, "avoidance_bench");
  std::vector<LaserScan> scans(count);
  for (LaserScan& s : scans) {
    s.angle_min_rad = -0.75 * kPi;
    s.angle_increment_rad = 1.5 * kPi / 199;
    s.range_max_m = 10;
    for (int i = 0; i < 200; ++i)
      s.ranges.push_back(random.uniform01() < 0.1 ? INFINITY : random.uniform(0.2, 9.0));
  }
  return scans;
}

void BM_SectorExtraction(benchmark::State& state) {
  const auto scans = randomScans(64);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(extractSectors(scans[i++ % 64], 0.2, 10.0));
}
BENCHMARK(BM_SectorExtraction);

void BM_EngineProcess(benchmark::State& state) {
  FuzzyRuleBase rules(kRules[state.range(0)]);
  const auto scans = randomScans(64);
  std::vector<SectorRanges> inputs;
  for (const LaserScan& s : scans) inputs.push_back(extractSectors(s, 0.2, 10.0));
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(rules.evaluate(inputs[i % 64], 0.3 * std::sin(double(i))));
    ++i;
  }
  state.SetLabel(state.range(0) == 0 ? "avoidance.fll" : "avoidance-seed.fll");
}
BENCHMARK(BM_EngineProcess)->Arg(0)->Arg(1);

void BM_DecidePerScan(benchmark::State& state) {
  AvoidanceConfig config;
  config.rules_file = kRules[state.range(0)];
  FuzzyAvoidance avoidance(config, RobotConfig{});
  const auto scans = randomScans(64);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(avoidance.decide(scans[i++ % 64]));
  state.SetLabel(state.range(0) == 0 ? "avoidance.fll" : "avoidance-seed.fll");
}
BENCHMARK(BM_DecidePerScan)->Arg(0)->Arg(1);

}  // namespace
}  // namespace marblebot

BENCHMARK_MAIN();
