// The camera renderer (sim) against OpenCV: a rendered marble's pixels must match the filled
// cv::projectPoints image of the sphere's limb circle (issue #7, acceptance 1). The camera
// extrinsics are written out by hand here, independently of the renderer's code.
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <vector>

#include "marblebot/core/config.h"
#include "marblebot/core/error.h"
#include "marblebot/core/random.h"
#include "marblebot/map/occupancy_grid.h"
#include "marblebot/sim/camera.h"

namespace marblebot {
namespace {

struct Overlap {
  double iou = 0;
  double centroid_error_px = 0;
  bool fully_in_view = false;
};

// Camera at robot pose (x, y, yaw) with mounting (mount_x, height, pitch down): world -> camera
// rotation rows are the camera axes in world coordinates.
void worldToCamera(const CameraConfig& c, const Pose2& robot, cv::Matx33d& r_wc, cv::Vec3d& t) {
  const double cy = std::cos(robot.theta), sy = std::sin(robot.theta);
  const double cp = std::cos(c.pitch_rad), sp = std::sin(c.pitch_rad);
  const cv::Vec3d forward(cp * cy, cp * sy, -sp);
  const cv::Vec3d right(sy, -cy, 0.0);  // robot -y
  const cv::Vec3d down = forward.cross(right);
  r_wc = cv::Matx33d(right[0], right[1], right[2], down[0], down[1], down[2], forward[0],
                     forward[1], forward[2]);
  const cv::Vec3d centre(robot.x + c.mount_x_m * cy, robot.y + c.mount_x_m * sy, c.mount_height_m);
  t = -(r_wc * centre);
}

Overlap compare(const CameraConfig& config, const Pose2& robot, Point2 marble, double radius) {
  const OccupancyGrid grid(800, 800, 0.05, {-20.0, -20.0});
  const CameraRenderer renderer(grid, config, radius);
  const CameraImage image = renderer.render(robot, std::vector<Point2>{marble});
  cv::Mat rendered(image.height, image.width, CV_8UC1, cv::Scalar(0));
  for (int i = 0; i < image.width * image.height; ++i) {
    const int b = image.bgr[3 * i], g = image.bgr[3 * i + 1], r = image.bgr[3 * i + 2];
    if (r - std::max(b, g) > 40) rendered.data[i] = 255;
  }
  // Limb circle of the sphere seen from the optical centre.
  cv::Matx33d r_wc;
  cv::Vec3d t;
  worldToCamera(config, robot, r_wc, t);
  const cv::Vec3d o = -(r_wc.t() * t);
  const cv::Vec3d c(marble.x, marble.y, radius);
  const double d = cv::norm(c - o);
  const cv::Vec3d a = (c - o) / d;
  cv::Vec3d e1 = a.cross(cv::Vec3d(0, 0, 1));
  e1 /= cv::norm(e1);
  const cv::Vec3d e2 = a.cross(e1);
  const cv::Vec3d limb_centre = c - a * (radius * radius / d);
  const double limb_radius = radius * std::sqrt(1.0 - radius * radius / (d * d));
  std::vector<cv::Point3d> limb;
  for (int k = 0; k < 720; ++k) {
    const double phi = 2.0 * CV_PI * k / 720;
    limb.push_back(
        cv::Point3d(limb_centre + limb_radius * (std::cos(phi) * e1 + std::sin(phi) * e2)));
  }
  const double f = config.width_px / (2.0 * std::tan(config.hfov_rad / 2.0));
  const cv::Matx33d k(f, 0, config.cx_px, 0, f, config.cy_px, 0, 0, 1);
  const std::vector<double> dist{config.k1, config.k2, config.p1, config.p2, config.k3};
  cv::Vec3d rvec;
  cv::Rodrigues(r_wc, rvec);
  std::vector<cv::Point2d> projected;
  cv::projectPoints(limb, rvec, t, k, dist, projected);
  Overlap result;
  result.fully_in_view = true;
  std::vector<cv::Point2f> polygon;
  for (const auto& p : projected) {
    if (p.x < 0.5 || p.y < 0.5 || p.x > image.width - 1.5 || p.y > image.height - 1.5)
      result.fully_in_view = false;
    polygon.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y));
  }
  // Filled projection sampled at pixel centres (integer coordinates, as OpenCV).
  cv::Mat truth(image.height, image.width, CV_8UC1, cv::Scalar(0));
  const cv::Rect box = cv::boundingRect(polygon) & cv::Rect(0, 0, image.width, image.height);
  for (int v = box.y; v < box.y + box.height; ++v)
    for (int u = box.x; u < box.x + box.width; ++u)
      if (cv::pointPolygonTest(polygon, cv::Point2f(u, v), false) > 0)
        truth.at<std::uint8_t>(v, u) = 255;
  const double inter = cv::countNonZero(truth & rendered);
  const double uni = cv::countNonZero(truth | rendered);
  result.iou = uni > 0 ? inter / uni : 0.0;
  const cv::Moments mt = cv::moments(truth, true), mr = cv::moments(rendered, true);
  if (mt.m00 > 0 && mr.m00 > 0)
    result.centroid_error_px =
        std::hypot(mt.m10 / mt.m00 - mr.m10 / mr.m00, mt.m01 / mt.m00 - mr.m01 / mr.m00);
  else
    result.centroid_error_px = 1e9;
  return result;
}

