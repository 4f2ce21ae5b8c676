#pragma once
// Where the camera's time goes (private to the mission library): frames at a rate set by the
// mission's phase (mission.frame_rate_*_hz, at most camera.rate_hz): fast while looking around
// a node, slower on the way to a marble, slowest between nodes, none while backing off,
// relocalizing (the pose is doubtful) or done. A phase change, and every look-around, takes
// the next frame at once.
#include "marblebot/core/config.h"
#include "marblebot/mission/mission.h"

namespace marblebot::mission_detail {

class CameraSchedule {
 public:
  /// vision: false takes no frames at all (--vision off).
  CameraSchedule(const MissionConfig& mission, const CameraConfig& camera, bool vision);

  /// Frames per sim second in `phase` (0: none).
  double rate(MissionPhase phase) const;
  /// Whether a frame is due at t_s (sim s) in `phase`.
  bool wantsFrame(double t_s, MissionPhase phase) const;
  /// A frame was taken at t_s in `phase`: the next one is due a period later.
  void frameTaken(double t_s, MissionPhase phase);
  /// The phase changes from `from` to `to` at t_s.
  void phaseChange(double t_s, MissionPhase from, MissionPhase to);

 private:
  /// After a frame in a phase that takes none, the next is due this much later (sim s); a
  /// phase change brings it forward.
  static constexpr double kIdlePeriodS = 1.0;

  MissionConfig mission_;
  double camera_rate_hz_;
  bool vision_;
  double next_frame_s_ = 0.0;
};

}  // namespace marblebot::mission_detail
