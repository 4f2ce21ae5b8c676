# The robot's behaviour: the mission, tying the robot-stack modules together, and the wander
# placeholder. Robot stack: never links sim (only its plain sensor headers).
marblebot_module(mission
  SOURCES wander.cpp behaviours.cpp mission.cpp mission_route.cpp leg_planner.cpp
          marble_ledger.cpp camera_schedule.cpp view_coverage.cpp blocked_passages.cpp
          doorway_watch.cpp marble_place.cpp
  PUBLIC_DEPS marblebot::core marblebot::map marblebot::rooms marblebot::learning
              marblebot::control marblebot::avoidance
  PRIVATE_DEPS marblebot::planning marblebot::vision)
