# The tick loop: the one place that holds the simulator and the robot stack together.
marblebot_module(runner
  SOURCES run.cpp
  PUBLIC_DEPS marblebot::core marblebot::map marblebot::report marblebot::mission
  PRIVATE_DEPS marblebot::sim marblebot::localization marblebot::vision)
target_compile_definitions(marblebot_runner PRIVATE MARBLEBOT_VERSION="${PROJECT_VERSION}")
