// `marblebot eval hough` and `marblebot eval distance`: the seed's journals A4 (detection) and
// A5 (distance) redone over seeds and positions (issue #7). Each trial renders one frame with
// one marble at a random range (1 to 12 m from the optical centre) and bearing across the field
// of view, seen from the centre of a 50 x 50 m walled room with a few pillars behind, with the
// configured camera, with and without pixel noise; the detector sees pixels only. Ground truth
// (independent of the detector): the sphere centre's pinhole projection in the undistorted image,
// f tan(beta) for the radius (beta = asin(R / range)), range and bearing from the optical centre.
// "Fully in view": 72 points of the sphere's limb circle all project (cv::projectPoints, through
// projectWorldPoints) inside the frame with a 1 px margin. A detection is the marble when its
// centre is within max(3 px, r / 2) of the truth; any other detection is invented.
// Per distance bin: recall (fully in view), precision (all frames), centre error (px), radius
// error (%), distance MAE (%), distance bias (%), bearing error (deg); rows for 1-8 m and 8-12 m.
// `eval hough` writes hough.csv and hough.png, `eval distance` distance.csv and distance.png; the
// CSV has every column in both.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "cli_common.h"
#include "marblebot/core/config.h"
#include "marblebot/core/error.h"
#include "marblebot/core/random.h"
#include "marblebot/map/occupancy_grid.h"
#include "marblebot/report/charts.h"
#include "marblebot/report/output_directory.h"
#include "marblebot/sim/camera.h"
#include "marblebot/vision/marble_detector.h"
#include "subcommand.h"

namespace marblebot::app {

// Shared by eval_distance_command.cpp (declared there).
Subcommand addMarbleVisionEval(CLI::App& eval, const std::string& name,
                               const std::string& description, bool distance_view);

namespace {

constexpr double kRoomHalfM = 25.0;
constexpr double kResolutionM = 0.05;
constexpr int kLimbPoints = 72;

struct MarbleEvalOptions {
  int runs = 10;
  int trials = 120;  // per run and noise condition
  double noise = 4.0;
  double min_range_m = 1.0;
  double max_range_m = 12.0;
  double bin_m = 1.0;
  std::uint64_t seed = 1;
  std::string config_path;
  std::vector<std::string> overrides;
  std::string out_dir;
};

OccupancyGrid makeRoom() {
  const int n = static_cast<int>(std::lround(2.0 * kRoomHalfM / kResolutionM));
  OccupancyGrid grid(n, n, kResolutionM, {-kRoomHalfM, -kRoomHalfM});
  for (int i = 0; i < n; ++i)
    for (int t = 0; t < 2; ++t) {
      grid.set({i, t}, CellState::kOccupied);
      grid.set({t, i}, CellState::kOccupied);
      grid.set({i, n - 1 - t}, CellState::kOccupied);
      grid.set({n - 1 - t, i}, CellState::kOccupied);
    }
  // Pillars 15-20 m out: wall edges and corners in the background of many frames.
  const double pillars[][2] = {{16, 3}, {-15, -6}, {4, 17}, {-7, -18}, {12, -14}, {-13, 12}};
  for (const auto& p : pillars) {
    const int c0 = static_cast<int>((p[0] + kRoomHalfM) / kResolutionM);
    const int r0 = static_cast<int>((p[1] + kRoomHalfM) / kResolutionM);
    for (int r = r0; r < r0 + 20; ++r)
      for (int c = c0; c < c0 + 20; ++c) grid.set({c, r}, CellState::kOccupied);
  }
  return grid;
}

struct Truth {
  double u = 0, v = 0, radius_px = 0, range_m = 0, bearing_rad = 0;
  bool in_view = false;
};

Truth truthOf(const CameraConfig& camera, double radius, const Pose2& robot, Point2 marble) {
  std::array<double, 9> r{};
  std::array<double, 3> o{};
  cameraExtrinsics(camera, robot, r, o);
  const std::array<double, 3> w{marble.x - o[0], marble.y - o[1], radius - o[2]};
  // Camera coordinates: R^T w (columns of R are the camera axes in the world).
  const double x = r[0] * w[0] + r[3] * w[1] + r[6] * w[2];
  const double y = r[1] * w[0] + r[4] * w[1] + r[7] * w[2];
  const double z = r[2] * w[0] + r[5] * w[1] + r[8] * w[2];
  const double f = focalLengthPx(camera);
  Truth t;
  t.range_m = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
  const double beta = std::asin(std::min(1.0, radius / t.range_m));
  t.radius_px = f * std::tan(beta);
  t.u = camera.cx_px + f * x / z;
  t.v = camera.cy_px + f * y / z;
  const double c = std::cos(robot.theta), s = std::sin(robot.theta);
  t.bearing_rad = std::atan2(-s * w[0] + c * w[1], c * w[0] + s * w[1]);
  // Limb circle: tangent points at distance range cos(beta) from the optical centre.
  const std::array<double, 3> a{w[0] / t.range_m, w[1] / t.range_m, w[2] / t.range_m};
  std::array<double, 3> e1{-a[1], a[0], 0.0};
  const double n1 = std::hypot(e1[0], e1[1]);
  e1 = {e1[0] / n1, e1[1] / n1, 0.0};
  const std::array<double, 3> e2{a[1] * e1[2] - a[2] * e1[1], a[2] * e1[0] - a[0] * e1[2],
                                 a[0] * e1[1] - a[1] * e1[0]};
  const double tangent = t.range_m * std::cos(beta);
  std::vector<std::array<double, 3>> limb;
  for (int k = 0; k < kLimbPoints; ++k) {
    const double phi = 2.0 * kPi * k / kLimbPoints;
    std::array<double, 3> p{};
    for (int i = 0; i < 3; ++i)
      p[i] = o[i] + tangent * (std::cos(beta) * a[i] +
                               std::sin(beta) * (std::cos(phi) * e1[i] + std::sin(phi) * e2[i]));
    limb.push_back(p);
  }
  t.in_view = true;
  for (const ProjectedPoint& p : projectWorldPoints(camera, robot, limb))
    t.in_view = t.in_view && p.in_view && p.u_px >= 0.5 && p.v_px >= 0.5 &&
                p.u_px <= camera.width_px - 1.5 && p.v_px <= camera.height_px - 1.5;
  return t;
}

struct BinStats {
  int trials = 0, in_view = 0, found_in_view = 0, detections = 0, true_detections = 0;
  double centre_sum = 0, centre_max = 0, radius_sum = 0, range_abs_sum = 0, range_sum = 0,
         bearing_sum = 0, bearing_max = 0;
  int measured = 0;  // matched detections (any visibility) with errors summed

