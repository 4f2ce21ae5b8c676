#include "marblebot/mission/wander.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "marblebot/avoidance/avoidance_gate.h"
#include "marblebot/core/error.h"

namespace marblebot {

ScanClearance measureClearance(const LaserScan& scan, double half_width_m) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  ScanClearance c{kInf, kInf, kInf};
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    if (!std::isfinite(scan.ranges[i])) continue;
    const Point2 p = scan.endpointInRobotFrame(i);
    if (p.x > 0.0 && std::abs(p.y) < half_width_m) c.ahead_m = std::min(c.ahead_m, p.x);
    const double d = std::hypot(p.x, p.y);
    if (p.y >= 0.0)
      c.left_m = std::min(c.left_m, d);
    else
      c.right_m = std::min(c.right_m, d);
  }
  return c;
}

namespace {

// Side openings must lie at least this far off the heading: straight ahead is where driving
// goes anyway.
constexpr double kMinSideBearingRad = kPi / 6.0;
// Both sides count as equally open (a tie) when their closest returns differ by less (m).
constexpr double kTieM = 0.25;
// With no side opening in view, look again this soon (sim s).
constexpr double kRetryS = 0.5;
// Novelty memory: square cells of the dead-reckoned plane (m), and the scans a cell takes to
// cross at about half the cruise speed (one "pass").
constexpr double kVisitCellM = 2.0;
constexpr double kScansPerPass = 40.0;
// Distances along a bearing (m) at which the memory is read.
constexpr double kLookM[] = {2.0, 5.0, 9.0};
// Weight of straying from the preferred direction (passes per pi rad), and how much better
// (passes) an opening must be than straight on to turn for it.
constexpr double kAlignWeight = 0.5;
constexpr double kTurnGain = 0.25;
// Step of the bearings tried inside an opening (rad).
constexpr double kBearingStepRad = kPi / 18.0;

std::int64_t cellKey(double x_m, double y_m) {
  const auto i = static_cast<std::int64_t>(std::floor(x_m / kVisitCellM));
  const auto j = static_cast<std::int64_t>(std::floor(y_m / kVisitCellM));
  return (i << 32) ^ (j & 0xffffffff);
}

}  // namespace

ReactiveWander::ReactiveWander(const WanderConfig& wander, const RobotConfig& robot,
                               RandomStream random)
    : wander_(wander), robot_(robot), random_(random) {
  if (wander_.explore_max_s < wander_.explore_min_s)
    throw InputError("wander.explore_max_s " + std::to_string(wander_.explore_max_s) +
                     ": expected >= wander.explore_min_s (" +
                     std::to_string(wander_.explore_min_s) + ")");
}

void ReactiveWander::scheduleExploration(double now_s) {
  next_explore_s_ = now_s + random_.uniform(wander_.explore_min_s, wander_.explore_max_s);
  scheduled_look_ = true;
}

void ReactiveWander::trackHeading(double now_s) {
  // Dead reckoning from the commands alone (the behaviour sees no odometry): the motor lag
  // shifts a turn in time but keeps its angle, so the heading is good to a few degrees per
  // minute, enough to hold a general direction.
  if (last_stamp_s_ >= 0.0) {
    const double dt = now_s - last_stamp_s_;
    const double mid = heading_rad_ + 0.5 * last_turn_rate_ * dt;  // midpoint rule for the arc
    x_m_ += last_speed_ * dt * std::cos(mid);
    y_m_ += last_speed_ * dt * std::sin(mid);
    heading_rad_ += last_turn_rate_ * dt;
  }
  last_stamp_s_ = now_s;
  ++visits_[cellKey(x_m_, y_m_)];
  if (now_s >= next_heading_change_s_) {
    preferred_rad_ = random_.uniform(-kPi, kPi);
    next_heading_change_s_ = now_s + wander_.heading_change_s * random_.uniform(0.5, 1.5);
  }
}

int ReactiveWander::visitsAt(double x_m, double y_m) const {
  const auto it = visits_.find(cellKey(x_m, y_m));
  return it == visits_.end() ? 0 : it->second;
}

double ReactiveWander::explorationCost(double bearing_rad) const {
  double passes = 0.0;
  const double heading = heading_rad_ + bearing_rad;
  for (double d : kLookM)
    passes += visitsAt(x_m_ + d * std::cos(heading), y_m_ + d * std::sin(heading)) / kScansPerPass;
  return passes + kAlignWeight * std::abs(normalizeAngle(preferredBearing() - bearing_rad)) / kPi;
}

double ReactiveWander::preferredBearing() const {
  return normalizeAngle(preferred_rad_ - heading_rad_);
}

