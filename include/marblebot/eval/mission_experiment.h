#pragma once
// `marblebot eval mission` (issue #8): the whole mission over seeds and maps, with all modules
// on and with each module off or swapped: marbles mapped (within 0.3 m) and collected, their
// position error, collisions, distance, sim time, real-time factor. Each run keeps its own
// outputs under runs/ of the output folder. Each run is `marblebot run` in a process of its own
// (src/app/eval_mission_command.cpp, as a sweep); this library holds the variants, the
// aggregation and the tables. Issue #18: each run's efficiency against the oracle tour
// (summary.json's efficiency section, from ground truth by evaluation), per run and as medians.
#include <cstdint>
#include <string>
#include <vector>

#include "marblebot/core/config.h"
#include "marblebot/map/occupancy_grid.h"
#include "marblebot/report/output_directory.h"
#include "marblebot/report/run_report.h"
#include "marblebot/runner/run.h"

namespace marblebot::eval {

/// One module setting or strategy change away from the defaults ("all-on": none).
struct MissionVariant {
  std::string name;
  std::vector<std::string> args;  ///< `marblebot run` options; empty for all-on
};
/// all-on (the defaults), each module off or swapped, --marbles-known, each of issue #18's
/// strategy changes on alone, and all of them on (issue-18, issue-18-known).
const std::vector<MissionVariant>& knownMissionVariants();
/// "all", or names of known variants; throws InputError naming the unknown one.
std::vector<MissionVariant> chooseMissionVariants(const std::vector<std::string>& names);

struct MissionExperimentOptions {
  int runs = 10;           ///< seeds per map and variant
  std::uint64_t seed = 1;  ///< seed of the first run (then +1 per run)
  void validate() const;
};

struct MissionRunRow {
  std::string map, variant;
  std::uint64_t seed = 0;
  RunSummary summary;
};

struct MissionAggregate {
  std::string map, variant;
  int runs = 0, completed = 0, mission_complete = 0, collisions = 0, runs_with_collision = 0;
  double marbles = 0, mapped_03 = 0, collected = 0, error_sum = 0;
  int error_runs = 0;
  double distance = 0, sim_time = 0, wall_time = 0, max_sim_time = 0;
  /// Per run, for the medians: sim time, and the efficiency against the oracle tour (NaN
  /// where a run's summary has none).
  std::vector<double> sim_times, distance_over_oracle, time_over_oracle, spl, last_marble_s;
  /// The realistic world's closed doors: in all, seen by the lidar (RunSummary::kDoorSeenScans),
  /// found by the mission, within the robot's reach (RunSummary::kDoorReachM) and handled with an
  /// event (RunSummary::ClosedDoorRecord::handled; all 0 in the clean world).
  int closed_doors = 0, closed_doors_seen = 0, closed_doors_found = 0;
  int closed_doors_reachable = 0, closed_doors_handled = 0;
  void add(const RunSummary& s);
};

struct MissionResults {
  std::vector<MissionRunRow> runs;
  std::vector<MissionAggregate> table;  ///< per map and variant
  bool completed = true;                ///< false: stopped early
};

std::string missionRunsCsv(const std::vector<MissionRunRow>& runs);
std::string missionSummaryCsv(const std::vector<MissionAggregate>& table);
std::string missionTableText(const std::vector<MissionAggregate>& table);
/// One line on a run, for progress.
std::string missionRunLine(const MissionRunRow& row);
std::vector<std::string> missionOutputFiles();
/// mission_runs.csv, mission_summary.csv, mission.png.
void writeMissionOutputs(const MissionResults& results, const MissionExperimentOptions& options,
                         const OutputDirectory& out);

}  // namespace marblebot::eval
