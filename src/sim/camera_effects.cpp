// Camera effects: see include/marblebot/sim/camera_effects.h.
#include "marblebot/sim/camera_effects.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "marblebot/core/error.h"

namespace marblebot {
namespace {

void requireEffect(const char* name, double value) {
  if (!(value >= 0.0) || !std::isfinite(value))
    throw InputError(std::string("camera effects: ") + name + " " + std::to_string(value) +
                     ": expected a finite value >= 0");
}

// Weights of the centred box of length `length_px` over the pixel offsets -reach .. reach:
// the overlap of each pixel [j - 1/2, j + 1/2] with [-L/2, L/2], over L (they sum to 1).
std::vector<double> boxKernel(double length_px, int& reach) {
  const double half = 0.5 * length_px;
  reach = static_cast<int>(std::ceil(half - 0.5));
  std::vector<double> weights(2 * reach + 1);
  for (int j = -reach; j <= reach; ++j)
    weights[j + reach] =
        std::max(0.0, std::min(j + 0.5, half) - std::max(j - 0.5, -half)) / length_px;
  return weights;
}

// The blur of every row into `out` (floats, same layout as the image).
void blurRows(const CameraImage& image, double length_px, std::vector<float>& out) {
  int reach = 0;
  const std::vector<double> weights = boxKernel(length_px, reach);
  const int w = image.width;
  out.assign(image.bgr.size(), 0.f);
  for (int y = 0; y < image.height; ++y) {
    const std::uint8_t* row = image.bgr.data() + static_cast<std::size_t>(y) * w * 3;
    float* target = out.data() + static_cast<std::size_t>(y) * w * 3;
    for (int x = 0; x < w; ++x) {
      double sum[3] = {0.0, 0.0, 0.0};
      for (int j = -reach; j <= reach; ++j) {
        const int source = std::clamp(x + j, 0, w - 1);  // edge pixels repeated
        const double weight = weights[j + reach];
        for (int c = 0; c < 3; ++c) sum[c] += weight * row[3 * source + c];
      }
      for (int c = 0; c < 3; ++c) target[3 * x + c] = static_cast<float>(sum[c]);
    }
  }
}

std::uint8_t toGreyLevel(double value) {
  return static_cast<std::uint8_t>(std::clamp(std::floor(value + 0.5), 0.0, 255.0));
}

}  // namespace

CameraEffects CameraEffects::fromWorld(const WorldConfig& world) {
  CameraEffects effects;
  if (!world.realistic()) return effects;
  effects.noise_stddev = world.camera_noise_stddev;
  effects.gain_stddev = world.camera_gain_stddev;
  effects.offset_stddev = world.camera_offset_stddev;
  effects.blur_px_per_rad_s = world.camera_blur_px_per_rad_s;
  return effects;
}

void applyHorizontalMotionBlur(CameraImage& image, double length_px) {
  if (!(length_px > 1.0) || image.bgr.empty() || image.width <= 0) return;
  std::vector<float> blurred;
  blurRows(image, length_px, blurred);
  for (std::size_t i = 0; i < blurred.size(); ++i) image.bgr[i] = toGreyLevel(blurred[i]);
}

AppliedCameraEffects applyCameraEffects(CameraImage& image, const CameraEffects& effects,
                                        double turn_rate_rad_s, RandomStream& random) {
  requireEffect("noise_stddev", effects.noise_stddev);
  requireEffect("gain_stddev", effects.gain_stddev);
  requireEffect("offset_stddev", effects.offset_stddev);
  requireEffect("blur_px_per_rad_s", effects.blur_px_per_rad_s);
  if (!std::isfinite(turn_rate_rad_s))
    throw InputError("camera effects: turn rate " + std::to_string(turn_rate_rad_s) +
                     ": expected finite");
  AppliedCameraEffects applied;
  if (!effects.any() || image.bgr.empty() || image.width <= 0 || image.height <= 0) return applied;
  applied.blur_px = effects.blur_px_per_rad_s * std::abs(turn_rate_rad_s);
  if (!(applied.blur_px > 1.0)) applied.blur_px = 0.0;
  if (effects.gain_stddev > 0.0) applied.gain = random.gaussian(1.0, effects.gain_stddev);
  if (effects.offset_stddev > 0.0) applied.offset = random.gaussian(0.0, effects.offset_stddev);
  std::vector<float> values;
  if (applied.blur_px > 0.0)
    blurRows(image, applied.blur_px, values);
  else
    values.assign(image.bgr.begin(), image.bgr.end());
  const bool noisy = effects.noise_stddev > 0.0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    double value = applied.gain * values[i] + applied.offset;
    if (noisy) value += random.gaussian(0.0, effects.noise_stddev);
    image.bgr[i] = toGreyLevel(value);
  }
  return applied;
}

}  // namespace marblebot
