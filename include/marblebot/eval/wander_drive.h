#pragma once
// `marblebot wander`: fuzzy avoidance alone with no goal (issue #4), or the reactive wander,
// driven for a while; measured on ground truth: collisions, the least clearance (distance
// field at the true pose minus the robot's radius), speed, the share of the reachable free
// area passed within 1 m, and the share of scans spent escaping.
#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "marblebot/core/config.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/map/occupancy_grid.h"
#include "marblebot/report/output_directory.h"
#include "marblebot/report/run_report.h"

namespace marblebot {
class Episode;
}

namespace marblebot::eval {

struct WanderDriveOptions {
  std::string behaviour = "fuzzy";  ///< "fuzzy" (the avoidance) or "reactive" (ReactiveWander)
  double duration_s = 600.0;        ///< sim seconds
  void validate() const;
};

class WanderDrive {
 public:
  /// Builds the world and the behaviour (InputError on a bad rule file or marbles that do
  /// not fit), before any output is touched. config.avoidance.rules_file must be resolved.
  WanderDrive(const LoadedMap& map, const DistanceField& field, const Config& config,
              const Pose2& start, const WanderDriveOptions& options);
  ~WanderDrive();
  /// Writes trajectory.csv into `out` while the drive goes (memory stays flat); without it the
  /// rows are kept and written by writeOutputs. Call before run(); `out` must outlive the drive.
  void streamInto(const OutputDirectory& out);
  /// Drives until the duration is up (or *stop_requested); returns the exit reason
  /// ("time_limit" or "interrupted").
  std::string run(const std::atomic<bool>* stop_requested = nullptr);
  /// False when run() was interrupted.
  bool completed() const;
  /// summary.json, trajectory.csv, overview.png, config.yaml.
  static std::vector<std::string> outputFiles();
  void writeOutputs(const std::string& map_name, const OutputDirectory& out) const;
  /// The closing line of the command.
  std::string closingLine(const std::string& out_dir) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace marblebot::eval