int ReactiveWander::tieBreak(const ScanClearance& c) {
  // Ties used to break left, which made the robot trace the same walls round and round.
  const bool tie =
      (std::isinf(c.left_m) && std::isinf(c.right_m)) || std::abs(c.left_m - c.right_m) < kTieM;
  if (tie) return random_.uniformIndex(2) == 0 ? +1 : -1;
  return c.left_m > c.right_m ? +1 : -1;
}

double ReactiveWander::bestEscapeBearing(const LaserScan& scan, double half_width_m,
                                         double wanted_m, const ScanClearance& c) {
  // Endpoints in the robot frame; the free length along bearing b is the nearest endpoint
  // ahead of the robot along b within half_width_m of that line.
  std::vector<Point2> ends;
  ends.reserve(scan.ranges.size());
  for (std::size_t i = 0; i < scan.ranges.size(); ++i)
    if (std::isfinite(scan.ranges[i])) ends.push_back(scan.endpointInRobotFrame(i));
  auto free_length = [&](double b) {
    const double ux = std::cos(b), uy = std::sin(b);
    double free = std::numeric_limits<double>::infinity();
    for (const Point2& p : ends) {
      const double along = p.x * ux + p.y * uy;
      if (along > 0.0 && std::abs(p.y * ux - p.x * uy) < half_width_m) free = std::min(free, along);
    }
    return std::min(free, scan.range_max_m);
  };
  // Candidate bearings every kBearingStepRad over the scan's field of view, first the side
  // the seed's tie-break prefers so that equal lengths go that way.
  const int side = tieBreak(c);
  const double fov_half = 0.5 * std::abs(scan.angle_increment_rad) *
                          static_cast<double>(scan.ranges.size() > 0 ? scan.ranges.size() - 1 : 0);
  double best = side * fov_half, best_free = -1.0;
  for (double step = kBearingStepRad; step <= fov_half + 1e-9; step += kBearingStepRad)
    for (int s : {side, -side}) {
      const double b = s * step;
      const double free = free_length(b);
      if (free > best_free + 0.05) best = b, best_free = free;
    }
  if (best_free < wanted_m) return side * fov_half;  // nothing clear in view: look behind
  return best;
}

bool ReactiveWander::pickSideOpening(const LaserScan& scan, bool may_pick_random,
                                     double& bearing_rad) {
  // Runs of consecutive open beams (range >= gap_range_m, or no return). A run's usable part
  // leaves at each edge the angle the robot's half width (plus a margin) takes at the range of
  // the obstacle that bounds it there (the closed beam next to the run; gap_range_m at the
  // scan's ends), so a door narrower than the robot is never chosen and a door far away
  // still is. Bearings are the beams' angles in the robot frame; the scanner's 0.1 m forward
  // offset is neglected here.
  const double half_width = robot_.radius_m + 0.15;
  auto margin = [&](double edge_range_m) {
    return std::asin(std::min(1.0, half_width / std::max(edge_range_m, half_width)));
  };
  std::vector<std::pair<double, double>> intervals;  // usable bearings [low, high] (rad)
  auto close_run = [&](double first, double last, double first_edge_m, double last_edge_m) {
    const double low = first + margin(first_edge_m), high = last - margin(last_edge_m);
    if (low > high) return;
    // Keep only the side parts: |bearing| >= kMinSideBearingRad.
    if (high >= kMinSideBearingRad) intervals.emplace_back(std::max(low, kMinSideBearingRad), high);
    if (low <= -kMinSideBearingRad)
      intervals.emplace_back(low, std::min(high, -kMinSideBearingRad));
  };
  bool in_run = false;
  double run_first = 0.0, run_last = 0.0, first_edge = wander_.gap_range_m;
  double previous_range = wander_.gap_range_m;
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double r = scan.ranges[i];
    const bool open = r >= wander_.gap_range_m;  // +inf (no return) is open, NaN is not
    const double bearing = scan.mount.theta + scan.beamAngle(i);
    if (open && !in_run) {
      in_run = true;
      run_first = bearing;
      first_edge = std::isfinite(previous_range) ? previous_range : wander_.gap_range_m;
    }
    if (open) run_last = bearing;
    if (!open && in_run) {
      in_run = false;
      close_run(run_first, run_last, first_edge, std::isfinite(r) ? r : wander_.gap_range_m);
    }
    previous_range = r;
  }
  if (in_run) close_run(run_first, run_last, first_edge, wander_.gap_range_m);
  if (intervals.empty()) return false;
  if (may_pick_random && random_.uniform01() < wander_.explore_random_share) {
    // Every opening is equally likely (a door as likely as a wide hall), then a uniform
    // bearing inside it.
    const auto& chosen = intervals[random_.uniformIndex(intervals.size())];
    bearing_rad = random_.uniform(chosen.first, chosen.second);
    return true;
  }
  // The usable bearing towards the least visited places (and the preferred direction); taken
  // only when clearly better than driving straight on.
  double best = 0.0, best_cost = explorationCost(0.0) - kTurnGain;
  for (const auto& [low, high] : intervals)
    for (double b = low;; b = std::min(high, b + kBearingStepRad)) {
      const double cost = explorationCost(b);
      if (cost < best_cost) best = b, best_cost = cost;
      if (b >= high) break;
    }
  if (best == 0.0) return false;
  bearing_rad = best;
  return true;
}

