#include "marblebot/runner/observers.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "marblebot/core/error.h"
#include "marblebot/localization/carmen_log.h"
#include "marblebot/report/run_video.h"
#include "marblebot/sim/camera.h"
#include "marblebot/vision/marble_vision.h"

namespace marblebot {

std::uint64_t TrajectoryRecorder::everyFor(double rate_hz, double dt_s) {
  return static_cast<std::uint64_t>(std::max<long long>(1, std::llround(1.0 / (rate_hz * dt_s))));
}

void TrajectoryRecorder::streamTo(TrajectoryFiles* files, OverviewPath* path) {
  files_ = files;
  path_ = path;
}

void TrajectoryRecorder::add(const Episode& episode, double t_s, const Pose2& estimate,
                             const Pose2& odometry) {
  const Simulator& sim = episode.simulator();
  const VelocityCommand v = sim.trueVelocity();
  const TrajectorySample sample{t_s,      sim.truePose(), estimate,
                                odometry, v.speed_m_s,    v.turn_rate_rad_s};
  ++rows_;
  last_t_s_ = t_s;
  if (files_) files_->add(sample);
  if (path_) path_->add(sample);
  if (!files_ && !path_) samples_.push_back(sample);
}

void TrajectoryRecorder::onStart(Episode& episode) {
  if (layout_ == Layout::kStartTicksEnd)
    add(episode, 0.0, episode.estimate(), episode.spec().start);
}

void TrajectoryRecorder::onTick(Episode& episode, const TickRecord& tick) {
  const std::uint64_t phase = layout_ == Layout::kStartTicksEnd ? 0 : 1 % every_;
  if (tick.tick % every_ == phase) add(episode, tick.t_s, tick.estimate, tick.odometry_world);
  last_estimate_ = tick.estimate;
  last_odometry_ = tick.odometry_world;
}

void TrajectoryRecorder::onFinish(Episode& episode) {
  if (layout_ != Layout::kStartTicksEnd) return;
  const double now = episode.simulator().time();
  if (last_t_s_ < now) add(episode, now, last_estimate_, last_odometry_);
}

void RunMetrics::onStart(Episode& episode) {
  previous_truth_ = episode.simulator().truePose();
}

void RunMetrics::onTick(Episode& episode, const TickRecord& tick) {
  const Pose2 truth = episode.simulator().truePose();
  if (tick.step->new_collisions > 0) collisions_.emplace_back(tick.t_s, Point2{truth.x, truth.y});
  distance_m_ += distance(truth, previous_truth_);
  previous_truth_ = truth;
  errors_.add(truth, tick.estimate);
}

int beamsEndingOnLeaf(const LaserScan& scan, const Pose2& scanner, const OccupancyGrid& map,
                      const OccupancyGrid& world, const ClosedDoor& door) {
  constexpr double kPastReturnM = 0.03;  // into the leaf's cell: returns lie on its face
  constexpr double kLeafHalfDepthM = 0.3;
  int on_leaf = 0;
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double r = scan.ranges[i];
    if (!std::isfinite(r) || r >= scan.range_max_m) continue;
    const double angle = scanner.theta + scan.beamAngle(i);
    const Point2 past{scanner.x + (r + kPastReturnM) * std::cos(angle),
                      scanner.y + (r + kPastReturnM) * std::sin(angle)};
    const CellIndex cell = world.worldToCell(past);
    if (!world.contains(cell) || world.isFree(cell) || !map.contains(cell) || !map.isFree(cell))
      continue;
    if (distanceToSegment(past, door.a, door.b) <= kLeafHalfDepthM) ++on_leaf;
  }
  return on_leaf;
}

ClosedDoorSightings::ClosedDoorSightings(const OccupancyGrid& map, double max_range_m)
    : map_(map), max_range_m_(max_range_m) {}

void ClosedDoorSightings::onStart(Episode& episode) {
  world_ = episode.worldChanges();
  sightings_.assign(world_ ? world_->closed_doors.size() : 0, Sighting{});
}

void ClosedDoorSightings::onTick(Episode& episode, const TickRecord& tick) {
  if (!world_ || !tick.step->scan) return;
  const LaserScan& scan = *tick.step->scan;
  const Pose2 scanner = episode.simulator().truePose().compose(scan.mount);
  for (std::size_t d = 0; d < sightings_.size(); ++d) {
    const ClosedDoor& door = world_->closed_doors[d];
    const double range = distance(Point2{scanner.x, scanner.y}, door.middle());
    if (range > max_range_m_) continue;
    if (beamsEndingOnLeaf(scan, scanner, map_, world_->grid, door) < kLeafMinBeams) continue;
    Sighting& s = sightings_[d];
    ++s.scans;
    s.nearest_m = s.nearest_m < 0.0 ? range : std::min(s.nearest_m, range);
  }
}

CarmenLogWriter::CarmenLogWriter(std::string path) : file_(std::move(path), "--carmen-log") {
  file_.stream() << "# CARMEN log from marblebot: ROBOTLASER1 lines, poses are wheel odometry\n";
}

