// eval hough --world realistic (issue #19): the distractors of a frame never hide the marble
// (checked on the rendered pixels: every pixel of the marble alone is the same with the
// distractors added), they lie in the field of view, and a small realistic run keeps its
// precision and recall; a bad --world is an input error.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "marblebot/core/config.h"
#include "marblebot/core/error.h"
#include "marblebot/core/random.h"
#include "marblebot/eval/hough_experiment.h"
#include "marblebot/sim/camera.h"

namespace marblebot::eval {
namespace {

TEST(HoughRealistic, DistractorsAreInViewAndNeverCoverTheMarble) {
  const OccupancyGrid room = detectionRoom();
  const Config config;
  const CameraConfig& camera = config.camera;
  const double radius = config.marbles.radius_m;
  const CameraRenderer renderer(room, camera, radius);
  RandomStream random(4, "hough-realistic-test");
  int frames = 0, objects_in_view = 0, objects = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const Pose2 robot{random.uniform(-1.0, 1.0), random.uniform(-1.0, 1.0),
                      random.uniform(-kPi, kPi)};
    const double range = random.uniform(1.0, 8.0), bearing = random.uniform(-0.4, 0.4);
    const Point2 eye = robot.transform({camera.mount_x_m, 0.0});
    const Point2 marble{eye.x + range * std::cos(robot.theta + bearing),
                        eye.y + range * std::sin(robot.theta + bearing)};
    const std::vector<SceneObject> distractors =
        randomDistractors(6, 4, camera, radius, robot, marble, random);
    EXPECT_LE(distractors.size(), 10u);
    const CameraImage alone = renderer.render(robot, std::vector<Point2>{marble});
    const CameraImage empty = renderer.render(robot, std::vector<Point2>{});
    const CameraImage both = renderer.render(robot, std::vector<Point2>{marble}, distractors);
    for (std::size_t i = 0; i < alone.bgr.size(); i += 3) {
      const bool marble_pixel = alone.bgr[i] != empty.bgr[i] ||
                                alone.bgr[i + 1] != empty.bgr[i + 1] ||
                                alone.bgr[i + 2] != empty.bgr[i + 2];
      if (!marble_pixel) continue;
      ASSERT_EQ(both.bgr[i], alone.bgr[i]) << "trial " << trial << " pixel " << i / 3;
      ASSERT_EQ(both.bgr[i + 1], alone.bgr[i + 1]);
      ASSERT_EQ(both.bgr[i + 2], alone.bgr[i + 2]);
    }
    for (const SceneObject& o : distractors) {
      ++objects;
      EXPECT_TRUE(o.isValid());
      const CameraImage one = renderer.render(robot, std::vector<Point2>{}, {o});
      objects_in_view += one.bgr != empty.bgr;
    }
    ++frames;
  }
  EXPECT_EQ(frames, 40);
  EXPECT_GE(objects, 40 * 5);                    // most placements succeed
  EXPECT_GE(objects_in_view, objects * 9 / 10);  // and are seen
}

// 1 run x 80 frames at 1-8 m: the acceptance (precision >= 99 %, recall >= 95 %) measured over
// 2400 frames is 99.5 % / 99.3 %; this small run must stay near it.
TEST(HoughRealistic, SmallRunKeepsPrecisionAndRecall) {
  HoughExperimentOptions options;
  options.runs = 1;
  options.trials = 80;
  options.max_range_m = 8.0;
  options.world = "realistic";
  options.validate();
  const HoughResults results = runHoughExperiment(Config{}, options);
  ASSERT_EQ(results.noise_levels.size(), 1u);
  DetectionBin all;
  for (const DetectionBin& b : results.bins[0]) all.add(b);
  EXPECT_EQ(all.trials, 80);
  EXPECT_GE(all.in_view, 30);
  EXPECT_GE(all.recall(), 95.0);
  EXPECT_GE(all.precision(), 97.0);
  options.world = "cluttered";
  EXPECT_THROW(options.validate(), InputError);
}

}  // namespace
}  // namespace marblebot::eval
