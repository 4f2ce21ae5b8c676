// Marble detection on rendered frames against the ground truth of the scene: the sphere's true
// centre ray (pinhole projection, undistorted image), true range and bearing (issue #7,
// acceptance 3, 4 and 7's bad input).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "marblebot/core/config.h"
#include "marblebot/core/error.h"
#include "marblebot/core/random.h"
#include "marblebot/map/occupancy_grid.h"
#include "marblebot/sim/camera.h"
#include "marblebot/vision/marble_detector.h"

namespace marblebot {
namespace {

struct Truth {
  double u = 0, v = 0, range = 0, bearing = 0, half_angle = 0;
};

// Pitch 0 camera at robot pose facing theta: camera axes by hand.
Truth truthOf(const CameraConfig& c, const Pose2& robot, Point2 marble, double radius) {
  const double f = c.width_px / (2.0 * std::tan(c.hfov_rad / 2.0));
  const double ox = robot.x + c.mount_x_m * std::cos(robot.theta);
  const double oy = robot.y + c.mount_x_m * std::sin(robot.theta);
  const double dx = marble.x - ox, dy = marble.y - oy, dz = radius - c.mount_height_m;
  const double forward = dx * std::cos(robot.theta) + dy * std::sin(robot.theta);
  const double left = -dx * std::sin(robot.theta) + dy * std::cos(robot.theta);
  Truth t;
  t.u = c.cx_px + f * (-left) / forward;
  t.v = c.cy_px + f * (-dz) / forward;
  t.range = std::sqrt(dx * dx + dy * dy + dz * dz);
  t.bearing = std::atan2(left, forward);
  t.half_angle = std::asin(radius / t.range);
  return t;
}

TEST(MarbleDetector, FindsMarblesAccuratelyFrom1p5To8Metres) {
  const OccupancyGrid grid(800, 800, 0.05, {-20.0, -20.0});
  CameraConfig camera;
  VisionConfig vision;
  const CameraRenderer renderer(grid, camera, 0.5);
  const MarbleDetector detector(camera, vision);
  const Pose2 robot{0.5, 0.3, -0.4};
  int cases = 0, found = 0, extra = 0;
  double range_error_sum = 0, worst_centre = 0, worst_bearing = 0;
  for (double range = 1.5; range <= 8.01; range += 0.5) {
    for (const double bearing_deg : {0.0, 12.0, -20.0}) {
      const double b = robot.theta + bearing_deg * kPi / 180.0;
      const double ox = robot.x + camera.mount_x_m * std::cos(robot.theta);
      const double oy = robot.y + camera.mount_x_m * std::sin(robot.theta);
      const double horizontal = std::sqrt(range * range - 0.01);
      const Point2 marble{ox + horizontal * std::cos(b), oy + horizontal * std::sin(b)};
      const CameraImage image = renderer.render(robot, std::vector<Point2>{marble});
      const DetectionResult result = detector.detect({image.bgr.data(), image.width, image.height});
      ASSERT_EQ(result.status, DetectionStatus::kOk);
      const Truth t = truthOf(camera, robot, marble, 0.5);
      ++cases;
      if (result.marbles.empty()) continue;
      ++found;
      extra += static_cast<int>(result.marbles.size()) - 1;
      const MarbleDetection& d = result.marbles.front();
      const double centre_error = std::hypot(d.centre_u_px - t.u, d.centre_v_px - t.v);
      worst_centre = std::max(worst_centre, centre_error);
      range_error_sum += std::abs(d.range_m - t.range) / t.range;
      worst_bearing = std::max(worst_bearing, std::abs(d.bearing_rad - t.bearing));
      EXPECT_LE(centre_error, 1.0) << range << " m, " << bearing_deg << " deg";
      EXPECT_NEAR(std::tan(d.half_angle_rad) / std::tan(t.half_angle), 1.0, 0.02)
          << range << " m, " << bearing_deg << " deg";
      const Point2 world = MarbleDetector::worldPosition(d, robot);
      EXPECT_LT(distance(world, marble), 0.03 * range) << range << " m";
    }
  }
  EXPECT_EQ(found, cases);
  EXPECT_EQ(extra, 0);
  EXPECT_LE(range_error_sum / std::max(found, 1), 0.02);
  EXPECT_LE(worst_bearing, 0.5 * kPi / 180.0);
  std::printf("found %d/%d, extra %d, range MAE %.3f%%, worst centre %.3f px, bearing %.4f deg\n",
              found, cases, extra, 100.0 * range_error_sum / std::max(found, 1), worst_centre,
              worst_bearing * 180.0 / kPi);
}

TEST(MarbleDetector, NothingInventedOnWallsAndFloor) {
  OccupancyGrid grid(200, 200, 0.05, {-5.0, -5.0});
  for (int i = 0; i < 200; ++i) {
    grid.set({i, 0}, CellState::kOccupied);
    grid.set({0, i}, CellState::kOccupied);
    grid.set({i, 120}, CellState::kOccupied);
  }
  for (int r = 60; r < 70; ++r)
    for (int c = 100; c < 110; ++c) grid.set({c, r}, CellState::kOccupied);
  CameraConfig camera;
  camera.noise_stddev = 4.0;
  const CameraRenderer renderer(grid, camera, 0.5);
  const MarbleDetector detector(camera, VisionConfig{});
  RandomStream noise(5);
  int invented = 0;
  for (int k = 0; k < 24; ++k) {
    const Pose2 robot{-2.0 + 0.1 * k, -1.0, -kPi + k * 2.0 * kPi / 24};
    const CameraImage image = renderer.render(robot, std::vector<Point2>{}, &noise);
    invented += static_cast<int>(
        detector.detect({image.bgr.data(), image.width, image.height}).marbles.size());
  }
  EXPECT_EQ(invented, 0);
}

TEST(MarbleDetector, BadInputGivesNoDetections) {
  const MarbleDetector detector(CameraConfig{}, VisionConfig{});
  EXPECT_EQ(detector.detect({nullptr, 0, 0}).status, DetectionStatus::kEmptyImage);
  std::vector<std::uint8_t> small(100 * 80 * 3, 128);
  EXPECT_EQ(detector.detect({small.data(), 100, 80}).status, DetectionStatus::kWrongSize);
  // Pure noise: bounded (rejected as too textured) or empty, never a crash.
  RandomStream random(3);
  std::vector<std::uint8_t> noise(320 * 240 * 3);
  for (auto& b : noise) b = static_cast<std::uint8_t>(random.uniformIndex(256));
  const DetectionResult r = detector.detect({noise.data(), 320, 240});
  EXPECT_TRUE(r.status == DetectionStatus::kTooTextured || r.marbles.empty());
  MarbleDetection d;
  const Point2 p = MarbleDetector::worldPosition(d, Pose2{std::nan(""), 0.0, 0.0});
  EXPECT_TRUE(std::isnan(p.x));
  VisionConfig alt;
  alt.hough_gradient_alt = true;
  alt.accumulator_threshold = 5.0;
  EXPECT_THROW(MarbleDetector(CameraConfig{}, alt), InputError);
}

}  // namespace
}  // namespace marblebot
