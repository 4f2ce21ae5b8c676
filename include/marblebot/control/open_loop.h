#pragma once
// Open-loop timed commands (seed section 3.1: ChangeDirection / ChangeSpeed with the change of
// angle in degrees or the distance in metres, the time to perform it and the time until it
// starts), scheduled on sim time (ticks), never on wall-clock time: the seed's journal A2 saw
// "non-constant undershoot and overshoot" because its time was neither.
//
// The wheels lag the command (DC motors, mechanical time constant ~0.19 s: motor/dc_motor.h),
// so a constant velocity held for the duration ends short by about speed * tau and then coasts.
// The shaped profile instead asks for a smooth velocity profile y(t) (raised-cosine ramps and a
// plateau) through an approximate inverse of the motor, u = y + (tau_m + tau_e) dy/dt, averaged
// over each tick (the command is held per tick), and then scales it so that the motor model,
// integrated with CVODE through MotorIntegrator, reaches the requested amount exactly. When
// that smooth profile would exceed the robot's limit, a hold-and-brake profile (a constant
// command, then the reverse over the last ~tau ln 2, the braking tick sized with the model so
// the wheels stop at the end) is used if it fits. Both
// wheels have the same linear dynamics, so a move and a turn are the same scalar problem.
// Only the nominal geometry is known here: the true robot's wheel radii and track differ by a
// per-run error that no open-loop command can see.
#include <cstdint>
#include <string>
#include <vector>

#include "marblebot/core/config.h"
#include "marblebot/core/pose.h"

namespace marblebot {

enum class TimedCommandKind { kTurn, kMove };

/// One timed command. Turn amounts are degrees, counter-clockwise positive (marblebot's
/// convention; the seed's positive turns right). Move amounts are metres, negative backwards.
struct TimedCommand {
  TimedCommandKind kind = TimedCommandKind::kMove;
  double amount = 0.0;      ///< deg (turn) or m (move)
  double duration_s = 1.0;  ///< time to perform it (sim s, > 0)
  double start_s = 0.0;     ///< sim time at which it starts (>= 0)
  double endS() const { return start_s + duration_s; }
};

/// The seed's ChangeDirection(angle, duration, start) in its own sign convention (positive
/// turns right): ChangeDirection(-80, 4, 5) is a turn of +80 degrees (left) here.
TimedCommand changeDirection(double seed_angle_deg, double duration_s, double start_s);
/// The seed's ChangeSpeed(distance, duration, start).
TimedCommand changeSpeed(double distance_m, double duration_s, double start_s);

/// Reads a YAML script: a list under `commands:`, each `{turn_deg: A}` or `{move_m: D}` with
/// `duration_s` and optional `start_s` (default: when the previous command ends), or the seed's
/// calls `{change_direction: [angle_deg, duration_s, start_s]}` /
/// `{change_speed: [distance_m, duration_s, start_s]}`. Throws InputError naming the file, the
/// entry and the key.
std::vector<TimedCommand> loadOpenLoopScript(const std::string& path);

enum class ProfileShape { kShaped, kNaive };
const char* profileShapeName(ProfileShape shape);

/// A command turned into one value per tick: speed (m/s) for a move, turn rate (rad/s) for a
/// turn, held over ticks [first_tick, first_tick + values.size()).
struct CommandProfile {
  TimedCommand command;
  ProfileShape shape = ProfileShape::kShaped;
  std::int64_t first_tick = 0;
  std::vector<double> values;
  bool feasible = true;
  std::string reason;            ///< why not, when infeasible
  double peak = 0.0;             ///< max |value|
  double limit = 0.0;            ///< the robot's limit for this kind
  double ramp_s = 0.0;           ///< shaped: ramp time of the velocity profile
  double predicted_end = 0.0;    ///< motor model: amount (m or rad) done at the command's end
  double predicted_final = 0.0;  ///< same, settle_s later
};

class OpenLoopPlanner {
 public:
  /// dt_s: the tick; settle_s: how long after a command's end its coasting is counted.
  OpenLoopPlanner(const RobotConfig& robot, const MotorConfig& motor, double dt_s, double settle_s);
  /// Plans one command. Never throws for an infeasible request: the profile says so (peak
  /// above the robot's speed or turn limit); throws InputError for a non-finite amount, a
  /// duration below one tick or a negative start.
  CommandProfile plan(const TimedCommand& command, ProfileShape shape) const;
  /// The motor model's response (amount done per tick, m or rad, cumulative) to per-tick values
  /// of this kind, for `extra_ticks` more ticks at zero command.
  std::vector<double> predict(TimedCommandKind kind, const std::vector<double>& values,
                              int extra_ticks) const;

 private:
  std::vector<double> shapedValues(double amount, double duration_s, double ramp_s) const;
  std::vector<double> holdAndBrakeValues(TimedCommandKind kind, double amount, int ticks,
                                         int settle_ticks) const;
  double limitFor(TimedCommandKind kind) const;
  RobotConfig robot_;
  MotorConfig motor_;
  double dt_s_;
  double settle_s_;
};

/// Plays planned profiles on the tick clock. Commands of the same kind may not overlap (a move
/// and a turn may: they add up into an arc). Throws InputError naming the two commands.
class OpenLoopController {
 public:
  explicit OpenLoopController(std::vector<CommandProfile> profiles);
  /// Command for tick `tick` (the tick that starts at sim time tick * dt).
  VelocityCommand command(std::int64_t tick) const;
  /// First tick after every profile has ended.
  std::int64_t endTick() const;
  const std::vector<CommandProfile>& profiles() const { return profiles_; }

 private:
  std::vector<CommandProfile> profiles_;
};

}  // namespace marblebot
