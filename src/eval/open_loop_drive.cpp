#include "marblebot/eval/open_loop_drive.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "marblebot/core/error.h"
#include "marblebot/mission/behaviours.h"
#include "marblebot/report/run_report.h"
#include "marblebot/runner/episode.h"
#include "marblebot/runner/observers.h"

namespace marblebot::eval {
namespace {

std::string describe(const TimedCommand& c) {
  char text[128];
  std::snprintf(text, sizeof text, "%s %g %s in %g s from %g s",
                c.kind == TimedCommandKind::kTurn ? "turn" : "move", c.amount,
                c.kind == TimedCommandKind::kTurn ? "deg" : "m", c.duration_s, c.start_s);
  return text;
}

// Sum of per-tick true velocities (m or rad) over ticks [from, to).
double integrate(const std::vector<double>& per_tick, std::int64_t from, std::int64_t to,
                 double dt) {
  double sum = 0.0;
  for (std::int64_t k = std::max<std::int64_t>(from, 0);
       k < std::min<std::int64_t>(to, static_cast<std::int64_t>(per_tick.size())); ++k)
    sum += per_tick[k] * dt;
  return sum;
}

// The true speed and turn rate of every tick.
class VelocityLog final : public TickObserver {
 public:
  std::string name() const override { return "velocity_log"; }
  void onTick(Episode& episode, const TickRecord& /*tick*/) override {
    const VelocityCommand v = episode.simulator().trueVelocity();
    speed.push_back(v.speed_m_s);
    turn.push_back(v.turn_rate_rad_s);
  }
  std::vector<double> speed, turn;
};

}  // namespace

std::vector<CommandProfile> planOpenLoopScript(const std::vector<TimedCommand>& commands,
                                               const Config& config, ProfileShape shape,
                                               bool allow_infeasible, const std::string& script,
                                               std::vector<std::string>& warnings) {
  const OpenLoopPlanner planner(config.robot, config.motor, config.sim.dt_s,
                                config.control.settle_s);
  std::vector<CommandProfile> profiles;
  for (std::size_t i = 0; i < commands.size(); ++i) {
    profiles.push_back(planner.plan(commands[i], shape));
    const CommandProfile& p = profiles.back();
    if (p.feasible) continue;
    const std::string message = script + ": command " + std::to_string(i) + " (" +
                                describe(commands[i]) + ") is infeasible: " + p.reason;
    if (!allow_infeasible) throw InputError(message + " (--allow-infeasible runs it clamped)");
    warnings.push_back(message + "; running it clamped");
  }
  return profiles;
}

struct OpenLoopDrive::Impl {
  Impl(const LoadedMap& map, const Config& config, const Pose2& start,
       std::vector<CommandProfile> profiles)
      : map(map),
        config(config),
        profiles(std::move(profiles)),
        controller(this->profiles),  // InputError if commands of one kind overlap
        settle_ticks(std::llround(config.control.settle_s / config.sim.dt_s)),
        episode(makeSpec(start), std::make_unique<OpenLoopBehaviour>(controller)),
        trajectory(TrajectoryRecorder::everyFor(config.output.trajectory_rate_hz, config.sim.dt_s),
                   TrajectoryRecorder::Layout::kFromFirstTick) {
    episode.addObserver(velocities);
    episode.addObserver(trajectory);
  }
  EpisodeSpec makeSpec(const Pose2& start) const {
    EpisodeSpec spec;
    spec.grid = &map.grid;
    spec.glass = &map.glass;
    spec.config = config;
    spec.start = start;
    spec.max_ticks = static_cast<std::uint64_t>(controller.endTick() + settle_ticks);
    return spec;
  }
  // One commands.csv row; `within` counts the commands within tolerance.
  std::string row(std::size_t i, int& within) const;

