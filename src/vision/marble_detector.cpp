// Marble detection: see include/marblebot/vision/marble_detector.h.
#include "marblebot/vision/marble_detector.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "marblebot/core/error.h"

namespace marblebot {
namespace {

constexpr int kProfiles = 72;  // radial profiles per candidate

double focalLength(const CameraConfig& c) {
  return c.width_px / (2.0 * std::tan(c.hfov_rad / 2.0));
}

// Camera -> robot rotation, pitch down positive (columns: camera x right, y down, z forward).
std::array<double, 9> mountRotation(double pitch) {
  const double c = std::cos(pitch), s = std::sin(pitch);
  return {0.0, -s, c, -1.0, 0.0, 0.0, 0.0, -c, -s};
}

void requireRange(const std::string& key, double value, double lo, double hi) {
  if (!(value >= lo && value <= hi))
    throw InputError(key + " = " + std::to_string(value) + ": expected in [" + std::to_string(lo) +
                     ", " + std::to_string(hi) + "]");
}

float bilinear(const cv::Mat& img, double u, double v) {
  const int x0 = static_cast<int>(std::floor(u)), y0 = static_cast<int>(std::floor(v));
  if (x0 < 0 || y0 < 0 || x0 + 1 >= img.cols || y0 + 1 >= img.rows) return -1.f;
  const float fx = static_cast<float>(u - x0), fy = static_cast<float>(v - y0);
  const float* r0 = img.ptr<float>(y0);
  const float* r1 = img.ptr<float>(y0 + 1);
  return (1 - fy) * ((1 - fx) * r0[x0] + fx * r0[x0 + 1]) +
         fy * ((1 - fx) * r1[x0] + fx * r1[x0 + 1]);
}

struct ConeFit {
  bool ok = false;
  std::array<double, 3> axis{};
  double half_angle = 0;
  double rms = 0;
  int inliers = 0;
};

// Least squares w . r_i = 1 over unit rays r_i; axis = w / |w|, cos(beta) = 1 / |w|.
ConeFit fitCone(const std::vector<std::array<double, 3>>& rays, std::vector<char>& use) {
  ConeFit fit;
  for (int pass = 0; pass < 3; ++pass) {
    cv::Matx33d a = cv::Matx33d::zeros();
    cv::Vec3d b(0, 0, 0);
    int n = 0;
    for (std::size_t i = 0; i < rays.size(); ++i) {
      if (!use[i]) continue;
      const cv::Vec3d r(rays[i][0], rays[i][1], rays[i][2]);
      a += r * r.t();
      b += r;
      ++n;
    }
    if (n < 8) return fit;
    if (!(std::abs(cv::determinant(a)) > 1e-18)) return fit;
    const cv::Vec3d w = a.solve(b, cv::DECOMP_LU);
    const double norm = cv::norm(w);
    if (!(norm > 1.0)) return fit;
    fit.axis = {w[0] / norm, w[1] / norm, w[2] / norm};
    fit.half_angle = std::acos(1.0 / norm);
    // Angular residuals; drop points beyond 3 robust sigmas (occlusion, image border).
    std::vector<double> residual(rays.size(), 0.0), magnitudes;
    for (std::size_t i = 0; i < rays.size(); ++i) {
      const double c =
          std::clamp(fit.axis[0] * rays[i][0] + fit.axis[1] * rays[i][1] + fit.axis[2] * rays[i][2],
                     -1.0, 1.0);
      residual[i] = std::acos(c) - fit.half_angle;
      if (use[i]) magnitudes.push_back(std::abs(residual[i]));
    }
    std::nth_element(magnitudes.begin(), magnitudes.begin() + magnitudes.size() / 2,
                     magnitudes.end());
    const double sigma = std::max(1.4826 * magnitudes[magnitudes.size() / 2], 1e-5);
    double sum2 = 0;
    int inliers = 0;
    for (std::size_t i = 0; i < rays.size(); ++i) {
      use[i] = use[i] && std::abs(residual[i]) <= 3.0 * sigma;
      if (use[i]) {
        sum2 += residual[i] * residual[i];
        ++inliers;
      }
    }
    fit.inliers = inliers;
    fit.rms = inliers > 0 ? std::sqrt(sum2 / inliers) : 0.0;
  }
  fit.ok = fit.inliers >= 8;
  return fit;
}

// Bounds on the number of pixels cv::Canny(image, low, high) (aperture 3, L1 gradient) marks as
// edges, from one pass of Canny's own first stage on the same Sobel gradients: non-maximum
// suppression along the gradient direction with its tests (OpenCV 4.6 imgproc/src/canny.cpp:
// sectors split at tan 22.5 deg in 15-bit fixed point, magnitude 0 outside the image). A pixel
// kept by that suppression with magnitude > high is a hysteresis seed, hence an edge; every edge
// is kept with magnitude > low: strong <= edges <= weak. One pass (branch-free above the low
// threshold) costs a fraction of Canny's hysteresis on a textured frame, where that blows up
// (DEPENDENCIES.md).
struct EdgeBounds {
  int strong = 0;
  int weak = 0;
};

EdgeBounds cannyEdgeBounds(const cv::Mat& dx, const cv::Mat& dy, int low, int high) {
  const int rows = dx.rows, cols = dx.cols, stride = cols + 2;
  thread_local std::vector<int> magnitude;  // (rows + 2) x (cols + 2), zero border
  magnitude.resize(static_cast<std::size_t>(rows + 2) * stride);
  std::fill_n(magnitude.begin(), stride, 0);
  std::fill_n(magnitude.end() - stride, stride, 0);
  for (int y = 1; y <= rows; ++y) {
    magnitude[static_cast<std::size_t>(y) * stride] = 0;
    magnitude[static_cast<std::size_t>(y) * stride + cols + 1] = 0;
  }
  for (int y = 0; y < rows; ++y) {
    const std::int16_t* gx = dx.ptr<std::int16_t>(y);
    const std::int16_t* gy = dy.ptr<std::int16_t>(y);
    int* m = magnitude.data() + static_cast<std::size_t>(y + 1) * stride + 1;
    for (int x = 0; x < cols; ++x) m[x] = std::abs(gx[x]) + std::abs(gy[x]);
  }
  constexpr int kTg22 = 13573;  // tan(22.5 deg) * 2^15, rounded
  EdgeBounds bounds;
  for (int y = 0; y < rows; ++y) {
    const std::int16_t* gx = dx.ptr<std::int16_t>(y);
    const std::int16_t* gy = dy.ptr<std::int16_t>(y);
    const int* m = magnitude.data() + static_cast<std::size_t>(y + 1) * stride + 1;
    int strong = 0, weak = 0;
    for (int x = 0; x < cols; ++x) {
      const int v = m[x];
      if (v <= low) continue;  // most pixels of a rendered frame: flat background
      const int xs = gx[x], ys = gy[x];
      const int ax = std::abs(xs), ay = std::abs(ys) << 15;
      const int tg22x = ax * kTg22, tg67x = tg22x + (ax << 16);
      const bool horizontal = ay<tg22x, vertical = ay> tg67x;
      const bool diagonal = !horizontal && !vertical;
      // Neighbours along the gradient at x - offset and x + offset; the diagonal tests are
      // strict on both sides, the others only on the first (Canny's tie rule).
      const int offset = horizontal ? 1 : vertical ? stride : stride + ((xs ^ ys) < 0 ? -1 : 1);
      const bool kept = v > m[x - offset] && v >= m[x + offset] + (diagonal ? 1 : 0);
      weak += kept;
      strong += kept && v > high;
    }
    bounds.strong += strong;
    bounds.weak += weak;
  }
  return bounds;
}

}  // namespace

const char* toString(DetectionStatus status) {
  switch (status) {
    case DetectionStatus::kOk:
      return "ok";
    case DetectionStatus::kEmptyImage:
      return "empty_image";
    case DetectionStatus::kWrongSize:
      return "wrong_size";
    case DetectionStatus::kTooTextured:
      return "too_textured";
  }
  return "unknown";
}

struct MarbleDetector::Impl {
  CameraConfig camera;
  VisionConfig vision;
  double f = 0;
  cv::Mat map1, map2;  // undistortion maps (built once)
  cv::Mat valid_mask;  // undistorted pixels that come from inside the frame (eroded)
  std::array<double, 3> chroma_unit{};  // unit marble chroma direction (BGR minus grey)
  std::array<std::array<std::int32_t, 256>, 3> contrast_lut{};  // 256 level unit gain, rounded
  float contrast_gain = 1.f;
  float marble_level = 0.f;      // contrast of the darkest lit marble pixel (shade 0.45)
  double marble_saturation = 0;  // chroma length over grey level of the marble colour
  std::array<double, 9> mount{};

