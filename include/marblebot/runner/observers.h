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
#include "marblebot/report/run_report.h"
#include "marblebot/runner/episode.h"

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
  /// Ticks between rows for `rate_hz` rows per sim second (at least 1).
  static std::uint64_t everyFor(double rate_hz, double dt_s);
  std::string name() const override { return "record"; }
  void onStart(Episode& episode) override;
  void onTick(Episode& episode, const TickRecord& tick) override;
  void onFinish(Episode& episode) override;
  const std::vector<TrajectorySample>& samples() const { return samples_; }

 private:
  void add(const Episode& episode, double t_s, const Pose2& estimate, const Pose2& odometry);
  std::uint64_t every_;
  Layout layout_;
  std::vector<TrajectorySample> samples_;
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

/// Odometry and scans as CARMEN ROBOTLASER1 lines, written to a temporary name beside `path`
/// and moved into place by finish().
class CarmenLogWriter final : public TickObserver {
 public:
  /// Throws InputError when the file cannot be opened.
  explicit CarmenLogWriter(std::string path);
  std::string name() const override { return "carmen_log"; }
  void onTick(Episode& episode, const TickRecord& tick) override;
  /// Closes the log and moves it into place; throws RunError when writing failed.
  void finish();

 private:
  std::string temporary() const { return path_ + ".partial"; }
  std::string path_;
  std::ofstream out_;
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
