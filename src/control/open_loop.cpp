#include "marblebot/control/open_loop.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "marblebot/core/error.h"
#include "marblebot/motor/dc_motor.h"

namespace marblebot {
namespace {

// Shortest ramp of the shaped velocity profile (s): shorter ones ask for steps the motor
// inverse turns into spikes.
constexpr double kMinRampS = 0.05;
// Ramp times tried between kMinRampS and half the duration.
constexpr int kRampCandidates = 120;
// Sub-samples per tick when averaging the profile over a tick (Simpson's rule).
constexpr int kSimpsonIntervals = 4;

// The raised-cosine trapezoid: 0 -> h over ramp_s, plateau, h -> 0 over the last ramp_s.
double velocityProfile(double t, double duration, double ramp, double h) {
  if (t <= 0.0 || t >= duration) return 0.0;
  const double edge = std::min(t, duration - t);
  if (edge >= ramp) return h;
  return h * 0.5 * (1.0 - std::cos(kPi * edge / ramp));
}

// Peak of the commanded profile per unit plateau height: max of (1 - cos x) / 2 + k sin x with
// k = tau pi / (2 ramp), which is 1/2 + sqrt(1/4 + k^2) (or 1 when the ramp is longer than
// needed to reach the maximum inside it).
double peakFactor(double tau, double ramp) {
  const double k = tau * kPi / (2.0 * ramp);
  return 0.5 + std::sqrt(0.25 + k * k);
}

std::string where(const std::string& path, std::size_t index) {
  return path + ": commands[" + std::to_string(index) + "]";
}

double scalar(const YAML::Node& entry, const std::string& key, const std::string& at) {
  try {
    const double v = entry[key].as<double>();
    if (!std::isfinite(v)) throw InputError(at + "." + key + ": expected a finite number");
    return v;
  } catch (const YAML::Exception&) {
    throw InputError(at + "." + key + ": expected a number");
  }
}

TimedCommand parseEntry(const YAML::Node& entry, const std::string& at, double default_start) {
  if (!entry.IsMap())
    throw InputError(at + ": expected a map such as {turn_deg: 90, duration_s: 2}");
  for (const auto& kv : entry) {
    // A key that is a list or a map ({change_speed: 32, [, 18]} in flow style) is bad input,
    // not a conversion error (found by tools/fuzz).
    if (!kv.first.IsScalar())
      throw InputError(at + ": a key is a " +
                       std::string(kv.first.IsSequence() ? "list" : "map or null") +
                       "; expected turn_deg, move_m, duration_s, start_s, change_direction or "
                       "change_speed");
    const std::string key = kv.first.as<std::string>();
    static const char* known[] = {"turn_deg", "move_m",           "duration_s",
                                  "start_s",  "change_direction", "change_speed"};
    if (std::find(std::begin(known), std::end(known), key) == std::end(known))
      throw InputError(at + ": unknown key '" + key +
                       "' (expected turn_deg or move_m with duration_s [, start_s], or "
                       "change_direction / change_speed: [amount, duration_s, start_s])");
  }
  for (const char* seed_call : {"change_direction", "change_speed"}) {
    if (!entry[seed_call]) continue;
    const YAML::Node args = entry[seed_call];
    if (!args.IsSequence() || args.size() != 3)
      throw InputError(at + "." + seed_call + ": expected [amount, duration_s, start_s]");
    double v[3];
    for (std::size_t i = 0; i < 3; ++i) {
      try {
        v[i] = args[i].as<double>();
      } catch (const YAML::Exception&) {
        throw InputError(at + "." + seed_call + "[" + std::to_string(i) + "]: expected a number");
      }
    }
    return std::string(seed_call) == "change_direction" ? changeDirection(v[0], v[1], v[2])
                                                        : changeSpeed(v[0], v[1], v[2]);
  }
  const bool turn = static_cast<bool>(entry["turn_deg"]);
  const bool move = static_cast<bool>(entry["move_m"]);
  if (turn == move) throw InputError(at + ": expected exactly one of turn_deg, move_m");
  TimedCommand c;
  c.kind = turn ? TimedCommandKind::kTurn : TimedCommandKind::kMove;
  c.amount = scalar(entry, turn ? "turn_deg" : "move_m", at);
  if (!entry["duration_s"]) throw InputError(at + ": missing duration_s");
  c.duration_s = scalar(entry, "duration_s", at);
  c.start_s = entry["start_s"] ? scalar(entry, "start_s", at) : default_start;
  return c;
}

// A script is a short experiment: each command at most an hour, all within a sim day (the
// profiles and the per-tick log of the drive hold every tick in memory).
constexpr double kMaxCommandS = 3600.0;
constexpr double kMaxScriptS = 86400.0;
constexpr double kMaxAmount = 1e5;  // deg or m
constexpr std::size_t kMaxCommands = 10000;

std::string number(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

void checkBounds(const TimedCommand& c, const std::string& at) {
  if (!std::isfinite(c.amount) || std::abs(c.amount) > kMaxAmount)
    throw InputError(at + " amount " + number(c.amount) +
                     ": expected |amount| <= " + number(kMaxAmount) + " (deg or m)");
  if (!(c.duration_s > 0.0 && c.duration_s <= kMaxCommandS))
    throw InputError(at + ".duration_s " + number(c.duration_s) + ": expected in (0, " +
                     number(kMaxCommandS) + "] s");
  if (!(c.start_s >= 0.0 && c.start_s + c.duration_s <= kMaxScriptS))
    throw InputError(at + ".start_s " + number(c.start_s) + ": expected >= 0 and the command " +
                     "to end within " + number(kMaxScriptS) + " s");
}

}  // namespace

TimedCommand changeDirection(double seed_angle_deg, double duration_s, double start_s) {
  return {TimedCommandKind::kTurn, -seed_angle_deg, duration_s, start_s};
}
TimedCommand changeSpeed(double distance_m, double duration_s, double start_s) {
  return {TimedCommandKind::kMove, distance_m, duration_s, start_s};
}

std::vector<TimedCommand> loadOpenLoopScript(const std::string& path) {
  if (!std::filesystem::is_regular_file(path))
    throw InputError("open-loop script " + path + ": no such file");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw InputError("open-loop script " + path + ": " + e.what());
  }
  if (!root.IsMap() || !root["commands"] || !root["commands"].IsSequence())
    throw InputError("open-loop script " + path + ": expected a list under 'commands:'");
  std::vector<TimedCommand> commands;
  double previous_end = 0.0;
  if (root["commands"].size() > kMaxCommands)
    throw InputError("open-loop script " + path + ": " + std::to_string(root["commands"].size()) +
                     " commands; expected at most " + std::to_string(kMaxCommands));
  for (std::size_t i = 0; i < root["commands"].size(); ++i) {
    commands.push_back(parseEntry(root["commands"][i], where(path, i), previous_end));
    const TimedCommand& c = commands.back();
    checkBounds(c, where(path, i));
    previous_end = c.endS();
  }
  if (commands.empty()) throw InputError("open-loop script " + path + ": no commands");
  return commands;
}

const char* profileShapeName(ProfileShape shape) {
  return shape == ProfileShape::kShaped ? "shaped" : "naive";
}

OpenLoopPlanner::OpenLoopPlanner(const RobotConfig& robot, const MotorConfig& motor, double dt_s,
                                 double settle_s)
    : robot_(robot), motor_(motor), dt_s_(dt_s), settle_s_(settle_s) {
  MB_ASSERT(dt_s > 0.0 && settle_s >= 0.0, "tick and settle time checked by the config");
}

double OpenLoopPlanner::limitFor(TimedCommandKind kind) const {
  return kind == TimedCommandKind::kTurn ? robot_.max_turn_rate_rad_s : robot_.max_speed_m_s;
}

std::vector<double> OpenLoopPlanner::shapedValues(double amount, double duration_s,
                                                  double ramp_s) const {
  const int ticks = std::max(1, static_cast<int>(std::lround(duration_s / dt_s_)));
  const double duration = ticks * dt_s_;
  const double h = amount / (duration - ramp_s);
  const double lead = mechanicalTimeConstant(motor_) + motor_.inductance_h / motor_.resistance_ohm;
  std::vector<double> values(ticks);
  for (int k = 0; k < ticks; ++k) {
    const double t0 = k * dt_s_, t1 = t0 + dt_s_;
    // Tick average of y (Simpson) plus tau * (mean slope over the tick, exact).
    double sum = 0.0;
    for (int j = 0; j <= kSimpsonIntervals; ++j) {
      const double w = (j == 0 || j == kSimpsonIntervals) ? 1.0 : (j % 2 ? 4.0 : 2.0);
      sum += w * velocityProfile(t0 + dt_s_ * j / kSimpsonIntervals, duration, ramp_s, h);
    }
    const double mean_y = sum / (3.0 * kSimpsonIntervals);
    const double slope =
        (velocityProfile(t1, duration, ramp_s, h) - velocityProfile(t0, duration, ramp_s, h)) /
        dt_s_;
    values[k] = mean_y + lead * slope;
  }
  return values;
}

std::vector<double> OpenLoopPlanner::predict(TimedCommandKind kind,
                                             const std::vector<double>& values,
                                             int extra_ticks) const {
  // Wheel speed asked for per unit command (the simulator's driveMotors, nominal geometry):
  // a move drives both wheels at v / r, a turn drives them at -+ w (track / 2) / r.
  const double r = robot_.wheel_radius_m, half_track = robot_.track_width_m / 2.0;
  const double wheel_per_unit = kind == TimedCommandKind::kMove ? 1.0 / r : half_track / r;
  MotorIntegrator wheel(motor_);
  std::vector<double> done;
  done.reserve(values.size() + extra_ticks);
  const std::size_t total = values.size() + static_cast<std::size_t>(extra_ticks);
  for (std::size_t k = 0; k < total; ++k) {
    const double u = k < values.size() ? values[k] : 0.0;
    const double target = u * wheel_per_unit;
    wheel.setVoltages(driverVoltages(motor_, target, target));
    const double angle = wheel.advance(dt_s_).angle_left_rad;
    done.push_back(angle / wheel_per_unit);
  }
  return done;
}

std::vector<double> OpenLoopPlanner::holdAndBrakeValues(TimedCommandKind kind, double amount,
                                                        int ticks, int settle_ticks) const {
  // Brake time for a first-order lag at full speed against the same command reversed:
  // tau ln 2. The ticks [ticks - brake_ticks, ticks) carry the reverse command and the tick
  // before them a fraction in [-1, 1], found by linearity, so that the wheels stop at the end.
  // That fraction only exists when the zero crossing of the end speed lies within that one
  // tick: the brake length is searched around tau ln 2 / dt (with ceil() alone the brake was
  // up to a tick too long, the wheels ended turning backwards and the robot coasted back by
  // ~1 deg after the command's end).
  const double tau = mechanicalTimeConstant(motor_);
  const double nominal_ticks = tau * std::log(2.0) / dt_s_;
  auto build = [&](int brake_ticks, double boundary_value) {
    std::vector<double> v(ticks, 1.0);
    for (int k = ticks - brake_ticks; k < ticks; ++k) v[k] = -1.0;
    v[ticks - brake_ticks - 1] = boundary_value;
    return v;
  };
  // Speed at the end (model, per unit command): mean speed over the tick after the end.
  auto end_speed = [&](const std::vector<double>& v) {
    const std::vector<double> done = predict(kind, v, 1);
    return (done[ticks] - done[ticks - 1]) / dt_s_;
  };
  const int first = std::max(1, static_cast<int>(std::floor(nominal_ticks)) - 1);
  const int last = static_cast<int>(std::ceil(nominal_ticks)) + 1;
  if (ticks <= first + 1) return std::vector<double>(ticks, amount / (ticks * dt_s_));
  std::vector<double> values;
  double best_residual = INFINITY;
  for (int brake_ticks = first; brake_ticks <= last && brake_ticks + 1 < ticks; ++brake_ticks) {
    const double s_plus = end_speed(build(brake_ticks, 1.0));
    const double s_minus = end_speed(build(brake_ticks, -1.0));
    const double boundary = std::abs(s_plus - s_minus) > 0
                                ? std::clamp(1.0 - 2.0 * s_plus / (s_plus - s_minus), -1.0, 1.0)
                                : 1.0;
    std::vector<double> candidate = build(brake_ticks, boundary);
    const double residual = std::abs(end_speed(candidate));
    if (residual < best_residual) best_residual = residual, values = std::move(candidate);
  }
  const double achieved = predict(kind, values, settle_ticks).back();
  for (double& v : values) v *= amount / achieved;
  return values;
}

CommandProfile OpenLoopPlanner::plan(const TimedCommand& command, ProfileShape shape) const {
  if (!std::isfinite(command.amount) || !std::isfinite(command.duration_s) ||
      !std::isfinite(command.start_s))
    throw InputError("open-loop command: amount, duration and start must be finite");
  if (command.duration_s < dt_s_)
    throw InputError("open-loop command duration " + std::to_string(command.duration_s) +
                     " s: expected at least one tick (" + std::to_string(dt_s_) + " s)");
  if (command.start_s < 0.0)
    throw InputError("open-loop command start " + std::to_string(command.start_s) +
                     " s: expected >= 0");
  CommandProfile p;
  p.command = command;
  p.shape = shape;
  p.first_tick = std::llround(command.start_s / dt_s_);
  p.limit = limitFor(command.kind);
  const double amount =
      command.kind == TimedCommandKind::kTurn ? degToRad(command.amount) : command.amount;
  const int ticks = std::max(1, static_cast<int>(std::lround(command.duration_s / dt_s_)));
  const double duration = ticks * dt_s_;
  const int settle_ticks = static_cast<int>(std::lround(settle_s_ / dt_s_));

  if (shape == ProfileShape::kNaive || amount == 0.0) {
    p.values.assign(ticks, amount / duration);
  } else {
    // Ramp with the lowest peak command (peak = |amount| f(ramp) / (T - ramp)).
    const double tau = mechanicalTimeConstant(motor_);
    const double max_ramp = std::max(kMinRampS, duration / 2.0);
    double best_ramp = max_ramp, best_peak = INFINITY;
    for (int i = 0; i <= kRampCandidates; ++i) {
      const double ramp = kMinRampS + (max_ramp - kMinRampS) * i / kRampCandidates;
      if (ramp >= duration) continue;
      const double peak = std::abs(amount) * peakFactor(tau, ramp) / (duration - ramp);
      if (peak < best_peak) best_peak = peak, best_ramp = ramp;
    }
    p.ramp_s = best_ramp;
    p.values = shapedValues(amount, duration, best_ramp);
    // The motor model (CVODE) says what this profile achieves; the system is linear, so one
    // scale makes the amount exact, settled.
    const std::vector<double> done = predict(command.kind, p.values, settle_ticks);
    const double achieved = done.back();
    if (std::abs(achieved) > 0.0)
      for (double& v : p.values) v *= amount / achieved;
  }
  for (double v : p.values) p.peak = std::max(p.peak, std::abs(v));
  if (shape == ProfileShape::kShaped && p.peak > p.limit) {
    // Too tight for the smooth profile: hold a constant command and brake with the opposite
    // command over the last ticks, so the wheels stop at the end (the time-optimal shape for a
    // first-order lag under an input limit). The braking tick is sized with the motor model
    // so that the speed is zero at the end; one scale then fixes the amount.
    const std::vector<double> fast = holdAndBrakeValues(command.kind, amount, ticks, settle_ticks);
    double fast_peak = 0.0;
    for (double v : fast) fast_peak = std::max(fast_peak, std::abs(v));
    if (fast_peak < p.peak) {
      p.values = fast;
      p.peak = fast_peak;
      p.ramp_s = 0.0;
    }
  }
  const std::vector<double> done = predict(command.kind, p.values, settle_ticks);
  p.predicted_end = done[ticks - 1];
  p.predicted_final = done.back();
  if (p.peak > p.limit * (1.0 + 1e-9)) {
    std::ostringstream why;
    why << (command.kind == TimedCommandKind::kTurn ? "turn rate " : "speed ") << p.peak
        << (command.kind == TimedCommandKind::kTurn ? " rad/s" : " m/s") << " needed, limit "
        << p.limit << ": give it more than " << command.duration_s << " s";
    p.feasible = false;
    p.reason = why.str();
  }
  return p;
}

OpenLoopController::OpenLoopController(std::vector<CommandProfile> profiles)
    : profiles_(std::move(profiles)) {
  for (std::size_t i = 0; i < profiles_.size(); ++i)
    for (std::size_t j = i + 1; j < profiles_.size(); ++j) {
      const CommandProfile &a = profiles_[i], &b = profiles_[j];
      if (a.command.kind != b.command.kind) continue;
      const std::int64_t a_end = a.first_tick + static_cast<std::int64_t>(a.values.size());
      const std::int64_t b_end = b.first_tick + static_cast<std::int64_t>(b.values.size());
      if (a.first_tick < b_end && b.first_tick < a_end)
        throw InputError("open-loop commands " + std::to_string(i) + " and " + std::to_string(j) +
                         " overlap in time and are of the same kind (" +
                         (a.command.kind == TimedCommandKind::kTurn ? "turn" : "move") + ")");
    }
}

VelocityCommand OpenLoopController::command(std::int64_t tick) const {
  VelocityCommand c;
  for (const CommandProfile& p : profiles_) {
    const std::int64_t k = tick - p.first_tick;
    if (k < 0 || k >= static_cast<std::int64_t>(p.values.size())) continue;
    (p.command.kind == TimedCommandKind::kTurn ? c.turn_rate_rad_s : c.speed_m_s) += p.values[k];
  }
  return c;
}

std::int64_t OpenLoopController::endTick() const {
  std::int64_t end = 0;
  for (const CommandProfile& p : profiles_)
    end = std::max(end, p.first_tick + static_cast<std::int64_t>(p.values.size()));
  return end;
}

}  // namespace marblebot
