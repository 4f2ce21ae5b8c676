// Detection against distractors (issue #19): rendered frames with a red box, a red cylinder, a
// green, an orange and a pale red sphere, and a red sphere of twice the marble's radius give no
// detection; the same frames with a marble beside the distractor give exactly one, where the
// marble truly is (its pinhole projection and range worked out by hand). Clean frames and the
// realistic camera effects (gain, offset, noise, motion blur) alike.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "marblebot/core/config.h"
#include "marblebot/core/random.h"
#include "marblebot/map/occupancy_grid.h"
#include "marblebot/sim/camera.h"
#include "marblebot/sim/camera_effects.h"
#include "marblebot/vision/marble_detector.h"

namespace marblebot {
namespace {

constexpr double kRadius = 0.5;                           // marble (m)
constexpr std::array<std::uint8_t, 3> kRed{40, 40, 220};  // the marble's own albedo

// A floor point `range` m from the optical centre of a robot at the origin facing +x, at
// `bearing_deg` (left positive).
Point2 around(const CameraConfig& c, double range, double bearing_deg) {
  const double b = bearing_deg * kPi / 180.0;
  return {c.mount_x_m + range * std::cos(b), range * std::sin(b)};
}

struct Distractor {
  std::string name;
  SceneObject object;
};

std::vector<Distractor> distractors(const CameraConfig& c) {
  const Point2 at3 = around(c, 3.0, 12.0);
  return {
      {"red box at 3 m", SceneObject::box(at3, 0.9, 0.8, 1.0, 0.3, kRed)},
      {"red cube at 3 m, face on", SceneObject::box(at3, 1.0, 1.0, 1.0, 0.0, kRed)},
      {"red cylinder at 4 m", SceneObject::cylinder(around(c, 4.0, 12.0), 0.45, 1.0, kRed)},
      {"green sphere at 3 m", SceneObject::sphere(at3, kRadius, {40, 190, 40})},
      {"orange sphere at 3 m", SceneObject::sphere(at3, kRadius, {30, 130, 230})},
      {"pale red sphere at 3 m", SceneObject::sphere(at3, kRadius, {150, 140, 250})},
      {"red sphere of twice the radius at 7 m",
       SceneObject::sphere(around(c, 7.0, 12.0), 2.0 * kRadius, kRed)},
  };
}

VisionConfig clutterVision() {
  VisionConfig v;
  v.check_shape_and_ground = true;
  return v;
}

class DistractorFrames : public ::testing::TestWithParam<bool> {};  // camera effects on or off

TEST_P(DistractorFrames, DistractorsGiveNothingAndTheMarbleBesideThemOne) {
  const bool effects_on = GetParam();
  const OccupancyGrid grid(800, 800, 0.05, {-20.0, -20.0});
  const CameraConfig camera;
  const CameraRenderer renderer(grid, camera, kRadius);
  const MarbleDetector detector(camera, clutterVision());
  WorldConfig world;
  world.profile = "realistic";
  const CameraEffects effects = effects_on ? CameraEffects::fromWorld(world) : CameraEffects{};
  RandomStream random(19, "distractor-test");
  const Pose2 robot{0.0, 0.0, 0.0};
  // The marble: 4 m out, 15 degrees right; truth by hand for a pitch-0 camera (u right = -left).
  const Point2 marble = around(camera, 4.0, -15.0);
  const double f = focalLengthPx(camera);
  const double forward = marble.x - camera.mount_x_m, left = marble.y;
  const double true_u = camera.cx_px - f * left / forward;
  const double true_v = camera.cy_px + f * (camera.mount_height_m - kRadius) / forward;
  const double true_range =
      std::sqrt(forward * forward + left * left + std::pow(kRadius - camera.mount_height_m, 2));
  for (const Distractor& d : distractors(camera)) {
    for (const bool with_marble : {false, true}) {
      const std::vector<Point2> marbles =
          with_marble ? std::vector<Point2>{marble} : std::vector<Point2>{};
      CameraImage image = renderer.render(robot, marbles, {d.object});
      applyCameraEffects(image, effects, 0.6, random);
      const DetectionResult result = detector.detect({image.bgr.data(), image.width, image.height});
      ASSERT_EQ(result.status, DetectionStatus::kOk) << d.name;
      ASSERT_EQ(result.marbles.size(), with_marble ? 1u : 0u)
          << d.name << (with_marble ? " with" : " without") << " the marble, effects "
          << effects_on;
      if (!with_marble) continue;
      const MarbleDetection& m = result.marbles.front();
      EXPECT_LE(std::hypot(m.centre_u_px - true_u, m.centre_v_px - true_v), 1.0) << d.name;
      EXPECT_NEAR(m.range_m / true_range, 1.0, 0.02) << d.name;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(CleanAndRealistic, DistractorFrames, ::testing::Values(false, true));

// The colour checks are on by default: another hue or a pale red is rejected as colour, before
// any shape check; the double-size red sphere is a perfect circle and fails only the ground tie.
TEST(DistractorChecks, EachDistractorIsRejectedForItsReason) {
  const OccupancyGrid grid(800, 800, 0.05, {-20.0, -20.0});
  const CameraConfig camera;
  const CameraRenderer renderer(grid, camera, kRadius);
  const MarbleDetector defaults(camera, VisionConfig{});
  const MarbleDetector clutter(camera, clutterVision());
  const Pose2 robot{0.0, 0.0, 0.0};
  auto detect = [&](const MarbleDetector& detector, const SceneObject& object) {
    const CameraImage image = renderer.render(robot, std::vector<Point2>{}, {object});
    return detector.detect({image.bgr.data(), image.width, image.height});
  };
  const Point2 at3 = around(camera, 3.0, 0.0);
  for (const std::array<std::uint8_t, 3> colour :
       {std::array<std::uint8_t, 3>{30, 130, 230}, std::array<std::uint8_t, 3>{150, 140, 250}}) {
    const DetectionResult r = detect(defaults, SceneObject::sphere(at3, kRadius, colour));
    EXPECT_TRUE(r.marbles.empty());
    EXPECT_GE(r.rejected_colour, 1);
  }
  const SceneObject twice = SceneObject::sphere(around(camera, 7.0, 0.0), 2.0 * kRadius, kRed);
  EXPECT_EQ(detect(defaults, twice).marbles.size(), 1u);  // without the checks: a "marble"
  const DetectionResult r = detect(clutter, twice);
  EXPECT_TRUE(r.marbles.empty());
  EXPECT_GE(r.rejected_ground, 1);
  EXPECT_EQ(r.rejected_shape, 0);
}

}  // namespace
}  // namespace marblebot
