# planning module: OMPL paths keep the clearance (dense check on the distance field).
marblebot_test(path_planner_test SOURCES path_planner_test.cpp
  LIBS marblebot::planning marblebot::rooms marblebot::map)
add_dependencies(path_planner_test marblebot-mapgen)  # a generated scan-like plan (issue #14)
target_compile_definitions(path_planner_test PRIVATE
                           MARBLEBOT_MAPGEN="$<TARGET_FILE:marblebot-mapgen>")
# The straight-chain planner (--planner straight) on a hand-checked map.
marblebot_test(straight_chain_planner_test SOURCES straight_chain_planner_test.cpp
  LIBS marblebot::planning marblebot::map)
