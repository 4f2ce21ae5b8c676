#include "camera_schedule.h"

#include <algorithm>

namespace marblebot::mission_detail {

CameraSchedule::CameraSchedule(const MissionConfig& mission, const CameraConfig& camera,
                               bool vision)
    : mission_(mission), camera_rate_hz_(camera.rate_hz), vision_(vision) {}

double CameraSchedule::rate(MissionPhase phase) const {
  double rate = 0.0;
  switch (phase) {
    case MissionPhase::kLookAround:
      rate = mission_.frame_rate_turning_hz;
      break;
    case MissionPhase::kFetchMarble:
      rate = mission_.frame_rate_approach_hz;
      break;
    case MissionPhase::kDriveToNode:
      rate = mission_.frame_rate_driving_hz;
      break;
    default:
      rate = 0.0;  // backing off, relocalizing (the pose is doubtful), done
  }
  return std::min(rate, camera_rate_hz_);
}

bool CameraSchedule::wantsFrame(double t_s, MissionPhase phase) const {
  if (!vision_) return false;
  const double r = rate(phase);
  return r > 0.0 && t_s + 1e-9 >= next_frame_s_;
}

void CameraSchedule::frameTaken(double t_s, MissionPhase phase) {
  const double r = rate(phase);
  next_frame_s_ = t_s + (r > 0 ? 1.0 / r : kIdlePeriodS);
}

void CameraSchedule::phaseChange(double t_s, MissionPhase from, MissionPhase to) {
  if (to == MissionPhase::kLookAround || to != from) next_frame_s_ = std::min(next_frame_s_, t_s);
}

}  // namespace marblebot::mission_detail
