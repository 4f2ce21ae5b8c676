#include "marblebot/mission/behaviours.h"

#include <cmath>
#include <utility>

namespace marblebot {

ReactiveWanderBehaviour::ReactiveWanderBehaviour(const WanderConfig& wander,
                                                 const RobotConfig& robot, RandomStream random)
    : wander_(wander, robot, std::move(random)) {}

std::optional<VelocityCommand> ReactiveWanderBehaviour::decide(const Perception& now) {
  if (!now.scan) return std::nullopt;
  return wander_.decide(*now.scan);
}

FuzzyWanderBehaviour::FuzzyWanderBehaviour(const AvoidanceConfig& avoidance,
                                           const RobotConfig& robot)
    : avoidance_(avoidance, robot) {}

std::optional<VelocityCommand> FuzzyWanderBehaviour::decide(const Perception& now) {
  if (!now.scan) return std::nullopt;
  const VelocityCommand command = avoidance_.decide(*now.scan);
  ++scans_;
  escaping_scans_ += avoidance_.status().escaping;
  return command;
}

OpenLoopBehaviour::OpenLoopBehaviour(OpenLoopController controller)
    : controller_(std::move(controller)) {}

VelocityCommand OpenLoopBehaviour::initialCommand() const {
  return controller_.command(0);
}

std::optional<VelocityCommand> OpenLoopBehaviour::decide(const Perception& now) {
  return controller_.command(static_cast<std::int64_t>(now.tick));
}

bool ExternalCommandBehaviour::wantsFrame(double t_s) const {
  return std::abs(t_s - frame_at_s_) < half_tick_s_;
}

std::optional<VelocityCommand> ExternalCommandBehaviour::decide(const Perception& /*now*/) {
  return command_;
}

}  // namespace marblebot
