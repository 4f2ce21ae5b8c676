#include "marblebot/runner/run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "marblebot/core/error.h"
#include "marblebot/core/random.h"
#include "marblebot/localization/carmen_log.h"
#include "marblebot/localization/monte_carlo_localizer.h"
#include "marblebot/map/raster.h"
#include "marblebot/mission/mission.h"
#include "marblebot/mission/wander.h"
#include "marblebot/report/output_directory.h"
#include "marblebot/report/run_video.h"
#include "marblebot/sim/camera.h"
#include "marblebot/sim/simulator.h"
#include "marblebot/vision/marble_detector.h"
#include "marblebot/vision/marble_map.h"

#ifndef MARBLEBOT_VERSION
#define MARBLEBOT_VERSION "0.0.0"
#endif

namespace marblebot {
namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string formatPoint(double x, double y) {
  std::ostringstream out;
  out << "(" << x << ", " << y << ")";
  return out.str();
}

// Per-phase wall time of the robot-stack side of the tick.
struct LoopProfile {
  double mission_setup_s = 0.0;
  double localization_s = 0.0;
  double camera_render_s = 0.0;
  double vision_s = 0.0;
  double behaviour_s = 0.0;
  double live_view_s = 0.0;
  double record_s = 0.0;
  double output_s = 0.0;
};

// The robot's pose estimate. `pf` is the robot stack's particle filter, fed odometry every
// tick and each scan; `odom` composes wheel odometry onto the known start; `truth` is the
// comparison that reads ground truth (and says so in summary.json).
class PoseEstimator {
 public:
  PoseEstimator(const RunRequest& request) : mode_(request.localization), start_(request.start) {
    if (mode_ != LocalizationMode::kParticleFilter) return;
    const LocalizationConfig& options = request.config.localization;
    filter_ = std::make_unique<MonteCarloLocalizer>(
        request.map->grid, options, deriveSeed(request.config.sim.seed, "localization"));
    const double s = options.initial_stddev_m;
    filter_->initialiseAt(start_, diagonalCovariance(s, s, degToRad(options.initial_stddev_deg)));
  }

  Pose2 update(const StepResult& step, const Simulator& sim) {
    switch (mode_) {
      case LocalizationMode::kTruth:
        return sim.truePose();
      case LocalizationMode::kOdometry:
        return start_.compose(step.odometry.pose);
      case LocalizationMode::kParticleFilter:
        filter_->addOdometry(step.odometry);
        if (step.scan) filter_->addScan(*step.scan);
        return filter_->estimate();
    }
    return start_;
  }

  /// What the robot believes: the estimate with its spread. The filter's covariance is that
  /// of its dominant cluster at the last update; odometry and truth get a fixed small spread
  /// (odometry cannot know its own drift).
  PoseBelief belief(const Pose2& estimate) const {
    PoseBelief b;
    b.pose = estimate;
    if (!filter_) {
      b.position_sd_m = mode_ == LocalizationMode::kTruth ? 0.0 : 0.05;
      b.heading_sd_rad = mode_ == LocalizationMode::kTruth ? 0.0 : 0.01;
      return b;
    }
    const LocalizationEstimate& e = filter_->lastEstimate();
    b.position_sd_m = std::sqrt(std::max({e.covariance[0], e.covariance[4], 0.0}));
    b.heading_sd_rad = std::sqrt(std::max(e.covariance[8], 0.0));
    b.lost = filter_->status() == LocalizerStatus::kLost;
    return b;
  }

  std::vector<Pose2> particles() const {
    std::vector<Pose2> poses;
    if (filter_)
      for (const Particle& p : filter_->particles()) poses.push_back(p.pose);
    return poses;
  }

  void report(RunSummary& s) const {
    if (!filter_) return;
    const LocalizationSummary& f = filter_->summary();
    s.localization_status = toString(filter_->status());
    s.localization_filter = {{"updates", static_cast<double>(f.updates)},
                             {"resamples", static_cast<double>(f.resamples)},
                             {"recoveries", static_cast<double>(f.recoveries)},
                             {"particles_min", static_cast<double>(f.particles_min)},
                             {"particles_max", static_cast<double>(f.particles_max)},
                             {"particles_mean", f.particles_mean}};
  }

