#pragma once
// `marblebot calibrate`: renders a checkerboard from seeded random poses with the configured
// camera (true intrinsics and Brown distortion), finds its corners with OpenCV, estimates fx,
// fy, cx, cy, k1, k2, p1, p2 with Ceres (Zhang's method, reprojection residuals over intrinsics
// and board poses) and with cv::calibrateCamera, and compares both with the true values.
// Acceptance (issue #7, item 6): f within 0.5 %, k1 and k2 within 5 % of the true values.
// Outputs: calibration.csv, board.png (the first view found); the table is printed.
//
// Each view is rendered at `supersample` times the resolution and box-averaged down (a sensor
// integrates light over each pixel's area; one sample per pixel leaves staircase edges that
// bias sub-pixel corners by a few 1/100 px, enough to move k2 by 10-30 %), then the configured
// pixel noise is added.
#include <cstdint>
#include <string>
#include <vector>

#include "marblebot/core/config.h"
#include "marblebot/report/output_directory.h"
#include "marblebot/sim/camera.h"
#include "marblebot/vision/calibration.h"

namespace marblebot::eval {

struct CalibrationExperimentOptions {
  int views = 20;          ///< views of the board found and used, [3, 500]
  int inner_cols = 8;      ///< inner corners per row, [3, 30]
  int inner_rows = 6;      ///< inner corners per column, [3, 30]
  double square_m = 0.06;  ///< [0.005, 1]
  int supersample = 4;     ///< sub-pixels per pixel side, [1, 8]
  std::uint64_t seed = 1;  ///< of the views ("calibrate") and the pixel noise
  void validate() const;   ///< InputError naming the flag
};

struct CalibrationExperimentResult {
  CameraIntrinsics truth;  ///< the configured camera's
  CalibrationResult ceres, opencv;
  int rendered = 0;        ///< views rendered to find options.views boards
  CameraImage first_view;  ///< the first view whose board was found
};
/// Throws RunError when the board is found in fewer than options.views of 20 x views renders.
CalibrationExperimentResult runCalibrationExperiment(const Config& config,
                                                     const CalibrationExperimentOptions& options);

/// The error of an estimate in % of |truth| ("%+.3f"), or "(abs %+.2e)" when the truth is 0.
std::string percentError(double estimate, double truth);
/// Issue #7's bounds on an estimate: fx and fy within 0.5 %, k1 and k2 within 5 %.
struct CalibrationAcceptance {
  bool focal = false;
  bool distortion = false;
};
CalibrationAcceptance calibrationAcceptance(const CameraIntrinsics& truth,
                                            const CameraIntrinsics& estimate);

/// The printed table (with the views, RMS and acceptance lines) and calibration.csv.
std::string calibrationTableText(const CalibrationExperimentResult& result);
std::string calibrationCsv(const CalibrationExperimentResult& result);
std::vector<std::string> calibrationOutputFiles();
/// calibration.csv and board.png.
void writeCalibrationOutputs(const CalibrationExperimentResult& result, const OutputDirectory& out);

}  // namespace marblebot::eval
