// Camera calibration: see include/marblebot/vision/calibration.h.
#include "marblebot/vision/calibration.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>

namespace marblebot {
namespace {

constexpr int kSubPixHalfWindow = 5;
constexpr double kSubPixBlurSigmaPx = 1.0;
constexpr int kMaxIterations = 200;

std::vector<cv::Point3f> boardPoints(const BoardGeometry& b) {
  std::vector<cv::Point3f> points;
  for (int j = 0; j < b.inner_rows; ++j)
    for (int i = 0; i < b.inner_cols; ++i)
      points.emplace_back(static_cast<float>(i * b.square_m), static_cast<float>(j * b.square_m),
                          0.f);
  return points;
}

bool usable(const ChessboardCorners& v, const BoardGeometry& b) {
  return v.found && v.corners.size() == static_cast<std::size_t>(b.inner_cols * b.inner_rows);
}

// Reprojection residual (px) of one board corner: intrinsics [fx, fy, cx, cy, k1, k2, p1, p2],
// view pose [angle-axis (3), translation (3)] board -> camera. OpenCV's projection model.
struct ReprojectionResidual {
  double X, Y, u, v;

  template <typename T>
  bool operator()(const T* const k, const T* const pose, T* residual) const {
    const T board[3] = {T(X), T(Y), T(0.0)};
    T p[3];
    ceres::AngleAxisRotatePoint(pose, board, p);
    p[0] += pose[3];
    p[1] += pose[4];
    p[2] += pose[5];
    const T x = p[0] / p[2], y = p[1] / p[2];
    const T r2 = x * x + y * y;
    const T radial = T(1.0) + r2 * (k[4] + r2 * k[5]);
    const T xd = x * radial + T(2.0) * k[6] * x * y + k[7] * (r2 + T(2.0) * x * x);
    const T yd = y * radial + k[6] * (r2 + T(2.0) * y * y) + T(2.0) * k[7] * x * y;
    residual[0] = k[0] * xd + k[2] - u;
    residual[1] = k[1] * yd + k[3] - v;
    return true;
  }
};

}  // namespace

const char* toString(CalibrationStatus status) {
  switch (status) {
    case CalibrationStatus::kOk:
      return "ok";
    case CalibrationStatus::kTooFewViews:
      return "too_few_views";
    case CalibrationStatus::kNoConvergence:
      return "no_convergence";
  }
  return "unknown";
}

ChessboardCorners findChessboard(const BgrImageView& frame, int inner_cols, int inner_rows) {
  ChessboardCorners out;
  if (frame.data == nullptr || frame.width <= 0 || frame.height <= 0 || inner_cols < 2 ||
      inner_rows < 2)
    return out;
  const cv::Mat bgr(frame.height, frame.width, CV_8UC3, const_cast<std::uint8_t*>(frame.data));
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  std::vector<cv::Point2f> corners;
  if (!cv::findChessboardCorners(grey, cv::Size(inner_cols, inner_rows), corners,
                                 cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE))
    return out;
  // A light blur: cornerSubPix then works on smooth gradients, not the noise of single pixels.
  cv::GaussianBlur(grey, grey, cv::Size(0, 0), kSubPixBlurSigmaPx);
  cv::cornerSubPix(grey, corners, cv::Size(kSubPixHalfWindow, kSubPixHalfWindow), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-3));
  out.found = true;
  for (const cv::Point2f& c : corners) out.corners.push_back({c.x, c.y});
  return out;
}

