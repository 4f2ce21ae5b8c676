# mission module: the wander behaviours, and the mission's phase machine on synthetic beliefs,
# scans and marble maps (no simulator).
marblebot_test(wander_test SOURCES wander_test.cpp LIBS marblebot::mission)
marblebot_test(mission_test SOURCES mission_test.cpp
  LIBS marblebot::mission marblebot::vision marblebot::map)
# The view coverage is private to the mission library: the test reaches its header directly.
marblebot_test(view_coverage_test SOURCES view_coverage_test.cpp
  LIBS marblebot::mission marblebot::map marblebot::rooms)
target_include_directories(view_coverage_test PRIVATE ${PROJECT_SOURCE_DIR}/src/mission)
# Blocked passages are private to the mission library too.
marblebot_test(blocked_passages_test SOURCES blocked_passages_test.cpp
  LIBS marblebot::mission marblebot::map)
target_include_directories(blocked_passages_test PRIVATE ${PROJECT_SOURCE_DIR}/src/mission)
# So is the leg planner.
marblebot_test(leg_planner_test SOURCES leg_planner_test.cpp
  LIBS marblebot::mission marblebot::map marblebot::planning marblebot::rooms)
target_include_directories(leg_planner_test PRIVATE ${PROJECT_SOURCE_DIR}/src/mission)
# And the doorway watch.
marblebot_test(doorway_watch_test SOURCES doorway_watch_test.cpp
  LIBS marblebot::mission marblebot::map)
target_include_directories(doorway_watch_test PRIVATE ${PROJECT_SOURCE_DIR}/src/mission)
# And whether a marble can stand near its mapped place.
marblebot_test(marble_place_test SOURCES marble_place_test.cpp
  LIBS marblebot::mission marblebot::map)
target_include_directories(marble_place_test PRIVATE ${PROJECT_SOURCE_DIR}/src/mission)
