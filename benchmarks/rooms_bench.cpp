// rooms_bench: the rooms pipeline on bigworld (target <= 1 s) and its parts; one OMPL query
// between two nodes that do not see each other (target median <= 50 ms).
// Run: build/benchmarks/rooms_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>

#include "marblebot/core/random.h"
#include "marblebot/planning/path_planner.h"
#include "marblebot/rooms/decomposition.h"
#include "marblebot/rooms/route.h"

namespace marblebot {
namespace {

struct Bigworld {
  LoadedMap map = loadMap(std::string(MARBLEBOT_SOURCE_DIR) + "/maps/bigworld.yaml");
  DistanceField field{map.grid};
  Point2 start{map.start_pose->x, map.start_pose->y};
  RoomsOptions options;
};
const Bigworld& bigworld() {
  static const Bigworld b;
  return b;
}

void BM_Decompose(benchmark::State& state) {
  const Bigworld& b = bigworld();
  for (auto _ : state)
    benchmark::DoNotOptimize(decomposeRooms(b.map.grid, b.field, b.options, b.start));
}
BENCHMARK(BM_Decompose)->Unit(benchmark::kMillisecond);

void BM_RouteProblem(benchmark::State& state) {
  const Bigworld& b = bigworld();
  const RoomDecomposition rooms = decomposeRooms(b.map.grid, b.field, b.options, b.start);
  RouteOptions ro;
  ro.clearance_m = b.options.clearance();
  for (auto _ : state)
    benchmark::DoNotOptimize(makeRouteProblem(b.map.grid, b.field, rooms, b.start, ro));
  state.counters["nodes"] = static_cast<double>(rooms.nodes.size());
}
BENCHMARK(BM_RouteProblem)->Unit(benchmark::kMillisecond);

void BM_Tsp(benchmark::State& state) {
  const Bigworld& b = bigworld();
  const RoomDecomposition rooms = decomposeRooms(b.map.grid, b.field, b.options, b.start);
  RouteOptions ro;
  ro.clearance_m = b.options.clearance();
  const RouteProblem p = makeRouteProblem(b.map.grid, b.field, rooms, b.start, ro);
  for (auto _ : state) {
    RandomStream rng(1);
    benchmark::DoNotOptimize(planRoute(p, RouteStrategy::kTsp, ro, rng));
  }
}
BENCHMARK(BM_Tsp)->Unit(benchmark::kMillisecond);

/// The whole pipeline the mission runs once per map: decomposition, nodes, coverage, distances
/// and the tsp route.
void BM_RoomsPipelineBigworld(benchmark::State& state) {
  const Bigworld& b = bigworld();
  RouteOptions ro;
  ro.clearance_m = b.options.clearance();
  for (auto _ : state) {
    const RoomDecomposition rooms = decomposeRooms(b.map.grid, b.field, b.options, b.start);
    const RouteProblem p = makeRouteProblem(b.map.grid, b.field, rooms, b.start, ro);
    RandomStream rng(1);
    benchmark::DoNotOptimize(planRoute(p, RouteStrategy::kTsp, ro, rng));
  }
}
BENCHMARK(BM_RoomsPipelineBigworld)->Unit(benchmark::kMillisecond);

/// One OMPL query per iteration, cycling through node pairs whose straight segment is blocked.
void BM_OmplQuery(benchmark::State& state) {
  const Bigworld& b = bigworld();
  const RoomDecomposition rooms = decomposeRooms(b.map.grid, b.field, b.options, b.start);
  PlannerOptions po;
  po.clearance_m = b.options.clearance();
  PathPlanner planner(b.map.grid, b.field, po);
  std::vector<std::pair<Point2, Point2>> pairs;
  RandomStream rng(3);
  while (pairs.size() < 64) {
    const Point2 a = rooms.nodes[rng.uniformIndex(rooms.nodes.size())].position;
    const Point2 c = rooms.nodes[rng.uniformIndex(rooms.nodes.size())].position;
    if (segmentClearance(b.field, a, c, 0.01) < po.clearance_m) pairs.push_back({a, c});
  }
  std::size_t k = 0, failed = 0;
  for (auto _ : state) {
    const auto& [a, c] = pairs[k++ % pairs.size()];
    failed += !planner.plan(a, c).ok();
  }
  state.counters["failed"] = static_cast<double>(failed);
}
BENCHMARK(BM_OmplQuery)->Unit(benchmark::kMillisecond)->Iterations(64);

}  // namespace
}  // namespace marblebot

BENCHMARK_MAIN();
