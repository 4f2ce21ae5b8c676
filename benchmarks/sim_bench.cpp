// Simulator speed on bigworld: physics (dt 10 ms) + motor ODE (CVODE) + lidar at 10 Hz +
// odometry, the robot commanded at 10 Hz. Reports simulated seconds per wall second
// (real_time_factor) and the wall time per phase per simulated second.
//
//   build/benchmarks/sim_bench --benchmark_min_time=2
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>

#include "marblebot/map/occupancy_grid.h"
#include "marblebot/mission/wander.h"
#include "marblebot/sim/simulator.h"

namespace marblebot {
namespace {

const LoadedMap& bigworld() {
  static const LoadedMap map = loadMap(std::string(MARBLEBOT_SOURCE_DIR) + "/maps/bigworld.yaml");
  return map;
}

// command_pattern 0: the wander behaviour, deciding on every scan (10 Hz).
// command_pattern 1: a new command every 100 ms whatever the scan says (worst case for the
// motor integrator: it re-initialises at every change).
// command_pattern 2: as 0, with the lidar cast on the grid instead of by Box2D.
void simulatorBigworld(benchmark::State& state) {
  const int command_pattern = static_cast<int>(state.range(0));
  Config config;
  config.lidar.box2d_ray_cast = command_pattern != 2;
  config.lidar.caster_by_cost = false;
  const LoadedMap& map = bigworld();
  Simulator sim(map.grid, config, *map.start_pose);
  ReactiveWander wander(config.wander, config.robot, RandomStream(1, "behaviour"));
  VelocityCommand command;
  std::uint64_t tick = 0;
  for (auto _ : state) {
    // One iteration = one simulated second.
    for (int i = 0; i < 100; ++i, ++tick) {
      const StepResult r = sim.step(command);
      if (r.scan) {
        command = wander.decide(*r.scan);
        if (command_pattern == 1) command.turn_rate_rad_s += 0.05 * std::sin(0.37 * tick);
      }
    }
  }
  const SimulatorProfile& p = sim.profile();
  const double sim_seconds = sim.time();
  const double per_sim_second_us = 1e6 / sim_seconds;
  state.counters["motor_us_per_sim_s"] = p.motor_s * per_sim_second_us;
  state.counters["physics_us_per_sim_s"] = p.physics_s * per_sim_second_us;
  state.counters["lidar_us_per_sim_s"] = p.lidar_s * per_sim_second_us;
  state.counters["odometry_us_per_sim_s"] = p.odometry_s * per_sim_second_us;
  state.counters["motor_reinits_per_sim_s"] = sim.motorStats().reinitialisations / sim_seconds;
  // Items = simulated seconds, so items_per_second is the real-time factor.
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.SetLabel("items_per_second = real-time factor");
}
BENCHMARK(simulatorBigworld)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace marblebot

BENCHMARK_MAIN();
