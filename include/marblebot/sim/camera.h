#pragma once
// Software renderer of the robot camera (ground truth side: it renders the true world).
//
// Scene: floor (z = 0), the map's non-free cells extruded to camera.wall_height_m, marbles as
// Lambert-shaded spheres resting on the floor, a plain sky, and optionally a planar
// checkerboard (for calibration). Camera: OpenCV pinhole model with Brown distortion
// (k1, k2, p1, p2, k3) applied in focal-normalised coordinates, exactly as cv::projectPoints.
// Each pixel centre (integer coordinates, as OpenCV) is sampled once along its ray, which is
// precomputed once through the inverse of the distortion (Newton iteration to 1e-12).
//
// Frames: camera x right, y down, z forward (OpenCV); robot x forward, y left, z up; the camera
// sits at (mount_x_m, 0, mount_height_m) in the robot frame, pitched down by pitch_rad.
// Walls: first non-free cell along each ray's horizontal direction, found by a grid traversal
// per azimuth bin (one per image column), so wall edges are exact to about 1 px; marbles
// and the checkerboard are intersected exactly per pixel.
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>
#include "marblebot/sim/simulator_side.h"

#include "marblebot/core/config.h"
#include "marblebot/core/pose.h"
#include "marblebot/core/random.h"
#include "marblebot/map/occupancy_grid.h"

namespace marblebot {

struct Marble;

/// An 8-bit BGR image, row-major, 3 bytes per pixel, no padding.
struct CameraImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> bgr;
};

/// A planar checkerboard in the world: `origin` is its first inner corner (world m), `x_axis`
/// and `y_axis` unit vectors along the rows and columns of squares; squares of `square_m`.
/// It has (inner_cols + 1) x (inner_rows + 1) squares, and a white border of one square.
struct CheckerboardTarget {
  std::array<double, 3> origin{};
  std::array<double, 3> x_axis{1, 0, 0};
  std::array<double, 3> y_axis{0, 0, -1};
  double square_m = 0.1;
  int inner_cols = 8;
  int inner_rows = 6;
  /// World position of inner corner (i, j), i along x_axis (cols), j along y_axis (rows).
  std::array<double, 3> corner(int i, int j) const {
    return {origin[0] + square_m * (i * x_axis[0] + j * y_axis[0]),
            origin[1] + square_m * (i * x_axis[1] + j * y_axis[1]),
            origin[2] + square_m * (i * x_axis[2] + j * y_axis[2])};
  }
};

/// Camera pose in the world: optical centre (m) and rotation camera -> world (row-major 3x3,
/// columns are the camera's x, y, z axes in world coordinates).
struct CameraPose {
  std::array<double, 3> position{};
  std::array<double, 9> rotation{};
};

/// Camera pose of a robot at `robot` (world) with the config's mounting.
CameraPose cameraPoseOf(const Pose2& robot, const CameraConfig& config);
/// fx = fy = width / (2 tan(hfov / 2)) (px).
double focalLengthPx(const CameraConfig& config);

class CameraRenderer {
 public:
  /// Throws InputError when the config cannot be rendered (camera not below the wall height,
  /// sizes out of range). marble_radius_m: sphere radius (seed 0.5 m).
  CameraRenderer(const OccupancyGrid& grid, const CameraConfig& config,
                 double marble_radius_m = 0.5);
  ~CameraRenderer();
  CameraRenderer(const CameraRenderer&) = delete;
  CameraRenderer& operator=(const CameraRenderer&) = delete;

  /// One frame seen from a robot at `robot` (world pose) with marbles centred above the given
  /// floor points. `noise` (optional) adds Gaussian pixel noise of config.noise_stddev per
  /// channel (drawn from a quantile table seeded by `noise`, rounded to whole grey levels).
  /// A non-finite pose throws InputError; non-finite marble positions are skipped.
  CameraImage render(const Pose2& robot, const std::vector<Point2>& marbles,
                     RandomStream* noise = nullptr) const;
  /// Same, skipping collected marbles.
  CameraImage render(const Pose2& robot, const std::vector<Marble>& marbles,
                     RandomStream* noise = nullptr) const;
  /// Same from an arbitrary camera pose, with an optional checkerboard (calibration).
  CameraImage renderFrom(const CameraPose& camera, const std::vector<Point2>& marbles,
                         const std::optional<CheckerboardTarget>& board,
                         RandomStream* noise = nullptr) const;

  const CameraConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Writes a frame as PNG (atomic writes are the caller's business). Throws InputError naming
/// the path when it cannot be written.
void writeCameraImagePng(const CameraImage& image, const std::string& path);

}  // namespace marblebot
