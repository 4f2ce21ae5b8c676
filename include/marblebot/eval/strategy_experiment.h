#pragma once
// `marblebot eval strategy`: the seed's journal A1 (route strategy from 10 start positions,
// "successful" 9 of 10) redone over N seeded start positions on several maps: route length of
// tsp and greedy, ratio to the best tour found (Held-Karp where it can run, else a long
// iterated local search, and both strategies), share of starts within 5% of best. Outputs:
// strategy.csv and strategy.png; the table is printed.
#include <cstdint>
#include <string>
#include <vector>

#include "marblebot/core/config.h"
#include "marblebot/core/pose.h"
#include "marblebot/map/occupancy_grid.h"
#include "marblebot/report/output_directory.h"

namespace marblebot::eval {

struct StrategyExperimentOptions {
  int runs = 10;                   ///< start positions per map, [1, 10000]
  std::uint64_t seed = 1;          ///< of the start positions and the tsp restarts
  int reference_iterations = 200;  ///< iterated local search steps of the best-found reference
  void validate() const;           ///< InputError naming --runs
};

/// One start on one map: the route lengths (m) of each strategy and the best found.
struct StrategyRow {
  std::string map;
  int run = 0;
  Point2 start{};
  int nodes = 0;
  double tsp = 0, greedy = 0, best = 0;
  bool exact = false;  ///< best is Held-Karp's optimum
  double tspRatio() const { return tsp / best; }
  double greedyRatio() const { return greedy / best; }
};

/// Every start of one map (`name` as given), decomposed from the map's start pose.
std::vector<StrategyRow> runStrategyOnMap(const std::string& name, const LoadedMap& map,
                                          const Config& config,
                                          const StrategyExperimentOptions& options);

/// Ratios to the best over a set of rows.
struct StrategySummary {
  std::size_t runs = 0;
  int nodes = 0;  ///< of the first row (0 when none)
  double tsp_mean = 0, tsp_max = 0, greedy_mean = 0, greedy_max = 0;
  int tsp_within = 0, greedy_within = 0;  ///< starts with ratio <= 1.05
};
StrategySummary summarizeStrategy(const std::vector<const StrategyRow*>& rows);

std::string strategyCsv(const std::vector<StrategyRow>& rows);
/// One line per map (in `maps` order), then "all".
std::string strategyTableText(const std::vector<StrategyRow>& rows,
                              const std::vector<std::string>& maps);
std::vector<std::string> strategyOutputFiles();
/// strategy.csv and strategy.png (the ratio per start, maps in order).
void writeStrategyOutputs(const std::vector<StrategyRow>& rows, const OutputDirectory& out);

}  // namespace marblebot::eval