TEST(CameraRenderer, MarblePixelsMatchOpenCvProjectionOfTheLimb) {
  int tested = 0;
  double worst_iou = 1.0, worst_centroid = 0.0;
  for (const double pitch : {0.0, 0.12}) {
    CameraConfig config;
    config.pitch_rad = pitch;
    const Pose2 robot{1.0, -2.0, 0.7};
    for (const double range : {1.5, 2.0, 3.0, 5.0, 7.5, 10.0}) {
      for (const double bearing_deg : {0.0, 8.0, -15.0, 22.0, -27.0}) {
        const double b = robot.theta + bearing_deg * CV_PI / 180.0;
        const Point2 camera{robot.x + config.mount_x_m * std::cos(robot.theta),
                            robot.y + config.mount_x_m * std::sin(robot.theta)};
        const Point2 marble{camera.x + range * std::cos(b), camera.y + range * std::sin(b)};
        const Overlap o = compare(config, robot, marble, 0.5);
        if (!o.fully_in_view) continue;
        ++tested;
        worst_iou = std::min(worst_iou, o.iou);
        worst_centroid = std::max(worst_centroid, o.centroid_error_px);
        EXPECT_GE(o.iou, 0.9) << "range " << range << " bearing " << bearing_deg << " pitch "
                              << pitch;
        EXPECT_LE(o.centroid_error_px, 0.5)
            << "range " << range << " bearing " << bearing_deg << " pitch " << pitch;
      }
    }
  }
  EXPECT_GE(tested, 30);
  std::printf("cases %d, worst IoU %.4f, worst centroid error %.3f px\n", tested, worst_iou,
              worst_centroid);
}

TEST(CameraRenderer, WallsFloorAndSkyWhereTheyMustBe) {
  // A wall across x = 5 m, 2.5 m high; camera at 0.4 m looking along +x.
  OccupancyGrid grid(400, 400, 0.05, {-10.0, -10.0});
  for (int row = 0; row < 400; ++row)
    for (int col = 300; col < 400; ++col) grid.set({col, row}, CellState::kOccupied);
  CameraConfig config;
  config.k1 = config.k2 = config.p1 = config.p2 = config.k3 = 0.0;
  const CameraRenderer renderer(grid, config);
  const CameraImage image = renderer.render(Pose2{-0.1, 0.0, 0.0}, std::vector<Point2>{});
  const double f = config.width_px / (2.0 * std::tan(config.hfov_rad / 2.0));
  // Wall top at v = cy - f (2.5 - 0.4) / 5, bottom at cy + f 0.4 / 5.
  const double top = config.cy_px - f * 2.1 / 5.0, bottom = config.cy_px + f * 0.4 / 5.0;
  auto pixel = [&](int u, int v) {
    const int i = 3 * (v * image.width + u);
    return std::array<int, 3>{image.bgr[i], image.bgr[i + 1], image.bgr[i + 2]};
  };
  const auto wall = pixel(160, 120), sky = pixel(160, static_cast<int>(top) - 2),
             floor = pixel(160, static_cast<int>(bottom) + 2);
  EXPECT_NE(wall, sky);
  EXPECT_NE(wall, floor);
  EXPECT_EQ(pixel(160, static_cast<int>(std::ceil(top)) + 1), wall);
  EXPECT_EQ(pixel(160, static_cast<int>(std::floor(bottom)) - 1), wall);
  EXPECT_GT(sky[0], sky[2]);  // blue sky
}

