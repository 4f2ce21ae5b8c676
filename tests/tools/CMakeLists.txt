# tools: the map generator reproduces the committed maps, and those maps are usable.
marblebot_test(mapgen_test SOURCES mapgen_test.cpp LIBS marblebot_opencv)
add_dependencies(mapgen_test marblebot-mapgen)
target_compile_definitions(mapgen_test PRIVATE MAPGEN_BINARY="$<TARGET_FILE:marblebot-mapgen>")
# The one rule on the sources (the build enforces it too: cmake/RobotStackRule.cmake).
add_test(NAME robot_stack_rule
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 "-DMODULES=${MARBLEBOT_ROBOT_STACK}" -P ${CMAKE_CURRENT_SOURCE_DIR}/robot_stack_rule.cmake)
# tools: random office plans and scan-like renderings (marblebot-mapgen office / scan) are
# deterministic, varied, loadable by the project's map loader and reachable by the robot.
marblebot_test(mapgen_office_test SOURCES mapgen_office_test.cpp LIBS marblebot::map marblebot_opencv)
add_dependencies(mapgen_office_test marblebot-mapgen)
target_compile_definitions(mapgen_office_test PRIVATE MAPGEN_BINARY="$<TARGET_FILE:marblebot-mapgen>")
