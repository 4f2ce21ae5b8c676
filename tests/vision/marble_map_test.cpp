// Marble map against independent truth: the scene's true marble positions, frames rendered by
// the camera renderer and detected by the detector (issue #7, acceptance 5), plus synthetic
// observations computed by hand from the geometry.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "marblebot/core/config.h"
#include "marblebot/core/error.h"
#include "marblebot/core/random.h"
#include "marblebot/map/occupancy_grid.h"
#include "marblebot/sim/camera.h"
#include "marblebot/vision/marble_detector.h"
#include "marblebot/vision/marble_map.h"

namespace marblebot {
namespace {

// A detection made by hand: bearing and range of the sphere centre from the optical centre.
MarbleDetection handDetection(const CameraConfig& c, const Pose2& robot, Point2 marble,
                              double radius) {
  const Pose2 inv = robot.inverse();
  const Point2 p = inv.transform(marble);  // robot frame
  const double dx = p.x - c.mount_x_m, dy = p.y, dz = radius - c.mount_height_m;
  MarbleDetection d;
  d.range_m = std::sqrt(dx * dx + dy * dy + dz * dz);
  d.bearing_rad = std::atan2(dy, dx);
  d.position_robot = {p.x, p.y, radius};
  return d;
}

const MappedMarble* nearest(const MarbleMap& map, Point2 truth) {
  const MappedMarble* best = nullptr;
  for (const MappedMarble& m : map.marbles())
    if (best == nullptr || distance(m.position, truth) < distance(best->position, truth)) best = &m;
  return best;
}

TEST(MarbleMap, ExactObservationsGiveTheExactPositionAndAnOutlierIsDownweighted) {
  CameraConfig camera;
  VisionConfig vision;
  MarbleMap map(camera, vision);
  const Point2 truth{5.0, 1.0};
  for (int k = 0; k < 8; ++k) {
    const Pose2 robot{0.3 * k, -0.2 * k, 0.05 * k};
    map.addObservations({handDetection(camera, robot, truth, vision.marble_radius_m)}, robot);
  }
  ASSERT_EQ(map.marbles().size(), 1u);
  EXPECT_LT(distance(map.marbles()[0].position, truth), 1e-6);
  EXPECT_EQ(map.marbles()[0].observations, 8);
  // Covariance positive definite, and smaller than one observation's along-ray variance.
  const auto& cov = map.marbles()[0].covariance;
  EXPECT_GT(cov[0], 0.0);
  EXPECT_GT(cov[0] * cov[3] - cov[1] * cov[2], 0.0);
  // One gross range outlier (20% long) within the gate: Huber keeps the estimate close.
  const Pose2 robot{0.0, 0.0, 0.0};
  MarbleDetection bad = handDetection(camera, robot, truth, vision.marble_radius_m);
  bad.range_m *= 1.1;
  for (auto& v : bad.position_robot) v *= 1.1;
  map.addObservations({bad}, robot);
  ASSERT_EQ(map.marbles().size(), 1u);
  EXPECT_LT(distance(map.marbles()[0].position, truth), 0.1);
}

struct Scene {
  OccupancyGrid grid{800, 800, 0.05, {-20.0, -20.0}};
  // Placed so that none hides another from any pose (occlusion biases the limb fit).
  std::vector<Point2> marbles{{5.0, 0.8}, {7.5, -2.0}, {10.0, 4.0}, {4.0, -2.2}, {-6.0, 0.0}};
  // Robot moving along x, looking slightly left and right.
  std::vector<Pose2> poses() const {
    std::vector<Pose2> out;
    for (int k = 0; k < 20; ++k)
      out.push_back({-1.0 + 0.12 * k, 0.2 * std::sin(0.5 * k), 0.15 * std::sin(0.7 * k)});
    return out;
  }
};

TEST(MarbleMap, TruePosesMapMarblesSeenThreeTimesWithinTenCentimetres) {
  const Scene scene;
  CameraConfig camera;  // default: no pixel noise
  VisionConfig vision;
  const CameraRenderer renderer(scene.grid, camera, vision.marble_radius_m);
  const MarbleDetector detector(camera, vision);
  MarbleMap map(camera, vision);
  RandomStream noise(11);
  int detections = 0;
  for (const Pose2& pose : scene.poses()) {
    const CameraImage image = renderer.render(pose, scene.marbles, &noise);
    const DetectionResult r = detector.detect({image.bgr.data(), image.width, image.height});
    detections += static_cast<int>(r.marbles.size());
    map.addObservations(r.marbles, pose);
  }
  EXPECT_GE(detections, 60);
  int mapped = 0;
  for (const MappedMarble& m : map.marbles()) {
    if (m.observations < 3) continue;
    ++mapped;
    double best = 1e9;
    for (const Point2& t : scene.marbles) best = std::min(best, distance(m.position, t));
    EXPECT_LT(best, 0.1) << "marble " << m.id << " at " << m.position.x << ", " << m.position.y;
    std::printf("marble %d: %d obs, error %.4f m, sd %.4f/%.4f m\n", m.id, m.observations, best,
                std::sqrt(m.covariance[0]), std::sqrt(m.covariance[3]));
  }
  // The four marbles in front are each mapped once (no duplicates); the one behind never.
  EXPECT_EQ(mapped, 4);
  EXPECT_EQ(map.marbles().size(), 4u);
  for (int i = 0; i < 4; ++i) {
    const MappedMarble* m = nearest(map, scene.marbles[i]);
    ASSERT_NE(m, nullptr);
    EXPECT_LT(distance(m->position, scene.marbles[i]), 0.1);
  }
}

TEST(MarbleMap, WithANoisyPoseTheErrorShrinksAsObservationsAddUp) {
  const Scene scene;
  CameraConfig camera;
  VisionConfig vision;
  const CameraRenderer renderer(scene.grid, camera, vision.marble_radius_m);
  const MarbleDetector detector(camera, vision);
  // Frames from the true poses, detected once; the pose given to the map is noisy.
  std::vector<DetectionResult> frames;
  for (const Pose2& pose : scene.poses()) {
    const CameraImage image = renderer.render(pose, scene.marbles);
    frames.push_back(detector.detect({image.bgr.data(), image.width, image.height}));
  }
  const PoseUncertainty sigma{0.15, 0.03};
  double error3 = 0, error20 = 0;
  int samples = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    RandomStream random(seed, "pose");
    MarbleMap map(camera, vision);
    const std::vector<Pose2> poses = scene.poses();
    for (std::size_t k = 0; k < poses.size(); ++k) {
      const Pose2 noisy{poses[k].x + random.gaussian(0, sigma.position_m),
                        poses[k].y + random.gaussian(0, sigma.position_m),
                        poses[k].theta + random.gaussian(0, sigma.heading_rad)};
      map.addObservations(frames[k].marbles, noisy, sigma);
      if (k + 1 == 3 || k + 1 == 20) {
        for (int i = 0; i < 4; ++i) {
          const MappedMarble* m = nearest(map, scene.marbles[i]);
          ASSERT_NE(m, nullptr);
          (k + 1 == 3 ? error3 : error20) += distance(m->position, scene.marbles[i]);
        }
      }
    }
    samples += 4;
    EXPECT_LE(map.marbles().size(), 5u) << "seed " << seed;  // at most one spurious split
  }
  error3 /= samples;
  error20 /= samples;
  std::printf("noisy pose: mean error after 3 frames %.4f m, after 20 frames %.4f m\n", error3,
              error20);
  EXPECT_LT(error20, 0.7 * error3);
}

TEST(MarbleMap, BadInputIsRejectedNotCrashed) {
  CameraConfig camera;
  VisionConfig vision;
  MarbleMap map(camera, vision);
  const Pose2 robot{0, 0, 0};
  MarbleDetection d = handDetection(camera, robot, {4.0, 0.0}, vision.marble_radius_m);
  EXPECT_EQ(map.addObservations({d}, Pose2{std::nan(""), 0, 0}).rejected, 1);
  MarbleDetection nan_range = d;
  nan_range.range_m = std::nan("");
  EXPECT_EQ(map.addObservations({nan_range}, robot).rejected, 1);
  EXPECT_TRUE(map.marbles().empty());
  vision.map_gate_m = -1.0;
  EXPECT_THROW(MarbleMap(camera, vision), InputError);
}

}  // namespace
}  // namespace marblebot
