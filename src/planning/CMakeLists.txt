# planning (issue #3): OMPL paths between points keeping a clearance on the distance field.
# OMPL 1.5 has no imported target (DEPENDENCIES.md): wrap its variables, headers SYSTEM.
find_package(ompl 1.5 REQUIRED CONFIG)
if(NOT TARGET marblebot_ompl)
  add_library(marblebot_ompl INTERFACE)
  target_include_directories(marblebot_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(marblebot_ompl INTERFACE ${OMPL_LIBRARIES})
endif()
# The straight-chain planner checks its segments with rooms' segmentKeepsClearance.
marblebot_module(planning
  SOURCES path_planner.cpp grid_planner.cpp straight_chain_planner.cpp
  PUBLIC_DEPS marblebot::core marblebot::map
  PRIVATE_DEPS marblebot_ompl marblebot::rooms)
