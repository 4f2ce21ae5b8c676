#pragma once
// `marblebot eval control`: journal A2 redone (issue #4). A grid of turns and moves over a
// range of durations, each run in an empty 50 x 50 m world from rest, for the shaped profile
// and for the seed's naive constant-velocity command, with the default config (each seed has
// its own true wheel radii and track: errors the open-loop controller cannot know) and with
// those errors set to 0. The achieved amount comes from ground truth at the command's end and
// control.settle_s later.
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "marblebot/control/open_loop.h"
#include "marblebot/core/config.h"
#include "marblebot/map/occupancy_grid.h"
#include "marblebot/report/output_directory.h"

namespace marblebot::eval {

struct ControlExperimentOptions {
  std::vector<double> angles_deg = {10, 45, 80, 90, 180, 360};
  std::vector<double> turn_durations_s = {1, 2, 4, 8};
  std::vector<double> distances_m = {0.5, 2, 6, 20};
  std::vector<double> move_durations_s = {1, 2, 5, 10, 20, 30};
  int seeds = 5;           ///< seeds per request with the default config
  std::uint64_t seed = 1;  ///< first seed
  /// Set by Ctrl-C: the experiment stops after the request being run (results.completed false).
  const std::atomic<bool>* stop_requested = nullptr;
  void validate() const;
};

/// What a command achieved on ground truth (m or deg): at its end and settled.
struct Achieved {
  double at_end = 0.0;
  double final = 0.0;
};
/// One profile played from rest in `world` (an empty walled square), started at its centre.
Achieved runControlProfile(const OccupancyGrid& world, const Config& config,
                           const CommandProfile& profile);
/// The empty 50 x 50 m walled world of the experiment (0.1 m cells).
OccupancyGrid emptyControlWorld();

/// A request's tolerance: 1% of the amount, at least 1 deg or 2 cm.
double controlTolerance(const TimedCommand& command);

struct ControlRow {
  TimedCommand command;
  ProfileShape shape = ProfileShape::kShaped;
  std::string wheels;  ///< "default" or "ideal"
  bool feasible = true;
  int runs = 0, within = 0;
  double mean_abs_end = 0, max_abs_end = 0, mean_abs_final = 0, max_abs_final = 0;
  double tolerance = 0;
  /// Default wheels only: misses split by cause. A miss is the wheel error's when the same
  /// profile on the nominal robot is within tolerance (the shaping is right); a miss of the
  /// nominal robot is shaping's.
  int missed_wheel = 0, missed_shaping = 0;
  double max_abs_scale_pct = 0;  ///< largest |achieved / achieved on the nominal robot - 1| (%)
};

struct ControlResults {
  std::vector<TimedCommand> grid;  ///< the requests, in order
  std::vector<ControlRow> rows;    ///< per request x shape x wheels
  std::string runs_csv;            ///< control_runs.csv
  bool completed = true;           ///< false: stopped early, rows for part of the grid only
};
ControlResults runControlExperiment(const Config& config, const ControlExperimentOptions& options);

/// control_summary.csv; the text table (its header, with the rows when `with_rows`); the
/// totals and the wheel-error lines.
std::string controlSummaryCsv(const ControlResults& results);
std::string controlTableText(const ControlResults& results, bool with_rows);
std::string controlTotalsText(const ControlResults& results, const Config& config);
std::vector<std::string> controlOutputFiles();
/// control_runs.csv, control_summary.csv, control.png.
void writeControlOutputs(const ControlResults& results, const OutputDirectory& out);

}  // namespace marblebot::eval
