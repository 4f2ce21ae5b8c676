// calibrate: the percentage errors of the table (and the absolute error when the truth is 0)
// and issue #7's acceptance bounds (f within 0.5 %, k1 and k2 within 5 %), by hand.
#include "marblebot/eval/calibration_experiment.h"

#include <gtest/gtest.h>

#include "marblebot/core/error.h"

namespace marblebot::eval {
namespace {

TEST(PercentError, RelativeToTheTruthsMagnitude) {
  EXPECT_EQ(percentError(101.0, 100.0), "+1.000");
  EXPECT_EQ(percentError(99.5, 100.0), "-0.500");
  EXPECT_EQ(percentError(-0.11, -0.12), "+8.333");  // (-0.11 + 0.12) / 0.12
  EXPECT_EQ(percentError(0.5, 0.0), "(abs +5.00e-01)");
}

CameraIntrinsics intrinsics(double f, double k1, double k2) {
  CameraIntrinsics c;
  c.fx = c.fy = f, c.cx = 160, c.cy = 120, c.k1 = k1, c.k2 = k2;
  return c;
}

TEST(CalibrationAcceptance, FocalAndDistortionBounds) {
  const CameraIntrinsics truth = intrinsics(400.0, 0.25, -0.12);
  CameraIntrinsics e = intrinsics(401.9, 0.26, -0.125);  // 0.475 %, 4 %, 4.2 %
  CalibrationAcceptance ok = calibrationAcceptance(truth, e);
  EXPECT_TRUE(ok.focal);
  EXPECT_TRUE(ok.distortion);
  e.fy = 402.1;   // 0.525 %
  e.k2 = -0.127;  // 5.8 %
  ok = calibrationAcceptance(truth, e);
  EXPECT_FALSE(ok.focal);
  EXPECT_FALSE(ok.distortion);
}

TEST(CalibrationOptions, Ranges) {
  CalibrationExperimentOptions o;
  EXPECT_NO_THROW(o.validate());
  o.views = 2;
  EXPECT_THROW(o.validate(), InputError);
  o.views = 20, o.supersample = 9;
  EXPECT_THROW(o.validate(), InputError);
  o.supersample = 1, o.square_m = 0.001;
  EXPECT_THROW(o.validate(), InputError);
}

}  // namespace
}  // namespace marblebot::eval