  double rayFromPixel(double u, double v, std::array<double, 3>& ray) const {
    const double x = (u - camera.cx_px) / f, y = (v - camera.cy_px) / f;
    const double n = std::sqrt(x * x + y * y + 1.0);
    ray = {x / n, y / n, 1.0 / n};
    return n;
  }
  /// The marble-colour contrast of each pixel; `max_level` its largest value.
  cv::Mat contrastImage(const BgrImageView& frame, int& max_level) const;
  /// The blurred, undistorted contrast image; none when no pixel of the frame has the marble
  /// colour (then no candidate could pass the colour check: remapping and blurring only
  /// average, so nothing reaches the colour level, and the frame costs one pass).
  std::optional<cv::Mat> preprocess(const BgrImageView& frame) const;
  bool edgesWithinBound(const cv::Mat& blurred8, DetectionResult& result) const;
  double colourFraction(const cv::Mat& blurred, const cv::Vec3f& circle) const;
  /// Hue difference (rad) and saturation share of the frame pixels within 0.7 r of the
  /// candidate's centre that have the marble contrast; false when there are none.
  bool hueAndSaturation(const BgrImageView& frame, const cv::Vec3f& circle, double& hue_difference,
                        double& saturation_fraction) const;
  /// The distractor tests after refinement (shape, then height above the floor); counts the
  /// rejection in `result`.
  bool shapeAndGroundAgree(const MarbleDetection& d, DetectionResult& result) const;
  void addOrMerge(const MarbleDetection& d, std::vector<MarbleDetection>& found) const;
  bool refine(const cv::Mat& contrast, const cv::Vec3f& circle, MarbleDetection& out) const;
};

MarbleDetector::MarbleDetector(const CameraConfig& camera, const VisionConfig& vision)
    : impl_(std::make_unique<Impl>()) {
  requireRange("camera.width_px", camera.width_px, 8, 4096);
  requireRange("camera.height_px", camera.height_px, 8, 4096);
  requireRange("camera.hfov_rad", camera.hfov_rad, 1e-3, 2.5);
  requireRange("vision.min_radius_px", vision.min_radius_px, 1.0, vision.max_radius_px);
  requireRange("vision.marble_radius_m", vision.marble_radius_m, 1e-6, 10.0);
  if (vision.hough_gradient_alt)
    requireRange("vision.accumulator_threshold (gradient_alt)", vision.accumulator_threshold, 1e-6,
                 0.999);  // ALT returns nothing for param2 >= 1 (DEPENDENCIES.md)
  Impl& m = *impl_;
  m.camera = camera;
  m.vision = vision;
  m.f = focalLength(camera);
  m.mount = mountRotation(camera.pitch_rad);
  const cv::Matx33d k(m.f, 0, camera.cx_px, 0, m.f, camera.cy_px, 0, 0, 1);
  const cv::Mat dist =
      (cv::Mat_<double>(1, 5) << camera.k1, camera.k2, camera.p1, camera.p2, camera.k3);
  const cv::Size size(camera.width_px, camera.height_px);
  // Fixed-point maps (CV_16SC2): the fastest remap, 1/32 px interpolation steps.
  cv::initUndistortRectifyMap(k, dist, cv::Mat(), k, size, CV_16SC2, m.map1, m.map2);
  cv::Mat ones(size, CV_8UC1, cv::Scalar(255));
  cv::remap(ones, m.valid_mask, m.map1, m.map2, cv::INTER_NEAREST, cv::BORDER_CONSTANT, 0);
  cv::erode(m.valid_mask, m.valid_mask, cv::Mat(), cv::Point(-1, -1), 2);
  // Marble chroma direction: albedo minus its grey level.
  const double b = vision.marble_b, g = vision.marble_g, r = vision.marble_r;
  const double grey = (b + g + r) / 3.0;
  const double cb = b - grey, cg = g - grey, cr = r - grey;
  const double norm = std::sqrt(cb * cb + cg * cg + cr * cr);
  if (!(norm > 20.0))
    throw InputError("vision.marble_b/g/r: the marble colour (" + std::to_string(vision.marble_b) +
                     ", " + std::to_string(vision.marble_g) + ", " +
                     std::to_string(vision.marble_r) +
                     ") is too close to grey to tell from floor and walls");
  m.chroma_unit = {cb / norm, cg / norm, cr / norm};
  m.marble_saturation = norm / std::max(grey, 1.0);
  m.contrast_gain = static_cast<float>(200.0 / norm);  // full-lit marble -> 200
  for (int c = 0; c < 3; ++c)
    for (int level = 0; level < 256; ++level)
      m.contrast_lut[c][level] = static_cast<std::int32_t>(
          std::lround(256.0 * level * m.chroma_unit[c] * m.contrast_gain) + (c == 0 ? 128 : 0));
  m.marble_level = 0.45f * 200.f;
}

MarbleDetector::~MarbleDetector() = default;

cv::Mat MarbleDetector::Impl::contrastImage(const BgrImageView& frame, int& max_level) const {
  // (p - grey) . u = p . u because the chroma direction u sums to zero, so the contrast is a
  // sum of three per-channel terms, looked up in 1/256 grey level fixed point (the rounding
  // offset is in the first table): round(gain p . u), clamped to [0, 255].
  cv::Mat contrast(frame.height, frame.width, CV_8UC1);
  const std::int32_t* lb = contrast_lut[0].data();
  const std::int32_t* lg = contrast_lut[1].data();
  const std::int32_t* lr = contrast_lut[2].data();
  std::uint8_t highest = 0;
  for (int y = 0; y < frame.height; ++y) {
    const std::uint8_t* p = frame.data + static_cast<std::size_t>(y) * frame.width * 3;
    std::uint8_t* out = contrast.ptr<std::uint8_t>(y);
    for (int x = 0; x < frame.width; ++x, p += 3) {
      const std::int32_t value = (lb[p[0]] + lg[p[1]] + lr[p[2]]) >> 8;
      out[x] = static_cast<std::uint8_t>(std::clamp(value, 0, 255));
      highest = std::max(highest, out[x]);
    }
  }
  max_level = highest;
  return contrast;
}

bool MarbleDetector::Impl::refine(const cv::Mat& contrast, const cv::Vec3f& circle,
                                  MarbleDetection& out) const {
  const double cu = circle[0], cv0 = circle[1], r = circle[2];
  std::vector<std::array<double, 3>> rays;
  rays.reserve(kProfiles);
  const double step = 0.25;
  for (int k = 0; k < kProfiles; ++k) {
    const double phi = 2.0 * kPi * k / kProfiles;
    const double du = std::cos(phi), dv = std::sin(phi);
    // Inside level: the brightest of the profile just inside the circle.
    float inside = 0.f;
    for (double s = 0.5 * r; s <= 0.9 * r; s += 0.5)
      inside = std::max(inside, bilinear(contrast, cu + s * du, cv0 + s * dv));
    const double outer = 1.35 * r + 3.0;
    const float outside = std::max(0.f, bilinear(contrast, cu + outer * du, cv0 + outer * dv));
    if (inside < 0.5f * marble_level || inside <= outside + 10.f) continue;
    const float level = 0.5f * (inside + outside);
    // From outside inwards: the first sample at or above the level, interpolated.
    float previous = -1.f;
    double crossing = -1.0;
    for (double s = outer; s >= 0.5 * r; s -= step) {
      const float value = bilinear(contrast, cu + s * du, cv0 + s * dv);
      if (value < 0.f) break;  // left the image
      if (value >= level && previous >= 0.f) {
        crossing = s + step * (value - level) / (value - previous);
        break;
      }
      previous = value;
    }
    if (crossing < 0.0) continue;
    const double u = cu + crossing * du, v = cv0 + crossing * dv;
    const int iu = static_cast<int>(std::lround(u)), iv = static_cast<int>(std::lround(v));
    if (iu < 1 || iv < 1 || iu >= contrast.cols - 1 || iv >= contrast.rows - 1) continue;
    if (!valid_mask.at<std::uint8_t>(iv, iu)) continue;
    std::array<double, 3> ray{};
    rayFromPixel(u, v, ray);
    rays.push_back(ray);
  }
  std::vector<char> use(rays.size(), 1);
  const ConeFit fit = fitCone(rays, use);
  if (!fit.ok || fit.half_angle <= 0.0 || fit.half_angle >= kPi / 2) return false;
  out.hough_u_px = cu;
  out.hough_v_px = cv0;
  out.hough_radius_px = r;
  const auto& a = fit.axis;
  out.centre_u_px = camera.cx_px + f * a[0] / a[2];
  out.centre_v_px = camera.cy_px + f * a[1] / a[2];
  out.half_angle_rad = fit.half_angle;
  out.radius_px = f * std::tan(fit.half_angle);
  out.range_m = vision.marble_radius_m / std::sin(fit.half_angle);
  out.limb_points = fit.inliers;
  out.fit_rms_rad = fit.rms;
  // Robot frame: mount rotation, then the camera's offset.
  const std::array<double, 3> d{mount[0] * a[0] + mount[1] * a[1] + mount[2] * a[2],
                                mount[3] * a[0] + mount[4] * a[1] + mount[5] * a[2],
                                mount[6] * a[0] + mount[7] * a[1] + mount[8] * a[2]};
  out.bearing_rad = std::atan2(d[1], d[0]);
  out.elevation_rad = std::atan2(d[2], std::hypot(d[0], d[1]));
  out.position_robot = {camera.mount_x_m + out.range_m * d[0], out.range_m * d[1],
                        camera.mount_height_m + out.range_m * d[2]};
  return true;
}

// The blurred, undistorted marble-colour contrast image Hough works on.
std::optional<cv::Mat> MarbleDetector::Impl::preprocess(const BgrImageView& frame) const {
  int max_level = 0;
  const cv::Mat contrast = contrastImage(frame, max_level);
  if (vision.min_colour_fraction > 0.0 && max_level < 0.5f * marble_level) return std::nullopt;
  cv::Mat undistorted, blurred8;
  cv::remap(contrast, undistorted, map1, map2, cv::INTER_LINEAR, cv::BORDER_CONSTANT, 0);
  if (vision.blur_sigma_px > 0.0)
    cv::GaussianBlur(undistorted, blurred8, cv::Size(0, 0), vision.blur_sigma_px);
  else
    blurred8 = undistorted;
  return blurred8;
}

// Bound Hough's cost: its work grows with the edge pixels (DEPENDENCIES.md). Canny's edge count
// is bounded first from the gradients (cannyEdgeBounds); Canny itself only runs when the
// bounds straddle the cap (Hough runs its own Canny anyway). Returns false when Hough need not
// run: the frame is too textured (status set) or has no edge at all.
bool MarbleDetector::Impl::edgesWithinBound(const cv::Mat& blurred8,
                                            DetectionResult& result) const {
  const int low = static_cast<int>(std::floor(vision.canny_threshold / 2.0));
  const int high = static_cast<int>(std::floor(vision.canny_threshold));
  cv::Mat dx, dy, edges;
  cv::spatialGradient(blurred8, dx, dy, 3, cv::BORDER_REPLICATE);
  const EdgeBounds bounds = cannyEdgeBounds(dx, dy, low, high);
  if (bounds.strong > vision.max_edge_pixels) {
    result.edge_pixels = bounds.strong;
    result.status = DetectionStatus::kTooTextured;
    return false;
  }
  if (bounds.strong == 0) return false;  // no hysteresis seed: Canny finds no edge at all
  if (bounds.weak <= vision.max_edge_pixels) {
    result.edge_pixels = bounds.weak;
    return true;
  }
  cv::Canny(dx, dy, edges, low, high);
  result.edge_pixels = cv::countNonZero(edges);
  if (result.edge_pixels <= vision.max_edge_pixels) return true;
  result.status = DetectionStatus::kTooTextured;
  return false;
}

// Share of the pixels within 0.7 r of a candidate's centre that have the marble colour (-1
// when none of them is a valid pixel).
double MarbleDetector::Impl::colourFraction(const cv::Mat& blurred, const cv::Vec3f& c) const {
  const double r = c[2];
  int inside = 0, coloured = 0;
  const double probe = 0.7 * r;
  const int step = std::max(1, static_cast<int>(probe / 6.0));
  for (int dv = -static_cast<int>(probe); dv <= probe; dv += step) {
    for (int du = -static_cast<int>(probe); du <= probe; du += step) {
      if (du * du + dv * dv > probe * probe) continue;
      const int u = static_cast<int>(std::lround(c[0])) + du;
      const int v = static_cast<int>(std::lround(c[1])) + dv;
      if (u < 0 || v < 0 || u >= blurred.cols || v >= blurred.rows) continue;
      if (!valid_mask.at<std::uint8_t>(v, u)) continue;
      ++inside;
      if (blurred.at<float>(v, u) >= 0.5f * marble_level) ++coloured;
    }
  }
  return inside == 0 ? -1.0 : static_cast<double>(coloured) / inside;
}

// The frame pixel behind each sample of the undistorted image is read through the integer part
// of the undistortion map (CV_16SC2: source x, y), so the colours are the camera's own.
bool MarbleDetector::Impl::hueAndSaturation(const BgrImageView& frame, const cv::Vec3f& c,
                                            double& hue_difference,
                                            double& saturation_fraction) const {
  const double probe = 0.7 * c[2];
  const int reach = static_cast<int>(probe);
  const int cu = static_cast<int>(std::lround(c[0])), cv0 = static_cast<int>(std::lround(c[1]));
  const std::int32_t* lb = contrast_lut[0].data();
  const std::int32_t* lg = contrast_lut[1].data();
  const std::int32_t* lr = contrast_lut[2].data();
  const std::int32_t level = static_cast<std::int32_t>(std::ceil(0.5f * marble_level));
  double sum[3] = {0.0, 0.0, 0.0};
  int count = 0;
  for (int dv = -reach; dv <= reach; ++dv) {
    for (int du = -reach; du <= reach; ++du) {
      if (du * du + dv * dv > probe * probe) continue;
      const int u = cu + du, v = cv0 + dv;
      if (u < 0 || v < 0 || u >= map1.cols || v >= map1.rows) continue;
      if (!valid_mask.at<std::uint8_t>(v, u)) continue;
      const cv::Vec2s source = map1.at<cv::Vec2s>(v, u);
      if (source[0] < 0 || source[1] < 0 || source[0] >= frame.width || source[1] >= frame.height)
        continue;
      const std::uint8_t* p =
          frame.data + (static_cast<std::size_t>(source[1]) * frame.width + source[0]) * 3;
      if (((lb[p[0]] + lg[p[1]] + lr[p[2]]) >> 8) < level) continue;
      for (int k = 0; k < 3; ++k) sum[k] += p[k];
      ++count;
    }
  }
  if (count == 0) return false;
  const double mean[3] = {sum[0] / count, sum[1] / count, sum[2] / count};
  const double grey = (mean[0] + mean[1] + mean[2]) / 3.0;
  const double chroma[3] = {mean[0] - grey, mean[1] - grey, mean[2] - grey};
  const double length =
      std::sqrt(chroma[0] * chroma[0] + chroma[1] * chroma[1] + chroma[2] * chroma[2]);
  if (!(length > 0.0) || !(grey > 0.0)) return false;
  const double cosine =
      (chroma[0] * chroma_unit[0] + chroma[1] * chroma_unit[1] + chroma[2] * chroma_unit[2]) /
      length;
  hue_difference = std::acos(std::clamp(cosine, -1.0, 1.0));
  saturation_fraction = length / grey / marble_saturation;
  return true;
}

bool MarbleDetector::Impl::shapeAndGroundAgree(const MarbleDetection& d,
                                               DetectionResult& result) const {
  // The share of the half-angle, plus a floor (px, as an angle at the focal length) that keeps
  // small, far marbles: their limb points are no finer than about a tenth of a pixel.
  const double rms_bound =
      vision.max_limb_rms_fraction * d.half_angle_rad + vision.limb_rms_floor_px / f;
  if (!(d.fit_rms_rad <= rms_bound)) {
    ++result.rejected_shape;
    return false;
  }
  const double height_error = std::abs(d.position_robot[2] - vision.marble_radius_m);
  if (!(height_error <= vision.max_centre_height_error_fraction * vision.marble_radius_m)) {
    ++result.rejected_ground;
    return false;
  }
  return true;
}

// The same marble found twice (concentric candidates): keeps the better-supported one.
// Centres closer than the larger half-angle are one marble (a real pair would have to
// interpenetrate, or one be hidden mostly behind the other).
void MarbleDetector::Impl::addOrMerge(const MarbleDetection& d,
                                      std::vector<MarbleDetection>& found) const {
  std::array<double, 3> axis{};
  rayFromPixel(d.centre_u_px, d.centre_v_px, axis);
  for (MarbleDetection& other : found) {
    std::array<double, 3> other_axis{};
    rayFromPixel(other.centre_u_px, other.centre_v_px, other_axis);
    const double cosine =
        axis[0] * other_axis[0] + axis[1] * other_axis[1] + axis[2] * other_axis[2];
    if (std::acos(std::clamp(cosine, -1.0, 1.0)) <
        std::max(other.half_angle_rad, d.half_angle_rad)) {
      if (d.limb_points > other.limb_points) other = d;
      return;
    }
  }
  found.push_back(d);
}

DetectionResult MarbleDetector::detect(const BgrImageView& frame) const {
  const Impl& m = *impl_;
  DetectionResult result;
  if (frame.data == nullptr || frame.width <= 0 || frame.height <= 0) {
    result.status = DetectionStatus::kEmptyImage;
    return result;
  }
  if (frame.width != m.camera.width_px || frame.height != m.camera.height_px) {
    result.status = DetectionStatus::kWrongSize;
    return result;
  }
  const std::optional<cv::Mat> preprocessed = m.preprocess(frame);
  if (!preprocessed) return result;  // no pixel of the marble's colour
  const cv::Mat& blurred8 = *preprocessed;
  if (!m.edgesWithinBound(blurred8, result)) return result;
  std::vector<cv::Vec3f> circles;
  const int method = m.vision.hough_gradient_alt ? cv::HOUGH_GRADIENT_ALT : cv::HOUGH_GRADIENT;
  cv::HoughCircles(blurred8, circles, method, 1.0, m.vision.min_centre_distance_px,
                   m.vision.canny_threshold, m.vision.accumulator_threshold,
                   static_cast<int>(m.vision.min_radius_px),
                   static_cast<int>(m.vision.max_radius_px));
  result.hough_candidates = static_cast<int>(circles.size());
  cv::Mat blurred;
  if (!circles.empty()) blurred8.convertTo(blurred, CV_32F);
  if (circles.size() > static_cast<std::size_t>(m.vision.max_circles))
    circles.resize(m.vision.max_circles);
  for (const cv::Vec3f& c : circles) {
    // A candidate centred inside a marble already found is that marble again (Hough returns
    // many concentric circles): skip it before the costly refinement.
    bool known = false;
    for (const MarbleDetection& d : result.marbles)
      known = known || std::hypot(c[0] - d.centre_u_px, c[1] - d.centre_v_px) < d.radius_px;
    if (known) continue;
    const double fraction = m.colourFraction(blurred, c);
    if (fraction < 0.0 || fraction < m.vision.min_colour_fraction) continue;
    MarbleDetection d;
    d.colour_fraction = fraction;
    if (!m.hueAndSaturation(frame, c, d.hue_difference_rad, d.saturation_fraction) ||
        !(d.hue_difference_rad <= m.vision.max_hue_difference_rad) ||
        !(d.saturation_fraction >= m.vision.min_saturation_fraction)) {
      ++result.rejected_colour;
      continue;
    }
    if (!m.refine(blurred, c, d)) continue;
    if (!(d.range_m <= m.vision.max_range_m)) continue;
    if (m.vision.check_shape_and_ground && !m.shapeAndGroundAgree(d, result)) continue;
    m.addOrMerge(d, result.marbles);
  }
  return result;
}

Point2 MarbleDetector::worldPosition(const MarbleDetection& d, const Pose2& robot) {
  if (!robot.isFinite()) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return {nan, nan};
  }
  return robot.transform({d.position_robot[0], d.position_robot[1]});
}