  /// Wall-clock figures of the filter, for the profile (they differ between identical runs).
  void reportTiming(RunSummary& s) const {
    if (!filter_) return;
    const LocalizationSummary& f = filter_->summary();
    s.profile.emplace_back("localization_update_mean", f.update_time_mean_s);
    s.profile.emplace_back("localization_update_max", f.update_time_max_s);
  }

 private:
  LocalizationMode mode_;
  Pose2 start_;
  std::unique_ptr<MonteCarloLocalizer> filter_;
};

// Odometry and scans as CARMEN ROBOTLASER1 lines, written to `path` under a temporary name and
// moved into place when the run ends.
class CarmenLogStream {
 public:
  explicit CarmenLogStream(const std::string& path) : path_(path) {
    if (path_.empty()) return;
    out_.open(temporary(), std::ios::trunc);
    if (!out_) throw InputError(path_ + ": cannot write the CARMEN log");
    out_ << "# CARMEN log from marblebot: ROBOTLASER1 lines, poses are wheel odometry\n";
  }
  void add(const StepResult& step) {
    if (out_.is_open() && step.scan)
      out_ << carmenRobotLaserLine(*step.scan, step.odometry) << '\n';
  }
  void finish() {
    if (!out_.is_open()) return;
    out_.close();
    if (!out_) throw RunError(path_ + ": writing the CARMEN log failed");
    std::filesystem::rename(temporary(), path_);
  }

