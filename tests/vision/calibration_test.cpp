// Checkerboard rendering and calibration against independent truth: the rendered board's
// corners found by OpenCV sit where cv::projectPoints puts the true corners with the true
// intrinsics and pose, and Ceres recovers the configured intrinsics (issue #7, acceptance 6).
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>

#include <cmath>
#include <cstdio>
#include <vector>

#include "marblebot/core/config.h"
#include "marblebot/core/random.h"
#include "marblebot/map/occupancy_grid.h"
#include "marblebot/sim/camera.h"
#include "marblebot/vision/calibration.h"

namespace marblebot {
namespace {

using Vec3 = std::array<double, 3>;

Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec3 unit(const Vec3& a) {
  const double n = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  return {a[0] / n, a[1] / n, a[2] / n};
}

CameraPose lookAt(const Vec3& position, const Vec3& target, double roll) {
  const Vec3 z = unit({target[0] - position[0], target[1] - position[1], target[2] - position[2]});
  const Vec3 x0 = unit(cross(z, {0.0, 0.0, 1.0}));
  const Vec3 y0 = cross(z, x0);
  const double c = std::cos(roll), s = std::sin(roll);
  const Vec3 x{c * x0[0] + s * y0[0], c * x0[1] + s * y0[1], c * x0[2] + s * y0[2]};
  const Vec3 y = cross(z, x);
  return {position, {x[0], y[0], z[0], x[1], y[1], z[1], x[2], y[2], z[2]}};
}

// A sensor integrates over each pixel: render 4 x 4 sub-pixels per pixel and average them
// (sub-pixel centres: pixel u covers 4u .. 4u + 3, centre 4u + 1.5).
CameraConfig fineCamera(const CameraConfig& c) {
  CameraConfig fine = c;
  fine.width_px *= 4;
  fine.height_px *= 4;
  fine.cx_px = 4 * c.cx_px + 1.5;
  fine.cy_px = 4 * c.cy_px + 1.5;
  return fine;
}
CameraImage boxDown(const CameraImage& fine) {
  CameraImage out{fine.width / 4, fine.height / 4, {}};
  out.bgr.resize(static_cast<std::size_t>(out.width) * out.height * 3);
  for (int v = 0; v < out.height; ++v)
    for (int u = 0; u < out.width; ++u)
      for (int ch = 0; ch < 3; ++ch) {
        int sum = 0;
        for (int dv = 0; dv < 4; ++dv)
          for (int du = 0; du < 4; ++du)
            sum +=
                fine.bgr[(static_cast<std::size_t>(4 * v + dv) * fine.width + 4 * u + du) * 3 + ch];
        out.bgr[(static_cast<std::size_t>(v) * out.width + u) * 3 + ch] =
            static_cast<std::uint8_t>((sum + 8) / 16);
      }
  return out;
}

struct Rig {
  CameraConfig camera;
  OccupancyGrid grid{100, 100, 0.1, {-5.0, -5.0}};
  CheckerboardTarget board;
  Rig() {
    board.square_m = 0.06;
    board.x_axis = {1, 0, 0};
    board.y_axis = {0, 0, -1};
    board.origin = {-3.5 * 0.06, 0.0, 1.2 + 2.5 * 0.06};
  }
  CameraPose view(RandomStream& random) const {
    const double width = 9 * board.square_m;
    const double az = random.uniform(-0.7, 0.7), el = random.uniform(-0.5, 0.5);
    const double range = width * random.uniform(1.1, 2.4);
    const Vec3 p{range * std::sin(az) * std::cos(el), -range * std::cos(az) * std::cos(el),
                 1.2 + range * std::sin(el)};
    const Vec3 t{random.uniform(-0.3, 0.3) * width, 0.0, 1.2 + random.uniform(-0.25, 0.25) * width};
    return lookAt(p, t, random.uniform(-0.5, 0.5));
  }
};

TEST(Calibration, FoundCornersSitWhereOpenCvProjectsTheTrueCorners) {
  const Rig rig;
  const CameraRenderer renderer(rig.grid, rig.camera);
  const double f = focalLengthPx(rig.camera);
  const cv::Matx33d k(f, 0, rig.camera.cx_px, 0, f, rig.camera.cy_px, 0, 0, 1);
  const cv::Mat dist = (cv::Mat_<double>(1, 5) << rig.camera.k1, rig.camera.k2, rig.camera.p1,
                        rig.camera.p2, rig.camera.k3);
  RandomStream random(7);
  int views = 0;
  double sum2 = 0, sum_u = 0, sum_v = 0, worst = 0;
  int corners = 0;
  for (int attempt = 0; attempt < 40 && views < 10; ++attempt) {
    const CameraPose pose = rig.view(random);
    const CameraImage image = renderer.renderFrom(pose, {}, rig.board);
    const ChessboardCorners found = findChessboard({image.bgr.data(), image.width, image.height},
                                                   rig.board.inner_cols, rig.board.inner_rows);
    if (!found.found) continue;
    ++views;
    const auto& r = pose.rotation;
    const cv::Matx33d r_wc(r[0], r[3], r[6], r[1], r[4], r[7], r[2], r[5], r[8]);
    const cv::Vec3d t = -(r_wc * cv::Vec3d(pose.position[0], pose.position[1], pose.position[2]));
    cv::Vec3d rvec;
    cv::Rodrigues(r_wc, rvec);
    std::vector<cv::Point3d> object;
    for (int j = 0; j < rig.board.inner_rows; ++j)
      for (int i = 0; i < rig.board.inner_cols; ++i) {
        const auto c = rig.board.corner(i, j);
        object.emplace_back(c[0], c[1], c[2]);
      }
    std::vector<cv::Point2d> projected;
    cv::projectPoints(object, rvec, t, k, dist, projected);
    // OpenCV may order the symmetric board from either end: take the nearer of both orders.
    double direct = 0, reversed = 0;
    const std::size_t n = projected.size();
    for (std::size_t i = 0; i < n; ++i) {
      direct +=
          std::hypot(found.corners[i][0] - projected[i].x, found.corners[i][1] - projected[i].y);
      reversed += std::hypot(found.corners[n - 1 - i][0] - projected[i].x,
                             found.corners[n - 1 - i][1] - projected[i].y);
    }
    for (std::size_t i = 0; i < n; ++i) {
      const auto& c = found.corners[direct <= reversed ? i : n - 1 - i];
      const double du = c[0] - projected[i].x, dv = c[1] - projected[i].y;
      sum2 += du * du + dv * dv;
      sum_u += du;
      sum_v += dv;
      worst = std::max(worst, std::hypot(du, dv));
      ++corners;
    }
  }
  ASSERT_GE(views, 8);
  const double rms = std::sqrt(sum2 / corners);
  std::printf("corners vs projectPoints: rms %.3f px, mean (%.3f, %.3f) px, worst %.3f px\n", rms,
              sum_u / corners, sum_v / corners, worst);
  EXPECT_LT(rms, 0.35);
  EXPECT_LT(worst, 1.0);
  EXPECT_LT(std::abs(sum_u / corners), 0.1);
  EXPECT_LT(std::abs(sum_v / corners), 0.1);
}

TEST(Calibration, CeresRecoversTheTrueIntrinsics) {
  const Rig rig;
  const CameraRenderer renderer(rig.grid, fineCamera(rig.camera));
  RandomStream random(1);
  std::vector<ChessboardCorners> views;
  for (int attempt = 0; attempt < 150 && views.size() < 30; ++attempt) {
    const CameraImage image = boxDown(renderer.renderFrom(rig.view(random), {}, rig.board));
    ChessboardCorners c = findChessboard({image.bgr.data(), image.width, image.height},
                                         rig.board.inner_cols, rig.board.inner_rows);
    if (c.found) views.push_back(c);
  }
  ASSERT_EQ(views.size(), 30u);
  const BoardGeometry geometry{rig.board.inner_cols, rig.board.inner_rows, rig.board.square_m};
  const CalibrationResult r = calibrateWithCeres(views, geometry, rig.camera.width_px,
                                                 rig.camera.height_px, rig.camera.hfov_rad);
  const CalibrationResult cv =
      calibrateWithOpenCv(views, geometry, rig.camera.width_px, rig.camera.height_px);
  ASSERT_EQ(r.status, CalibrationStatus::kOk);
  const double f = focalLengthPx(rig.camera);
  std::printf("ceres: fx %.3f fy %.3f cx %.3f cy %.3f k1 %.5f k2 %.5f rms %.4f; opencv fx %.3f\n",
              r.intrinsics.fx, r.intrinsics.fy, r.intrinsics.cx, r.intrinsics.cy, r.intrinsics.k1,
              r.intrinsics.k2, r.rms_px, cv.intrinsics.fx);
  EXPECT_NEAR(r.intrinsics.fx / f, 1.0, 0.005);
  EXPECT_NEAR(r.intrinsics.fy / f, 1.0, 0.005);
  EXPECT_NEAR(r.intrinsics.k1 / rig.camera.k1, 1.0, 0.05);
  EXPECT_NEAR(r.intrinsics.k2 / rig.camera.k2, 1.0, 0.05);
  // Same data, same model: OpenCV's own calibration lands on the same minimum.
  EXPECT_NEAR(r.intrinsics.fx, cv.intrinsics.fx, 0.05);
  EXPECT_NEAR(r.rms_px, cv.rms_px, 1e-3);
}

TEST(Calibration, TooFewViewsAndBadFramesAreReported) {
  EXPECT_FALSE(findChessboard({nullptr, 0, 0}, 8, 6).found);
  const BoardGeometry geometry;
  EXPECT_EQ(calibrateWithCeres({}, geometry, 320, 240, 1.0).status,
            CalibrationStatus::kTooFewViews);
}

}  // namespace
}  // namespace marblebot
