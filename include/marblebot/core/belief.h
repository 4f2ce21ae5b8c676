#pragma once
// What the robot believes about its own pose: the estimate its localization gives, with the
// spread it reports. Robot stack (no ground truth): the episode hands it to vision and to the
// behaviour every tick.
#include "marblebot/core/pose.h"

namespace marblebot {

struct PoseBelief {
  Pose2 pose;                   ///< world frame
  double position_sd_m = 0.0;   ///< spread of the estimate (sqrt of the larger variance, m)
  double heading_sd_rad = 0.0;  ///< spread of the heading (rad)
  bool lost = false;            ///< the localizer says it is lost
};

}  // namespace marblebot
