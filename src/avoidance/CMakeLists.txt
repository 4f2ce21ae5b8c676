# Fuzzy obstacle avoidance (issue #4). Robot stack: never links sim.
find_package(PkgConfig REQUIRED)
# GLOBAL: the app and the tests link this static library and need the target too.
if(NOT TARGET PkgConfig::FUZZYLITE)
  pkg_check_modules(FUZZYLITE REQUIRED IMPORTED_TARGET GLOBAL fuzzylite)
endif()
marblebot_module(avoidance
  SOURCES lidar_sectors.cpp fuzzy_avoidance.cpp
  PUBLIC_DEPS marblebot::core
  PRIVATE_DEPS PkgConfig::FUZZYLITE)
