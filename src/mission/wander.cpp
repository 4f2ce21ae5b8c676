#include "marblebot/mission/wander.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace marblebot {

ScanClearance measureClearance(const LaserScan& scan, double half_width_m) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  ScanClearance c{kInf, kInf, kInf};
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double r = scan.ranges[i];
    if (!std::isfinite(r)) continue;
    const double a = scan.beamAngle(i);
    const Point2 p = scan.mount.transform({r * std::cos(a), r * std::sin(a)});
    if (p.x > 0.0 && std::abs(p.y) < half_width_m) c.ahead_m = std::min(c.ahead_m, p.x);
    const double d = std::hypot(p.x, p.y);
    if (p.y >= 0.0)
      c.left_m = std::min(c.left_m, d);
    else
      c.right_m = std::min(c.right_m, d);
  }
  return c;
}

ReactiveWander::ReactiveWander(const WanderConfig& wander, const RobotConfig& robot,
                               RandomStream random)
    : wander_(wander), robot_(robot), random_(random) {}

VelocityCommand ReactiveWander::decide(const LaserScan& scan) {
  const double half_width = robot_.radius_m + 0.15;
  const ScanClearance c = measureClearance(scan, half_width);
  // Blocked ahead: turn on the spot; keep the chosen direction until the way is clear with
  // some margin (hysteresis), so the robot does not dither in corners.
  const double clear_again = wander_.stop_distance_m * 1.5;
  if (c.ahead_m < wander_.stop_distance_m || (turn_direction_ != 0 && c.ahead_m < clear_again)) {
    if (turn_direction_ == 0) {
      turn_direction_ = c.left_m >= c.right_m ? +1 : -1;
      extra_turn_scans_ = static_cast<int>(random_.uniformIndex(15));  // up to 1.5 s more
    }
    return {0.0, turn_direction_ * wander_.turn_rate_rad_s};
  }
  if (turn_direction_ != 0 && extra_turn_scans_ > 0) {
    --extra_turn_scans_;
    return {0.0, turn_direction_ * wander_.turn_rate_rad_s};
  }
  turn_direction_ = 0;
  // Slow down as the way ahead shortens; steer gently away from the nearer side wall.
  const double slow_down = std::clamp((c.ahead_m - wander_.stop_distance_m) / 2.0, 0.3, 1.0);
  // Only walls within a metre push, so the robot does not weave between distant walls.
  auto push = [](double range) { return range < 1.0 ? 1.0 / std::max(range, 0.3) - 1.0 : 0.0; };
  const double side_push = std::clamp(push(c.right_m) - push(c.left_m), -1.0, 1.0);
  return {wander_.cruise_speed_m_s * slow_down, 0.4 * side_push};
}

}  // namespace marblebot