  const LoadedMap& map;
  Config config;
  std::vector<CommandProfile> profiles;
  OpenLoopController controller;
  std::int64_t settle_ticks;
  Episode episode;
  VelocityLog velocities;
  TrajectoryRecorder trajectory;
  std::unique_ptr<TrajectoryFiles> files;
  std::unique_ptr<OverviewPath> path;
  std::string exit_reason;
};

std::string OpenLoopDrive::Impl::row(std::size_t i, int& within) const {
  const double dt = config.sim.dt_s;
  const CommandProfile& p = profiles[i];
  const bool is_turn = p.command.kind == TimedCommandKind::kTurn;
  const std::int64_t end = p.first_tick + static_cast<std::int64_t>(p.values.size());
  // Coasting counts until settle_s after the end or until the next command of the kind.
  std::int64_t final_end = end + settle_ticks;
  for (const CommandProfile& q : profiles)
    if (q.command.kind == p.command.kind && q.first_tick >= end)
      final_end = std::min(final_end, q.first_tick);
  const std::vector<double>& v = is_turn ? velocities.turn : velocities.speed;
  const double unit = is_turn ? 180.0 / kPi : 1.0;  // report turns in degrees
  const double at_end = integrate(v, p.first_tick, end, dt) * unit;
  const double final = integrate(v, p.first_tick, final_end, dt) * unit;
  const double tolerance = std::max(0.01 * std::abs(p.command.amount), is_turn ? 1.0 : 0.02);
  within += std::abs(final - p.command.amount) <= tolerance &&
            std::abs(at_end - p.command.amount) <= tolerance;
  char text[512];
  std::snprintf(
      text, sizeof text, "%zu,%s,%s,%.6g,%s,%.6g,%.6g,%d,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n", i,
      is_turn ? "turn" : "move", profileShapeName(p.shape), p.command.amount, is_turn ? "deg" : "m",
      p.command.duration_s, p.command.start_s, p.feasible ? 1 : 0, p.peak, p.limit, at_end, final,
      at_end - p.command.amount, final - p.command.amount, p.predicted_final * unit);
  return text;
}

OpenLoopDrive::OpenLoopDrive(const LoadedMap& map, const Config& config, const Pose2& start,
                             std::vector<CommandProfile> profiles)
    : impl_(std::make_unique<Impl>(map, config, start, std::move(profiles))) {}

OpenLoopDrive::~OpenLoopDrive() = default;

void OpenLoopDrive::streamInto(const OutputDirectory& out) {
  Impl& m = *impl_;
  m.files = std::make_unique<TrajectoryFiles>(out.file("trajectory.csv"));
  m.path = std::make_unique<OverviewPath>(m.map.grid, m.config.output.overview_max_px);
  m.trajectory.streamTo(m.files.get(), m.path.get());
}

std::string OpenLoopDrive::run(const std::atomic<bool>* stop_requested) {
  impl_->exit_reason = impl_->episode.run(stop_requested);
  return impl_->exit_reason;
}

bool OpenLoopDrive::completed() const {
  return impl_->exit_reason != "interrupted";
}

std::string OpenLoopDrive::commandRows() const {
  std::string rows;
  int within = 0;
  for (std::size_t i = 0; i < impl_->profiles.size(); ++i) rows += impl_->row(i, within);
  return rows;
}

int OpenLoopDrive::withinTolerance() const {
  int within = 0;
  for (std::size_t i = 0; i < impl_->profiles.size(); ++i) impl_->row(i, within);
  return within;
}

std::vector<std::string> OpenLoopDrive::outputFiles() {
  return {"summary.json", "commands.csv", "trajectory.csv", "overview.png", "config.yaml"};
}

void OpenLoopDrive::writeOutputs(const std::string& script, const std::string& shape,
                                 const OutputDirectory& out) const {
  const Impl& m = *impl_;
  const Simulator& sim = m.episode.simulator();
  out.writeText("config.yaml", configToYaml(m.config));
  out.writeText("commands.csv",
                "index,kind,shape,amount,unit,duration_s,start_s,feasible,peak_command,limit,"
                "achieved_at_end,achieved_final,error_at_end,error_final,model_final\n" +
                    commandRows());
  if (m.files)
    m.files->close();
  else
    out.writeText("trajectory.csv", trajectoryCsv(m.trajectory.samples()));
  OverviewContent overview;
  overview.grid = &m.map.grid;
  overview.trajectory = &m.trajectory.samples();
  overview.path = m.path.get();
  const std::vector<MarbleRecord> no_marbles;
  overview.marbles = &no_marbles;
  overview.collisions = &sim.collisionPoints();
  overview.robot_radius_m = m.config.robot.radius_m;
  overview.title = script + "  " + shape;
  writeOverviewPng(overview, m.config.output.overview_max_px, out.file("overview.png"));
  std::ostringstream json;
  json << "{\n  \"script\": \"" << script << "\",\n  \"shape\": \"" << shape
       << "\",\n  \"commands\": " << m.profiles.size()
       << ",\n  \"within_tolerance\": " << withinTolerance()
       << ",\n  \"collisions\": " << sim.collisionCount() << ",\n  \"sim_time_s\": " << sim.time()
       << ",\n  \"completed\": " << (completed() ? "true" : "false") << ",\n  \"exit_reason\": \""
       << m.exit_reason << "\"\n}\n";
  out.writeText("summary.json", json.str());
}

}  // namespace marblebot::eval
