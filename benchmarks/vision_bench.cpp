// Camera renderer and marble detection costs (issue #7, acceptance 2 and 7): bigworld, a robot
// at its start pose looking at three marbles, 320x240.
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>

#include <string>
#include <vector>

#include "marblebot/core/random.h"
#include "marblebot/map/occupancy_grid.h"
#include "marblebot/sim/camera.h"
#include "marblebot/vision/marble_detector.h"

namespace marblebot {
namespace {

// One core: OpenCV's own worker threads would otherwise do part of remap / blur / Canny off the
// timed thread (and spin-wait on it), which hides cost on a loaded 2-core machine.
[[maybe_unused]] const bool kOpenCvSingleThreaded = [] {
  cv::setNumThreads(1);
  return true;
}();

struct Scene {
  LoadedMap map = loadMap(std::string(MARBLEBOT_SOURCE_DIR) + "/maps/bigworld.yaml");
  Pose2 robot = map.start_pose.value_or(Pose2{});
  std::vector<Point2> marbles{robot.transform({3.0, 0.5}), robot.transform({5.0, -1.2}),
                              robot.transform({8.0, 2.0})};
};

// The two Hough methods with their measured parameters (issue #7: HOUGH_GRADIENT accumulator
// threshold 12; HOUGH_GRADIENT_ALT perfectness 0.9), the rest of the vision config default.
VisionConfig visionFor(std::int64_t alt) {
  VisionConfig v;
  v.hough_gradient_alt = alt != 0;
  v.accumulator_threshold = alt != 0 ? 0.9 : 12.0;
  v.canny_threshold = 60.0;
  return v;
}

void BM_RenderFrame(benchmark::State& state) {
  Scene scene;
  CameraConfig config;
  config.noise_stddev = static_cast<double>(state.range(0));
  const CameraRenderer renderer(scene.map.grid, config);
  RandomStream noise(1);
  double yaw = 0;
  for (auto _ : state) {
    Pose2 pose = scene.robot;
    pose.theta = normalizeAngle(pose.theta + yaw);
    yaw += 0.01;
    CameraImage image = renderer.render(pose, scene.marbles, &noise);
    benchmark::DoNotOptimize(image.bgr.data());
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderFrame)->Arg(0)->Arg(4)->Unit(benchmark::kMicrosecond);

void BM_DetectAndRange(benchmark::State& state) {
  Scene scene;
  CameraConfig config;
  config.noise_stddev = static_cast<double>(state.range(0));
  const CameraRenderer renderer(scene.map.grid, config);
  RandomStream noise(2);
  const CameraImage image = renderer.render(scene.robot, scene.marbles, &noise);
  const MarbleDetector detector(config, visionFor(state.range(1)));
  std::size_t found = 0;
  for (auto _ : state) {
    const DetectionResult r = detector.detect({image.bgr.data(), image.width, image.height});
    found = r.marbles.size();
    benchmark::DoNotOptimize(found);
  }
  state.counters["marbles"] = static_cast<double>(found);
}
// Args: pixel noise (grey levels), Hough method (0: HOUGH_GRADIENT, 1: HOUGH_GRADIENT_ALT).
BENCHMARK(BM_DetectAndRange)
    ->Args({0, 0})
    ->Args({4, 0})
    ->Args({0, 1})
    ->Args({4, 1})
    ->Unit(benchmark::kMicrosecond);

// A worst case: uniform random pixels (the renderer never makes this; bounded by the edge cap).
void BM_DetectOnNoise(benchmark::State& state) {
  RandomStream random(3);
  std::vector<std::uint8_t> noise(320 * 240 * 3);
  for (auto& b : noise) b = static_cast<std::uint8_t>(random.uniformIndex(256));
  const MarbleDetector detector(CameraConfig{}, visionFor(state.range(0)));
  for (auto _ : state) {
    const DetectionResult r = detector.detect({noise.data(), 320, 240});
    benchmark::DoNotOptimize(r.marbles.size());
  }
}
BENCHMARK(BM_DetectOnNoise)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace marblebot

BENCHMARK_MAIN();
