#pragma once
// Realistic camera effects on a rendered frame (issue #19, world.profile realistic; ground truth
// side: the robot is told none of it). In the order a camera produces them:
//   1. horizontal motion blur: a box of length L = blur_px_per_rad_s * |turn rate| px centred on
//      each pixel (the image sweeps horizontally while the robot turns during the exposure);
//      pixel j's weight is the overlap of [j - 1/2, j + 1/2] with [-L/2, L/2], over L, and the
//      frame's edge pixels are repeated beyond it (L <= 1 px: no blur);
//   2. exposure: every channel value p becomes gain * p + offset, gain ~ N(1, gain_stddev) and
//      offset ~ N(0, offset_stddev) grey levels, both drawn once per frame;
//   3. sensor noise: N(0, noise_stddev) grey levels per channel and pixel;
// then rounded to the nearest grey level and clamped to [0, 255].
// Draws come from the caller's RandomStream (e.g. RandomStream(seed, "camera-effects")), in a
// fixed order (gain, offset, then the pixels row-major, B G R): same stream, same frame. A draw
// is made only for an effect that is on (its stddev > 0), so zero effects draw nothing and leave
// the frame byte-identical.
#include "marblebot/sim/simulator_side.h"

#include "marblebot/core/config.h"
#include "marblebot/core/random.h"
#include "marblebot/sim/camera.h"

namespace marblebot {

/// What applyCameraEffects does to a frame; all zero: nothing.
struct CameraEffects {
  double noise_stddev = 0.0;       ///< per pixel and channel (grey levels)
  double gain_stddev = 0.0;        ///< per frame, relative (gain 1 +- this)
  double offset_stddev = 0.0;      ///< per frame (grey levels)
  double blur_px_per_rad_s = 0.0;  ///< motion blur length per rad/s of turn rate (px)

  /// The world's camera keys when world.profile is realistic; all zero when clean.
  static CameraEffects fromWorld(const WorldConfig& world);
  bool any() const {
    return noise_stddev > 0.0 || gain_stddev > 0.0 || offset_stddev > 0.0 ||
           blur_px_per_rad_s > 0.0;
  }
};

/// What one call drew (for logs and tests).
struct AppliedCameraEffects {
  double gain = 1.0;     ///< exposure gain applied
  double offset = 0.0;   ///< exposure offset (grey levels)
  double blur_px = 0.0;  ///< motion blur length (px; 0: none)
};

/// Applies `effects` to `image` in place. turn_rate_rad_s: the robot's true turn rate during
/// the frame (rad/s, either sign). Throws InputError for a negative or non-finite effect or
/// turn rate; an empty image is left as it is.
AppliedCameraEffects applyCameraEffects(CameraImage& image, const CameraEffects& effects,
                                        double turn_rate_rad_s, RandomStream& random);

/// The horizontal box blur of step 1 alone (length_px <= 1: unchanged).
void applyHorizontalMotionBlur(CameraImage& image, double length_px);

}  // namespace marblebot
