#pragma once
// `marblebot run`: the mission (or the reactive wander) driven by an episode
// (runner/episode.h), with the trajectory, the run's metrics, the CARMEN log, the live view and
// the progress line watching it, and every output file of DESIGN.md written at the end.
#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "marblebot/core/config.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/map/occupancy_grid.h"
#include "marblebot/mission/mission.h"
#include "marblebot/report/run_report.h"
#include "marblebot/runner/episode.h"

namespace marblebot {

class OutputDirectory;

/// What drives the robot: the mission (issue #8) or the reactive wander (no route).
struct BehaviourRequest {
  bool mission = true;
  MissionOptions options;
};

struct RunRequest {
  Config config;
  BehaviourRequest behaviour;
  std::string video_path;  ///< if set: map view and camera view side by side, as MP4
  bool gui = false;        ///< the same view live in a window (the app checks for a display)
  const LoadedMap* map = nullptr;
  const DistanceField* field = nullptr;  ///< the map's distance field, if made already
  Pose2 start;
  std::string out_dir;
  LocalizationMode localization = LocalizationMode::kOdometry;
  std::vector<std::pair<std::string, std::string>> modules;  ///< recorded in summary.json
  std::vector<std::string> command;  ///< the argument list that remakes this run (summary.json)
  std::string carmen_log_path;       ///< if set: odometry and scans as CARMEN ROBOTLASER1 lines
  bool show_progress = false;        ///< progress line on stderr
  const std::atomic<bool>* stop_requested = nullptr;  ///< set by Ctrl-C
  bool global_localization = false;  ///< pf: the filter starts uniform over free space
  /// More observers (an experiment's), called after the run's own; not owned.
  std::vector<TickObserver*> observers;
  /// Writes an experiment's own files into the run's folder after the run's files and before
  /// summary.json (the marker of a finished run).
  std::function<void(const Episode&, const OutputDirectory&)> write_extra_outputs;
};

struct RunOutcome {
  bool completed = false;
  std::string exit_reason;
  RunSummary summary;
};

/// Checks that the robot fits somewhere on the map; throws InputError naming the map.
void checkMapFitsRobot(const LoadedMap& map, const DistanceField& field, double robot_radius_m);

/// Estimates what the config's size-setting keys would allocate on this map (the route's
/// geodesic grid, rooms.geodesic_cell_m; the global search's shortlist,
/// localization.max_particles x global_shortlist_factor) and throws InputError naming the key,
/// its value, the estimate and the limit (kMemoryBudgetBytes) when it would not fit: up front,
/// instead of running out of memory minutes later.
void checkMemoryBudget(const Config& config, const LoadedMap& map);
inline constexpr double kMemoryBudgetBytes = 4.0 * 1024 * 1024 * 1024;

/// The start pose: the one given, else the map's YAML start, else defaultStartPose. Throws
/// InputError if it is outside the map or closer to a wall than the robot's radius.
Pose2 chooseStartPose(const std::optional<Pose2>& requested, const LoadedMap& map,
                      const DistanceField& field, double robot_radius_m);

/// Runs until the time limit or a stop request, then writes every output file into
/// request.out_dir (summary.json last). Throws RunError on a failure at run time.
RunOutcome runMission(const RunRequest& request);

}  // namespace marblebot
