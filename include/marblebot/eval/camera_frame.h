#pragma once
// `marblebot camera`: one camera frame rendered by the simulator from a robot pose with exactly
// the marbles given, and where OpenCV's cv::projectPoints puts each marble's centre with the
// same K and distortion: a check of the renderer against OpenCV's camera model. Outputs:
// frame.png and projections.json.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "marblebot/core/config.h"
#include "marblebot/core/pose.h"
#include "marblebot/map/occupancy_grid.h"
#include "marblebot/report/output_directory.h"
#include "marblebot/sim/camera.h"
#include "marblebot/vision/marble_detector.h"

namespace marblebot::eval {

struct CameraFrame {
  Pose2 pose;                                  ///< the robot's
  CameraImage image;                           ///< with config.camera.noise_stddev noise
  std::vector<std::array<double, 3>> centres;  ///< the marbles' centres (world m)
  std::vector<ProjectedPoint> projected;       ///< one per centre
  std::array<double, 3> camera_position{};     ///< optical centre (world m)
};
/// Renders on `grid` with config's camera and marble radius; pixel noise from stream
/// (seed, "camera").
CameraFrame renderCameraFrame(const OccupancyGrid& grid, const Config& config, const Pose2& pose,
                              const std::vector<Point2>& marbles, std::uint64_t seed);

/// projections.json's text: the camera (K, distortion, pose) and each marble's projection.
std::string projectionsJson(const CameraFrame& frame, const Config& config);
std::vector<std::string> cameraFrameOutputFiles();
/// frame.png and projections.json.
void writeCameraFrameOutputs(const CameraFrame& frame, const Config& config,
                             const OutputDirectory& out);

}  // namespace marblebot::eval
