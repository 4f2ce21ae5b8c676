#pragma once
// `marblebot localize` (issue #19, item 3): a CARMEN log replayed through the particle filter
// against a map, scored against a reference trajectory when there is one: the log's TRUEPOS
// lines, or a TUM file (a run's groundtruth.tum, or its estimate.tum to check that a replay
// reproduces the run's own filter). Evaluation: the reference never reaches the filter.
#include <istream>
#include <optional>
#include <string>
#include <vector>

#include "marblebot/core/pose.h"
#include "marblebot/localization/carmen_log.h"
#include "marblebot/localization/log_replay.h"
#include "marblebot/map/occupancy_grid.h"
#include "marblebot/report/output_directory.h"

namespace marblebot::eval {

struct TimedPose {
  double t_s = 0.0;
  Pose2 pose;
};

/// A TUM trajectory (timestamp tx ty tz qx qy qz qw per line, # comments): the planar pose,
/// heading from the quaternion's yaw. Throws InputError naming `source` and the line.
std::vector<TimedPose> readTumTrajectory(std::istream& in, const std::string& source);

/// The reference pose of each replay step: the record's TRUEPOS if any, else the `tum` sample
/// nearest in time within `tolerance_s`, else none.
std::vector<std::optional<Pose2>> referencePoses(const std::vector<CarmenScanRecord>& records,
                                                 const std::vector<TimedPose>& tum,
                                                 double tolerance_s);

struct LogErrors {
  int matched = 0;  ///< steps with a reference pose
  double rmse_m = 0.0, p95_m = 0.0, max_m = 0.0, heading_rmse_deg = 0.0;
};
/// Position and heading error of the estimates against the references (steps without one are
/// left out).
LogErrors logErrors(const LogReplay& replay, const std::vector<std::optional<Pose2>>& reference);

struct LocalizeReport {
  std::string log, map, reference;  ///< paths as given ("" when no reference)
  std::uint64_t seed = 0;
  bool global = false;
  const LogReplay* replay = nullptr;
  const std::vector<std::optional<Pose2>>* reference_poses = nullptr;
  std::optional<LogErrors> errors;
};
std::vector<std::string> localizeOutputFiles();
/// summary.json, estimate.tum (one row per scan) and localize.png (the estimate over the map,
/// beside the reference where there is one).
void writeLocalizeOutputs(const LocalizeReport& report, const OccupancyGrid& grid, int max_px,
                          const OutputDirectory& out);
/// One line for the terminal.
std::string localizeSummaryLine(const LocalizeReport& report);

}  // namespace marblebot::eval
