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
#include "marblebot/mission/wander.h"
#include "marblebot/report/output_directory.h"
#include "marblebot/sim/simulator.h"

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
  double localization_s = 0.0;
  double behaviour_s = 0.0;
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

  void report(RunSummary& s) const {
    if (!filter_) return;
    const LocalizationSummary& f = filter_->summary();
    s.localization_status = toString(filter_->status());
    s.localization_filter = {{"updates", static_cast<double>(f.updates)},
                             {"resamples", static_cast<double>(f.resamples)},
                             {"recoveries", static_cast<double>(f.recoveries)},
                             {"particles_min", static_cast<double>(f.particles_min)},
                             {"particles_max", static_cast<double>(f.particles_max)},
                             {"particles_mean", f.particles_mean},
                             {"update_time_mean_s", f.update_time_mean_s},
                             {"update_time_max_s", f.update_time_max_s}};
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

void writeOutputs(const RunRequest& request, const OutputDirectory& out, const Simulator& sim,
                  const std::vector<TrajectorySample>& trajectory, RunSummary& summary,
                  LoopProfile& profile) {
  const auto t0 = Clock::now();
  const std::vector<MarbleRecord> marbles = marbleRecords(sim);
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
  std::ostringstream title;
  title << summary.map << "  seed " << summary.seed << "  " << std::fixed;
  title.precision(0);
  title << summary.sim_time_s << " s  collisions " << summary.collisions << "  marbles "
        << summary.marbles_collected << "/" << summary.marbles_total << " collected";
  overview.title = title.str();
  writeOverviewPng(overview, request.config.output.overview_max_px,
                   out.temporaryPath("overview.png"));
  out.commit("overview.png");
  profile.output_s += secondsSince(t0);
  summary.profile.emplace_back("output", profile.output_s);
  out.writeText("summary.json", summaryJson(summary));  // last: marks a finished write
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
  ReactiveWander behaviour(config.wander, config.robot, RandomStream(config.sim.seed, "behaviour"));
  LoopProfile profile;
  PoseEstimator estimator(request);
  CarmenLogStream carmen_log(request.carmen_log_path);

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

    auto t0 = Clock::now();
    odometry_world = request.start.compose(step.odometry.pose);
    estimate = estimator.update(step, sim);
    carmen_log.add(step);
    profile.localization_s += secondsSince(t0);

    t0 = Clock::now();
    if (step.scan) command = behaviour.decide(*step.scan);
    profile.behaviour_s += secondsSince(t0);

    t0 = Clock::now();
    const Pose2 truth = sim.truePose();
    distance_m += distance(truth, previous_truth);
    previous_truth = truth;
    errors.add(truth, estimate);
    if (tick % sample_every == 0) record(step.time_s);
    profile.record_s += secondsSince(t0);

    if (request.show_progress && tick % 2000 == 0 && secondsSince(last_progress) > 0.25) {
      printProgress(sim, config.sim.duration_s, secondsSince(wall_start));
      last_progress = Clock::now();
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
  const SimulatorProfile& sp = sim.profile();
  s.profile = {{"sim_motor", sp.motor_s},
               {"sim_physics", sp.physics_s},
               {"sim_lidar", sp.lidar_s},
               {"sim_odometry", sp.odometry_s},
               {"localization", profile.localization_s},
               {"behaviour", profile.behaviour_s},
               {"record", profile.record_s}};
  const MotorIntegratorStats& ms = sim.motorStats();
  s.world = {{"wall_boxes", sim.info().wall_boxes},
             {"scans", static_cast<double>(sp.scans)},
             {"motor_reinitialisations", static_cast<double>(ms.reinitialisations)},
             {"motor_internal_steps", static_cast<double>(ms.internal_steps)},
             {"motor_skipped_at_rest", static_cast<double>(ms.skipped_at_rest)}};
  writeOutputs(request, out, sim, trajectory, s, profile);
  return outcome;
}

}  // namespace marblebot
