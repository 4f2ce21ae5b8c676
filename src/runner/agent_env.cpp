#include "marblebot/runner/agent_env.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "marblebot/core/error.h"
#include "marblebot/mission/behaviours.h"
#include "marblebot/sim/camera.h"
#include "marblebot/vision/marble_detector.h"
#include "marblebot/vision/marble_vision.h"

namespace marblebot {
namespace {

std::string text(double value) {
  std::string s = std::to_string(value);
  s.erase(s.find_last_not_of('0') + 1);
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

void copyPose(const Pose2& pose, double* out) {
  out[0] = pose.x;
  out[1] = pose.y;
  out[2] = pose.theta;
}

}  // namespace

AgentEnv::AgentEnv(const AgentEnvSpec& spec) : spec_(spec) {
  MB_ASSERT(spec_.grid != nullptr, "agent env without a map");
  validateConfig(spec_.config);
  if (spec_.localization == LocalizationMode::kTruth)
    throw InputError(
        "localization 'truth' would give the agent ground truth; expected 'odom' or 'pf'");
  const EnvConfig& env = spec_.config.env;
  const double dt = spec_.config.sim.dt_s;
  ticks_per_step_ = static_cast<int>(ticksIn(env.decision_period_s, dt));
  if (ticks_per_step_ < 1)
    throw InputError("env.decision_period_s = " + text(env.decision_period_s) +
                     " is shorter than one tick (sim.dt_s = " + text(dt) + ")");
  time_limit_ticks_ = std::max<std::uint64_t>(1, ticksIn(env.time_limit_s, dt));
  last_ranges_.assign(static_cast<std::size_t>(beams()), spec_.config.lidar.range_max_m);
}

AgentEnv::~AgentEnv() = default;

void AgentEnv::reset(std::uint64_t seed) {
  EpisodeSpec spec;
  spec.grid = spec_.grid;
  spec.glass = spec_.glass;
  spec.config = spec_.config;
  spec.config.sim.seed = seed;
  spec.start = spec_.start;
  spec.localization = spec_.localization;
  spec.vision = spec_.detections;
  spec.camera = spec_.camera;
  spec.max_ticks = time_limit_ticks_ + 1;
  auto behaviour = std::make_unique<ExternalCommandBehaviour>();
  ExternalCommandBehaviour* held = behaviour.get();
  // Built before the old episode is dropped: on InputError the env keeps its last episode.
  auto episode = std::make_unique<Episode>(spec, std::move(behaviour));
  episode_ = std::move(episode);
  behaviour_ = held;
  seed_ = seed;
  done_ = false;
  marbles_collected_ = 0;
  collisions_ = 0;
  std::fill(last_ranges_.begin(), last_ranges_.end(), spec_.config.lidar.range_max_m);
  behaviour_->wantFrameAt(spec.config.sim.dt_s, spec.config.sim.dt_s);
  AgentStepResult first;
  runTick(first);
}

VelocityCommand AgentEnv::command(const std::array<double, 2>& action) const {
  if (!std::isfinite(action[0]) || !std::isfinite(action[1]))
    throw InputError("action (" + text(action[0]) + ", " + text(action[1]) +
                     ") is not finite; expected two finite numbers");
  const std::array<double, 2> low = actionLow(), high = actionHigh();
  const double a = std::clamp(action[0], low[0], high[0]);
  const double b = std::clamp(action[1], low[1], high[1]);
  if (spec_.action == ActionKind::kVelocity) return {a, b};
  return {(a + b) / 2, (b - a) / spec_.config.robot.track_width_m};
}

AgentStepResult AgentEnv::step(const std::array<double, 2>& action) {
  if (!episode_) throw RunError("step() before reset(): call reset() first");
  if (done_)
    throw RunError("step() after the episode ended (terminated or truncated): call reset() first");
  const VelocityCommand next = command(action);
  behaviour_->hold(next);
  episode_->setNextCommand(next);
  const double dt = spec_.config.sim.dt_s;
  const std::uint64_t left = time_limit_ticks_ - std::min(time_limit_ticks_, ticks());
  const std::uint64_t n = std::min<std::uint64_t>(ticks_per_step_, left);
  behaviour_->wantFrameAt(static_cast<double>(ticks() + n) * dt, dt);
  AgentStepResult result;
  const EnvConfig& env = spec_.config.env;
  while (result.ticks < static_cast<int>(n)) {
    runTick(result);
    const int placed = marblesPlaced();
    result.terminated = (placed > 0 && marbles_collected_ >= placed) ||
                        (env.terminate_on_collision && result.collisions > 0);
    if (result.terminated) break;
  }
  result.truncated = !result.terminated && ticks() >= time_limit_ticks_;
  result.reward = env.marble_reward * result.marbles - env.collision_penalty * result.collisions -
                  env.time_penalty_per_s * result.ticks * dt;
  done_ = result.terminated || result.truncated;
  return result;
}

void AgentEnv::runTick(AgentStepResult& result) {
  const TickRecord& tick = episode_->step();
  const StepResult& step = *tick.step;
  ++result.ticks;
  const int marbles = static_cast<int>(step.collected_marbles.size());
  result.marbles += marbles;
  result.collisions += step.new_collisions;
  marbles_collected_ += marbles;
  collisions_ += step.new_collisions;
  if (!step.scan) return;
  const double range_max = step.scan->range_max_m;
  const std::vector<double>& ranges = step.scan->ranges;
  for (std::size_t i = 0; i < last_ranges_.size() && i < ranges.size(); ++i)
    last_ranges_[i] = std::isfinite(ranges[i]) ? ranges[i] : range_max;
}

void AgentEnv::observe(const ObservationBuffers& out) const {
  MB_ASSERT(episode_ != nullptr, "observation before reset");
  const TickRecord& tick = episode_->lastTick();
  if (out.lidar)
    for (std::size_t i = 0; i < last_ranges_.size(); ++i)
      out.lidar[i] = static_cast<float>(last_ranges_[i]);
  if (out.odometry) copyPose(tick.odometry_world, out.odometry);
  if (out.estimate) copyPose(tick.estimate, out.estimate);
  if (out.velocity) {
    out.velocity[0] = tick.step ? tick.step->odometry.speed_m_s : 0.0;
    out.velocity[1] = tick.step ? tick.step->odometry.turn_rate_rad_s : 0.0;
  }
  if (out.camera) {
    const std::size_t pixels = static_cast<std::size_t>(cameraWidth()) * cameraHeight();
    const CameraImage* frame = episode_->lastFrame();
    if (!frame || frame->bgr.size() != pixels * 3) {
      std::fill(out.camera, out.camera + pixels * 3, std::uint8_t{0});
    } else {
      const std::uint8_t* bgr = frame->bgr.data();
      for (std::size_t p = 0; p < pixels; ++p) {  // BGR -> RGB
        out.camera[3 * p] = bgr[3 * p + 2];
        out.camera[3 * p + 1] = bgr[3 * p + 1];
        out.camera[3 * p + 2] = bgr[3 * p];
      }
    }
  }
  if (!out.detections) return;
  std::vector<std::pair<double, double>> kept;
  if (const MarbleVision* vision = episode_->vision())
    for (const MarbleDetection& d : vision->lastDetections())
      kept.emplace_back(d.range_m, d.bearing_rad);
  std::sort(kept.begin(), kept.end());
  const std::size_t rows = static_cast<std::size_t>(maxDetections());
  for (std::size_t r = 0; r < rows; ++r) {
    out.detections[2 * r] = r < kept.size() ? static_cast<float>(kept[r].first) : 0.0f;
    out.detections[2 * r + 1] = r < kept.size() ? static_cast<float>(kept[r].second) : 0.0f;
  }
  if (out.detection_count)
    *out.detection_count = static_cast<std::int32_t>(std::min(kept.size(), rows));
}

std::array<double, 2> AgentEnv::actionLow() const {
  const std::array<double, 2> high = actionHigh();
  return {-high[0], -high[1]};
}

std::array<double, 2> AgentEnv::actionHigh() const {
  const RobotConfig& robot = spec_.config.robot;
  if (spec_.action == ActionKind::kWheelSpeeds) return {robot.max_speed_m_s, robot.max_speed_m_s};
  return {robot.max_speed_m_s, robot.max_turn_rate_rad_s};
}

double AgentEnv::timeS() const {
  return episode_ ? episode_->simulator().time() : 0.0;
}

std::uint64_t AgentEnv::ticks() const {
  return episode_ ? episode_->ticks() : 0;
}

int AgentEnv::marblesPlaced() const {
  return episode_ ? episode_->simulator().info().marbles_placed : 0;
}

}  // namespace marblebot
