#include "marblebot/control/path_follower.h"

#include <algorithm>
#include <cmath>

#include "marblebot/core/error.h"

namespace marblebot {
namespace {

// How far along the path (m) progress may jump forward in one call, so that a stretch of path
// passing close to an earlier one is not mistaken for it.
constexpr double kProgressWindowM = 2.0;
// Corners farther ahead than this (m) do not limit the speed (at 1.2 m/s and 0.6 m/s^2 the
// braking distance is 1.2 m).
constexpr double kCornerHorizonM = 4.0;
// A sharp turn's first vertex counts as reached when the progress along the path is this close
// to it (m): the look-ahead point then moves on past it (holding it until the robot is exactly
// there would make the pursuit circle the vertex).
constexpr double kCornerReachedM = 0.03;
// Slowest forward speed while following (m/s), so the goal is reached in finite time.
constexpr double kCreepSpeedM_S = 0.05;

struct Projection {
  double distance = INFINITY;
  double arc = 0.0;
};

Projection projectOnSegment(const Point2& p, const Point2& a, const Point2& b, double arc_a) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double len2 = dx * dx + dy * dy;
  double t = len2 > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const Point2 q{a.x + t * dx, a.y + t * dy};
  return {distance(p, q), arc_a + t * std::sqrt(len2)};
}

void requirePositive(const char* key, double value) {
  if (!(value > 0.0) || !std::isfinite(value))
    throw InputError(std::string("control.") + key + " " + std::to_string(value) +
                     ": expected a finite value > 0");
}

}  // namespace

const char* followerStatusName(FollowerStatus status) {
  switch (status) {
    case FollowerStatus::kIdle:
      return "idle";
    case FollowerStatus::kFollowing:
      return "following";
    case FollowerStatus::kArrived:
      return "arrived";
  }
  return "?";
}

PathFollower::PathFollower(const ControlConfig& control, const RobotConfig& robot)
    : control_(control),
      robot_(robot),
      turn_window_m_(control.lookahead_min_m + control.lookahead_time_s * control.max_speed_m_s) {
  requirePositive("lookahead_min_m", control.lookahead_min_m);
  requirePositive("sharp_turn_deg", control.sharp_turn_deg);
  requirePositive("max_speed_m_s", control.max_speed_m_s);
  requirePositive("lateral_accel_m_s2", control.lateral_accel_m_s2);
  requirePositive("decel_m_s2", control.decel_m_s2);
  requirePositive("goal_tolerance_m", control.goal_tolerance_m);
  requirePositive("turn_in_place_rad", control.turn_in_place_rad);
  requirePositive("heading_gain", control.heading_gain);
}

void PathFollower::setPath(std::vector<Point2> path, std::vector<double> room_m) {
  if (path.empty()) throw InputError("path follower: empty path");
  for (const Point2& p : path)
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
      throw InputError("path follower: path point not finite");
  if (!room_m.empty() && room_m.size() != path.size())
    throw InputError("path follower: " + std::to_string(room_m.size()) + " clearances for " +
                     std::to_string(path.size()) + " path points");
  for (const double r : room_m)
    if (!(r >= 0.0)) throw InputError("path follower: clearance not >= 0");
  path_ = std::move(path);
  room_ = std::move(room_m);
  turning_in_place_ = true;
  arc_.assign(path_.size(), 0.0);
  for (std::size_t i = 1; i < path_.size(); ++i)
    arc_[i] = arc_[i - 1] + distance(path_[i - 1], path_[i]);
  total_length_ = arc_.back();
  turn_.assign(path_.size(), 0.0);
  for (std::size_t i = 1; i + 1 < path_.size(); ++i) {
    const Point2 a = path_[i - 1], b = path_[i], c = path_[i + 1];
    if (distance(a, b) <= 0.0 || distance(b, c) <= 0.0) continue;
    turn_[i] = angleDifference(std::atan2(c.y - b.y, c.x - b.x), std::atan2(b.y - a.y, b.x - a.x));
  }
  progress_m_ = 0.0;
  segment_ = 0;
  status_ = FollowerStatus::kFollowing;
}

