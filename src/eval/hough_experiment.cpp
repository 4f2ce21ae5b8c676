#include "marblebot/eval/hough_experiment.h"

#include "marblebot/eval/interruption.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "marblebot/core/error.h"
#include "marblebot/core/random.h"
#include "marblebot/report/charts.h"
#include "marblebot/sim/camera.h"
#include "marblebot/sim/camera_effects.h"

namespace marblebot::eval {
namespace {

constexpr double kRoomHalfM = 25.0;
constexpr double kResolutionM = 0.05;
constexpr int kLimbPoints = 72;
constexpr double kNearFarSplitM = 8.0;  // the rows for 1-8 m and 8-12 m

double ratio(double a, int b) {
  return b > 0 ? a / b : std::numeric_limits<double>::quiet_NaN();
}

std::string fmt(double v, int decimals) {
  if (!std::isfinite(v)) return "-";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  return buffer;
}

// 72 points of the limb circle: the tangent points at distance range cos(beta) from the
// optical centre `o`, around the unit direction `a` to the sphere centre.
std::vector<std::array<double, 3>> limbPoints(const std::array<double, 3>& o,
                                              const std::array<double, 3>& a, double range_m,
                                              double beta) {
  std::array<double, 3> e1{-a[1], a[0], 0.0};
  const double n1 = std::hypot(e1[0], e1[1]);
  e1 = {e1[0] / n1, e1[1] / n1, 0.0};
  const std::array<double, 3> e2{a[1] * e1[2] - a[2] * e1[1], a[2] * e1[0] - a[0] * e1[2],
                                 a[0] * e1[1] - a[1] * e1[0]};
  const double tangent = range_m * std::cos(beta);
  std::vector<std::array<double, 3>> limb;
  for (int k = 0; k < kLimbPoints; ++k) {
    const double phi = 2.0 * kPi * k / kLimbPoints;
    std::array<double, 3> p{};
    for (int i = 0; i < 3; ++i)
      p[i] = o[i] + tangent * (std::cos(beta) * a[i] +
                               std::sin(beta) * (std::cos(phi) * e1[i] + std::sin(phi) * e2[i]));
    limb.push_back(p);
  }
  return limb;
}

// One trial: a random robot pose near the room's centre and a marble at a random range and
// bearing in the field of view.
struct TrialScene {
  Pose2 robot;
  Point2 marble;
};
TrialScene randomScene(const HoughExperimentOptions& o, const CameraConfig& camera, double radius_m,
                       RandomStream& random) {
  const Pose2 robot{random.uniform(-1.0, 1.0), random.uniform(-1.0, 1.0),
                    random.uniform(-kPi, kPi)};
  const double range = random.uniform(o.min_range_m, o.max_range_m);
  const double bearing = random.uniform(-0.5, 0.5) * camera.hfov_rad;
  const double horizontal =
      std::sqrt(std::max(0.0, range * range - std::pow(radius_m - camera.mount_height_m, 2)));
  const Point2 origin = robot.transform({camera.mount_x_m, 0.0});
  return {robot,
          {origin.x + horizontal * std::cos(robot.theta + bearing),
           origin.y + horizontal * std::sin(robot.theta + bearing)}};
}

// The distance band (bins of o.bin_m from o.min_range_m) of a trial's true range.
int distanceBin(const MarbleTruth& truth, const HoughExperimentOptions& o, int bin_count) {
  return std::clamp(static_cast<int>((truth.range_m - o.min_range_m) / o.bin_m), 0, bin_count - 1);
}

// Every run and trial of one noise level into its bins.
void runNoiseLevel(const OccupancyGrid& room, const Config& config, const HoughExperimentOptions& o,
                   double noise_stddev, std::vector<DetectionBin>& bins) {
  const double radius = config.marbles.radius_m;
  VisionConfig vision = config.vision;
  vision.marble_radius_m = radius;
  vision.max_range_m = std::max(vision.max_range_m, o.max_range_m + 1.0);
  CameraConfig camera = config.camera;
  camera.noise_stddev = noise_stddev;
  const CameraRenderer renderer(room, camera, radius);
  const MarbleDetector detector(camera, vision);
  const int bin_count = static_cast<int>(bins.size());
  for (int run = 0; run < o.runs && !stopRequested(o.stop_requested); ++run) {
    RandomStream random(o.seed + run, "eval-marbles");
    RandomStream noise(o.seed + run, "eval-marbles-noise");
    for (int trial = 0; trial < o.trials; ++trial) {
      const TrialScene scene = randomScene(o, camera, radius, random);
      const MarbleTruth truth = marbleTruth(camera, radius, scene.robot, scene.marble);
      const int bin = distanceBin(truth, o, bin_count);
      const CameraImage image =
          renderer.render(scene.robot, std::vector<Point2>{scene.marble}, &noise);
      const DetectionResult result = detector.detect({image.bgr.data(), image.width, image.height});
      scoreTrial(truth, result.marbles, bins[bin]);
    }
  }
}

// Realistic world: every run and trial with distractors and camera effects (one condition).
void runRealisticWorld(const OccupancyGrid& room, const Config& config,
                       const HoughExperimentOptions& o, std::vector<DetectionBin>& bins) {
  const double radius = config.marbles.radius_m;
  VisionConfig vision = config.vision;
  vision.marble_radius_m = radius;
  vision.max_range_m = std::max(vision.max_range_m, o.max_range_m + 1.0);
  vision.check_shape_and_ground = true;  // the detector configured for a cluttered world
  CameraConfig camera = config.camera;
  camera.noise_stddev = 0.0;  // the effects add the world's noise
  WorldConfig world = config.world;
  world.profile = "realistic";
  const CameraEffects effects = CameraEffects::fromWorld(world);
  const CameraRenderer renderer(room, camera, radius);
  const MarbleDetector detector(camera, vision);
  const int bin_count = static_cast<int>(bins.size());
  for (int run = 0; run < o.runs && !stopRequested(o.stop_requested); ++run) {
    RandomStream random(o.seed + run, "eval-marbles");
    RandomStream distractors(o.seed + run, "eval-distractors");
    RandomStream camera_effects(o.seed + run, "eval-camera-effects");
    for (int trial = 0; trial < o.trials; ++trial) {
      const TrialScene scene = randomScene(o, camera, radius, random);
      const MarbleTruth truth = marbleTruth(camera, radius, scene.robot, scene.marble);
      const int bin = distanceBin(truth, o, bin_count);
      const std::vector<SceneObject> objects =
          randomDistractors(world.distractor_red_objects, world.distractor_spheres, camera, radius,
                            scene.robot, scene.marble, distractors);
      CameraImage image = renderer.render(scene.robot, std::vector<Point2>{scene.marble}, objects);
      const double turn_rate = distractors.uniform(-1.0, 1.0) * o.max_turn_rate_rad_s;
      applyCameraEffects(image, effects, turn_rate, camera_effects);
      const DetectionResult result = detector.detect({image.bgr.data(), image.width, image.height});
      scoreTrial(truth, result.marbles, bins[bin]);
    }
  }
}

// Albedos (BGR) of the distractors.
std::array<std::uint8_t, 3> redAlbedo(RandomStream& random) {
  auto level = [&](double lo, double hi) {
    return static_cast<std::uint8_t>(std::lround(random.uniform(lo, hi)));
  };
  const std::uint8_t b = level(30, 60), g = level(30, 60), r = level(190, 235);
  return {b, g, r};
}
constexpr std::array<std::array<std::uint8_t, 3>, 6> kOtherColours{{
    {40, 190, 40},    // green
    {210, 90, 40},    // blue
    {40, 200, 210},   // yellow
    {30, 130, 230},   // orange
    {200, 40, 200},   // magenta
    {160, 150, 235},  // pink: the marble's hue, pale
}};

}  // namespace

std::vector<SceneObject> randomDistractors(int red_objects, int spheres, const CameraConfig& camera,
                                           double radius_m, const Pose2& robot, Point2 marble,
                                           RandomStream& random) {
  const Point2 eye = robot.transform({camera.mount_x_m, 0.0});
  const double marble_distance = distance(eye, marble);
  const double marble_bearing = std::atan2(marble.y - eye.y, marble.x - eye.x);
  const double marble_half = std::asin(std::min(1.0, radius_m / marble_distance));
  constexpr double kMarginRad = 0.02;  // about 5 px between the marble and a distractor
  constexpr int kAttempts = 50;
  std::vector<SceneObject> objects;
  for (int k = 0; k < red_objects + spheres; ++k) {
    const bool red = k < red_objects;
    SceneObject object;
    if (red && random.uniform01() < 0.5) {
      object =
          SceneObject::box({}, random.uniform(0.3, 1.0), random.uniform(0.3, 1.0),
                           random.uniform(0.3, 1.2), random.uniform(-kPi, kPi), redAlbedo(random));
    } else if (red) {
      object = SceneObject::cylinder({}, random.uniform(0.2, 0.6), random.uniform(0.4, 1.4),
                                     redAlbedo(random));
    } else {
      const std::uint64_t pick = random.uniformIndex(kOtherColours.size() + 2);
      if (pick < kOtherColours.size()) {
        object = SceneObject::sphere({}, random.uniform(0.3, 0.7), kOtherColours[pick]);
      } else {  // the marble's colour at half or twice its radius
        const std::array<std::uint8_t, 3> marble_colour{static_cast<std::uint8_t>(camera.marble_b),
                                                        static_cast<std::uint8_t>(camera.marble_g),
                                                        static_cast<std::uint8_t>(camera.marble_r)};
        const double factor = pick == kOtherColours.size() ? 0.5 : 2.0;
        object = SceneObject::sphere({}, factor * radius_m, marble_colour);
      }
    }
    const double footprint = object.kind == SceneObject::Kind::kBox
                                 ? 0.5 * std::hypot(object.width_m, object.depth_m)
                                 : object.radius_m;
    const bool beside = random.uniform01() < 1.0 / 3.0;
    for (int attempt = 0; attempt < kAttempts; ++attempt) {
      Point2 at;
      if (beside) {
        const double direction = random.uniform(-kPi, kPi), gap = random.uniform(1.0, 2.0);
        at = {marble.x + gap * std::cos(direction), marble.y + gap * std::sin(direction)};
      } else {
        const double range = random.uniform(1.5, 12.0);
        const double bearing = robot.theta + random.uniform(-0.5, 0.5) * camera.hfov_rad;
        at = {eye.x + range * std::cos(bearing), eye.y + range * std::sin(bearing)};
      }
      const double range = distance(eye, at);
      if (distance(at, marble) < radius_m + footprint + 0.1) continue;  // no overlap
      if (range < footprint + 0.5) continue;                            // not on the camera
      const double half = std::asin(std::min(1.0, footprint / range));
      const double apart =
          std::abs(angleDifference(std::atan2(at.y - eye.y, at.x - eye.x), marble_bearing));
      if (apart < half + marble_half + kMarginRad) continue;  // would hide or frame the marble
      object.position = at;
      objects.push_back(object);
      break;
    }
  }
  return objects;
}

void HoughExperimentOptions::validate() const {
  if (runs < 1 || runs > 10000)
    throw InputError("--runs " + std::to_string(runs) + ": expected in [1, 10000]");
  if (trials < 1 || trials > 100000)
    throw InputError("--trials " + std::to_string(trials) + ": expected in [1, 100000]");
  if (!(noise >= 0.0 && noise <= 100.0))
    throw InputError("--noise " + std::to_string(noise) + ": expected in [0, 100]");
  if (!(min_range_m >= 0.6 && max_range_m > min_range_m && max_range_m <= 40.0))
    throw InputError("--min-range/--max-range " + std::to_string(min_range_m) + "/" +
                     std::to_string(max_range_m) + ": expected 0.6 <= min < max <= 40 m");
  if (!(bin_m >= 0.1 && bin_m <= max_range_m - min_range_m))
    throw InputError("--bin " + std::to_string(bin_m) + ": expected in [0.1, max - min] m");
  if (world != "clean" && world != "realistic")
    throw InputError("--world '" + world + "': expected clean or realistic");
  if (!(max_turn_rate_rad_s >= 0.0 && max_turn_rate_rad_s <= 10.0))
    throw InputError("--max-turn-rate " + std::to_string(max_turn_rate_rad_s) +
                     ": expected in [0, 10] rad/s");
}

int HoughExperimentOptions::bins() const {
  return static_cast<int>(std::ceil((max_range_m - min_range_m) / bin_m - 1e-9));
}

MarbleTruth marbleTruth(const CameraConfig& camera, double radius, const Pose2& robot,
                        Point2 marble) {
  std::array<double, 9> r{};
  std::array<double, 3> o{};
  cameraExtrinsics(camera, robot, r, o);
  const std::array<double, 3> w{marble.x - o[0], marble.y - o[1], radius - o[2]};
  // Camera coordinates: R^T w (columns of R are the camera axes in the world).
  const double x = r[0] * w[0] + r[3] * w[1] + r[6] * w[2];
  const double y = r[1] * w[0] + r[4] * w[1] + r[7] * w[2];
  const double z = r[2] * w[0] + r[5] * w[1] + r[8] * w[2];
  const double f = focalLengthPx(camera);
  MarbleTruth t;
  t.range_m = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
  const double beta = std::asin(std::min(1.0, radius / t.range_m));
  t.radius_px = f * std::tan(beta);
  t.u = camera.cx_px + f * x / z;
  t.v = camera.cy_px + f * y / z;
  const double c = std::cos(robot.theta), s = std::sin(robot.theta);
  t.bearing_rad = std::atan2(-s * w[0] + c * w[1], c * w[0] + s * w[1]);
  const std::array<double, 3> a{w[0] / t.range_m, w[1] / t.range_m, w[2] / t.range_m};
  t.in_view = true;
  for (const ProjectedPoint& p :
       projectWorldPoints(camera, robot, limbPoints(o, a, t.range_m, beta)))
    t.in_view = t.in_view && p.in_view && p.u_px >= 0.5 && p.v_px >= 0.5 &&
                p.u_px <= camera.width_px - 1.5 && p.v_px <= camera.height_px - 1.5;
  return t;
}

void DetectionBin::add(const DetectionBin& o) {
  trials += o.trials, in_view += o.in_view, found_in_view += o.found_in_view;
  detections += o.detections, true_detections += o.true_detections, measured += o.measured;
  centre_sum += o.centre_sum, radius_sum += o.radius_sum, range_abs_sum += o.range_abs_sum;
  range_sum += o.range_sum, bearing_sum += o.bearing_sum;
  centre_max = std::max(centre_max, o.centre_max);
  bearing_max = std::max(bearing_max, o.bearing_max);
}

double DetectionBin::recall() const {
  return ratio(100.0 * found_in_view, in_view);
}
double DetectionBin::precision() const {
  return ratio(100.0 * true_detections, detections);
}
double DetectionBin::centre() const {
  return ratio(centre_sum, measured);
}
double DetectionBin::radius() const {
  return ratio(radius_sum, measured);
}
double DetectionBin::rangeMae() const {
  return ratio(range_abs_sum, measured);
}
double DetectionBin::rangeBias() const {
  return ratio(range_sum, measured);
}
double DetectionBin::bearing() const {
  return ratio(bearing_sum, measured);
}

void scoreTrial(const MarbleTruth& t, const std::vector<MarbleDetection>& detections,
                DetectionBin& s) {
  ++s.trials;
  if (t.in_view) ++s.in_view;
  bool found = false;
  for (const MarbleDetection& d : detections) {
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

OccupancyGrid detectionRoom() {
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

HoughResults runHoughExperiment(const Config& config, const HoughExperimentOptions& options) {
  const OccupancyGrid room = detectionRoom();
  HoughResults results;
  if (options.realistic()) {
    results.noise_levels = {config.world.camera_noise_stddev};
    results.bins.assign(1, std::vector<DetectionBin>(options.bins()));
    runRealisticWorld(room, config, options, results.bins[0]);
    results.completed = !stopRequested(options.stop_requested);
    return results;
  }
  results.noise_levels = {0.0, options.noise};
  results.bins.assign(results.noise_levels.size(), std::vector<DetectionBin>(options.bins()));
  for (std::size_t n = 0; n < results.noise_levels.size(); ++n)
    runNoiseLevel(room, config, options, results.noise_levels[n], results.bins[n]);
  results.completed = !stopRequested(options.stop_requested);
  return results;
}

std::vector<HoughRow> houghRows(const HoughResults& results,
                                const HoughExperimentOptions& options) {
  std::vector<HoughRow> rows;
  for (std::size_t n = 0; n < results.noise_levels.size(); ++n) {
    const double noise = results.noise_levels[n];
    DetectionBin near, far;
    for (std::size_t b = 0; b < results.bins[n].size(); ++b) {
      const double from = options.min_range_m + b * options.bin_m;
      const double to = std::min(options.max_range_m, from + options.bin_m);
      rows.push_back({noise, from, to, results.bins[n][b]});
      (to <= kNearFarSplitM + 1e-9 ? near : far).add(results.bins[n][b]);
    }
    rows.push_back({noise, options.min_range_m, kNearFarSplitM, near});
    if (options.max_range_m > kNearFarSplitM + 1e-9)  // no empty 8-8 m row
      rows.push_back({noise, kNearFarSplitM, options.max_range_m, far});
  }
  return rows;
}

std::string houghTableText(const std::vector<HoughRow>& rows) {
  std::ostringstream table;
  char line[320];
  std::snprintf(line, sizeof line, "%5s %11s %6s %6s %7s %7s %8s %8s %8s %8s %8s %8s\n", "noise",
                "range (m)", "trials", "inview", "recall%", "prec%", "centre", "radius%", "dist%",
                "bias%", "bear deg", "bear max");
  table << line;
  for (const HoughRow& r : rows) {
    const DetectionBin& s = r.bin;
    std::snprintf(line, sizeof line, "%5.1f %5.1f-%-5.1f %6d %6d %7s %7s %8s %8s %8s %8s %8s %8s\n",
                  r.noise, r.from_m, r.to_m, s.trials, s.in_view, fmt(s.recall(), 1).c_str(),
                  fmt(s.precision(), 1).c_str(), fmt(s.centre(), 3).c_str(),
                  fmt(s.radius(), 3).c_str(), fmt(s.rangeMae(), 3).c_str(),
                  fmt(s.rangeBias(), 3).c_str(), fmt(s.bearing(), 4).c_str(),
                  fmt(s.bearing_max, 4).c_str());
    table << line;
  }
  return table.str();
}

std::string houghCsv(const std::vector<HoughRow>& rows) {
  std::ostringstream csv;
  csv << "noise_stddev,range_from_m,range_to_m,trials,fully_in_view,recall_percent,"
         "precision_percent,centre_error_px,centre_error_max_px,radius_error_percent,"
         "distance_mae_percent,distance_bias_percent,bearing_error_deg,bearing_error_max_deg\n";
  for (const HoughRow& r : rows) {
    const DetectionBin& s = r.bin;
    csv << r.noise << ',' << r.from_m << ',' << r.to_m << ',' << s.trials << ',' << s.in_view << ','
        << fmt(s.recall(), 3) << ',' << fmt(s.precision(), 3) << ',' << fmt(s.centre(), 4) << ','
        << fmt(s.centre_max, 4) << ',' << fmt(s.radius(), 4) << ',' << fmt(s.rangeMae(), 4) << ','
        << fmt(s.rangeBias(), 4) << ',' << fmt(s.bearing(), 5) << ',' << fmt(s.bearing_max, 5)
        << '\n';
  }
  return csv.str();
}

namespace {

// One panel per metric, one series per noise level.
LineChart houghChart(const HoughResults& results, const HoughExperimentOptions& o,
                     bool distance_view) {
  LineChart chart;
  chart.title = distance_view ? "eval distance: range and bearing error by distance"
                              : "eval hough: detection by distance";
  chart.x_label = "distance to the marble centre (m, bin centre)";
  const int bins = o.bins();
  for (int b = 0; b < bins; ++b) chart.x.push_back(o.min_range_m + (b + 0.5) * o.bin_m);
  auto panel = [&](const std::string& title, double reference,
                   double (DetectionBin::*metric)() const) {
    LinePanel p;
    p.title = title;
    p.reference = reference;
    for (std::size_t n = 0; n < results.noise_levels.size(); ++n) {
      LineSeries s;
      s.name = "noise " + fmt(results.noise_levels[n], 1);
      for (int b = 0; b < bins; ++b) s.y.push_back((results.bins[n][b].*metric)());
      p.series.push_back(s);
    }
    chart.panels.push_back(p);
  };
  if (distance_view) {
    panel("distance MAE (%), bound 2 % to 8 m", 2.0, &DetectionBin::rangeMae);
    panel("distance bias (%)", -1.0, &DetectionBin::rangeBias);
    panel("bearing error (deg), bound 0.5", 0.5, &DetectionBin::bearing);
    panel("recall (%)", 95.0, &DetectionBin::recall);
  } else {
    panel("recall (%), bound 95 to 8 m", 95.0, &DetectionBin::recall);
    panel("precision (%), bound 99", 99.0, &DetectionBin::precision);
    panel("centre error (px), bound 1", 1.0, &DetectionBin::centre);
    panel("radius error (%), bound 2", 2.0, &DetectionBin::radius);
  }
  return chart;
}

}  // namespace

std::vector<std::string> houghOutputFiles(const std::string& stem) {
  return {stem + ".csv", stem + ".png"};
}

void writeHoughOutputs(const HoughResults& results, const HoughExperimentOptions& options,
                       const std::string& stem, const OutputDirectory& out) {
  out.writeText(stem + ".csv", houghCsv(houghRows(results, options)));
  writeLineChartPng(houghChart(results, options, stem == "distance"),
                    out.temporaryPath(stem + ".png"));
  out.commit(stem + ".png");
}

}  // namespace marblebot::eval