void cameraExtrinsics(const CameraConfig& camera, const Pose2& robot,
                      std::array<double, 9>& rotation, std::array<double, 3>& position) {
  const std::array<double, 9> mount = mountRotation(camera.pitch_rad);
  const double c = std::cos(robot.theta), s = std::sin(robot.theta);
  const std::array<double, 9> yaw{c, -s, 0, s, c, 0, 0, 0, 1};
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k)
      rotation[r * 3 + k] =
          yaw[r * 3] * mount[k] + yaw[r * 3 + 1] * mount[3 + k] + yaw[r * 3 + 2] * mount[6 + k];
  const Point2 p = robot.transform({camera.mount_x_m, 0.0});
  position = {p.x, p.y, camera.mount_height_m};
}

std::vector<ProjectedPoint> projectWorldPoints(const CameraConfig& camera, const Pose2& robot,
                                               const std::vector<std::array<double, 3>>& points) {
  std::vector<ProjectedPoint> out(points.size());
  if (points.empty() || !robot.isFinite()) return out;
  std::array<double, 9> rot{};
  std::array<double, 3> pos{};
  cameraExtrinsics(camera, robot, rot, pos);
  // World -> camera: R^T (p - c); OpenCV wants rvec, tvec of world -> camera.
  const cv::Matx33d r_wc(rot[0], rot[3], rot[6], rot[1], rot[4], rot[7], rot[2], rot[5], rot[8]);
  const cv::Vec3d t = -(r_wc * cv::Vec3d(pos[0], pos[1], pos[2]));
  cv::Vec3d rvec;
  cv::Rodrigues(r_wc, rvec);
  const double f = focalLength(camera);
  const cv::Matx33d k(f, 0, camera.cx_px, 0, f, camera.cy_px, 0, 0, 1);
  const cv::Mat dist =
      (cv::Mat_<double>(1, 5) << camera.k1, camera.k2, camera.p1, camera.p2, camera.k3);
  std::vector<cv::Point3d> object;
  for (const auto& p : points) object.emplace_back(p[0], p[1], p[2]);
  std::vector<cv::Point2d> image;
  cv::projectPoints(object, rvec, t, k, dist, image);
  // The radial polynomial folds back beyond its monotone radius: such points are not in view.
  double monotone = 0.0;
  for (int i = 1; i <= 4000; ++i) {
    const double rr = i * 0.001, r2 = rr * rr;
    if (1.0 + r2 * (3.0 * camera.k1 + r2 * (5.0 * camera.k2 + 7.0 * camera.k3 * r2)) <= 0.0) break;
    monotone = rr;
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    const cv::Vec3d pc = r_wc * cv::Vec3d(points[i][0], points[i][1], points[i][2]) + t;
    out[i].u_px = image[i].x;
    out[i].v_px = image[i].y;
    out[i].in_front = pc[2] > 1e-9 && std::hypot(pc[0] / pc[2], pc[1] / pc[2]) <= monotone;
    out[i].in_view = out[i].in_front && image[i].x >= -0.5 && image[i].y >= -0.5 &&
                     image[i].x <= camera.width_px - 0.5 && image[i].y <= camera.height_px - 0.5;
  }
  return out;
}

}  // namespace marblebot