Point2 PathFollower::pointAt(double arc_m) const {
  if (arc_m >= total_length_) return path_.back();
  const auto it = std::upper_bound(arc_.begin(), arc_.end(), arc_m);
  const std::size_t i = static_cast<std::size_t>(std::max<std::ptrdiff_t>(1, it - arc_.begin()));
  const double len = arc_[i] - arc_[i - 1];
  const double t = len > 0 ? (arc_m - arc_[i - 1]) / len : 0.0;
  return {path_[i - 1].x + t * (path_[i].x - path_[i - 1].x),
          path_[i - 1].y + t * (path_[i].y - path_[i - 1].y)};
}

void PathFollower::updateProgress(const Point2& p) {
  if (path_.size() < 2) return;
  Projection best;
  std::size_t best_segment = segment_;
  for (std::size_t i = segment_; i + 1 < path_.size(); ++i) {
    if (arc_[i] > progress_m_ + kProgressWindowM) break;
    const Projection q = projectOnSegment(p, path_[i], path_[i + 1], arc_[i]);
    if (q.distance < best.distance - 1e-9) best = q, best_segment = i;
  }
  if (best.arc >= progress_m_) {
    progress_m_ = best.arc;
    segment_ = best_segment;
  }
}

double PathFollower::crossTrackError(const Point2& p) const {
  if (path_.empty()) return 0.0;
  if (path_.size() == 1) return distance(p, path_[0]);
  double best = INFINITY;
  for (std::size_t i = 0; i + 1 < path_.size(); ++i)
    best = std::min(best, projectOnSegment(p, path_[i], path_[i + 1], 0.0).distance);
  return best;
}

// Net turn (signed) over the window; with control.turn_window_peak the cumulative turn of
// largest size within it, so that an S-bend counts as its first turn.
double PathFollower::signedTurnFrom(std::size_t vertex) const {
  double turn = 0.0, peak = 0.0;
  for (std::size_t k = vertex; k + 1 < path_.size() && arc_[k] <= arc_[vertex] + turn_window_m_;
       ++k) {
    turn += turn_[k];
    if (std::abs(turn) > std::abs(peak)) peak = turn;
  }
  return control_.turn_window_peak ? peak : turn;
}

double PathFollower::turnFrom(std::size_t vertex) const {
  return std::abs(signedTurnFrom(vertex));
}

std::size_t PathFollower::heldVertex(double arc_m) const {
  const double sharp = degToRad(control_.sharp_turn_deg);
  for (std::size_t i = segment_ + 1; i + 1 < path_.size() && arc_[i] < arc_m; ++i) {
    if (progress_m_ >= arc_[i] - kCornerReachedM) continue;  // reached (progress only grows)
    if (turnFrom(i) >= sharp) return i;
  }
  return path_.size();
}

double PathFollower::lookaheadArc(double arc_m) const {
  const std::size_t held = heldVertex(arc_m);
  return held < path_.size() ? arc_[held] : arc_m;
}

double PathFollower::turnInPlaceRad(std::size_t vertex) const {
  const bool narrow = control_.narrow_room_m > 0.0 && vertex < room_.size() &&
                      room_[vertex] < control_.narrow_room_m;
  return narrow ? std::min(control_.turn_in_place_rad, control_.narrow_turn_in_place_rad)
                : control_.turn_in_place_rad;
}

// At a vertex where the path turns by `window_turn` (rad, absolute, over the turn window) the
// robot may pass at corner_speed (>= 90 deg) up to max speed (-> 0); with slow_for_spot_turns
// at corner_speed when the vertex's own turn, `spot_turn`, is turned on the spot.
double PathFollower::cornerSpeed(std::size_t i, double window_turn, double spot_turn) const {
  const bool turns_on_the_spot = control_.slow_for_spot_turns && spot_turn > turnInPlaceRad(i);
  const double share =
      turns_on_the_spot ? 0.0 : std::clamp(1.0 - window_turn / (kPi / 2.0), 0.0, 1.0);
  return control_.corner_speed_m_s + (control_.max_speed_m_s - control_.corner_speed_m_s) * share;
}