VelocityCommand ReactiveWander::decide(const LaserScan& scan) {
  const double now = scan.stamp_s;
  trackHeading(now);
  if (next_explore_s_ < 0.0) scheduleExploration(now);
  VelocityCommand command;
  if (wander_.min_beams >= 2) {
    // A lone spurious return ahead stopped the robot to turn on the spot: in the realistic
    // world (1% of beams) the global-localization wander spent 59-93% of its time turning.
    LaserScan backed = scan;
    dropLoneReturns(backed);
    command = choose(backed, now);
  } else {
    command = choose(scan, now);
  }
  last_turn_rate_ = command.turn_rate_rad_s;
  last_speed_ = command.speed_m_s;
  return command;
}

VelocityCommand ReactiveWander::choose(const LaserScan& scan, double now) {
  const double half_width = robot_.radius_m + 0.15;
  const ScanClearance c = measureClearance(scan, half_width);
  // Blocked ahead: turn on the spot; keep the chosen direction until the way is clear with
  // some margin (hysteresis), so the robot does not dither in corners.
  const double clear_again = wander_.stop_distance_m * 1.5;
  if (mode_ == Mode::kEscape && now < turn_until_s_)
    return {0.0, turn_direction_ * wander_.turn_rate_rad_s};
  if (mode_ != Mode::kEscape && c.ahead_m < wander_.stop_distance_m) {
    // Turn on the spot to the bearing with the longest free corridor; when no bearing in view
    // is clear for clear_again, turn to look behind (the scan's blind sector). Turning until
    // the way ahead was merely clear left the robot dithering in corners for tens of seconds.
    mode_ = Mode::kEscape;
    const double bearing = bestEscapeBearing(scan, half_width, clear_again, c);
    turn_direction_ = bearing > 0.0 ? +1 : -1;
    turn_until_s_ = now + std::abs(bearing) / wander_.turn_rate_rad_s;
    return {0.0, turn_direction_ * wander_.turn_rate_rad_s};
  }
  // The planned turn is done but the way is not clear (the turn's lag, a narrow corridor):
  // keep turning the same way until it is, never back (re-planning made it swing to and fro).
  if (mode_ == Mode::kEscape && c.ahead_m < clear_again)
    return {0.0, turn_direction_ * wander_.turn_rate_rad_s};
  if (mode_ == Mode::kTurnToGap && now < turn_until_s_)
    return {0.0, turn_direction_ * wander_.turn_rate_rad_s};
  if (mode_ != Mode::kDrive) {
    // After an escape (already towards the longest free corridor) or a turn into an opening,
    // drive on for a while first: looking for an opening at once after an escape turned the
    // robot back at the marble it had just turned from, to and fro for minutes.
    mode_ = Mode::kDrive;
    turn_direction_ = 0;
    scheduleExploration(now);
  }
  if (now >= next_explore_s_) {
    double bearing = 0.0;
    if (pickSideOpening(scan, scheduled_look_, bearing)) {
      // Turn on the spot towards it for |bearing| / rate seconds, then drive on.
      mode_ = Mode::kTurnToGap;
      turn_direction_ = bearing > 0 ? +1 : -1;
      turn_until_s_ = now + std::abs(bearing) / wander_.turn_rate_rad_s;
      return {0.0, turn_direction_ * wander_.turn_rate_rad_s};
    }
    next_explore_s_ = now + kRetryS;
    scheduled_look_ = false;
  }
  // Slow down as the way ahead shortens; steer gently away from the nearer side wall.
  const double slow_down = std::clamp((c.ahead_m - wander_.stop_distance_m) / 2.0, 0.3, 1.0);
  // Only walls within a metre push, so the robot does not weave between distant walls.
  auto push = [](double range) { return range < 1.0 ? 1.0 / std::max(range, 0.3) - 1.0 : 0.0; };
  const double side_push = std::clamp(push(c.right_m) - push(c.left_m), -1.0, 1.0);
  return {wander_.cruise_speed_m_s * slow_down, 0.4 * side_push};
}

}  // namespace marblebot
