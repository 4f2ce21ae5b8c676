#pragma once
// Camera calibration from views of a planar checkerboard (robot stack: pixels only).
//
// Corners: cv::findChessboardCorners, then cv::cornerSubPix (5x5 half-window, for 320x240
// frames). Intrinsics: Zhang's method ("A flexible new technique for camera
// calibration", PAMI 2000): OpenCV's model (fx, fy, cx, cy, k1, k2, p1, p2; k3 held at 0) and
// one rigid pose per view refined jointly by Ceres over the reprojection residuals (px), from an
// initial guess (f from the nominal field of view, principal point at the image centre, no
// distortion; view poses by cv::solvePnP under that guess). cv::calibrateCamera is run on the
// same corners for comparison (same model: CALIB_FIX_K3).
#include <array>
#include <string>
#include <vector>

#include "marblebot/vision/marble_detector.h"

namespace marblebot {

struct CameraIntrinsics {
  double fx = 0, fy = 0, cx = 0, cy = 0;  ///< px
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0;  ///< OpenCV's Brown model (k3 = 0)
};

/// Inner corners of one view, row by row as OpenCV orders them (px, pixel centres at integers).
struct ChessboardCorners {
  bool found = false;
  std::vector<std::array<double, 2>> corners;
};

/// Finds the (inner_cols x inner_rows) inner corners of a checkerboard in a BGR frame.
/// Bad frames (empty, non-positive sizes) give found = false.
ChessboardCorners findChessboard(const BgrImageView& frame, int inner_cols, int inner_rows);

enum class CalibrationStatus { kOk, kTooFewViews, kNoConvergence };
const char* toString(CalibrationStatus status);

struct CalibrationResult {
  CalibrationStatus status = CalibrationStatus::kOk;
  CameraIntrinsics intrinsics;
  double rms_px = 0;  ///< reprojection RMS over all corners
  int views = 0;
  int iterations = 0;  ///< solver iterations (Ceres) or 0 (OpenCV)
};

/// The board's corner grid in its own plane (m): corner k = (k % cols, k / cols) * square.
struct BoardGeometry {
  int inner_cols = 8;
  int inner_rows = 6;
  double square_m = 0.1;
};

/// Ceres calibration over the views whose corners were found (>= 3 needed). nominal_hfov_rad
/// and the image size give the initial guess only.
CalibrationResult calibrateWithCeres(const std::vector<ChessboardCorners>& views,
                                     const BoardGeometry& board, int width_px, int height_px,
                                     double nominal_hfov_rad);

/// cv::calibrateCamera on the same corners (CALIB_FIX_K3), for comparison.
CalibrationResult calibrateWithOpenCv(const std::vector<ChessboardCorners>& views,
                                      const BoardGeometry& board, int width_px, int height_px);

}  // namespace marblebot
