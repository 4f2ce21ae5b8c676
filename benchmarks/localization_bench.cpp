// Cost of one Monte Carlo localization update on bigworld: particles x 60 beams, with the
// motion model, the likelihood field, weighting, (forced) resampling and the cluster estimate.
// Issue #5 acceptance 5: 1000 particles x 60 beams <= 0.5 ms on one core.
#include <benchmark/benchmark.h>

#include <cmath>
#include <limits>

#include "marblebot/localization/monte_carlo_localizer.h"
#include "marblebot/map/raster.h"

namespace marblebot {
namespace {

const LoadedMap& bigworld() {
  static const LoadedMap map = loadMap(std::string(MARBLEBOT_SOURCE_DIR) + "/maps/bigworld.yaml");
  return map;
}

LaserScan castScan(const OccupancyGrid& grid, const Pose2& pose) {
  LaserScan scan;
  scan.angle_min_rad = -degToRad(135.0);
  scan.angle_increment_rad = degToRad(270.0) / 199;
  scan.range_min_m = 0.08;
  scan.range_max_m = 10.0;
  for (int i = 0; i < 200; ++i) {
    const auto r = castRayOnGrid(grid, {pose.x, pose.y}, pose.theta + scan.beamAngle(i), 10.0);
    scan.ranges.push_back(r ? *r : std::numeric_limits<double>::infinity());
  }
  return scan;
}

// state.range(0) particles (min = max, so KLD keeps the count fixed); resampling every update
// (ESS threshold 1) so its cost is included.
void BM_FilterUpdate(benchmark::State& state) {
  const LoadedMap& map = bigworld();
  LocalizationOptions options;
  options.min_particles = options.max_particles = static_cast<int>(state.range(0));
  options.max_beams = 60;
  options.resample_ess_fraction = 1.0;
  options.update_min_distance_m = 0.0;
  options.update_min_angle_deg = 0.0;
  // The tracking update alone: thousands of updates on one scan at the mouth of a long corridor
  // let the cloud random-walk along it until the fit check would start a (2M-candidate, seconds
  // long) global search.
  options.relocalize_fraction = 0.0;
  MonteCarloLocalizer filter(map.grid, options, 1);
  const Pose2 start = *map.start_pose;
  filter.initialiseAt(start, diagonalCovariance(0.2, 0.2, 0.1));
  const LaserScan scan = castScan(map.grid, start);
  OdometryReading odom;
  double x = 0.0;
  for (auto _ : state) {
    // A small move, so every scan is an update; back and forth, so that the particles stay where
    // the scan was cast (a drift of metres would make the fit poor and start relocalizations).
    x = x > 0.0 ? 0.0 : 0.001;
    odom.pose = {x, 0.0, 0.0};
    filter.addOdometry(odom);
    benchmark::DoNotOptimize(filter.addScan(scan));
  }
  state.counters["particles"] = static_cast<double>(filter.particleCount());
  state.counters["updates"] = static_cast<double>(filter.summary().updates);
  state.counters["relocalizations"] = static_cast<double>(filter.summary().relocalizations);
  state.SetItemsProcessed(state.iterations() * state.range(0) * 60);
}
BENCHMARK(BM_FilterUpdate)
    ->Arg(250)
    ->Arg(500)
    ->Arg(1000)
    ->Arg(2000)
    ->Arg(5000)
    ->Arg(20000)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace marblebot

BENCHMARK_MAIN();
