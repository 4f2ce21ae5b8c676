# rooms + planning (issue #3): decomposition + nodes + coverage + route on bigworld; one OMPL query.
marblebot_benchmark(rooms_bench SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/rooms_bench.cpp
  LIBS marblebot::rooms marblebot::planning marblebot::map)