 private:
  std::string temporary() const { return path_ + ".partial"; }
  std::string path_;
  std::ofstream out_;
};

std::string localizationName(LocalizationMode mode) {
  switch (mode) {
    case LocalizationMode::kParticleFilter:
      return "pf";
    case LocalizationMode::kTruth:
      return "truth";
    case LocalizationMode::kOdometry:
      return "odom";
  }
  return "odom";
}

int collectedCount(const Simulator& sim) {
  return static_cast<int>(std::count_if(sim.marbles().begin(), sim.marbles().end(),
                                        [](const Marble& m) { return m.collected; }));
}

void printProgress(const Simulator& sim, double duration_s, double wall_s) {
  const int collected = collectedCount(sim);
  std::fprintf(stderr, "\rsim %8.1f / %.0f s  %6.0fx real time  collisions %d  marbles %d/%zu ",
               sim.time(), duration_s, wall_s > 0 ? sim.time() / wall_s : 0.0, sim.collisionCount(),
               collected, sim.marbles().size());
  std::fflush(stderr);
}

std::vector<MarbleRecord> marbleRecords(const Simulator& sim) {
  std::vector<MarbleRecord> records;
  for (const Marble& m : sim.marbles()) {
    MarbleRecord r;
    r.id = m.id;
    r.truth = m.position;
    r.collected = m.collected;
    r.collected_at_s = m.collected_at_s;
    records.push_back(r);
  }
  return records;
}

// The mission's plan and map for the reports: mapped marbles matched to the truth, nodes.
struct MissionOutputs {
  std::vector<Point2> mapped;
  std::vector<Point2> false_marbles;
  std::vector<Point2> route;  // start, then the nodes in visiting order
  std::vector<Point2> visited, skipped;
  const std::vector<std::vector<Point2>>* outlines = nullptr;
};

// A mapped marble within this of a true one counts as that marble (m); the tolerance
// (0.3 m) is reported as its own figure.
constexpr double kMarbleMatchGate = 1.0;
constexpr double kMarbleTolerance = 0.3;

MissionOutputs missionOutputs(const Mission& mission, const Pose2& start,
                              std::vector<MarbleRecord>& marbles) {
  MissionOutputs o;
  for (const MappedMarble& m : mission.mappedMarbles()) o.mapped.push_back(m.position);
  for (int i : matchMappedMarbles(marbles, o.mapped, kMarbleMatchGate))
    o.false_marbles.push_back(o.mapped[i]);
  o.route.push_back({start.x, start.y});
  for (int id : mission.routeOrder()) o.route.push_back(mission.nodes()[id].position);
  for (const NodeRecord& n : mission.nodes()) {
    if (n.visited) o.visited.push_back(n.position);
    if (n.skipped) o.skipped.push_back(n.position);
  }
  o.outlines = &mission.roomOutlines();
  return o;
}

void summariseMission(const Mission& mission, const MissionOutputs& o,
                      const std::vector<MarbleRecord>& marbles, bool vision, RunSummary& s) {
  s.has_mission = true;
  s.route = mission.routeDescription();
  s.mission_phase = missionPhaseName(mission.phase());
  s.rooms_total = static_cast<int>(mission.nodes().size());
  s.rooms_visited = static_cast<int>(o.visited.size());
  double error_sum = 0.0;
  for (const MarbleRecord& m : marbles) {
    if (!m.mapped) continue;
    ++s.marbles_mapped;
    s.marbles_mapped_within_0_3m += m.error_m <= kMarbleTolerance;
    error_sum += m.error_m;
  }
  if (s.marbles_mapped > 0) s.marble_position_error_m = error_sum / s.marbles_mapped;
  s.marbles_false = vision ? static_cast<int>(o.false_marbles.size()) : -1;
  const MissionCounters& c = mission.counters();
  s.mission = {{"nodes_skipped", c.skipped_nodes},
               {"marbles_fetched", c.fetched_marbles},
               {"marbles_left_unreachable", c.skipped_marbles},
               {"collector_triggers", c.collector_triggers},
               {"plans", c.plans},
               {"plan_failures", c.plan_failures},
               {"straight_fallbacks", c.straight_fallbacks},
               {"stuck_backoffs", c.stuck_backoffs},
               {"relocalizations", c.relocalizations},
               {"decisions", c.decisions},
               {"avoidance_decisions", c.avoidance_ticks},
               {"camera_frames", c.frames},
               {"detections", c.detections},
               {"detections_dropped", c.dropped_detections}};
  for (const MissionEvent& e : mission.events()) s.events.emplace_back(e.t_s, e.text);
}

void writeOutputs(const RunRequest& request, const OutputDirectory& out, const Simulator& sim,
                  const Mission* mission, const std::vector<TrajectorySample>& trajectory,
                  RunSummary& summary, LoopProfile& profile) {
  const auto t0 = Clock::now();
  std::vector<MarbleRecord> marbles = marbleRecords(sim);
  MissionOutputs plan;
  if (mission) {
    plan = missionOutputs(*mission, request.start, marbles);
    summariseMission(*mission, plan, marbles, request.behaviour.options.vision, summary);
  }
  out.writeText("config.yaml", configToYaml(request.config));
  out.writeText("trajectory.csv", trajectoryCsv(trajectory));
  out.writeText("groundtruth.tum", tumTrajectory(trajectory, false));
  out.writeText("estimate.tum", tumTrajectory(trajectory, true));
  out.writeText("marbles.csv", marblesCsv(marbles));
  OverviewContent overview;
  overview.grid = &request.map->grid;
  overview.trajectory = &trajectory;
  overview.marbles = &marbles;
  overview.collisions = &sim.collisionPoints();
  overview.marble_radius_m = request.config.marbles.radius_m;
  overview.robot_radius_m = request.config.robot.radius_m;
  if (mission) {
    overview.room_outlines = plan.outlines;
    overview.route = &plan.route;
    overview.visited_nodes = &plan.visited;
    overview.skipped_nodes = &plan.skipped;
    overview.false_marbles = &plan.false_marbles;
  }
  std::ostringstream title;
  title << summary.map << "  seed " << summary.seed << "  " << std::fixed;
  title.precision(0);
  title << summary.sim_time_s << " s  collisions " << summary.collisions;
  if (mission)
    title << "  rooms " << summary.rooms_visited << "/" << summary.rooms_total << "  mapped "
          << summary.marbles_mapped_within_0_3m << "/" << summary.marbles_total << " (0.3 m)";
  title << "  collected " << summary.marbles_collected << "/" << summary.marbles_total;
  overview.title = title.str();
  writeOverviewPng(overview, request.config.output.overview_max_px,
                   out.temporaryPath("overview.png"));
  out.commit("overview.png");
  profile.output_s += secondsSince(t0);
  summary.profile.emplace_back("output", profile.output_s);
  out.writeText("summary.json", summaryJson(summary));  // last: marks a finished write
}

// Camera frames for the robot stack: rendered from the true pose (the simulator's side).
class CameraFeed {
 public:
  CameraFeed(const RunRequest& request)
      : renderer_(request.map->grid, request.config.camera, request.config.marbles.radius_m),
        noise_(request.config.sim.seed, "camera"),
        noisy_(request.config.camera.noise_stddev > 0) {}
  const CameraImage& render(const Simulator& sim) {
    last_ = renderer_.render(sim.truePose(), sim.marbles(), noisy_ ? &noise_ : nullptr);
    return last_;
  }
  const CameraImage& last() const { return last_; }