// Speed allowed now by the corners ahead: each vertex's corner speed, braking at decel_m_s2.
// With held_turn_from_heading the vertex the look-ahead point is held at counts the turn from
// the direction the robot comes to it in (the bearing from `here`), not from the leg before it.
double PathFollower::cornerSpeedLimit(const Point2& here) const {
  const std::size_t held =
      control_.held_turn_from_heading ? heldVertex(progress_m_ + lookahead_m_) : path_.size();
  double limit = control_.max_speed_m_s;
  for (std::size_t i = segment_ + 1; i + 1 < path_.size(); ++i) {
    const double d = arc_[i] - progress_m_;
    if (d > kCornerHorizonM) break;
    double window_turn = turnFrom(i);
    double spot_turn = std::abs(turn_[i]);
    if (i == held && distance(here, path_[i]) > kCornerReachedM) {
      const double slant =
          angleDifference(std::atan2(path_[i].y - here.y, path_[i].x - here.x),
                          std::atan2(path_[i].y - path_[i - 1].y, path_[i].x - path_[i - 1].x));
      window_turn = std::max(window_turn, std::abs(signedTurnFrom(i) - slant));
      spot_turn = std::max(spot_turn, std::abs(turn_[i] - slant));
    }
    const double v_corner = cornerSpeed(i, window_turn, spot_turn);
    limit = std::min(limit,
                     std::sqrt(v_corner * v_corner + 2.0 * control_.decel_m_s2 * std::max(0.0, d)));
  }
  return limit;
}

VelocityCommand PathFollower::command(const Pose2& estimate) {
  if (status_ != FollowerStatus::kFollowing) return {};
  const Point2 here{estimate.x, estimate.y};
  updateProgress(here);
  const double to_goal = distance(here, path_.back());
  if (to_goal < control_.goal_tolerance_m &&
      remainingDistance() < 2.0 * control_.goal_tolerance_m) {
    status_ = FollowerStatus::kArrived;
    last_speed_ = 0.0;
    return {};
  }
  const double lookahead =
      control_.lookahead_min_m + control_.lookahead_time_s * std::abs(last_speed_);
  lookahead_m_ = lookahead;
  const Point2 target = pointAt(lookaheadArc(progress_m_ + lookahead));
  const double dx = target.x - here.x, dy = target.y - here.y;
  const double chord = std::max(std::hypot(dx, dy), 1e-6);
  const double alpha = angleDifference(std::atan2(dy, dx), estimate.theta);
  lookahead_bearing_rad_ = alpha;
  const double max_turn = robot_.max_turn_rate_rad_s;
  // Turn on the spot when the look-ahead point lies far off the heading, until it is nearly
  // ahead (hysteresis: a pure-pursuit arc started at a large heading error swings wide of the
  // path). A new path starts with this alignment.
  // At a narrow vertex (control.narrow_room_m) the threshold is narrow_turn_in_place_rad: the
  // vertex passed last and the next one count.
  const double turn_in_place = std::min(turnInPlaceRad(segment_), turnInPlaceRad(segment_ + 1));
  if (std::abs(alpha) > turn_in_place) turning_in_place_ = true;
  if (turning_in_place_ && std::abs(alpha) < kAlignedFraction * turn_in_place)
    turning_in_place_ = false;
  if (turning_in_place_) {
    last_speed_ = 0.0;
    return {0.0, std::clamp(control_.heading_gain * alpha, -max_turn, max_turn)};
  }
  // Pure pursuit: the arc through the look-ahead point has curvature 2 sin(alpha) / chord.
  const double curvature = 2.0 * std::sin(alpha) / std::max(chord, control_.min_pursuit_chord_m);
  double v = std::min({control_.max_speed_m_s, robot_.max_speed_m_s, cornerSpeedLimit(here),
                       std::sqrt(2.0 * control_.decel_m_s2 * remainingDistance())});
  if (std::abs(curvature) > 1e-9)
    v = std::min(v, std::sqrt(control_.lateral_accel_m_s2 / std::abs(curvature)));
  if (std::abs(curvature) * v > max_turn) v = max_turn / std::abs(curvature);
  v = std::max(v, kCreepSpeedM_S);
  last_speed_ = v;
  return {v, std::clamp(v * curvature, -max_turn, max_turn)};
}

}  // namespace marblebot
