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
//
// Scene objects (issue #19: distractors that are not marbles): boxes (yawed, on the floor),
// vertical cylinders (on the floor) and spheres (resting on the floor) of any BGR colour, shaded
// like the marbles (Lambert, the same light) and intersected exactly per pixel inside the image
// box of each object; every surface (walls, floor, marbles, board, objects) is depth-tested
// against the others per pixel. With no objects a frame is bit-identical to one rendered before
// objects existed (the same code path).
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

/// An object of the scene that is not a marble (the ground truth side: the robot is not told of
/// it). World frame, metres, radians; every object stands or rests on the floor (z = 0).
struct SceneObject {
  enum class Kind {
    kBox,       ///< width_m along its yawed x, depth_m along its y, height_m up
    kCylinder,  ///< vertical: radius_m, height_m
    kSphere,    ///< radius_m, centre radius_m above the floor
  };
  Kind kind = Kind::kBox;
  Point2 position;       ///< floor point below the object's centre (world, m)
  double yaw_rad = 0.0;  ///< box: its x axis from world x, counter-clockwise
  double width_m = 0.5, depth_m = 0.5, height_m = 0.5;  ///< box sides; cylinder: height_m
  double radius_m = 0.25;                               ///< cylinder and sphere
  std::array<std::uint8_t, 3> bgr{40, 40, 220};         ///< albedo (B, G, R), 0..255

  static SceneObject box(Point2 at, double width_m, double depth_m, double height_m, double yaw_rad,
                         std::array<std::uint8_t, 3> bgr);
  static SceneObject cylinder(Point2 at, double radius_m, double height_m,
                              std::array<std::uint8_t, 3> bgr);
  static SceneObject sphere(Point2 at, double radius_m, std::array<std::uint8_t, 3> bgr);
  /// Finite position, sizes > 0 (yaw finite): objects that are not are skipped when rendering.
  bool isValid() const;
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

  /// The same three, with scene objects drawn too (occluding and occluded per pixel). Invalid
  /// objects (SceneObject::isValid false) are skipped. An empty `objects` gives exactly the
  /// frame of the overload without them.
  CameraImage render(const Pose2& robot, const std::vector<Point2>& marbles,
                     const std::vector<SceneObject>& objects, RandomStream* noise = nullptr) const;
  CameraImage render(const Pose2& robot, const std::vector<Marble>& marbles,
                     const std::vector<SceneObject>& objects, RandomStream* noise = nullptr) const;
  CameraImage renderFrom(const CameraPose& camera, const std::vector<Point2>& marbles,
                         const std::optional<CheckerboardTarget>& board,
                         const std::vector<SceneObject>& objects,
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
