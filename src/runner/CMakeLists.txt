# The episode (the tick loop, the one place that holds the simulator and the robot stack
# together), its shared observers, and `run`'s outputs.
marblebot_module(runner
  SOURCES episode.cpp observers.cpp run.cpp agent_env.cpp agent_env_reference.cpp oracle_tour.cpp
  PUBLIC_DEPS marblebot::core marblebot::map marblebot::report marblebot::mission marblebot::sim
  PRIVATE_DEPS marblebot::localization marblebot::vision marblebot::planning marblebot::rooms)
target_compile_definitions(marblebot_runner PRIVATE MARBLEBOT_VERSION="${PROJECT_VERSION}")
