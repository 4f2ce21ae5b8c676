// Camera effects (issue #19) against hand computations: the motion blur of a step edge is the
// box average worked out by hand, gain and offset have the configured statistics over many
// frames and are one value per frame, pixel noise has the configured spread, and zero effects
// change nothing and draw nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "marblebot/core/config.h"
#include "marblebot/core/error.h"
#include "marblebot/core/random.h"
#include "marblebot/sim/camera_effects.h"

namespace marblebot {
namespace {

CameraImage uniformImage(int width, int height, std::uint8_t level) {
  CameraImage image;
  image.width = width;
  image.height = height;
  image.bgr.assign(static_cast<std::size_t>(width) * height * 3, level);
  return image;
}

// Columns x < 160 black, the others 200, in every channel.
CameraImage verticalStep() {
  CameraImage image = uniformImage(320, 6, 0);
  for (int y = 0; y < image.height; ++y)
    for (int x = 160; x < image.width; ++x)
      for (int c = 0; c < 3; ++c) image.bgr[3 * (y * image.width + x) + c] = 200;
  return image;
}

int at(const CameraImage& image, int x, int y, int c) {
  return image.bgr[3 * (y * image.width + x) + c];
}

TEST(CameraEffects, ZeroEffectsLeaveTheFrameAndTheStreamAlone) {
  CameraImage image = verticalStep();
  const CameraImage before = image;
  RandomStream used(3), fresh(3);
  const AppliedCameraEffects applied = applyCameraEffects(image, CameraEffects{}, 1.5, used);
  EXPECT_EQ(image.bgr, before.bgr);
  EXPECT_EQ(applied.gain, 1.0);
  EXPECT_EQ(applied.offset, 0.0);
  EXPECT_EQ(used.nextU64(), fresh.nextU64());
  // The clean profile turns every effect off; realistic takes the world's keys.
  WorldConfig world;
  EXPECT_FALSE(CameraEffects::fromWorld(world).any());
  world.profile = "realistic";
  const CameraEffects realistic = CameraEffects::fromWorld(world);
  EXPECT_EQ(realistic.noise_stddev, world.camera_noise_stddev);
  EXPECT_EQ(realistic.gain_stddev, world.camera_gain_stddev);
  EXPECT_EQ(realistic.offset_stddev, world.camera_offset_stddev);
  EXPECT_EQ(realistic.blur_px_per_rad_s, world.camera_blur_px_per_rad_s);
}

// Box of length L centred on pixel x over a step at 159.5 (pixel 160 covers [159.5, 160.5]):
// the share of [x - L/2, x + L/2] beyond 159.5, times 200.
TEST(CameraEffects, MotionBlurOfAStepEdgeIsTheBoxAverage) {
  for (const double turn_rate : {2.0, -2.0, 1.3}) {
    CameraImage image = verticalStep();
    CameraEffects effects;
    effects.blur_px_per_rad_s = 4.0;
    RandomStream random(1);
    const AppliedCameraEffects applied = applyCameraEffects(image, effects, turn_rate, random);
    const double length = 4.0 * std::abs(turn_rate);
    EXPECT_DOUBLE_EQ(applied.blur_px, length);
    int ramp = 0;
    for (int x = 0; x < image.width; ++x) {
      const double share = std::clamp((x + 0.5 * length - 159.5) / length, 0.0, 1.0);
      for (int y = 0; y < image.height; ++y)
        for (int c = 0; c < 3; ++c)
          EXPECT_NEAR(at(image, x, y, c), 200.0 * share, 0.5 + 1e-9) << x << " L " << length;
      ramp += at(image, x, 0, 0) > 0 && at(image, x, 0, 0) < 200;
    }
    // Pixels strictly between black and 200: those whose box straddles the step.
    EXPECT_EQ(ramp, static_cast<int>(std::ceil(length)));
  }
  // A horizontal edge is not blurred; neither is anything at a turn rate under 1 px of blur.
  CameraImage rows = uniformImage(40, 10, 30);
  for (std::size_t i = rows.bgr.size() / 2; i < rows.bgr.size(); ++i) rows.bgr[i] = 220;
  const CameraImage before = rows;
  applyHorizontalMotionBlur(rows, 9.0);
  EXPECT_EQ(rows.bgr, before.bgr);
  CameraImage step = verticalStep();
  const CameraImage unblurred = step;
  CameraEffects effects;
  effects.blur_px_per_rad_s = 4.0;
  RandomStream random(2);
  applyCameraEffects(step, effects, 0.2, random);  // 0.8 px
  EXPECT_EQ(step.bgr, unblurred.bgr);
}

// Over many frames of a uniform grey 100: gain ~ N(1, 0.15) and offset ~ N(0, 8), one value per
// frame. Bounds: 4 standard errors of the mean and of the standard deviation (n = 4000).
TEST(CameraEffects, GainAndOffsetHaveTheirStatisticsAndAreOnePerFrame) {
  constexpr int kFrames = 4000;
  for (const bool gain : {true, false}) {
    CameraEffects effects;
    (gain ? effects.gain_stddev : effects.offset_stddev) = gain ? 0.15 : 8.0;
    RandomStream random(7, "camera-effects-test");
    double sum = 0, sum2 = 0;
    for (int frame = 0; frame < kFrames; ++frame) {
      CameraImage image = uniformImage(8, 8, 100);
      const AppliedCameraEffects applied = applyCameraEffects(image, effects, 0.0, random);
      for (std::uint8_t level : image.bgr) ASSERT_EQ(level, image.bgr[0]);  // one per frame
      EXPECT_EQ(image.bgr[0],
                static_cast<int>(std::floor(100.0 * applied.gain + applied.offset + 0.5)));
      const double x = gain ? applied.gain - 1.0 : applied.offset;
      sum += x;
      sum2 += x * x;
    }
    const double sigma = gain ? 0.15 : 8.0;
    const double mean = sum / kFrames, stddev = std::sqrt(sum2 / kFrames - mean * mean);
    EXPECT_NEAR(mean, 0.0, 4.0 * sigma / std::sqrt(kFrames)) << (gain ? "gain" : "offset");
    EXPECT_NEAR(stddev, sigma, 4.0 * sigma / std::sqrt(2.0 * kFrames))
        << (gain ? "gain" : "offset");
  }
}

// Pixel noise N(0, 4) rounded: variance 16 + 1/12 (rounding), zero mean, independent between
// neighbours; the same stream gives the same frame.
TEST(CameraEffects, PixelNoiseHasItsSpreadAndIsSeeded) {
  CameraEffects effects;
  effects.noise_stddev = 4.0;
  RandomStream a(9), b(9), c(10);
  CameraImage image = uniformImage(320, 240, 100), same = image, other = image;
  applyCameraEffects(image, effects, 0.0, a);
  applyCameraEffects(same, effects, 0.0, b);
  applyCameraEffects(other, effects, 0.0, c);
  EXPECT_EQ(image.bgr, same.bgr);
  EXPECT_NE(image.bgr, other.bgr);
  const double n = static_cast<double>(image.bgr.size());
  double sum = 0, sum2 = 0, cross = 0;
  for (std::size_t i = 0; i < image.bgr.size(); ++i) {
    const double d = image.bgr[i] - 100.0;
    sum += d;
    sum2 += d * d;
    if (i + 1 < image.bgr.size()) cross += d * (image.bgr[i + 1] - 100.0);
  }
  const double mean = sum / n, variance = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.0, 0.05);
  EXPECT_NEAR(std::sqrt(variance), std::sqrt(16.0 + 1.0 / 12.0), 0.05);
  EXPECT_NEAR(cross / n / variance, 0.0, 0.02);
}

TEST(CameraEffects, BadEffectsAreAnInputError) {
  CameraImage image = uniformImage(8, 8, 100);
  RandomStream random(1);
  CameraEffects effects;
  effects.noise_stddev = -1.0;
  EXPECT_THROW(applyCameraEffects(image, effects, 0.0, random), InputError);
  effects.noise_stddev = 1.0;
  EXPECT_THROW(applyCameraEffects(image, effects, std::nan(""), random), InputError);
  CameraImage empty;
  EXPECT_NO_THROW(applyCameraEffects(empty, effects, 0.0, random));
}

}  // namespace
}  // namespace marblebot
