// planner_compare: the measurement that chose the default planner (issue #14, docs/planning.md).
//   build/benchmarks/planner_compare [--pairs N] [--algorithms a,b,...] [--max-iterations N]
//                                    MAP.yaml...
// (--algorithms: any of grid, rrt_connect, lazy_prm_star, default all; --max-iterations: the
// sampling planners' budget per query, default planning.max_iterations' 20000)
// On each map: the room nodes of the mission's decomposition; N pairs of nodes drawn with a
// fixed seed (skipping pairs whose straight segment is clear: they need no planner); each
// algorithm plans every pair at the mission's narrow clearance (robot radius + margin) and at
// its widest (radius + 0.25 m, where doors may be too narrow: infeasible queries). Reported per
// algorithm: wall time per query (median, 95th percentile, worst), path length over the grid
// optimum (the grid planner on a lattice of every map cell, pulled taut), queries that failed
// where the optimum found a path, and infeasible queries answered. Wall times are for
// comparing the algorithms with each other in one run on one machine.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "marblebot/core/random.h"
#include "marblebot/planning/path_planner.h"
#include "marblebot/rooms/decomposition.h"

namespace marblebot {
namespace {

struct Row {
  std::vector<double> times_ms;
  std::vector<double> ratios;
  int failures = 0, infeasible = 0, queries = 0;
};

double percentileOf(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5))];
}

struct Pair {
  Point2 a, b;
  double optimum_m = -1.0;  ///< -1: infeasible at this clearance
};

std::vector<Pair> pairsOf(const LoadedMap& map, const DistanceField& field, int count,
                          double clearance) {
  const RoomsOptions rooms_options;
  const RoomDecomposition rooms = decomposeRooms(
      map.grid, field, rooms_options,
      map.start_pose ? std::optional<Point2>(Point2{map.start_pose->x, map.start_pose->y})
                     : std::nullopt);
  RandomStream rng(2024);
  PlannerOptions fine;
  fine.clearance_m = clearance;
  fine.grid_cell_m = map.grid.resolution();
  PathPlanner optimum(map.grid, field, fine);
  std::vector<Pair> pairs;
  for (int tries = 0; static_cast<int>(pairs.size()) < count && tries < 100 * count; ++tries) {
    Pair p{rooms.nodes[rng.uniformIndex(rooms.nodes.size())].position,
           rooms.nodes[rng.uniformIndex(rooms.nodes.size())].position};
    if (field.atWorld(p.a) < clearance || field.atWorld(p.b) < clearance) continue;
    const PlanResult straight_check = optimum.plan(p.a, p.b);
    if (straight_check.ok() && straight_check.waypoints.size() == 2) continue;  // clear segment
    if (straight_check.ok()) p.optimum_m = straight_check.length_m;
    pairs.push_back(p);
  }
  return pairs;
}

void measure(const LoadedMap& map, const DistanceField& field, const std::vector<Pair>& pairs,
             double clearance, PlanningAlgorithm algorithm, int max_iterations, Row& row) {
  PlannerOptions options;
  options.clearance_m = clearance;
  options.algorithm = algorithm;
  options.max_iterations = max_iterations;
  PathPlanner planner(map.grid, field, options);
  for (const Pair& p : pairs) {
    const auto t0 = std::chrono::steady_clock::now();
    const PlanResult r = planner.plan(p.a, p.b);
    row.times_ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    ++row.queries;
    if (p.optimum_m < 0) {
      row.infeasible += !r.ok();
      row.failures += r.ok();  // a path where none exists would be a bug
    } else if (!r.ok()) {
      ++row.failures;
    } else {
      row.ratios.push_back(r.length_m / p.optimum_m);
    }
  }
}

}  // namespace
}  // namespace marblebot

int main(int argc, char** argv) {
  using namespace marblebot;
  int pairs_per_map = 40;
  int max_iterations = PlannerOptions().max_iterations;
  std::vector<std::string> maps;
  std::vector<PlanningAlgorithm> algorithms = {
      PlanningAlgorithm::kGrid, PlanningAlgorithm::kRrtConnect, PlanningAlgorithm::kLazyPrmStar};
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--pairs" && i + 1 < argc) {
      pairs_per_map = std::stoi(argv[++i]);
    } else if (arg == "--max-iterations" && i + 1 < argc) {
      max_iterations = std::stoi(argv[++i]);
    } else if (arg == "--algorithms" && i + 1 < argc) {
      algorithms.clear();
      std::string list = argv[++i];
      for (std::size_t start = 0; start <= list.size();) {
        const std::size_t comma = std::min(list.find(',', start), list.size());
        algorithms.push_back(parsePlanningAlgorithm(list.substr(start, comma - start)));
        start = comma + 1;
      }
    } else {
      maps.push_back(arg);
    }
  }
  if (maps.empty()) {
    std::fprintf(stderr, "usage: planner_compare [--pairs N] MAP.yaml...\n");
    return 2;
  }
  std::map<std::string, Row> rows;
  for (const std::string& path : maps) {
    const LoadedMap map = loadMap(path);
    const DistanceField field(map.grid);
    for (double margin : {0.05, 0.25}) {
      const double clearance = 0.25 + margin;
      const std::vector<Pair> pairs = pairsOf(map, field, pairs_per_map, clearance);
      for (PlanningAlgorithm a : algorithms)
        measure(map, field, pairs, clearance, a, max_iterations, rows[planningAlgorithmName(a)]);
      std::fprintf(stderr, "%s clearance %.2f m: %zu pairs\n", path.c_str(), clearance,
                   pairs.size());
    }
  }
  std::printf(
      "| algorithm | queries | time per query median / p95 / max (ms) | length / grid optimum "
      "median / max | failures | infeasible answered |\n");
  std::printf("| --- | --- | --- | --- | --- | --- |\n");
  for (PlanningAlgorithm a : algorithms) {
    const Row& r = rows[planningAlgorithmName(a)];
    std::printf("| %s | %d | %.2f / %.2f / %.2f | %.3f / %.3f | %d | %d |\n",
                planningAlgorithmName(a), r.queries, percentileOf(r.times_ms, 0.5),
                percentileOf(r.times_ms, 0.95), percentileOf(r.times_ms, 1.0),
                percentileOf(r.ratios, 0.5), percentileOf(r.ratios, 1.0), r.failures, r.infeasible);
  }
  return 0;
}
