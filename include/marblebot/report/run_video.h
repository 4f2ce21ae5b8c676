#pragma once
// The live view of a run (--video, --gui): the map view (map, true and estimated robot,
// particles, lidar returns placed from the estimate, the path being followed, marbles true and
// mapped) beside the camera view with the frame's detections. Reports may read ground truth.
// No OpenCV types here.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "marblebot/core/pose.h"
#include "marblebot/map/occupancy_grid.h"

namespace marblebot {

struct LiveViewContent {
  double t_s = 0.0;
  Pose2 truth;
  Pose2 estimate;
  const std::vector<Pose2>* particles = nullptr;
  const std::vector<Point2>* lidar_points = nullptr;  ///< world m
  const std::vector<Point2>* path = nullptr;
  const std::vector<Point2>* true_marbles = nullptr;  ///< not yet collected
  const std::vector<Point2>* mapped_marbles = nullptr;
  /// Last camera frame (BGR, row-major, no padding); null before the first.
  const std::uint8_t* camera_bgr = nullptr;
  int camera_width = 0, camera_height = 0;
  const std::vector<std::array<double, 3>>* detections = nullptr;  ///< (u, v, radius) px
  std::string caption;
};

class LiveView {
 public:
  /// video_path: MP4 written there ('mp4v'), empty for none; window: show each frame in a
  /// window too (the caller has checked that a display exists). fps: playback rate.
  LiveView(const OccupancyGrid& grid, double marble_radius_m, double robot_radius_m,
           const std::string& video_path, bool window, double fps);
  ~LiveView();
  LiveView(const LiveView&) = delete;
  LiveView& operator=(const LiveView&) = delete;
  void add(const LiveViewContent& content);
  /// Finishes the file (the caller then moves it into place). Throws RunError if writing failed.
  void close();
  int frames() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// True when a window can be opened: DISPLAY names a reachable X server socket, or
/// WAYLAND_DISPLAY is set. (OpenCV's Qt backend aborts without one, so check first.)
bool displayAvailable(std::string& why_not);

}  // namespace marblebot
