# Fuzzy obstacle avoidance (issue #4). Robot stack: never links sim.
find_package(PkgConfig REQUIRED)
# GLOBAL: the app and the tests link this static library and need the target too.
if(NOT TARGET PkgConfig::FUZZYLITE)
  pkg_check_modules(FUZZYLITE REQUIRED IMPORTED_TARGET GLOBAL fuzzylite)
endif()
# The avoidance gate reads the map (which returns it explains).
marblebot_module(avoidance
  SOURCES lidar_sectors.cpp fuzzy_avoidance.cpp avoidance_gate.cpp
  PUBLIC_DEPS marblebot::core marblebot::map
  PRIVATE_DEPS PkgConfig::FUZZYLITE)
