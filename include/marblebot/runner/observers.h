#pragma once
// Observers of an episode shared by the commands: the trajectory, the run's own metrics, the
// CARMEN log, the live view and the progress line. Evaluation and reports: they may read the
// simulator's ground truth.
#include <chrono>
#include <cstdint>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "marblebot/core/sensors.h"
#include "marblebot/report/output_directory.h"
#include "marblebot/report/run_report.h"
#include "marblebot/runner/episode.h"
#include "marblebot/sim/world_changes.h"

namespace marblebot {

class LiveView;

/// Rows of trajectory.csv and the TUM files: truth, estimate, odometry, true speeds.
class TrajectoryRecorder final : public TickObserver {
 public:
  /// Where the samples fall, every `every` ticks.
  enum class Layout {
    kStartTicksEnd,  ///< t = 0, ticks every, 2 every, ... and the last tick (run)
    kFromFirstTick,  ///< ticks 1, 1 + every, ... (wander, openloop)
  };
  TrajectoryRecorder(std::uint64_t every, Layout layout) : every_(every), layout_(layout) {}
  /// Streams every row to `files` and `path` (either may be null) instead of keeping the rows
  /// in samples(): memory stays flat over long runs. Not owned; they must outlive the run.
  void streamTo(TrajectoryFiles* files, OverviewPath* path);
  /// Ticks between rows for `rate_hz` rows per sim second (at least 1).
  static std::uint64_t everyFor(double rate_hz, double dt_s);
  std::string name() const override { return "record"; }
  void onStart(Episode& episode) override;
  void onTick(Episode& episode, const TickRecord& tick) override;
  void onFinish(Episode& episode) override;
  /// The rows, unless streamed.
  const std::vector<TrajectorySample>& samples() const { return samples_; }
  /// Rows recorded so far (kept or streamed).
  std::uint64_t rows() const { return rows_; }

 private:
  void add(const Episode& episode, double t_s, const Pose2& estimate, const Pose2& odometry);
  std::uint64_t every_;
  Layout layout_;
  std::vector<TrajectorySample> samples_;
  TrajectoryFiles* files_ = nullptr;
  OverviewPath* path_ = nullptr;
  std::uint64_t rows_ = 0;
  double last_t_s_ = 0.0;
  Pose2 last_estimate_, last_odometry_;  ///< of the last tick, for the closing row
};

/// What `run` reports of the drive: distance along the true path, the estimate's error
/// against the truth at every tick, and where each collision began.
class RunMetrics final : public TickObserver {
 public:
  std::string name() const override { return "metrics"; }
  void onStart(Episode& episode) override;
  void onTick(Episode& episode, const TickRecord& tick) override;
  double distanceM() const { return distance_m_; }
  LocalizationStats localization() const { return errors_.stats(); }
  const std::vector<std::pair<double, Point2>>& collisions() const { return collisions_; }

 private:
  Pose2 previous_truth_;
  double distance_m_ = 0.0;
  LocalizationErrorAccumulator errors_;
  std::vector<std::pair<double, Point2>> collisions_;
};

/// The beams of `scan`, taken from `scanner` (world pose, ground truth), that end on the leaf
/// of the closed door `door` of the realistic world: just past the return (3 cm along the beam)
/// lies a cell occupied in `world` and free in `map`, within 0.3 m of the door's middle line
/// (a wall is at most 0.5 m thick). Evaluation only.
int beamsEndingOnLeaf(const LaserScan& scan, const Pose2& scanner, const OccupancyGrid& map,
                      const OccupancyGrid& world, const ClosedDoor& door);

/// The realistic world's closed doors as the robot's lidar saw them (ground truth, for
/// evaluation): per door, the scans on which at least kLeafMinBeams beams ended on its leaf
/// with its middle within max_range_m of the scanner, and the nearest such distance. A door its
/// lidar never saw so could not have been found by the mission: a person or an unmapped box
/// stood between, or the robot never came near (issue #19). Inactive in the clean world.
class ClosedDoorSightings final : public TickObserver {
 public:
  /// As the doorway watch asks of one scan calling a door closed (src/mission/doorway_watch.h,
  /// min_beams).
  static constexpr int kLeafMinBeams = 4;
  struct Sighting {
    int scans = 0;            ///< scans with kLeafMinBeams beams or more on the leaf
    double nearest_m = -1.0;  ///< the scanner's least distance to the middle on those (-1: none)
  };
  /// Keeps a reference to `map` (the map the robot is given).
  ClosedDoorSightings(const OccupancyGrid& map, double max_range_m);
  std::string name() const override { return "door_sightings"; }
  void onStart(Episode& episode) override;
  void onTick(Episode& episode, const TickRecord& tick) override;
  /// One per WorldChanges::closed_doors, in its order (empty in the clean world).
  const std::vector<Sighting>& sightings() const { return sightings_; }

 private:
  const OccupancyGrid& map_;
  double max_range_m_;
  const WorldChanges* world_ = nullptr;
  std::vector<Sighting> sightings_;
};

/// Odometry and scans as CARMEN ROBOTLASER1 lines, written to a unique temporary file beside
/// `path` and moved into place by finish() (report/output_directory.h, SideFile).
class CarmenLogWriter final : public TickObserver {
 public:
  /// Throws InputError when `path` is a folder, a device or any non-regular file, or its
  /// folder cannot be written: before the run starts.
  explicit CarmenLogWriter(std::string path);
  std::string name() const override { return "carmen_log"; }
  void onTick(Episode& episode, const TickRecord& tick) override;
  /// Closes the log and moves it into place; throws RunError when writing failed.
  void finish();

 private:
  SideFile file_;
};

/// The live view (--video, --gui): a frame every interval of sim time.
class LiveViewRecorder final : public TickObserver {
 public:
  LiveViewRecorder(LiveView& view, const CameraConfig& camera, double interval_s)
      : view_(view), camera_(camera), interval_s_(interval_s) {}
  std::string name() const override { return "live_view"; }
  void onTick(Episode& episode, const TickRecord& tick) override;

 private:
  LiveView& view_;
  CameraConfig camera_;
  double interval_s_;
  double next_frame_t_ = 0.0;
  std::optional<LaserScan> last_scan_;
};

/// A progress line on stderr (sim time, real-time factor, collisions, marbles), at most four
/// times a wall second; display only.
class ProgressLine final : public TickObserver {
 public:
  std::string name() const override { return "progress"; }
  void onStart(Episode& episode) override;
  void onTick(Episode& episode, const TickRecord& tick) override;
  void onFinish(Episode& episode) override;

 private:
  void print(const Episode& episode) const;
  std::chrono::steady_clock::time_point start_, last_;
};

/// Marbles collected so far (ground truth).
int collectedMarbles(const Simulator& sim);

}  // namespace marblebot
