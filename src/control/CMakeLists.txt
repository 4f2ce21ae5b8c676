# Open-loop timed commands and the path follower (issue #4). Robot stack: never links sim; uses
# the motor model (SUNDIALS via marblebot::motor).
marblebot_module(control
  SOURCES open_loop.cpp path_follower.cpp
  PUBLIC_DEPS marblebot::core marblebot::motor
  PRIVATE_DEPS yaml-cpp)