CalibrationResult calibrateWithCeres(const std::vector<ChessboardCorners>& views,
                                     const BoardGeometry& board, int width_px, int height_px,
                                     double nominal_hfov_rad) {
  CalibrationResult result;
  const std::vector<cv::Point3f> object = boardPoints(board);
  std::vector<const ChessboardCorners*> used;
  for (const ChessboardCorners& v : views)
    if (usable(v, board)) used.push_back(&v);
  result.views = static_cast<int>(used.size());
  if (used.size() < 3) {
    result.status = CalibrationStatus::kTooFewViews;
    return result;
  }
  const double f0 = width_px / (2.0 * std::tan(nominal_hfov_rad / 2.0));
  double k[8] = {f0, f0, (width_px - 1) / 2.0, (height_px - 1) / 2.0, 0, 0, 0, 0};
  const cv::Matx33d k0(f0, 0, k[2], 0, f0, k[3], 0, 0, 1);
  std::vector<std::array<double, 6>> poses(used.size());
  ceres::Problem problem;
  for (std::size_t v = 0; v < used.size(); ++v) {
    std::vector<cv::Point2f> image;
    for (const auto& c : used[v]->corners)
      image.emplace_back(static_cast<float>(c[0]), static_cast<float>(c[1]));
    cv::Vec3d rvec, tvec;
    cv::solvePnP(object, image, k0, cv::noArray(), rvec, tvec);
    poses[v] = {rvec[0], rvec[1], rvec[2], tvec[0], tvec[1], tvec[2]};
    for (std::size_t i = 0; i < object.size(); ++i) {
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<ReprojectionResidual, 2, 8, 6>(new ReprojectionResidual{
              object[i].x, object[i].y, used[v]->corners[i][0], used[v]->corners[i][1]}),
          nullptr, k, poses[v].data());
    }
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::SPARSE_SCHUR;  // poses eliminated, intrinsics kept
  options.max_num_iterations = kMaxIterations;
  options.function_tolerance = 1e-12;
  options.parameter_tolerance = 1e-12;
  options.logging_type = ceres::SILENT;
  options.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  result.iterations = static_cast<int>(summary.iterations.size());
  result.status = summary.termination_type == ceres::CONVERGENCE
                      ? CalibrationStatus::kOk
                      : CalibrationStatus::kNoConvergence;
  const int residuals = problem.NumResiduals();
  // final_cost = 0.5 sum r^2 (2 residuals per corner): RMS of the 2D error per corner, as
  // cv::calibrateCamera reports it.
  result.rms_px = std::sqrt(2.0 * summary.final_cost / std::max(residuals / 2, 1));
  result.intrinsics = {k[0], k[1], k[2], k[3], k[4], k[5], k[6], k[7]};
  return result;
}

CalibrationResult calibrateWithOpenCv(const std::vector<ChessboardCorners>& views,
                                      const BoardGeometry& board, int width_px, int height_px) {
  CalibrationResult result;
  const std::vector<cv::Point3f> object = boardPoints(board);
  std::vector<std::vector<cv::Point3f>> objects;
  std::vector<std::vector<cv::Point2f>> images;
  for (const ChessboardCorners& v : views) {
    if (!usable(v, board)) continue;
    objects.push_back(object);
    std::vector<cv::Point2f> image;
    for (const auto& c : v.corners)
      image.emplace_back(static_cast<float>(c[0]), static_cast<float>(c[1]));
    images.push_back(image);
  }
  result.views = static_cast<int>(images.size());
  if (images.size() < 3) {
    result.status = CalibrationStatus::kTooFewViews;
    return result;
  }
  cv::Mat k = cv::Mat::eye(3, 3, CV_64F), dist;
  std::vector<cv::Mat> rvecs, tvecs;
  // calibrateCamera returns the RMS of the per-corner 2D reprojection error.
  result.rms_px = cv::calibrateCamera(objects, images, cv::Size(width_px, height_px), k, dist,
                                      rvecs, tvecs, cv::CALIB_FIX_K3);
  result.intrinsics = {k.at<double>(0, 0), k.at<double>(1, 1), k.at<double>(0, 2),
                       k.at<double>(1, 2), dist.at<double>(0), dist.at<double>(1),
                       dist.at<double>(2), dist.at<double>(3)};
  return result;
}

}  // namespace marblebot
