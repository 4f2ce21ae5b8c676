#pragma once
// `marblebot openloop`: a script of timed turn / move commands (the seed's ChangeDirection /
// ChangeSpeed, on sim time) played open loop, and per command what was commanded against what
// the robot achieved on ground truth (issue #4).
#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "marblebot/control/open_loop.h"
#include "marblebot/core/config.h"
#include "marblebot/map/occupancy_grid.h"
#include "marblebot/report/output_directory.h"

namespace marblebot::eval {

/// The script's commands planned with `shape`. An infeasible command throws InputError naming
/// `script` and the command, unless allow_infeasible (then it is run clamped and a line about
/// it is appended to `warnings`).
std::vector<CommandProfile> planOpenLoopScript(const std::vector<TimedCommand>& commands,
                                               const Config& config, ProfileShape shape,
                                               bool allow_infeasible, const std::string& script,
                                               std::vector<std::string>& warnings);

class OpenLoopDrive {
 public:
  /// Builds the world and the controller (InputError if commands of one kind overlap).
  OpenLoopDrive(const LoadedMap& map, const Config& config, const Pose2& start,
                std::vector<CommandProfile> profiles);
  ~OpenLoopDrive();
  /// Writes trajectory.csv into `out` while the drive goes; call before run(). Without it the
  /// rows are kept and written by writeOutputs.
  void streamInto(const OutputDirectory& out);
  /// Plays the script and settles; returns the exit reason ("time_limit" or "interrupted").
  std::string run(const std::atomic<bool>* stop_requested = nullptr);
  /// False when run() was interrupted.
  bool completed() const;
  /// commands.csv's rows (without the header), one per command.
  std::string commandRows() const;
  /// Commands within tolerance at their end and settled (1% or 1 deg / 2 cm).
  int withinTolerance() const;
  static std::vector<std::string> outputFiles();
  /// summary.json, commands.csv, trajectory.csv, overview.png, config.yaml.
  void writeOutputs(const std::string& script, const std::string& shape,
                    const OutputDirectory& out) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace marblebot::eval
