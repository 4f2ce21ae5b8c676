// Cost of the wheel motor integration per 10 ms simulator tick, under the command patterns the
// simulator sees: at rest, constant voltages while accelerating, a controller changing the
// voltages every N ticks (random wheel speed targets), and long constant stretches.
// One benchmark iteration is one tick. Counters are per tick.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "marblebot/motor/dc_motor.h"

namespace {

using marblebot::MotorConfig;
using marblebot::MotorIntegrator;
using marblebot::MotorVoltages;

constexpr double kDt = 0.01;

void reportCounters(benchmark::State& state, const MotorIntegrator& motor) {
  const auto& s = motor.stats();
  const auto per_tick = benchmark::Counter::kAvgIterations;
  state.counters["reinits/tick"] =
      benchmark::Counter(static_cast<double>(s.reinitialisations), per_tick);
  state.counters["steps/tick"] =
      benchmark::Counter(static_cast<double>(s.internal_steps), per_tick);
  state.counters["rhs/tick"] = benchmark::Counter(static_cast<double>(s.rhs_evaluations), per_tick);
  state.counters["skipped/tick"] =
      benchmark::Counter(static_cast<double>(s.skipped_at_rest), per_tick);
}

std::vector<MotorVoltages> randomVoltages(const MotorConfig& motor, std::size_t count) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> target(-15.0, 15.0);  // rad/s: up to ~1.2 m/s wheels
  std::vector<MotorVoltages> out;
  out.reserve(count);
  for (std::size_t k = 0; k < count; ++k) {
    out.push_back(marblebot::driverVoltages(motor, target(rng), target(rng)));
  }
  return out;
}

// (a) At rest: zero voltages, zero state.
void BM_AtRest(benchmark::State& state) {
  MotorIntegrator motor(MotorConfig{});
  for (auto _ : state) benchmark::DoNotOptimize(motor.advance(kDt));
  reportCounters(state, motor);
}
BENCHMARK(BM_AtRest);

// (a) Constant voltages while accelerating: the first second after a start from rest, repeated
// (one re-initialisation per 100 ticks, from resetState).
void BM_ConstantAccelerating(benchmark::State& state) {
  MotorIntegrator motor(MotorConfig{});
  motor.setVoltages({10.0, 6.0});
  int tick = 0;
  for (auto _ : state) {
    if (++tick == 100) {
      tick = 0;
      motor.resetState({});
    }
    benchmark::DoNotOptimize(motor.advance(kDt));
  }
  reportCounters(state, motor);
}
BENCHMARK(BM_ConstantAccelerating);

// (b), (c) and long constant stretches: new random targets every range(0) ticks.
void BM_VoltagesChangeEveryNTicks(benchmark::State& state) {
  const MotorConfig config;
  const auto voltages = randomVoltages(config, 4096);
  const auto period = static_cast<int>(state.range(0));
  MotorIntegrator motor(config);
  std::size_t next = 0;
  int tick = 0;
  for (auto _ : state) {
    if (tick++ % period == 0) {
      motor.setVoltages(voltages[next]);
      next = (next + 1) % voltages.size();
    }
    benchmark::DoNotOptimize(motor.advance(kDt));
  }
  reportCounters(state, motor);
}
BENCHMARK(BM_VoltagesChangeEveryNTicks)
    ->ArgName("ticks")
    ->Arg(1)     // every 10 ms
    ->Arg(5)     // 20 Hz controller
    ->Arg(7)     // 70 ms
    ->Arg(10)    // 10 Hz controller
    ->Arg(300);  // long constant stretches (3 s)

}  // namespace

BENCHMARK_MAIN();
