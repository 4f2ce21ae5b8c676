#pragma once
// `marblebot eval fuzzy`: journal A7 redone (issue #4). N runs x M sim-minutes of fuzzy
// avoidance alone on each map, for each rule base, from seeded random start poses:
// collisions, minimum and 5th-percentile clearance (the distance field at the true pose minus
// the robot's radius), mean speed, time stuck (moved < 0.2 m in the last 10 s), share of the
// reachable free area covered (within 1 m of the true path), share of scans escaping.
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "marblebot/core/config.h"
#include "marblebot/core/pose.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/map/occupancy_grid.h"
#include "marblebot/map/raster.h"
#include "marblebot/report/output_directory.h"

namespace marblebot::eval {

struct FuzzyExperimentOptions {
  int runs = 20;           ///< runs per map and rule base
  double minutes = 10.0;   ///< sim minutes per run
  std::uint64_t seed = 1;  ///< base seed; each run's seed derives from it, the map and the run
  /// Set by Ctrl-C: the run in progress stops at the next tick and is dropped with its map and
  /// rule base (results.completed false); the finished rows are kept.
  const std::atomic<bool>* stop_requested = nullptr;
  void validate() const;
};

/// A map prepared for the experiment: its reachable region and the random start cells.
struct FuzzyArena {
  std::string name;  ///< as given (the map's path)
  LoadedMap map;
  DistanceField field;
  FreeRegions regions;
  std::vector<std::size_t> start_cells;  ///< free cells with clearance >= the start clearance
  int reachable_cells = 0;
};
/// Throws InputError when the robot fits nowhere or no place has the start clearance.
FuzzyArena makeFuzzyArena(std::string name, LoadedMap map, const Config& config);

struct FuzzyRun {
  int collisions = 0;
  double min_clearance_m = 0.0;
  std::vector<float> clearances;  ///< per tick
  double mean_speed_m_s = 0.0;
  double stuck_share = 0.0;
  double coverage_share = 0.0;
  double escaping_share = 0.0;
  Pose2 start;
};
/// Run `run` (0-based) of a rule base (an FLL path) on an arena.
FuzzyRun runFuzzyOnce(const FuzzyArena& arena, Config config, const std::string& rules_file,
                      int run, const FuzzyExperimentOptions& options);

struct FuzzyAggregate {
  std::string map, rules;  ///< short names (file stems)
  int runs = 0, collisions = 0, runs_with_collision = 0;
  double min_clearance = 0, p5_clearance = 0, mean_speed = 0, stuck = 0, max_stuck = 0,
         coverage = 0, escaping = 0;
};

struct FuzzyResults {
  std::vector<FuzzyAggregate> table;  ///< one row per map and rule base
  std::string runs_csv;               ///< fuzzy_runs.csv
  bool completed = true;              ///< false: stopped early
};
/// Every map x rule base x run; `progress` after each map and rule base.
FuzzyResults runFuzzyExperiment(const std::vector<FuzzyArena>& arenas,
                                const std::vector<std::string>& rule_names,
                                const std::vector<std::string>& rule_files, const Config& config,
                                const FuzzyExperimentOptions& options,
                                const std::function<void(const FuzzyAggregate&)>& progress = {});

/// The table as fuzzy_summary.csv and as the text table printed by the command.
std::string fuzzySummaryCsv(const std::vector<FuzzyAggregate>& table, double minutes,
                            double max_speed_m_s);
std::string fuzzyTableText(const std::vector<FuzzyAggregate>& table, double max_speed_m_s);
std::vector<std::string> fuzzyOutputFiles();
/// fuzzy_runs.csv, fuzzy_summary.csv and fuzzy.png.
void writeFuzzyOutputs(const FuzzyResults& results, const FuzzyExperimentOptions& options,
                       double max_speed_m_s, const OutputDirectory& out);

}  // namespace marblebot::eval
