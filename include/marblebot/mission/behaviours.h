#pragma once
// The behaviours that are not the mission: the reactive wander (run --route none, the
// localization experiments), fuzzy avoidance alone (wander, the fuzzy experiments), an
// open-loop script (openloop, the control experiments) and an external agent's commands (the
// Python Env). Each decides from what the robot perceives only.
#include <cstdint>
#include <memory>

#include "marblebot/avoidance/fuzzy_avoidance.h"
#include "marblebot/control/open_loop.h"
#include "marblebot/mission/behaviour.h"
#include "marblebot/mission/wander.h"

namespace marblebot {

/// ReactiveWander, a new command on each scan.
class ReactiveWanderBehaviour final : public Behaviour {
 public:
  ReactiveWanderBehaviour(const WanderConfig& wander, const RobotConfig& robot,
                          RandomStream random);
  std::optional<VelocityCommand> decide(const Perception& now) override;

 private:
  ReactiveWander wander_;
};

/// Fuzzy avoidance alone with no goal, a new command on each scan.
class FuzzyWanderBehaviour final : public Behaviour {
 public:
  /// Loads the rule base (InputError on a bad FLL file).
  FuzzyWanderBehaviour(const AvoidanceConfig& avoidance, const RobotConfig& robot);
  std::optional<VelocityCommand> decide(const Perception& now) override;
  std::uint64_t scans() const { return scans_; }
  /// Scans on which the avoidance was turning in place out of a corner.
  std::uint64_t escapingScans() const { return escaping_scans_; }

 private:
  FuzzyAvoidance avoidance_;
  std::uint64_t scans_ = 0, escaping_scans_ = 0;
};

/// Planned open-loop profiles played on the tick clock (the seed's timed commands).
class OpenLoopBehaviour final : public Behaviour {
 public:
  explicit OpenLoopBehaviour(OpenLoopController controller);
  VelocityCommand initialCommand() const override;
  /// The command of the next tick: the controller counts ticks from 0, the first tick.
  std::optional<VelocityCommand> decide(const Perception& now) override;
  const OpenLoopController& controller() const { return controller_; }

 private:
  OpenLoopController controller_;
};

/// An external agent's command (the Python Env: runner/agent_env.h): the command it was given,
/// held until the next; a camera frame at the sim time asked for. The agent decides between
/// ticks, so the env also hands the command to the episode (Episode::setNextCommand).
class ExternalCommandBehaviour final : public Behaviour {
 public:
  /// Held from now on.
  void hold(const VelocityCommand& command) { command_ = command; }
  /// A frame is wanted at the tick ending at t_s (+- half a tick of dt_s); NaN: none.
  void wantFrameAt(double t_s, double dt_s) {
    frame_at_s_ = t_s;
    half_tick_s_ = dt_s / 2;
  }
  bool wantsFrame(double t_s) const override;
  std::optional<VelocityCommand> decide(const Perception& now) override;

 private:
  VelocityCommand command_;
  double frame_at_s_ = -1.0;
  double half_tick_s_ = 0.0;
};

}  // namespace marblebot
