#include "marblebot/eval/calibration_experiment.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "marblebot/core/error.h"
#include "marblebot/core/random.h"
#include "marblebot/map/occupancy_grid.h"

namespace marblebot::eval {
namespace {

constexpr double kBoardHeightM = 1.2;  // board centre above the floor
constexpr int kRendersPerView = 20;    // give up after this many renders per view wanted

using Vec3 = std::array<double, 3>;

Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec3 unit(const Vec3& a) {
  const double n = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  return {a[0] / n, a[1] / n, a[2] / n};
}

// A camera at `position` looking at `target`, rolled about its optical axis (rad).
CameraPose lookAt(const Vec3& position, const Vec3& target, double roll) {
  const Vec3 z = unit({target[0] - position[0], target[1] - position[1], target[2] - position[2]});
  const Vec3 x0 = unit(cross(z, {0.0, 0.0, 1.0}));  // right, level
  const Vec3 y0 = cross(z, x0);                     // down
  const double c = std::cos(roll), s = std::sin(roll);
  const Vec3 x{c * x0[0] + s * y0[0], c * x0[1] + s * y0[1], c * x0[2] + s * y0[2]};
  const Vec3 y = cross(z, x);
  CameraPose pose;
  pose.position = position;
  pose.rotation = {x[0], y[0], z[0], x[1], y[1], z[1], x[2], y[2], z[2]};
  return pose;
}

// Board in the world plane y = 0, centred at (0, 0, kBoardHeightM).
CheckerboardTarget makeBoard(const CalibrationExperimentOptions& o) {
  CheckerboardTarget board;
  board.square_m = o.square_m;
  board.inner_cols = o.inner_cols;
  board.inner_rows = o.inner_rows;
  board.x_axis = {1, 0, 0};
  board.y_axis = {0, 0, -1};
  board.origin = {-0.5 * (o.inner_cols - 1) * o.square_m, 0.0,
                  kBoardHeightM + 0.5 * (o.inner_rows - 1) * o.square_m};
  return board;
}

// Q, the rotation taking e_z to the unit vector d (about e_z x d, Rodrigues' formula).
std::array<double, 9> rotationFromAxisTo(const Vec3& d) {
  const Vec3 axis = cross({0.0, 0.0, 1.0}, d);
  const double s = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
  const double c = d[2];
  std::array<double, 9> q{1, 0, 0, 0, 1, 0, 0, 0, 1};
  if (s <= 1e-12) return q;
  const Vec3 k{axis[0] / s, axis[1] / s, axis[2] / s};
  const std::array<double, 9> kx{0, -k[2], k[1], k[2], 0, -k[0], -k[1], k[0], 0};
  std::array<double, 9> kx2{};
  for (int r = 0; r < 3; ++r)
    for (int col = 0; col < 3; ++col)
      for (int m = 0; m < 3; ++m) kx2[r * 3 + col] += kx[r * 3 + m] * kx[m * 3 + col];
  for (int i = 0; i < 9; ++i) q[i] += s * kx[i] + (1.0 - c) * kx2[i];
  return q;
}

// Rotates a camera about its optical centre so that the ray that was its optical axis passes
// through the normalised image point (x, y): the aimed point then appears off centre.
CameraPose offsetAim(const CameraPose& pose, double x, double y) {
  const std::array<double, 9> q = rotationFromAxisTo(unit({x, y, 1.0}));
  CameraPose out = pose;  // the new camera is R Q^T
  for (int r = 0; r < 3; ++r)
    for (int col = 0; col < 3; ++col) {
      double sum = 0.0;
      for (int m = 0; m < 3; ++m) sum += pose.rotation[r * 3 + m] * q[col * 3 + m];
      out.rotation[r * 3 + col] = sum;
    }
  return out;
}

// A seeded random view: the camera in front of the board at 1.1-2.6 board widths, up to 40 deg
// off its normal, rolled up to 30 deg, turned so that the board centre lands anywhere within
// 0.7 of the half-image from the centre: boards near the image corners constrain k1 and k2.
CameraPose randomView(const CalibrationExperimentOptions& o, const CameraConfig& camera,
                      RandomStream& random) {
  const double width = (o.inner_cols + 1) * o.square_m;
  const double azimuth = degToRad(random.uniform(-40.0, 40.0));
  const double elevation = degToRad(random.uniform(-30.0, 30.0));
  const double range = width * random.uniform(1.1, 2.6);
  const Vec3 centre{0.0, 0.0, kBoardHeightM};
  const Vec3 position{centre[0] + range * std::sin(azimuth) * std::cos(elevation),
                      centre[1] - range * std::cos(azimuth) * std::cos(elevation),
                      centre[2] + range * std::sin(elevation)};
  const CameraPose aimed = lookAt(position, centre, degToRad(random.uniform(-30.0, 30.0)));
  const double f = focalLengthPx(camera);
  const double x = random.uniform(-0.7, 0.7) * 0.5 * camera.width_px / f;
  const double y = random.uniform(-0.7, 0.7) * 0.5 * camera.height_px / f;
  return offsetAim(aimed, x, y);
}

// The configured camera at `factor` times the resolution: the same field of view, distortion
// (focal-normalised) and pixel grid, each pixel split into factor x factor sub-pixels. Pixel u
// covers sub-pixels factor u .. factor u + factor - 1, whose centre is factor u + (factor - 1) / 2.
CameraConfig supersampled(const CameraConfig& camera, int factor) {
  CameraConfig fine = camera;
  fine.width_px = camera.width_px * factor;
  fine.height_px = camera.height_px * factor;
  fine.cx_px = factor * camera.cx_px + 0.5 * (factor - 1);
  fine.cy_px = factor * camera.cy_px + 0.5 * (factor - 1);
  fine.noise_stddev = 0.0;  // noise is added per output pixel
  return fine;
}

// Box average of factor x factor sub-pixels plus the configured pixel noise.
CameraImage downsample(const CameraImage& fine, int factor, double noise_stddev,
                       RandomStream& noise) {
  CameraImage out;
  out.width = fine.width / factor;
  out.height = fine.height / factor;
  out.bgr.resize(static_cast<std::size_t>(out.width) * out.height * 3);
  const double scale = 1.0 / (factor * factor);
  auto sub_pixel = [&](int v, int u, int ch) {
    return fine.bgr[(static_cast<std::size_t>(v) * fine.width + u) * 3 + ch];
  };
  for (int v = 0; v < out.height; ++v)
    for (int u = 0; u < out.width; ++u)
      for (int ch = 0; ch < 3; ++ch) {
        double sum = 0.0;
        for (int dv = 0; dv < factor; ++dv)
          for (int du = 0; du < factor; ++du)
            sum += sub_pixel(v * factor + dv, u * factor + du, ch);
        double value = sum * scale;
        if (noise_stddev > 0.0) value += noise.gaussian(0.0, noise_stddev);
        out.bgr[(static_cast<std::size_t>(v) * out.width + u) * 3 + ch] =
            static_cast<std::uint8_t>(std::clamp(std::lround(value), 0L, 255L));
      }
  return out;
}

// The views whose board was found; the first image and the render count into `result`.
std::vector<ChessboardCorners> findViews(const Config& config,
                                         const CalibrationExperimentOptions& o,
                                         CalibrationExperimentResult& result) {
  const CameraConfig& camera = config.camera;
  const OccupancyGrid grid(100, 100, 0.1, {-5.0, -5.0});  // no walls
  const CameraRenderer renderer(grid, supersampled(camera, o.supersample), config.marbles.radius_m);
  const CheckerboardTarget board = makeBoard(o);
  RandomStream random(o.seed, "calibrate");
  RandomStream noise(o.seed, "calibrate-noise");
  std::vector<ChessboardCorners> views;
  while (static_cast<int>(views.size()) < o.views && result.rendered < kRendersPerView * o.views) {
    const CameraImage image =
        downsample(renderer.renderFrom(randomView(o, camera, random), {}, board), o.supersample,
                   camera.noise_stddev, noise);
    ++result.rendered;
    ChessboardCorners corners =
        findChessboard({image.bgr.data(), image.width, image.height}, o.inner_cols, o.inner_rows);
    if (!corners.found) continue;
    if (views.empty()) result.first_view = image;
    views.push_back(std::move(corners));
  }
  return views;
}

struct ParameterRow {
  const char* name;
  double truth, ceres, opencv;
};

std::vector<ParameterRow> parameterRows(const CalibrationExperimentResult& r) {
  const CameraIntrinsics& t = r.truth;
  const CameraIntrinsics& c = r.ceres.intrinsics;
  const CameraIntrinsics& v = r.opencv.intrinsics;
  return {{"fx", t.fx, c.fx, v.fx}, {"fy", t.fy, c.fy, v.fy}, {"cx", t.cx, c.cx, v.cx},
          {"cy", t.cy, c.cy, v.cy}, {"k1", t.k1, c.k1, v.k1}, {"k2", t.k2, c.k2, v.k2},
          {"p1", t.p1, c.p1, v.p1}, {"p2", t.p2, c.p2, v.p2}};
}

}  // namespace

void CalibrationExperimentOptions::validate() const {
  if (supersample < 1 || supersample > 8)
    throw InputError("--supersample " + std::to_string(supersample) + ": expected in [1, 8]");
  if (views < 3 || views > 500)
    throw InputError("--views " + std::to_string(views) + ": expected in [3, 500]");
  if (inner_cols < 3 || inner_cols > 30 || inner_rows < 3 || inner_rows > 30)
    throw InputError("--cols/--rows " + std::to_string(inner_cols) + "x" +
                     std::to_string(inner_rows) + ": inner corners expected in [3, 30] each");
  if (!(square_m >= 0.005 && square_m <= 1.0))
    throw InputError("--square " + std::to_string(square_m) + ": expected in [0.005, 1] m");
}

CalibrationExperimentResult runCalibrationExperiment(const Config& config,
                                                     const CalibrationExperimentOptions& o) {
  CalibrationExperimentResult result;
  const std::vector<ChessboardCorners> views = findViews(config, o, result);
  if (static_cast<int>(views.size()) < o.views)
    throw RunError("calibrate: the board was found in only " + std::to_string(views.size()) +
                   " of " + std::to_string(result.rendered) + " rendered views");
  const CameraConfig& camera = config.camera;
  const BoardGeometry geometry{o.inner_cols, o.inner_rows, o.square_m};
  result.ceres =
      calibrateWithCeres(views, geometry, camera.width_px, camera.height_px, camera.hfov_rad);
  result.opencv = calibrateWithOpenCv(views, geometry, camera.width_px, camera.height_px);
  const double f = focalLengthPx(camera);
  result.truth = {f, f, camera.cx_px, camera.cy_px, camera.k1, camera.k2, camera.p1, camera.p2};
  return result;
}

std::string percentError(double estimate, double truth) {
  char buffer[32];
  if (std::abs(truth) < 1e-12)
    std::snprintf(buffer, sizeof buffer, "(abs %+.2e)", estimate - truth);
  else
    std::snprintf(buffer, sizeof buffer, "%+.3f", 100.0 * (estimate - truth) / std::abs(truth));
  return buffer;
}

CalibrationAcceptance calibrationAcceptance(const CameraIntrinsics& truth,
                                            const CameraIntrinsics& e) {
  auto within = [](double v, double t, double tol) { return std::abs(v - t) <= tol * std::abs(t); };
  return {within(e.fx, truth.fx, 0.005) && within(e.fy, truth.fy, 0.005),
          within(e.k1, truth.k1, 0.05) && within(e.k2, truth.k2, 0.05)};
}

std::string calibrationTableText(const CalibrationExperimentResult& r) {
  std::ostringstream table;
  char line[256];
  std::snprintf(line, sizeof line, "%-4s %12s %12s %12s %12s %12s\n", "", "true", "ceres",
                "ceres err %", "opencv", "opencv err %");
  table << line;
  for (const ParameterRow& p : parameterRows(r)) {
    std::snprintf(line, sizeof line, "%-4s %12.6g %12.6g %12s %12.6g %12s\n", p.name, p.truth,
                  p.ceres, percentError(p.ceres, p.truth).c_str(), p.opencv,
                  percentError(p.opencv, p.truth).c_str());
    table << line;
  }
  std::snprintf(line, sizeof line,
                "views %d (of %d rendered), reprojection RMS: ceres %.4f px (%s, %d iterations), "
                "opencv %.4f px\n",
                r.ceres.views, r.rendered, r.ceres.rms_px, toString(r.ceres.status),
                r.ceres.iterations, r.opencv.rms_px);
  table << line;
  const CalibrationAcceptance ok = calibrationAcceptance(r.truth, r.ceres.intrinsics);
  table << "acceptance (ceres): f within 0.5 %: " << (ok.focal ? "PASS" : "FAIL")
        << "; k1, k2 within 5 %: " << (ok.distortion ? "PASS" : "FAIL") << "\n";
  return table.str();
}

std::string calibrationCsv(const CalibrationExperimentResult& r) {
  std::ostringstream csv;
  csv << "parameter,true,ceres,ceres_error_percent,opencv,opencv_error_percent\n";
  for (const ParameterRow& p : parameterRows(r))
    csv << p.name << ',' << p.truth << ',' << p.ceres << ',' << percentError(p.ceres, p.truth)
        << ',' << p.opencv << ',' << percentError(p.opencv, p.truth) << '\n';
  csv << "rms_px,," << r.ceres.rms_px << ",," << r.opencv.rms_px << ",\n";
  return csv.str();
}

std::vector<std::string> calibrationOutputFiles() {
  return {"calibration.csv", "board.png"};
}

void writeCalibrationOutputs(const CalibrationExperimentResult& result,
                             const OutputDirectory& out) {
  out.writeText("calibration.csv", calibrationCsv(result));
  writeCameraImagePng(result.first_view, out.temporaryPath("board.png"));
  out.commit("board.png");
}

}  // namespace marblebot::eval
