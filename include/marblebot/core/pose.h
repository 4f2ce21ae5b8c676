#pragma once
// Planar poses and angles. World frame: x east, y north, theta counter-clockwise from +x,
// normalised to (-pi, pi]. Metres and radians throughout.
#include <algorithm>
#include <cmath>
#include <numbers>

namespace marblebot {

constexpr double kPi = std::numbers::pi;

/// Wraps an angle to (-pi, pi] (radians).
inline double normalizeAngle(double angle_rad) {
  if (!std::isfinite(angle_rad)) return angle_rad;
  double wrapped = std::remainder(angle_rad, 2.0 * kPi);  // in [-pi, pi]
  if (wrapped <= -kPi) wrapped += 2.0 * kPi;
  return wrapped;
}

/// Smallest signed difference a - b, in (-pi, pi].
inline double angleDifference(double a_rad, double b_rad) {
  return normalizeAngle(a_rad - b_rad);
}

constexpr double degToRad(double deg) {
  return deg * kPi / 180.0;
}
constexpr double radToDeg(double rad) {
  return rad * 180.0 / kPi;
}

struct Point2 {
  double x = 0.0;  ///< m
  double y = 0.0;  ///< m
};

/// A rigid transform in the plane: position (m) and heading (rad, CCW from +x).
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;

  /// this * other: `other` expressed in this pose's frame, returned in the parent frame.
  Pose2 compose(const Pose2& other) const {
    const double c = std::cos(theta), s = std::sin(theta);
    return {x + c * other.x - s * other.y, y + s * other.x + c * other.y,
            normalizeAngle(theta + other.theta)};
  }
  /// The inverse transform.
  Pose2 inverse() const {
    const double c = std::cos(theta), s = std::sin(theta);
    return {-c * x - s * y, s * x - c * y, normalizeAngle(-theta)};
  }
  /// A point given in this pose's frame, returned in the parent frame.
  Point2 transform(const Point2& p) const {
    const double c = std::cos(theta), s = std::sin(theta);
    return {x + c * p.x - s * p.y, y + s * p.x + c * p.y};
  }
  bool isFinite() const { return std::isfinite(x) && std::isfinite(y) && std::isfinite(theta); }
};

inline double distance(const Point2& a, const Point2& b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}
inline double distance(const Pose2& a, const Pose2& b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}
/// Distance (m) from p to the segment a-b (to a when a == b).
inline double distanceToSegment(const Point2& p, const Point2& a, const Point2& b) {
  const double dx = b.x - a.x, dy = b.y - a.y, length_sq = dx * dx + dy * dy;
  const double u = length_sq > 0.0
                       ? std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / length_sq, 0.0, 1.0)
                       : 0.0;
  return std::hypot(p.x - (a.x + u * dx), p.y - (a.y + u * dy));
}

/// Robot velocity command in the robot frame: forward speed (m/s) and turn rate (rad/s, CCW
/// positive; note the seed's convention is the opposite sign, positive turning right).
struct VelocityCommand {
  double speed_m_s = 0.0;
  double turn_rate_rad_s = 0.0;
};

}  // namespace marblebot