void CarmenLogWriter::onTick(Episode& /*episode*/, const TickRecord& tick) {
  if (tick.step->scan)
    file_.stream() << carmenRobotLaserLine(*tick.step->scan, tick.step->odometry) << '\n';
}

void CarmenLogWriter::finish() {
  file_.commit();
}

int collectedMarbles(const Simulator& sim) {
  return static_cast<int>(std::count_if(sim.marbles().begin(), sim.marbles().end(),
                                        [](const Marble& m) { return m.collected; }));
}

namespace {

// Lidar returns placed in the world from the estimate (what the robot believes it sees).
std::vector<Point2> lidarPoints(const LaserScan& scan, const Pose2& estimate) {
  std::vector<Point2> points;
  const Pose2 scanner = estimate.compose(scan.mount);
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double r = scan.ranges[i];
    if (!std::isfinite(r) || r >= scan.range_max_m) continue;
    const double a = scanner.theta + scan.beamAngle(i);
    points.push_back({scanner.x + r * std::cos(a), scanner.y + r * std::sin(a)});
  }
  return points;
}

// Detections drawn where the camera saw them: their centres re-projected through the camera's
// distortion (the detector works on the undistorted image).
std::vector<std::array<double, 3>> detectionCircles(const std::vector<MarbleDetection>& found,
                                                    const CameraConfig& camera,
                                                    const Pose2& estimate) {
  std::vector<std::array<double, 3>> world;  // detected centres, robot frame -> world
  const double cs = std::cos(estimate.theta), sn = std::sin(estimate.theta);
  for (const MarbleDetection& d : found) {
    const auto& p = d.position_robot;
    world.push_back({estimate.x + cs * p[0] - sn * p[1], estimate.y + sn * p[0] + cs * p[1], p[2]});
  }
  const std::vector<ProjectedPoint> projected = projectWorldPoints(camera, estimate, world);
  std::vector<std::array<double, 3>> circles;
  for (std::size_t i = 0; i < projected.size(); ++i)
    if (projected[i].in_front)
      circles.push_back({projected[i].u_px, projected[i].v_px, found[i].radius_px});
  return circles;
}

}  // namespace

void LiveViewRecorder::onTick(Episode& episode, const TickRecord& tick) {
  if (tick.step->scan) last_scan_ = tick.step->scan;
  if (tick.t_s + 1e-9 < next_frame_t_) return;
  next_frame_t_ = tick.t_s + interval_s_;
  const Simulator& sim = episode.simulator();
  LiveViewContent c;
  c.t_s = sim.time();
  c.truth = sim.truePose();
  c.estimate = tick.estimate;
  const std::vector<Pose2> particles = episode.particles();
  c.particles = &particles;
  const std::vector<Point2> lidar =
      last_scan_ ? lidarPoints(*last_scan_, tick.estimate) : std::vector<Point2>{};
  c.lidar_points = &lidar;
  std::vector<Point2> true_marbles, mapped;
  for (const Marble& m : sim.marbles())
    if (!m.collected) true_marbles.push_back(m.position);
  c.true_marbles = &true_marbles;
  std::vector<std::array<double, 3>> detections;
  std::ostringstream caption;
  caption.precision(1);
  caption << std::fixed << "t " << sim.time() << " s";
  const std::string status = episode.behaviour().statusText();
  c.path = episode.behaviour().currentPath();
  if (const MarbleVision* vision = episode.vision()) {
    for (const MappedMarble& m : vision->map().marbles()) mapped.push_back(m.position);
    detections = detectionCircles(vision->lastDetections(), camera_, tick.estimate);
  }
  if (!status.empty()) caption << "  " << status << "  mapped " << mapped.size();
  c.mapped_marbles = &mapped;
  c.detections = &detections;
  caption << "  collisions " << sim.collisionCount() << "  collected " << collectedMarbles(sim)
          << "/" << sim.marbles().size();
  c.caption = caption.str();
  if (const CameraImage* frame = episode.lastFrame()) {
    c.camera_bgr = frame->bgr.data();
    c.camera_width = frame->width;
    c.camera_height = frame->height;
  }
  view_.add(c);
}

void ProgressLine::onStart(Episode& /*episode*/) {
  start_ = last_ = std::chrono::steady_clock::now();
}

void ProgressLine::print(const Episode& episode) const {
  const Simulator& sim = episode.simulator();
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::fprintf(stderr, "\rsim %8.1f / %.0f s  %6.0fx real time  collisions %d  marbles %d/%zu ",
               sim.time(), episode.maxTicks() * episode.spec().config.sim.dt_s,
               wall_s > 0 ? sim.time() / wall_s : 0.0, sim.collisionCount(), collectedMarbles(sim),
               sim.marbles().size());
  std::fflush(stderr);
}

void ProgressLine::onTick(Episode& episode, const TickRecord& tick) {
  const auto now = std::chrono::steady_clock::now();
  if (tick.tick % 2000 != 0 || std::chrono::duration<double>(now - last_).count() <= 0.25) return;
  print(episode);
  last_ = std::chrono::steady_clock::now();
}

void ProgressLine::onFinish(Episode& episode) {
  print(episode);
  std::fprintf(stderr, "\n");
}

}  // namespace marblebot
