# planning (issue #14): the planner comparison behind docs/planning.md (a plain program: it
# prints a Markdown table of time per query, length against the grid optimum, failures).
add_executable(planner_compare ${CMAKE_CURRENT_SOURCE_DIR}/planner_compare.cpp)
target_link_libraries(planner_compare PRIVATE marblebot::planning marblebot::rooms marblebot::map
                                              marblebot::core)
