# Open-loop timed commands, the path follower, and the bar charts of the eval subcommands
# (issue #4). Robot stack: never links sim; uses the motor model (SUNDIALS via marblebot::motor).
marblebot_module(control
  SOURCES open_loop.cpp path_follower.cpp chart.cpp
  PUBLIC_DEPS marblebot::core marblebot::motor
  PRIVATE_DEPS yaml-cpp marblebot_opencv)
