// `marblebot eval strategy`: the seed's journal A1 (route strategy from 10 start positions,
// "successful" 9 of 10) redone over N seeded start positions on several maps: route length of
// tsp and greedy, ratio to the best tour found (a long iterated local search, Held-Karp where
// it can run, and both strategies), share of starts within 5% of best. Table on stdout,
// strategy.csv and strategy.png in --out.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli_common.h"
#include "marblebot/core/error.h"
#include "marblebot/core/random.h"
#include "marblebot/map/raster.h"
#include "marblebot/report/charts.h"
#include "marblebot/report/output_directory.h"
#include "marblebot/rooms/decomposition.h"
#include "marblebot/rooms/route.h"
#include "marblebot/runner/run.h"
#include "subcommand.h"

namespace marblebot::app {
namespace {

struct EvalStrategyOptions {
  int runs = 10;
  std::vector<std::string> maps{"maps/bigworld.yaml", "maps/smallworld.yaml",
                                "maps/fixtures/maze.yaml", "maps/fixtures/dead_end.yaml"};
  std::string config_path;
  std::uint64_t seed = 1;
  int reference_iterations = 200;
  std::string out_dir = "out/eval_strategy";
  std::vector<std::string> overrides;
};

struct Row {
  std::string map;
  int run = 0;
  Point2 start{};
  int nodes = 0;
  double tsp = 0, greedy = 0, best = 0;
  bool exact = false;
  double tspRatio() const { return tsp / best; }
  double greedyRatio() const { return greedy / best; }
};

/// Random start positions in the robot's reachable region of the map (seeded).
std::vector<Point2> randomStarts(const OccupancyGrid& grid, const DistanceField& field,
                                 double clearance, Point2 region_seed, int count,
                                 RandomStream& rng) {
  const FreeRegions regions = findFreeRegions(grid, field, clearance);
  const CellIndex seed_cell = grid.worldToCell(region_seed);
  const int label =
      regions.label[static_cast<std::size_t>(seed_cell.row) * grid.cols() + seed_cell.col];
  std::vector<Point2> starts;
  for (int guard = 0; static_cast<int>(starts.size()) < count && guard < 1000000; ++guard) {
    const CellIndex c{static_cast<int>(rng.uniformIndex(grid.cols())),
                      static_cast<int>(rng.uniformIndex(grid.rows()))};
    if (regions.label[static_cast<std::size_t>(c.row) * grid.cols() + c.col] == label)
      starts.push_back(grid.cellCentre(c));
  }
  return starts;
}

std::string fixed(double v, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
  return buffer;
}

int evalStrategyCommand(const EvalStrategyOptions& o) {
  if (o.runs < 1 || o.runs > 10000)
    throw InputError("--runs " + std::to_string(o.runs) + ": expected 1..10000");
  if (o.out_dir.empty()) throw InputError("--out '': expected a folder path");
  const Config config = loadConfig(resolveDataPath(o.config_path), o.overrides);
  const RoomsOptions rooms_options = roomsOptionsFromConfig(config);
  const RouteOptions route_options = routeOptionsFromConfig(config);
  std::vector<Row> rows;
  for (const std::string& map_path : o.maps) {
    const LoadedMap map = loadMapForConfig(map_path, config);
    const DistanceField field(map.grid);
    checkMapFitsRobot(map, field, rooms_options.clearance());
    const Pose2 start_pose = chooseStartPose(std::nullopt, map, field, rooms_options.clearance());
    const RoomDecomposition rooms =
        decomposeRooms(map.grid, field, rooms_options, Point2{start_pose.x, start_pose.y});
    RandomStream start_rng(o.seed, "eval_strategy_starts:" + map_path);
    const std::vector<Point2> starts = randomStarts(map.grid, field, rooms_options.clearance(),
                                                    rooms.region_seed, o.runs, start_rng);
    for (std::size_t k = 0; k < starts.size(); ++k) {
      const RouteProblem problem =
          makeRouteProblem(map.grid, field, rooms, starts[k], route_options);
      RandomStream rng(o.seed, "eval_strategy_route:" + map_path + ":" + std::to_string(k));
      Row row{map_path, static_cast<int>(k), starts[k], static_cast<int>(rooms.nodes.size())};
      row.tsp = planRoute(problem, RouteStrategy::kTsp, route_options, rng).length_m;
      row.greedy = planRoute(problem, RouteStrategy::kGreedy, route_options, rng).length_m;
      row.best = std::min(row.tsp, row.greedy);
      if (const auto exact = solveHeldKarp(problem)) {
        row.best = std::min(row.best, exact->length_m);
        row.exact = true;
      } else {
        row.best =
            std::min(row.best, bestKnownRoute(problem, o.reference_iterations, rng).length_m);
      }
      rows.push_back(row);
    }
  }

  OutputDirectory out(o.out_dir, {"strategy.csv", "strategy.png"});
  std::ostringstream csv;
  csv << "map,run,start_x,start_y,nodes,tsp_m,greedy_m,best_m,best_is_exact,tsp_ratio,greedy_"
         "ratio\n";
  for (const Row& r : rows)
    csv << r.map << "," << r.run << "," << fixed(r.start.x, 3) << "," << fixed(r.start.y, 3) << ","
        << r.nodes << "," << fixed(r.tsp, 3) << "," << fixed(r.greedy, 3) << "," << fixed(r.best, 3)
        << "," << (r.exact ? 1 : 0) << "," << fixed(r.tspRatio(), 5) << ","
        << fixed(r.greedyRatio(), 5) << "\n";
  out.writeText("strategy.csv", csv.str());

  std::cout << "map                              runs nodes  tsp:mean  max    <=5%   greedy:mean  "
               "max    <=5%\n";
  auto summary = [&](const std::string& name, const std::vector<const Row*>& subset) {
    double tsp_sum = 0, tsp_max = 0, greedy_sum = 0, greedy_max = 0;
    int tsp_ok = 0, greedy_ok = 0;
    for (const Row* r : subset) {
      tsp_sum += r->tspRatio(), greedy_sum += r->greedyRatio();
      tsp_max = std::max(tsp_max, r->tspRatio()),
      greedy_max = std::max(greedy_max, r->greedyRatio());
      tsp_ok += r->tspRatio() <= 1.05, greedy_ok += r->greedyRatio() <= 1.05;
    }
    const double n = static_cast<double>(subset.size());
    char line[256];
    std::snprintf(line, sizeof line,
                  "%-32s %4zu %5d  %7.4f %7.4f %5.1f%%   %7.4f   %7.4f %5.1f%%\n", name.c_str(),
                  subset.size(), subset.empty() ? 0 : subset.front()->nodes, tsp_sum / n, tsp_max,
                  100.0 * tsp_ok / n, greedy_sum / n, greedy_max, 100.0 * greedy_ok / n);
    std::cout << line;
  };
  std::vector<const Row*> all;
  for (const std::string& map_path : o.maps) {
    std::vector<const Row*> subset;
    for (const Row& r : rows)
      if (r.map == map_path) subset.push_back(&r);
    summary(map_path, subset);
  }
  for (const Row& r : rows) all.push_back(&r);
  summary("all", all);

  RatioPlotSeries tsp{"tsp", {}}, greedy{"greedy", {}};
  for (const Row& r : rows) tsp.y.push_back(r.tspRatio()), greedy.y.push_back(r.greedyRatio());
  writeRatioPlot({tsp, greedy}, "route length / best found, per start (maps in order)",
                 "start (all maps)", "ratio to best", 1.05, out.temporaryPath("strategy.png"));
  out.commit("strategy.png");
  std::cout << "outputs in " << o.out_dir << "/ (strategy.csv, strategy.png)\n";
  return 0;
}

}  // namespace

Subcommand addEvalStrategyCommand(CLI::App& eval) {
  CLI::App* cmd = eval.add_subcommand(
      "strategy", "Route strategies over start positions (journal A1): tsp vs greedy vs best");
  auto options = std::make_shared<EvalStrategyOptions>();
  EvalStrategyOptions& o = *options;
  cmd->add_option("--runs", o.runs, "Start positions per map")->capture_default_str();
  cmd->add_option("--maps", o.maps, "Maps (YAML or PNG)")->capture_default_str();
  cmd->add_option("--seed", o.seed, "Seed of the start positions and the tsp restarts")
      ->capture_default_str();
  cmd->add_option("--reference-iterations", o.reference_iterations,
                  "Iterated local search steps of the best-found reference")
      ->capture_default_str();
  cmd->add_option("--config", o.config_path, "YAML config over the built-in defaults");
  cmd->add_option("--out", o.out_dir, "Output folder")->capture_default_str();
  cmd->add_option("--set", o.overrides, "Any config value: section.key=value (repeatable)");
  return {cmd, [options] { return evalStrategyCommand(*options); }};
}

}  // namespace marblebot::app