TEST(CameraRenderer, BadInputIsAnErrorNotACrash) {
  const OccupancyGrid grid(100, 100, 0.05, {0.0, 0.0});
  CameraConfig config;
  const CameraRenderer renderer(grid, config);
  const double nan = std::nan("");
  EXPECT_THROW(renderer.render(Pose2{nan, 0.0, 0.0}, std::vector<Point2>{}), InputError);
  // Outside the map: all wall, no crash; a NaN marble is skipped.
  const CameraImage image =
      renderer.render(Pose2{-50.0, 3.0, 1.0}, std::vector<Point2>{{nan, 1.0}});
  EXPECT_EQ(image.bgr.size(), 320u * 240u * 3u);
  config.mount_height_m = 3.0;
  EXPECT_THROW(CameraRenderer(grid, config), InputError);
}

// Pixel noise: the difference between a noisy and a noise-free frame of the same scene must be
// N(0, sigma) rounded to whole grey levels: P(k) = Phi((k + 0.5) / sigma) - Phi((k - 0.5) / sigma)
// from erfc, independent between channels, and the same for the same seed. No value is clamped
// here (background colours lie 25+ levels inside [0, 255], sigma 4).
TEST(CameraRenderer, PixelNoiseIsRoundedGaussianAndSeeded) {
  const OccupancyGrid grid(400, 400, 0.05, {-10.0, -10.0});
  CameraConfig config;
  config.noise_stddev = 4.0;
  const CameraRenderer renderer(grid, config);
  const Pose2 robot{0.0, 0.0, 0.3};
  const CameraImage clean = renderer.render(robot, std::vector<Point2>{});
  RandomStream stream_a(11), stream_b(11), stream_c(12);
  const CameraImage noisy = renderer.render(robot, std::vector<Point2>{}, &stream_a);
  const CameraImage same = renderer.render(robot, std::vector<Point2>{}, &stream_b);
  const CameraImage other = renderer.render(robot, std::vector<Point2>{}, &stream_c);
  EXPECT_EQ(noisy.bgr, same.bgr);
  EXPECT_NE(noisy.bgr, other.bgr);
  ASSERT_EQ(noisy.bgr.size(), clean.bgr.size());
  const std::size_t n = noisy.bgr.size();
  std::vector<double> count(41, 0.0);
  double sum = 0, sum2 = 0, cross = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const int d = noisy.bgr[k] - clean.bgr[k];
    sum += d;
    sum2 += static_cast<double>(d) * d;
    if (d >= -20 && d <= 20) count[d + 20] += 1;
    if (k % 3 == 0) cross += static_cast<double>(d) * (noisy.bgr[k + 1] - clean.bgr[k + 1]);
  }
  const double mean = sum / n, variance = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.0, 0.05);
  // Rounding adds about 1/12 to the variance of sigma Z (Sheppard's correction).
  EXPECT_NEAR(std::sqrt(variance), std::sqrt(16.0 + 1.0 / 12.0), 0.04);
  EXPECT_NEAR(cross / (n / 3.0) / variance, 0.0, 0.02);  // B-G correlation
  auto phi = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
  for (int k = -12; k <= 12; ++k) {
    const double expected = phi((k + 0.5) / 4.0) - phi((k - 0.5) / 4.0);
    const double observed = count[k + 20] / n;
    EXPECT_NEAR(observed, expected, 4.0 * std::sqrt(expected / n) + 2e-4) << "level " << k;
  }
}

}  // namespace
}  // namespace marblebot