 private:
  CameraRenderer renderer_;
  RandomStream noise_;
  bool noisy_;
  CameraImage last_;
};

// The live view (--video, --gui) of one moment of the run.
void addLiveFrame(LiveView& view, const RunRequest& request, const Simulator& sim,
                  const PoseEstimator& estimator, const Pose2& estimate, const Mission* mission,
                  const CameraFeed* camera, const std::optional<LaserScan>& scan) {
  LiveViewContent c;
  c.t_s = sim.time();
  c.truth = sim.truePose();
  c.estimate = estimate;
  const std::vector<Pose2> particles = estimator.particles();
  c.particles = &particles;
  std::vector<Point2> lidar;
  if (scan) {
    const Pose2 scanner = estimate.compose(scan->mount);
    for (std::size_t i = 0; i < scan->ranges.size(); ++i) {
      const double r = scan->ranges[i];
      if (!std::isfinite(r) || r >= scan->range_max_m) continue;
      const double a = scanner.theta + scan->beamAngle(i);
      lidar.push_back({scanner.x + r * std::cos(a), scanner.y + r * std::sin(a)});
    }
  }
  c.lidar_points = &lidar;
  std::vector<Point2> true_marbles, mapped;
  for (const Marble& m : sim.marbles())
    if (!m.collected) true_marbles.push_back(m.position);
  c.true_marbles = &true_marbles;
  std::vector<std::array<double, 3>> detections;
  std::ostringstream caption;
  caption.precision(1);
  caption << std::fixed << "t " << sim.time() << " s";
  if (mission) {
    c.path = &mission->currentPath();
    for (const MappedMarble& m : mission->mappedMarbles()) mapped.push_back(m.position);
    caption << "  " << missionPhaseName(mission->phase()) << "  mapped " << mapped.size();
    // Detections drawn where the camera saw them: their centres re-projected through the
    // camera's distortion (the detector works on the undistorted image).
    std::vector<std::array<double, 3>> world;  // detected centres, robot frame -> world
    const double cs = std::cos(estimate.theta), sn = std::sin(estimate.theta);
    for (const MarbleDetection& d : mission->lastDetections()) {
      const auto& p = d.position_robot;
      world.push_back(
          {estimate.x + cs * p[0] - sn * p[1], estimate.y + sn * p[0] + cs * p[1], p[2]});
    }
    const std::vector<ProjectedPoint> projected =
        projectWorldPoints(request.config.camera, estimate, world);
    for (std::size_t i = 0; i < projected.size(); ++i)
      if (projected[i].in_front)
        detections.push_back(
            {projected[i].u_px, projected[i].v_px, mission->lastDetections()[i].radius_px});
  }
  c.mapped_marbles = &mapped;
  c.detections = &detections;
  caption << "  collisions " << sim.collisionCount() << "  collected " << collectedCount(sim) << "/"
          << sim.marbles().size();
  c.caption = caption.str();
  if (camera && !camera->last().bgr.empty()) {
    c.camera_bgr = camera->last().bgr.data();
    c.camera_width = camera->last().width;
    c.camera_height = camera->last().height;
  }
  view.add(c);
}

}  // namespace

void checkMapFitsRobot(const LoadedMap& map, const DistanceField& field, double robot_radius_m) {
  if (map.grid.freeCellCount() == 0)
    throw InputError(map.source_path +
                     ": the map has no free space (every cell is a wall or unknown)");
  if (field.maxDistance() < robot_radius_m) {
    std::ostringstream message;
    message << map.source_path << ": no free space where the robot fits (largest clearance "
            << field.maxDistance() << " m; robot.radius_m is " << robot_radius_m << " m)";
    throw InputError(message.str());
  }
}

