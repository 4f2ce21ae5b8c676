#include "marblebot/eval/strategy_experiment.h"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "marblebot/core/error.h"
#include "marblebot/core/random.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/map/raster.h"
#include "marblebot/report/charts.h"
#include "marblebot/rooms/decomposition.h"
#include "marblebot/rooms/route.h"
#include "marblebot/runner/run.h"

namespace marblebot::eval {
namespace {

constexpr double kWithinRatio = 1.05;  // "within 5% of the best"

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

std::string summaryLine(const std::string& name, const std::vector<const StrategyRow*>& rows) {
  const StrategySummary s = summarizeStrategy(rows);
  const double n = static_cast<double>(s.runs);
  char line[256];
  std::snprintf(line, sizeof line, "%-32s %4zu %5d  %7.4f %7.4f %5.1f%%   %7.4f   %7.4f %5.1f%%\n",
                name.c_str(), s.runs, s.nodes, s.tsp_mean, s.tsp_max, 100.0 * s.tsp_within / n,
                s.greedy_mean, s.greedy_max, 100.0 * s.greedy_within / n);
  return line;
}

}  // namespace

void StrategyExperimentOptions::validate() const {
  if (runs < 1 || runs > 10000)
    throw InputError("--runs " + std::to_string(runs) + ": expected 1..10000");
}

std::vector<StrategyRow> runStrategyOnMap(const std::string& name, const LoadedMap& map,
                                          const Config& config,
                                          const StrategyExperimentOptions& o) {
  const RoomsOptions rooms_options = roomsOptionsFromConfig(config);
  const RouteOptions route_options = routeOptionsFromConfig(config);
  const DistanceField field(map.grid);
  checkMapFitsRobot(map, field, rooms_options.clearance());
  const Pose2 start_pose = chooseStartPose(std::nullopt, map, field, rooms_options.clearance());
  const RoomDecomposition rooms =
      decomposeRooms(map.grid, field, rooms_options, Point2{start_pose.x, start_pose.y});
  RandomStream start_rng(o.seed, "eval_strategy_starts:" + name);
  const std::vector<Point2> starts = randomStarts(map.grid, field, rooms_options.clearance(),
                                                  rooms.region_seed, o.runs, start_rng);
  std::vector<StrategyRow> rows;
  for (std::size_t k = 0; k < starts.size(); ++k) {
    const RouteProblem problem = makeRouteProblem(map.grid, field, rooms, starts[k], route_options);
    RandomStream rng(o.seed, "eval_strategy_route:" + name + ":" + std::to_string(k));
    StrategyRow row{name, static_cast<int>(k), starts[k], static_cast<int>(rooms.nodes.size())};
    row.tsp = planRoute(problem, RouteStrategy::kTsp, route_options, rng).length_m;
    row.greedy = planRoute(problem, RouteStrategy::kGreedy, route_options, rng).length_m;
    row.best = std::min(row.tsp, row.greedy);
    if (const auto exact = solveHeldKarp(problem)) {
      row.best = std::min(row.best, exact->length_m);
      row.exact = true;
    } else {
      row.best = std::min(row.best, bestKnownRoute(problem, o.reference_iterations, rng).length_m);
    }
    rows.push_back(row);
  }
  return rows;
}

StrategySummary summarizeStrategy(const std::vector<const StrategyRow*>& rows) {
  StrategySummary s;
  s.runs = rows.size();
  s.nodes = rows.empty() ? 0 : rows.front()->nodes;
  double tsp_sum = 0, greedy_sum = 0;
  for (const StrategyRow* r : rows) {
    tsp_sum += r->tspRatio(), greedy_sum += r->greedyRatio();
    s.tsp_max = std::max(s.tsp_max, r->tspRatio());
    s.greedy_max = std::max(s.greedy_max, r->greedyRatio());
    s.tsp_within += r->tspRatio() <= kWithinRatio;
    s.greedy_within += r->greedyRatio() <= kWithinRatio;
  }
  const double n = static_cast<double>(rows.size());
  s.tsp_mean = tsp_sum / n, s.greedy_mean = greedy_sum / n;
  return s;
}

std::string strategyCsv(const std::vector<StrategyRow>& rows) {
  std::ostringstream csv;
  csv << "map,run,start_x,start_y,nodes,tsp_m,greedy_m,best_m,best_is_exact,tsp_ratio,greedy_"
         "ratio\n";
  for (const StrategyRow& r : rows)
    csv << r.map << "," << r.run << "," << fixed(r.start.x, 3) << "," << fixed(r.start.y, 3) << ","
        << r.nodes << "," << fixed(r.tsp, 3) << "," << fixed(r.greedy, 3) << "," << fixed(r.best, 3)
        << "," << (r.exact ? 1 : 0) << "," << fixed(r.tspRatio(), 5) << ","
        << fixed(r.greedyRatio(), 5) << "\n";
  return csv.str();
}

std::string strategyTableText(const std::vector<StrategyRow>& rows,
                              const std::vector<std::string>& maps) {
  std::string text =
      "map                              runs nodes  tsp:mean  max    <=5%   greedy:mean  "
      "max    <=5%\n";
  for (const std::string& map : maps) {
    std::vector<const StrategyRow*> subset;
    for (const StrategyRow& r : rows)
      if (r.map == map) subset.push_back(&r);
    text += summaryLine(map, subset);
  }
  std::vector<const StrategyRow*> all;
  for (const StrategyRow& r : rows) all.push_back(&r);
  return text + summaryLine("all", all);
}

std::vector<std::string> strategyOutputFiles() {
  return {"strategy.csv", "strategy.png"};
}

void writeStrategyOutputs(const std::vector<StrategyRow>& rows, const OutputDirectory& out) {
  out.writeText("strategy.csv", strategyCsv(rows));
  RatioPlotSeries tsp{"tsp", {}}, greedy{"greedy", {}};
  for (const StrategyRow& r : rows)
    tsp.y.push_back(r.tspRatio()), greedy.y.push_back(r.greedyRatio());
  writeRatioPlot({tsp, greedy}, "route length / best found, per start (maps in order)",
                 "start (all maps)", "ratio to best", kWithinRatio,
                 out.temporaryPath("strategy.png"));
  out.commit("strategy.png");
}

}  // namespace marblebot::eval
