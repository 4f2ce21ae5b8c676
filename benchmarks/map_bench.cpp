// Map module timings on a synthetic office-like grid (walls every few metres with doors).
#include <benchmark/benchmark.h>

#include <cmath>

#include "marblebot/map/distance_field.h"
#include "marblebot/map/raster.h"

namespace marblebot {
namespace {

/// cols x rows cells of 0.05 m: a border wall and a lattice of walls every 80 cells with
/// 20-cell doors, roughly the shape of a floor plan.
OccupancyGrid officeGrid(int cols, int rows) {
  OccupancyGrid grid(cols, rows, 0.05, {});
  for (int row = 0; row < rows; ++row) {
    for (int col = 0; col < cols; ++col) {
      const bool border = col == 0 || row == 0 || col == cols - 1 || row == rows - 1;
      const bool lattice = (col % 80 == 0 && row % 80 > 20) || (row % 80 == 0 && col % 80 > 20);
      if (border || lattice) grid.set({col, row}, CellState::kOccupied);
    }
  }
  return grid;
}

void BM_DistanceField(benchmark::State& state) {
  const OccupancyGrid grid =
      officeGrid(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  for (auto _ : state) benchmark::DoNotOptimize(DistanceField(grid).maxDistance());
  state.SetItemsProcessed(state.iterations() * grid.cols() * grid.rows());
}
BENCHMARK(BM_DistanceField)->Args({800, 600})->Args({1680, 1120});

/// 200 beams over 260 degrees, 10 m, from a point in a room (the lidar's use).
void BM_CastRayScan(benchmark::State& state) {
  const OccupancyGrid grid = officeGrid(1680, 1120);
  const Point2 from{2.1, 2.3};
  constexpr int kBeams = 200;
  const double fov = 260.0 * kPi / 180.0;
  for (auto _ : state) {
    double sum = 0.0;
    for (int i = 0; i < kBeams; ++i) {
      const double angle = -fov / 2 + fov * i / (kBeams - 1);
      sum += castRayOnGrid(grid, from, angle, 10.0).value_or(10.0);
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * kBeams);
}
BENCHMARK(BM_CastRayScan);

}  // namespace
}  // namespace marblebot

BENCHMARK_MAIN();
