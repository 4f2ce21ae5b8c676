#pragma once
// Included by every header of the simulator (include/marblebot/sim/). The robot stack never
// sees the simulator (DESIGN.md, the one rule): its libraries are compiled with
// MARBLEBOT_ROBOT_STACK defined (cmake/RobotStackRule.cmake), so including a simulator header
// there, directly or through another header, stops the build here.
#ifdef MARBLEBOT_ROBOT_STACK
#error \
    "a robot-stack library includes a simulator header (marblebot/sim/...): the robot stack sees sensor readings only (DESIGN.md, the one rule)"
#endif