Pose2 chooseStartPose(const std::optional<Pose2>& requested, const LoadedMap& map,
                      const DistanceField& field, double robot_radius_m) {
  std::optional<Pose2> start = requested ? requested : map.start_pose;
  const std::string origin = requested ? "--start" : map.source_path + ": start";
  if (!start) {
    start = defaultStartPose(map.grid, field, robot_radius_m);
    if (!start) throw InputError(map.source_path + ": no free place where the robot fits");
    return *start;
  }
  if (!start->isFinite()) throw InputError(origin + ": start pose must be finite numbers");
  const CellIndex cell = map.grid.worldToCell({start->x, start->y});
  if (!map.grid.contains(cell))
    throw InputError(origin + " " + formatPoint(start->x, start->y) + " is outside the map");
  const double clearance = field.atWorld({start->x, start->y});
  if (clearance < robot_radius_m) {
    std::ostringstream message;
    message << origin << " " << formatPoint(start->x, start->y)
            << (clearance <= 0 ? " is inside a wall" : " is too close to a wall") << " (clearance "
            << clearance << " m); expected a free place at least " << robot_radius_m
            << " m from any wall";
    throw InputError(message.str());
  }
  start->theta = normalizeAngle(start->theta);
  return *start;
}

RunOutcome runMission(const RunRequest& request) {
  MB_ASSERT(request.map != nullptr, "run request without a map");
  const Config& config = request.config;
  const auto wall_start = Clock::now();
  // Clear the previous run's files before anything else, so a failure below cannot leave a
  // mix of two runs.
  const OutputDirectory out(request.out_dir, runOutputFiles());
  Simulator sim(request.map->grid, config, request.start);
  LoopProfile profile;
  PoseEstimator estimator(request);
  CarmenLogStream carmen_log(request.carmen_log_path);

  // The robot's behaviour: the mission (built from the map and the known start only), or the
  // reactive wander when no route is asked for.
  auto t_setup = Clock::now();
  std::unique_ptr<Mission> mission;
  std::unique_ptr<ReactiveWander> wander;
  if (request.behaviour.mission)
    mission = std::make_unique<Mission>(request.map->grid, config, request.behaviour.options,
                                        request.start);
  else
    wander = std::make_unique<ReactiveWander>(config.wander, config.robot,
                                              RandomStream(config.sim.seed, "behaviour"));
  std::unique_ptr<CameraFeed> camera;
  if (mission && request.behaviour.options.vision) camera = std::make_unique<CameraFeed>(request);
  profile.mission_setup_s = secondsSince(t_setup);

  std::unique_ptr<LiveView> live_view;
  const std::string video_file = request.video_path.empty() ? "" : out.temporaryPath("video.mp4");
  if (!request.video_path.empty() || request.gui)
    live_view = std::make_unique<LiveView>(request.map->grid, config.marbles.radius_m,
                                           config.robot.radius_m, video_file, request.gui,
                                           1.0 / config.mission.video_frame_interval_s);
  double next_live_frame_t = 0.0;

  const double dt = config.sim.dt_s;
  const auto total_ticks = static_cast<std::uint64_t>(std::llround(config.sim.duration_s / dt));
  const auto sample_every = static_cast<std::uint64_t>(
      std::max<long long>(1, std::llround(1.0 / (config.output.trajectory_rate_hz * dt))));

  std::vector<TrajectorySample> trajectory;
  LocalizationErrorAccumulator errors;
  VelocityCommand command;
  Pose2 estimate = request.start, odometry_world = request.start;
  Pose2 previous_truth = request.start;
  double distance_m = 0.0;
  std::string exit_reason = "time_limit";
  std::optional<LaserScan> last_scan;
  std::vector<std::pair<double, Point2>> collision_log;
  auto record = [&](double t) {
    const VelocityCommand v = sim.trueVelocity();
    trajectory.push_back(
        {t, sim.truePose(), estimate, odometry_world, v.speed_m_s, v.turn_rate_rad_s});
  };
  record(0.0);

  auto last_progress = Clock::now();
  for (std::uint64_t tick = 1; tick <= total_ticks; ++tick) {
    if (request.stop_requested && request.stop_requested->load()) {
      exit_reason = "interrupted";
      break;
    }
    const StepResult step = sim.step(command);
    if (step.new_collisions > 0) {
      const Pose2 at = sim.truePose();
      collision_log.emplace_back(step.time_s, Point2{at.x, at.y});
    }

    auto t0 = Clock::now();
    odometry_world = request.start.compose(step.odometry.pose);
    estimate = estimator.update(step, sim);
    carmen_log.add(step);
    profile.localization_s += secondsSince(t0);
    const PoseBelief belief = estimator.belief(estimate);

    if (mission) {
      for (std::size_t i = 0; i < step.collected_marbles.size(); ++i)
        mission->collectorTriggered(step.time_s, belief);
      if (camera && mission->wantsFrame(step.time_s)) {
        t0 = Clock::now();
        const CameraImage& frame = camera->render(sim);
        profile.camera_render_s += secondsSince(t0);
        mission->addFrame(step.time_s, {frame.bgr.data(), frame.width, frame.height}, belief);
      }
    }

    t0 = Clock::now();
    if (step.scan) {
      command =
          mission ? mission->decide(step.time_s, belief, *step.scan) : wander->decide(*step.scan);
      last_scan = step.scan;
    }
    profile.behaviour_s += secondsSince(t0);

    t0 = Clock::now();
    const Pose2 truth = sim.truePose();
    distance_m += distance(truth, previous_truth);
    previous_truth = truth;
    errors.add(truth, estimate);
    if (tick % sample_every == 0) record(step.time_s);
    profile.record_s += secondsSince(t0);

    if (live_view && step.time_s + 1e-9 >= next_live_frame_t) {
      t0 = Clock::now();
      addLiveFrame(*live_view, request, sim, estimator, estimate, mission.get(), camera.get(),
                   last_scan);
      next_live_frame_t = step.time_s + config.mission.video_frame_interval_s;
      profile.live_view_s += secondsSince(t0);
    }
    if (request.show_progress && tick % 2000 == 0 && secondsSince(last_progress) > 0.25) {
      printProgress(sim, config.sim.duration_s, secondsSince(wall_start));
      last_progress = Clock::now();
    }
    if (mission && mission->finished()) {
      exit_reason = "mission_complete";
      break;
    }
  }
  if (trajectory.back().t_s < sim.time()) record(sim.time());
  if (request.show_progress) {
    printProgress(sim, config.sim.duration_s, secondsSince(wall_start));
    std::fprintf(stderr, "\n");
  }

  RunOutcome outcome;
  outcome.completed = exit_reason != "interrupted";
  outcome.exit_reason = exit_reason;
  RunSummary& s = outcome.summary;
  s.version = MARBLEBOT_VERSION;
  s.seed = config.sim.seed;
  s.map = request.map->source_path;
  s.sim_time_s = sim.time();
  s.wall_time_s = secondsSince(wall_start);
  s.real_time_factor = s.wall_time_s > 0 ? s.sim_time_s / s.wall_time_s : 0.0;
  s.ticks = sim.ticks();
  s.collisions = sim.collisionCount();
  s.collision_log = std::move(collision_log);
  s.distance_m = distance_m;
  s.completed = outcome.completed;
  s.exit_reason = exit_reason;
  s.modules = request.modules;
  s.marbles_total = static_cast<int>(sim.marbles().size());
  s.marbles_collected = collectedCount(sim);
  s.localization_mode = localizationName(request.localization);
  s.localization = errors.stats();
  s.odometry_final_error_m = distance(sim.truePose(), odometry_world);
  s.start = request.start;
  estimator.report(s);
  carmen_log.finish();
  if (live_view) {
    live_view->close();
    if (!request.video_path.empty() && live_view->frames() > 0) out.commit("video.mp4");
  }
  const SimulatorProfile& sp = sim.profile();
  const double planning_s = mission ? mission->planningSeconds() : 0.0;
  const double vision_s = mission ? mission->visionSeconds() : 0.0;
  s.profile = {{"sim_motor", sp.motor_s},
               {"sim_physics", sp.physics_s},
               {"sim_lidar", sp.lidar_s},
               {"sim_odometry", sp.odometry_s},
               {"mission_setup", profile.mission_setup_s},
               {"localization", profile.localization_s},
               {"camera_render", profile.camera_render_s},
               {"vision", vision_s},
               {"planning", planning_s},
               {"behaviour", profile.behaviour_s - planning_s},
               {"live_view", profile.live_view_s},
               {"record", profile.record_s}};
  estimator.reportTiming(s);
  const MotorIntegratorStats& ms = sim.motorStats();
  s.world = {{"wall_boxes", sim.info().wall_boxes},
             {"scans", static_cast<double>(sp.scans)},
             {"motor_reinitialisations", static_cast<double>(ms.reinitialisations)},
             {"motor_internal_steps", static_cast<double>(ms.internal_steps)},
             {"motor_skipped_at_rest", static_cast<double>(ms.skipped_at_rest)}};
  writeOutputs(request, out, sim, mission.get(), trajectory, s, profile);
  return outcome;
}

}  // namespace marblebot
