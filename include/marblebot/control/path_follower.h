#pragma once
// Closed-loop path following: pure pursuit (Coulter, "Implementation of the Pure Pursuit Path
// Tracking Algorithm", CMU-RI-TR-92-01, 1992) on the robot's pose estimate, with a look-ahead
// that grows with speed, speed limits from the curvature, before sharp corners and before the
// goal (v^2 = v_corner^2 + 2 a d), and a turn on the spot when the path lies far off the
// heading. Progress along the path only moves forward, so a path that passes near itself is
// not short-cut. A turn is measured over the look-ahead at cruise speed, so that a planner's
// path that turns a corner in many small vertices slows the robot as one corner does; the
// look-ahead point is held at the first vertex of a sharp turn (control.sharp_turn_deg) until
// the robot is there, so pure pursuit does not cut inside it. Two opt-in keys (issue #19):
// control.slow_for_spot_turns brings the robot to corner speed before a vertex it will turn on
// the spot, and control.min_pursuit_chord_m keeps the pursuit arc's chord from shrinking to the
// few centimetres left to a held vertex (where a small heading error asks for a swerve).
// Three more: control.narrow_room_m turns on the spot from a smaller heading error at vertices
// where the path leaves little room beside the robot (the clearance given with the path),
// control.held_turn_from_heading measures the turn at the held vertex from the direction the
// robot comes to it in, and
// control.turn_window_peak takes a turn over the window as its largest heading change, so that
// an S-bend is not netted out to a straight.
#include <vector>

#include "marblebot/core/config.h"
#include "marblebot/core/pose.h"

namespace marblebot {

enum class FollowerStatus {
  kIdle,       ///< no path
  kFollowing,  ///< driving along the path
  kArrived,    ///< within goal_tolerance_m of the last point; commands are zero
};
const char* followerStatusName(FollowerStatus status);

class PathFollower {
 public:
  /// Throws InputError for options out of range (names the key).
  PathFollower(const ControlConfig& control, const RobotConfig& robot);

  /// A new path (world m, >= 1 point, finite; else InputError); progress restarts at its start.
  /// `room_m`, if given, holds for each vertex the path's clearance beyond the robot's radius
  /// around it (m, >= 0; one per point, else InputError), for control.narrow_room_m. Empty: room
  /// everywhere.
  void setPath(std::vector<Point2> path, std::vector<double> room_m = {});
  /// The command for this tick from the pose estimate (world frame). Zero when idle or arrived.
  VelocityCommand command(const Pose2& estimate);

  FollowerStatus status() const { return status_; }
  /// Distance (m) from p to the path polyline (0 for an empty path).
  double crossTrackError(const Point2& p) const;
  /// Path length (m) still ahead of the last projection.
  double remainingDistance() const { return total_length_ - progress_m_; }
  /// Bearing (rad, robot frame, CCW) of the current look-ahead point: a goal direction for
  /// the fuzzy avoidance to blend with.
  double lookaheadBearing() const { return lookahead_bearing_rad_; }
  const std::vector<Point2>& path() const { return path_; }

 private:
  Point2 pointAt(double arc_m) const;
  void updateProgress(const Point2& p);
  /// Speed allowed now by the corners ahead (the robot at `here`).
  double cornerSpeedLimit(const Point2& here) const;
  /// The heading error (rad) that turns on the spot at vertex i: control.turn_in_place_rad, or
  /// narrow_turn_in_place_rad where the room beside the path there is narrow.
  double turnInPlaceRad(std::size_t vertex) const;
  /// Speed (m/s) at which the robot may pass vertex i, turning by `window_turn` over the turn
  /// window and by `spot_turn` at the vertex itself (rad, absolute).
  double cornerSpeed(std::size_t i, double window_turn, double spot_turn) const;
  /// The first vertex of a sharp turn before arc `arc_m` that the progress has not reached: the
  /// look-ahead point is held there. None: path_.size().
  std::size_t heldVertex(double arc_m) const;
  /// Heading change (rad, absolute) of the path over [arc_[i], arc_[i] + turn window].
  double turnFrom(std::size_t vertex) const;
  double signedTurnFrom(std::size_t vertex) const;  ///< the same, signed (CCW > 0)
  /// Where the look-ahead point goes (arc length): `arc_m`, or the first vertex of a sharp
  /// turn before it that the progress has not reached yet.
  double lookaheadArc(double arc_m) const;
  ControlConfig control_;
  RobotConfig robot_;
  std::vector<Point2> path_;
  std::vector<double> arc_;     ///< arc length at each vertex
  std::vector<double> turn_;    ///< signed heading change at each vertex (rad; 0 at the ends)
  std::vector<double> room_;    ///< clearance beyond the robot's radius at each vertex (m)
  double turn_window_m_ = 0.0;  ///< look-ahead at cruise speed: turns are summed over this
  double total_length_ = 0.0;
  double progress_m_ = 0.0;
  std::size_t segment_ = 0;
  double last_speed_ = 0.0;
  double lookahead_bearing_rad_ = 0.0;
  double lookahead_m_ = 0.0;  ///< the look-ahead of the last command (m)
  FollowerStatus status_ = FollowerStatus::kIdle;
  bool turning_in_place_ = false;  ///< aligning with the look-ahead point before driving on
  static constexpr double kAlignedFraction = 0.3;  ///< of turn_in_place_rad: aligned again
};

}  // namespace marblebot
