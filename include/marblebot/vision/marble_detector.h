#pragma once
// Marble detection and localisation from one camera frame (robot stack: pixels only).
//
// Pipeline (seed section 7, redone): a marble-colour contrast image (projection of each pixel's
// chroma onto the known marble chroma: low-chroma floor, walls and sky give ~0), undistorted
// with maps built once (cv::initUndistortRectifyMap + cv::remap, new camera matrix = K), Gaussian
// blur, cv::HoughCircles (HOUGH_GRADIENT by default), a colour check per candidate, then a
// sub-pixel refinement: the limb is located on radial profiles (half-level crossings) and its
// rays are fitted with the exact cone of a sphere seen by a pinhole camera: limb rays r satisfy
// a . r = cos(beta) with a the centre direction, beta the half-angle subtended, so w = a / cos
// beta solves the linear least squares w . r_i = 1. This handles the off-axis ellipse exactly.
// Range = R / sin(beta) (not f d / r, the small-angle shortcut of the seed's eq. 13-14).
//
// Not every red circle is a marble (issue #19: red boxes and cylinders, spheres of another
// colour or size). A candidate that passes the colour share must also pass, in this order:
//  - hue and saturation: the mean colour of its pixels that have the marble contrast (read from
//    the frame, so the blur mixes nothing in) must have the marble's hue (the angle between the
//    chromas, colour minus grey level, within vision.max_hue_difference_rad; a gain scales the
//    chroma and an offset adds grey, neither turns it) and at least
//    vision.min_saturation_fraction of its saturation (chroma length over grey level);
// The two below only with vision.check_shape_and_ground (off by default: in the clean world
// they also drop a few true views, two marbles overlapping in the image or a limb cut by a
// wall's edge, and clean runs must stay as they were):
//  - shape: the RMS residual of the limb's cone fit within vision.max_limb_rms_fraction of the
//    fitted half-angle plus vision.limb_rms_floor_px (a square's outline fitted with a circle
//    leaves about 10 %, a marble's about 0.4 %, 99 % of views under 1.2 %, measured on realistic
//    frames; an occluded limb's points off the circle are outliers of the fit);
//  - size against the ground: a marble of the known radius R rests on the floor, so the centre
//    the fit gives (range R / sin(beta) along the cone's axis, from the camera's height and
//    pitch) must be R above the floor, within vision.max_centre_height_error_fraction of R.
//    A sphere of radius k R on the floor reads as h + (k R - h) / k (camera height h): 0.7 m
//    instead of 0.5 m for k = 2 at h = 0.4 m; a box's or cylinder's best circle is tied to
//    neither.
// Each rejection is counted in DetectionResult.
//
// Cost is bounded on any frame: frames with more than vision.max_edge_pixels Canny edges give
// no detections (status kTooTextured), and at most vision.max_circles candidates are refined.
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "marblebot/core/config.h"
#include "marblebot/core/pose.h"

namespace marblebot {

/// A view of an 8-bit BGR frame (row-major, 3 bytes per pixel, no padding).
struct BgrImageView {
  const std::uint8_t* data = nullptr;
  int width = 0;
  int height = 0;
};

struct MarbleDetection {
  // Raw HoughCircles result, undistorted image (px; pixel centres at integer coordinates).
  double hough_u_px = 0, hough_v_px = 0, hough_radius_px = 0;
  // Refined: image of the sphere centre's ray (cone axis) in the undistorted image, and the
  // "equivalent on-axis radius" f tan(beta) (px).
  double centre_u_px = 0, centre_v_px = 0, radius_px = 0;
  double half_angle_rad = 0;  ///< beta, half the angle the sphere subtends
  double range_m = 0;         ///< optical centre to sphere centre (m)
  double bearing_rad = 0;     ///< azimuth of the centre in the robot frame, CCW from forward
  double elevation_rad = 0;   ///< up positive, robot frame
  std::array<double, 3> position_robot{};  ///< sphere centre in the robot frame (m)
  double colour_fraction = 0;              ///< of pixels inside the circle with the marble colour
  int limb_points = 0;                     ///< inliers of the cone fit
  double fit_rms_rad = 0;                  ///< RMS angular residual of the cone fit
  double hue_difference_rad = 0;   ///< chroma angle of the coloured pixels from the marble's
  double saturation_fraction = 0;  ///< their saturation over the marble colour's
};

enum class DetectionStatus { kOk, kEmptyImage, kWrongSize, kTooTextured };
const char* toString(DetectionStatus status);

struct DetectionResult {
  DetectionStatus status = DetectionStatus::kOk;
  std::vector<MarbleDetection> marbles;
  int hough_candidates = 0;
  /// Canny edge pixels of the blurred contrast image, or the bound that decided the frame
  /// without running Canny: the count of hysteresis seeds (a lower bound) when rejected as too
  /// textured, the count of suppression survivors above the low threshold (an upper bound) when
  /// accepted.
  int edge_pixels = 0;
  /// Candidates dropped by the tests against distractors (the header's essay): hue or
  /// saturation, the limb's shape, the centre's height above the floor.
  int rejected_colour = 0, rejected_shape = 0, rejected_ground = 0;
};

class MarbleDetector {
 public:
  /// Validates the configs (InputError naming the key) and builds the undistortion maps once.
  MarbleDetector(const CameraConfig& camera, const VisionConfig& vision);
  ~MarbleDetector();
  MarbleDetector(const MarbleDetector&) = delete;
  MarbleDetector& operator=(const MarbleDetector&) = delete;

  /// Detects marbles in one frame. A null/empty frame or one of the wrong size gives no
  /// detections and the status says why; never throws on image content.
  DetectionResult detect(const BgrImageView& frame) const;

  /// World position of a detection's centre on the floor plane (x, y) from a robot pose
  /// estimate (world). NaN pose -> NaN position.
  static Point2 worldPosition(const MarbleDetection& detection, const Pose2& robot);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A world point projected with cv::projectPoints (same K and distortion as the camera).
struct ProjectedPoint {
  double u_px = 0, v_px = 0;
  bool in_front = false;  ///< in front of the camera and inside the distortion's valid range
  bool in_view = false;   ///< in_front and inside the image
};

/// Projects world points (m) seen from a robot at `robot` with the camera's mounting.
std::vector<ProjectedPoint> projectWorldPoints(const CameraConfig& camera, const Pose2& robot,
                                               const std::vector<std::array<double, 3>>& points);

/// Camera -> world rotation (row-major, columns = camera axes) and optical centre of a robot.
void cameraExtrinsics(const CameraConfig& camera, const Pose2& robot,
                      std::array<double, 9>& rotation, std::array<double, 3>& position);

}  // namespace marblebot