  void add(const BinStats& o) {
    trials += o.trials, in_view += o.in_view, found_in_view += o.found_in_view;
    detections += o.detections, true_detections += o.true_detections, measured += o.measured;
    centre_sum += o.centre_sum, radius_sum += o.radius_sum, range_abs_sum += o.range_abs_sum;
    range_sum += o.range_sum, bearing_sum += o.bearing_sum;
    centre_max = std::max(centre_max, o.centre_max);
    bearing_max = std::max(bearing_max, o.bearing_max);
  }
  double ratio(double a, int b) const {
    return b > 0 ? a / b : std::numeric_limits<double>::quiet_NaN();
  }
  double recall() const { return ratio(100.0 * found_in_view, in_view); }
  double precision() const { return ratio(100.0 * true_detections, detections); }
  double centre() const { return ratio(centre_sum, measured); }
  double radius() const { return ratio(radius_sum, measured); }
  double rangeMae() const { return ratio(range_abs_sum, measured); }
  double rangeBias() const { return ratio(range_sum, measured); }
  double bearing() const { return ratio(bearing_sum, measured); }
};

void validate(const MarbleEvalOptions& o) {
  if (o.out_dir.empty()) throw InputError("--out '': expected a folder path");
  if (o.runs < 1 || o.runs > 10000)
    throw InputError("--runs " + std::to_string(o.runs) + ": expected in [1, 10000]");
  if (o.trials < 1 || o.trials > 100000)
    throw InputError("--trials " + std::to_string(o.trials) + ": expected in [1, 100000]");
  if (!(o.noise >= 0.0 && o.noise <= 100.0))
    throw InputError("--noise " + std::to_string(o.noise) + ": expected in [0, 100]");
  if (!(o.min_range_m >= 0.6 && o.max_range_m > o.min_range_m && o.max_range_m <= 40.0))
    throw InputError("--min-range/--max-range " + std::to_string(o.min_range_m) + "/" +
                     std::to_string(o.max_range_m) + ": expected 0.6 <= min < max <= 40 m");
  if (!(o.bin_m >= 0.1 && o.bin_m <= o.max_range_m - o.min_range_m))
    throw InputError("--bin " + std::to_string(o.bin_m) + ": expected in [0.1, max - min] m");
}

std::string fmt(double v, int decimals) {
  if (!std::isfinite(v)) return "-";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  return buffer;
}

int runMarbleEval(const MarbleEvalOptions& o, bool distance_view) {
  validate(o);
  const Config config = loadConfig(resolveDataPath(o.config_path), o.overrides);
  const double radius = config.marbles.radius_m;
  const OccupancyGrid room = makeRoom();
  const int bins = static_cast<int>(std::ceil((o.max_range_m - o.min_range_m) / o.bin_m - 1e-9));
  const std::vector<double> noise_levels{0.0, o.noise};
  std::vector<std::vector<BinStats>> stats(noise_levels.size(), std::vector<BinStats>(bins));
  VisionConfig vision = config.vision;
  vision.marble_radius_m = radius;
  vision.max_range_m = std::max(vision.max_range_m, o.max_range_m + 1.0);
  for (std::size_t n = 0; n < noise_levels.size(); ++n) {
    CameraConfig camera = config.camera;
    camera.noise_stddev = noise_levels[n];
    const CameraRenderer renderer(room, camera, radius);
    const MarbleDetector detector(camera, vision);
    for (int run = 0; run < o.runs; ++run) {
      RandomStream random(o.seed + run, "eval-marbles");
      RandomStream noise(o.seed + run, "eval-marbles-noise");
      for (int trial = 0; trial < o.trials; ++trial) {
        const Pose2 robot{random.uniform(-1.0, 1.0), random.uniform(-1.0, 1.0),
                          random.uniform(-kPi, kPi)};
        const double range = random.uniform(o.min_range_m, o.max_range_m);
        const double bearing = random.uniform(-0.5, 0.5) * camera.hfov_rad;
        const double horizontal =
            std::sqrt(std::max(0.0, range * range - std::pow(radius - camera.mount_height_m, 2)));
        const Point2 origin = robot.transform({camera.mount_x_m, 0.0});
        const Point2 marble{origin.x + horizontal * std::cos(robot.theta + bearing),
                            origin.y + horizontal * std::sin(robot.theta + bearing)};
        const Truth t = truthOf(camera, radius, robot, marble);
        const int bin =
            std::clamp(static_cast<int>((t.range_m - o.min_range_m) / o.bin_m), 0, bins - 1);
        BinStats& s = stats[n][bin];
        ++s.trials;
        if (t.in_view) ++s.in_view;
        const CameraImage image = renderer.render(robot, std::vector<Point2>{marble}, &noise);
        const DetectionResult result =
            detector.detect({image.bgr.data(), image.width, image.height});
        bool found = false;
        for (const MarbleDetection& d : result.marbles) {
          ++s.detections;
          const double centre = std::hypot(d.centre_u_px - t.u, d.centre_v_px - t.v);
          if (found || centre > std::max(3.0, 0.5 * t.radius_px)) continue;
          found = true;
          ++s.true_detections;
          ++s.measured;
          s.centre_sum += centre;
          s.centre_max = std::max(s.centre_max, centre);
          s.radius_sum += 100.0 * std::abs(d.radius_px - t.radius_px) / t.radius_px;
          s.range_abs_sum += 100.0 * std::abs(d.range_m - t.range_m) / t.range_m;
          s.range_sum += 100.0 * (d.range_m - t.range_m) / t.range_m;
          const double be = radToDeg(std::abs(angleDifference(d.bearing_rad, t.bearing_rad)));
          s.bearing_sum += be;
          s.bearing_max = std::max(s.bearing_max, be);
        }
        if (found && t.in_view) ++s.found_in_view;
      }
    }
  }
  // Table and CSV: one row per noise level and bin, then the 1-8 m and 8-12 m aggregates.
  std::ostringstream table, csv;
  csv << "noise_stddev,range_from_m,range_to_m,trials,fully_in_view,recall_percent,"
         "precision_percent,centre_error_px,centre_error_max_px,radius_error_percent,"
         "distance_mae_percent,distance_bias_percent,bearing_error_deg,bearing_error_max_deg\n";
  char line[320];
  std::snprintf(line, sizeof line, "%5s %11s %6s %6s %7s %7s %8s %8s %8s %8s %8s %8s\n", "noise",
                "range (m)", "trials", "inview", "recall%", "prec%", "centre", "radius%", "dist%",
                "bias%", "bear deg", "bear max");
  table << line;
  auto emit = [&](double noise, double from, double to, const BinStats& s) {
    std::snprintf(
        line, sizeof line, "%5.1f %5.1f-%-5.1f %6d %6d %7s %7s %8s %8s %8s %8s %8s %8s\n", noise,
        from, to, s.trials, s.in_view, fmt(s.recall(), 1).c_str(), fmt(s.precision(), 1).c_str(),
        fmt(s.centre(), 3).c_str(), fmt(s.radius(), 3).c_str(), fmt(s.rangeMae(), 3).c_str(),
        fmt(s.rangeBias(), 3).c_str(), fmt(s.bearing(), 4).c_str(), fmt(s.bearing_max, 4).c_str());
    table << line;
    csv << noise << ',' << from << ',' << to << ',' << s.trials << ',' << s.in_view << ','
        << fmt(s.recall(), 3) << ',' << fmt(s.precision(), 3) << ',' << fmt(s.centre(), 4) << ','
        << fmt(s.centre_max, 4) << ',' << fmt(s.radius(), 4) << ',' << fmt(s.rangeMae(), 4) << ','
        << fmt(s.rangeBias(), 4) << ',' << fmt(s.bearing(), 5) << ',' << fmt(s.bearing_max, 5)
        << '\n';
  };
  for (std::size_t n = 0; n < noise_levels.size(); ++n) {
    BinStats near, far;
    for (int b = 0; b < bins; ++b) {
      const double from = o.min_range_m + b * o.bin_m;
      const double to = std::min(o.max_range_m, from + o.bin_m);
      emit(noise_levels[n], from, to, stats[n][b]);
      (to <= 8.0 + 1e-9 ? near : far).add(stats[n][b]);
    }
    emit(noise_levels[n], o.min_range_m, 8.0, near);
    emit(noise_levels[n], 8.0, o.max_range_m, far);
  }
  // Plot: one panel per metric, one series per noise level.
  LineChart chart;
  chart.title = distance_view ? "eval distance: range and bearing error by distance"
                              : "eval hough: detection by distance";
  chart.x_label = "distance to the marble centre (m, bin centre)";
  for (int b = 0; b < bins; ++b) chart.x.push_back(o.min_range_m + (b + 0.5) * o.bin_m);
  auto panel = [&](const std::string& title, double reference, auto metric) {
    LinePanel p;
    p.title = title;
    p.reference = reference;
    for (std::size_t n = 0; n < noise_levels.size(); ++n) {
      LineSeries s;
      s.name = "noise " + fmt(noise_levels[n], 1);
      for (int b = 0; b < bins; ++b) s.y.push_back(metric(stats[n][b]));
      p.series.push_back(s);
    }
    chart.panels.push_back(p);
  };
  if (distance_view) {
    panel("distance MAE (%), bound 2 % to 8 m", 2.0,
          [](const BinStats& s) { return s.rangeMae(); });
    panel("distance bias (%)", -1.0, [](const BinStats& s) { return s.rangeBias(); });
    panel("bearing error (deg), bound 0.5", 0.5, [](const BinStats& s) { return s.bearing(); });
    panel("recall (%)", 95.0, [](const BinStats& s) { return s.recall(); });
  } else {
    panel("recall (%), bound 95 to 8 m", 95.0, [](const BinStats& s) { return s.recall(); });
    panel("precision (%), bound 99", 99.0, [](const BinStats& s) { return s.precision(); });
    panel("centre error (px), bound 1", 1.0, [](const BinStats& s) { return s.centre(); });
    panel("radius error (%), bound 2", 2.0, [](const BinStats& s) { return s.radius(); });
  }
  const std::string stem = distance_view ? "distance" : "hough";
  const OutputDirectory out(o.out_dir, {stem + ".csv", stem + ".png"});
  out.writeText(stem + ".csv", csv.str());
  writeLineChartPng(chart, out.temporaryPath(stem + ".png"));
  out.commit(stem + ".png");
  std::cout << table.str();
  return 0;
}

}  // namespace

Subcommand addMarbleVisionEval(CLI::App& eval, const std::string& name,
                               const std::string& description, bool distance_view) {
  CLI::App* cmd = eval.add_subcommand(name, description);
  auto options = std::make_shared<MarbleEvalOptions>();
  MarbleEvalOptions& o = *options;
  o.out_dir = "out-eval-" + name;
  cmd->add_option("--runs", o.runs, "Seeds (runs)")->capture_default_str();
  cmd->add_option("--trials", o.trials, "Frames per run and noise level")->capture_default_str();
  cmd->add_option("--noise", o.noise, "Pixel noise of the noisy condition (grey levels)")
      ->capture_default_str();
  cmd->add_option("--min-range", o.min_range_m, "Nearest marble (m)")->capture_default_str();
  cmd->add_option("--max-range", o.max_range_m, "Farthest marble (m)")->capture_default_str();
  cmd->add_option("--bin", o.bin_m, "Distance bin width (m)")->capture_default_str();
  cmd->add_option("--seed", o.seed, "First seed")->capture_default_str();
  cmd->add_option("--config", o.config_path, "YAML config over the built-in defaults");
  cmd->add_option("--set", o.overrides, "Any config value: section.key=value (repeatable)");
  cmd->add_option("--out", o.out_dir, "Output folder")->capture_default_str();
  return {cmd, [options, distance_view] { return runMarbleEval(*options, distance_view); }};
}

Subcommand addEvalHoughCommand(CLI::App& eval) {
  return addMarbleVisionEval(eval, "hough", "Marble detection by distance (journal A4)", false);
}

}  // namespace marblebot::app
